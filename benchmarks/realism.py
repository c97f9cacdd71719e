"""The face beside people: the figures of ``paraface evaluate`` that have a human band, on
the benchmark corpus (``corpus.py``), for the default preset and the paper's.

For each recording (phones from the spectral fallback: lip sync plays no part here) and for
the long ones pooled (LibriVox joined and the TTS paragraphs), it prints head s.d. per axis
and angular speed while speaking, the still share, nods and brow raises per minute,
head-motion peaks near an accent against chance, blinks per minute while speaking, the
variety of blinks, the gaze on the listener and head turns per minute. Then the first
saccade times of the five
LibriVox lines animated with the same seed, which must all differ. With ``--seeds N`` the
pooled figures again for seeds 0..N-1, as mean and range: 1.5 min of speech holds a few
dozen nods and blinks, and the spread over seeds is what a figure's difference has to
exceed to mean anything.

With ``--live`` the same figures for the live mode: each recording streamed through the
engine in 10 ms blocks, its frames (60 fps) as the animation and the behaviours it decided
as the schedule; what counts as speaking comes from the offline analysis, as for a capture.

Run: ``python benchmarks/realism.py [--profile neutral] [--profile albrecht2002] [--seeds 5]
[--live]``.
"""

from __future__ import annotations

import argparse
from types import SimpleNamespace

import numpy as np
from corpus import corpus

import paraface
from paraface.audio import load
from paraface.channels import CHANNEL_UNITS
from paraface.evaluate.behaviour import from_performance, realism_statistics
from paraface.profile import load_profile
from paraface.stream import StreamEngine
from paraface.synthesis.model import Animation

POOLED = ("librivox_joined", "tts_explain", "tts_questions")
KEYS = (
    ("head_sd_pitch", "sd pitch", "{:.1f}"),
    ("head_sd_yaw", "sd yaw", "{:.1f}"),
    ("head_sd_roll", "sd roll", "{:.1f}"),
    ("speaking_speed_median", "speed med", "{:.1f}"),
    ("speaking_speed_p95", "speed p95", "{:.0f}"),
    ("head_still", "still", "{:.0%}"),
    ("nods_per_min", "nods/min", "{:.1f}"),
    ("brows_per_min", "brows/min", "{:.1f}"),
    ("peaks_near_accent", "peaks@acc", "{:.2f}"),
    ("peaks_chance", "chance", "{:.2f}"),
    ("blink_rate_speaking", "blinks/min", "{:.1f}"),
    ("blink_duration_cv", "blink CV", "{:.2f}"),
    ("blink_closure_sd", "closure sd", "{:.2f}"),
    ("gaze_on_listener", "gaze on", "{:.0%}"),
)


def streamed(path, *, profile: str, seed: int = 0) -> SimpleNamespace:
    """The live mode's performance of ``path``, with what ``from_performance`` reads."""
    signal = load(path)
    engine = StreamEngine(load_profile(profile), seed=seed)
    frames = []
    for start in range(0, len(signal.samples), 160):
        frames += engine.push(signal.samples[start : start + 160])
    frames += engine.finish()
    fps = engine.params.fps
    channels = {c: np.array([f.channels[c] for f in frames]) for c in frames[0].channels}
    animation = Animation(fps, (len(frames) - 1) / fps, channels, dict(CHANNEL_UNITS))
    analysis = paraface.analyze(signal, profile=profile, phones="spectral")
    return SimpleNamespace(animation=animation, analysis=analysis, schedule=engine.behaviors)


def offline(path, *, profile: str, seed: int = 0):
    return paraface.animate(path, phones="spectral", profile=profile, seed=seed)


def turns_per_min(performances: list) -> float:
    turns = sum(
        b.kind in ("head_turn", "head_tilt") for perf in performances for b in perf.schedule
    )
    return turns / (sum(perf.analysis.duration_s for perf in performances) / 60.0)


def row(name: str, materials: list, performances: list) -> str:
    stats = {s.key: s.value for s in realism_statistics(materials)}
    cells = [fmt.format(stats[key]) if stats[key] == stats[key] else "n/a" for key, _, fmt in KEYS]
    return f"| {name} | " + " | ".join(cells) + f" | {turns_per_min(performances):.1f} |"


def over_seeds(paths: list, profile: str, seeds: int, perform=offline) -> str:
    """The pooled figures for each seed, as mean (min-max) per figure."""
    draws: dict[str, list[float]] = {}
    for seed in range(seeds):
        perfs = [perform(p, profile=profile, seed=seed) for p in paths]
        stats = realism_statistics([from_performance(perf, str(seed)) for perf in perfs])
        for s in stats:
            draws.setdefault(s.key, []).append(s.value)
        draws.setdefault("turns", []).append(turns_per_min(perfs))
    cells = []
    for key, _, fmt in [*KEYS, ("turns", "", "{:.1f}")]:
        values = np.array(draws[key], dtype=float)
        if np.isnan(values).any():
            cells.append("n/a")
            continue
        mean, low, high = (fmt.format(v) for v in (values.mean(), values.min(), values.max()))
        cells.append(f"{mean} ({low}–{high})")
    return f"| **pooled, seeds 0–{seeds - 1}** | " + " | ".join(cells) + " |"


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--profile", action="append", default=None)
    parser.add_argument("--seeds", type=int, default=1, help="pooled figures over this many")
    parser.add_argument("--live", action="store_true", help="the live mode's figures")
    args = parser.parse_args()
    recordings = corpus()
    perform = streamed if args.live else offline
    for profile in args.profile or ["neutral", "albrecht2002"]:
        print(f"\nprofile {profile}{', live' if args.live else ''}\n")
        print("| recording | " + " | ".join(label for _, label, _ in KEYS) + " | turns/min |")
        print("|---" * (len(KEYS) + 2) + "|")
        materials = {}
        performances = {}
        for name, path in recordings.items():
            perf = perform(path, profile=profile)
            performances[name] = perf
            materials[name] = from_performance(perf, name)
            print(row(name, [materials[name]], [perf]))
        names = [n for n in POOLED if n in materials]
        if names:
            print(
                row(
                    "**pooled: " + ", ".join(names) + "**",
                    [materials[n] for n in names],
                    [performances[n] for n in names],
                )
            )
            if args.seeds > 1:
                print(over_seeds([recordings[n] for n in names], profile, args.seeds, perform))
        lines = [n for n in recordings if n.startswith("librivox_") and n != "librivox_joined"]
        firsts = []
        for name in lines:
            saccades = [b.start_s for b in performances[name].schedule if b.kind == "saccade"]
            firsts.append(round(saccades[0], 3) if saccades else None)
        distinct = len(set(firsts)) == len(firsts)
        print(f"\nfirst saccade of each LibriVox line, seed 0: {firsts} (all differ: {distinct})")


if __name__ == "__main__":
    np.set_printoptions(precision=3)
    main()
