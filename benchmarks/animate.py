"""How much do the behaviour rules, lip sync and the synthesis add to the analysis?

Times, on the same long signal in one run: the analysis (with spectral phones, the faster
mode, and with recognition); behaviour generation, loudness scaling, layering and sampling
at 30 fps, with and without lip sync; and the JSON writer. Targets:

- behaviour generation plus synthesis (without lip sync) at most 5 % of the analysis time;
- lip sync adds at most 5 % to the time of ``animate`` with recognition excluded: loading
  the recording (a 16 kHz WAV, the cheapest to read), the analysis with spectral phones,
  and generation, synthesis and the JSON written to disk, with the recognised phones.

Run: ``python benchmarks/animate.py [--seconds 60] [--repeat 5]``.
"""

from __future__ import annotations

import os
import shutil
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import soundfile
from analysis import EXAMPLE, best_time, options, recognised

from paraface.analysis import analyze_signal
from paraface.atomic import write_text_atomically
from paraface.audio import load
from paraface.behavior import GENERATORS, generate_behaviors
from paraface.performance import perform
from paraface.synthesis import sample, scale_by_loudness

MAX_SHARE = 0.05
NOT_LIPS = frozenset(GENERATORS) - {"lip_sync"}


def paired_best(a: Callable[[], Any], b: Callable[[], Any], repeat: int) -> tuple[float, float]:
    """The fastest of ``repeat`` calls of each, made in turns."""
    times: tuple[list[float], list[float]] = ([], [])
    for _ in range(repeat):
        for run, out in zip((a, b), times, strict=True):
            start = time.perf_counter()
            run()
            out.append(time.perf_counter() - start)
    return min(times[0]), min(times[1])


def verdict(share: float) -> str:
    return "met" if share <= MAX_SHARE else "NOT met"


def main() -> None:
    args = options(__doc__).parse_args()
    signal, profile, analysis = recognised(args.seconds)
    schedule = generate_behaviors(analysis, profile, seed=0)
    scaled = scale_by_loudness(schedule, analysis, profile)

    folder = Path(tempfile.mkdtemp())
    recording = folder / "bench.wav"
    soundfile.write(recording, signal.samples, signal.sample_rate, subtype="PCM_16")

    def everything(rules: frozenset[str] | None) -> None:
        text = perform(analysis, profile, rules=rules).to_json()
        write_text_atomically(folder / "bench.animation.json", text)

    rows = {
        "load (16 kHz WAV)": lambda: load(recording),
        "analyze_signal (spectral)": lambda: analyze_signal(signal, profile, phones="spectral"),
        "analyze_signal (recognize, default jobs)": lambda: analyze_signal(signal, profile),
        "generate_behaviors": lambda: generate_behaviors(analysis, profile, seed=0),
        "scale_by_loudness": lambda: scale_by_loudness(schedule, analysis, profile),
        "sample (layer, shape) at 30 fps": lambda: sample(
            scaled, profile, duration_s=analysis.duration_s, fps=30.0
        ),
        "sample at 60 fps": lambda: sample(
            scaled, profile, duration_s=analysis.duration_s, fps=60.0
        ),
        "perform without lip sync": lambda: perform(analysis, profile, rules=NOT_LIPS),
        "perform (all rules)": lambda: perform(analysis, profile),
    }
    # the rows after the analyses take milliseconds: more calls make their best reliable
    times = {
        name: best_time(run, args.repeat if name.startswith("analyze") else 6 * args.repeat)
        for name, run in rows.items()
    }
    # the two that give lip sync's share alternate, so both see the same load
    without, with_all = paired_best(
        lambda: everything(NOT_LIPS), lambda: everything(None), 20 * args.repeat
    )
    times["perform + JSON written, without lip sync"] = without
    times["perform + JSON written (all rules)"] = with_all
    audio_s = signal.duration_s
    spectral = times["analyze_signal (spectral)"]
    n_visemes = sum(b.kind == "viseme" for b in schedule)
    print(
        f"Input: {EXAMPLE.name} tiled to {audio_s:.1f} s; {len(schedule)} behaviours "
        f"({n_visemes} visemes); best of {args.repeat}; cpu count {os.cpu_count()}\n"
    )
    print("| step | seconds | real time | share of analysis (spectral) |")
    print("|---|---:|---:|---:|")
    for name, seconds in times.items():
        print(f"| {name} | {seconds:.4f} | {audio_s / seconds:.0f}x | {seconds / spectral:.1%} |")

    rules = times["perform without lip sync"]
    for label, base in (
        ("spectral", spectral),
        ("recognize", times["analyze_signal (recognize, default jobs)"]),
    ):
        share = rules / base
        print(
            f"- behaviour generation + synthesis (no lip sync) ≤ {MAX_SHARE:.0%} of the "
            f"analysis ({label}): {share:.1%} — {verdict(share)}"
        )
    with_lips = times["load (16 kHz WAV)"] + spectral + times["perform + JSON written (all rules)"]
    lips = (
        times["perform + JSON written (all rules)"]
        - times["perform + JSON written, without lip sync"]
    )
    share = lips / with_lips
    print(
        f"- lip sync adds ≤ {MAX_SHARE:.0%} to animate, recognition excluded: "
        f"{lips * 1000:.1f} ms of {with_lips * 1000:.0f} ms = {share:.1%} — {verdict(share)}"
    )
    shutil.rmtree(folder)


if __name__ == "__main__":
    main()
