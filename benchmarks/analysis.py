"""How fast is the speech analysis, stage by stage, compared with RAPT alone?

Pitch tracking with RAPT is the one stage the analysis cannot do without, so its cost is
the yardstick: everything else should add little to it. This script times each stage and
the whole analysis on the same long signal in one run, prints a Markdown table and checks
the two speed targets:

(a) the whole analysis with spectral phones takes at most 2 x RAPT alone;
(b) with phone recognition it runs at least 20x real time on one core (jobs=1), and at
    least 45x real time with the default jobs (Rhubarb Lip Sync's phonetic mode, measured
    on the 2-core benchmark machine).

Rows with jobs=1 show the cost without worker processes, as on a machine whose other cores
are busy.

Run: ``python benchmarks/analysis.py [--seconds 60] [--repeat 3]``.
"""

from __future__ import annotations

import argparse
import math
import os
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from paraface.analysis import Analysis, analyze_signal
from paraface.analysis.contour import (
    contour_semitones,
    find_extrema,
    fit_contour,
    speaker_stats,
)
from paraface.analysis.frames import compute_frames
from paraface.analysis.loudness import relative_loudness
from paraface.analysis.pauses import filled_pauses, silent_mask, silent_pauses
from paraface.analysis.phones import recognize_phones
from paraface.analysis.pitch import rapt, track_pitch
from paraface.analysis.spectral import spectral_segments
from paraface.audio import Signal, from_array, load
from paraface.profile import Profile, load_profile

EXAMPLE = Path(__file__).resolve().parent.parent / "examples" / "arctic_a0007.wav"
RATE_HZ = 16_000
SPECTRAL_MAX_RAPT_RATIO = 2.0
RECOGNIZE_MIN_RTF_PER_CORE = 20.0
RECOGNIZE_MIN_RTF_DEFAULT_JOBS = 45.0


def long_signal(seconds: float) -> Signal:
    """The bundled example repeated until it lasts at least ``seconds``."""
    example = load(EXAMPLE)
    copies = max(1, math.ceil(seconds / example.duration_s))
    samples = np.tile(example.samples, copies)
    return from_array(samples, sample_rate=RATE_HZ, name="bench")


def options(doc: str, *, repeat: int = 5) -> argparse.ArgumentParser:
    """The options every benchmark takes: the input length and the calls per row."""
    parser = argparse.ArgumentParser(description=doc.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=60.0, help="least input length (s)")
    parser.add_argument("--repeat", type=int, default=repeat, help="calls per row; the best counts")
    return parser


def recognised(seconds: float) -> tuple[Signal, Profile, Analysis]:
    """The long signal, the neutral profile and its analysis with phone recognition."""
    signal = long_signal(seconds)
    profile = load_profile("neutral")
    return signal, profile, analyze_signal(signal, profile, phones="recognize")


def best_time(run: Callable[[], Any], repeat: int) -> float:
    """Fastest of ``repeat`` calls, in seconds: the least disturbed by other load."""
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        run()
        times.append(time.perf_counter() - start)
    return min(times)


def stages(signal: Signal, profile: Profile) -> dict[str, Callable[[], Any]]:
    """Each row's work; later stages get their inputs from earlier ones, computed once."""
    window_s = profile.loudness.window_s
    frames = compute_frames(signal, window_s=window_s)
    silent = silent_mask(frames, profile.pauses)
    silences = silent_pauses(signal, frames, silent, profile.pauses)
    track = track_pitch(signal, profile.pitch)
    floor, ceiling = profile.pitch.search_floor_hz, profile.pitch.search_ceiling_hz

    def pauses() -> None:
        silent_pauses(signal, frames, silent_mask(frames, profile.pauses), profile.pauses)

    def contour() -> None:
        measured = contour_semitones(track.f0_hz, profile.contour)
        fitted = fit_contour(measured, profile.contour)
        speaker = speaker_stats(track, profile.contour)
        find_extrema(measured, fitted, speaker.prominence_threshold_st, profile.contour)

    return {
        f"RAPT alone ({floor:g}-{ceiling:g} Hz, one pass)": lambda: rapt(signal, floor, ceiling),
        "compute_frames": lambda: compute_frames(signal, window_s=window_s),
        "silent_mask + silent_pauses": pauses,
        "track_pitch (rapt)": lambda: track_pitch(signal, profile.pitch, tracker="rapt"),
        "track_pitch (praat)": lambda: track_pitch(signal, profile.pitch, tracker="praat"),
        "fit_contour + speaker_stats + find_extrema": contour,
        "relative_loudness": lambda: relative_loudness(
            frames, profile.loudness, digital_silence_dbfs=profile.pauses.digital_silence_dbfs
        ),
        "filled_pauses": lambda: filled_pauses(frames, track, silent, profile.pauses),
        "spectral_segments": lambda: spectral_segments(
            frames, silent, silences, profile.phones, duration_s=signal.duration_s
        ),
        "recognize_phones (jobs=1)": lambda: recognize_phones(
            signal, silences, profile.phones, jobs=1
        ),
        "recognize_phones (jobs=2)": lambda: recognize_phones(
            signal, silences, profile.phones, jobs=2
        ),
        "analyze_signal (spectral)": lambda: analyze_signal(signal, profile, phones="spectral"),
        "analyze_signal (spectral, jobs=1)": lambda: analyze_signal(
            signal, profile, phones="spectral", jobs=1
        ),
        "analyze_signal (recognize, default jobs)": lambda: analyze_signal(
            signal, profile, phones="recognize"
        ),
        "analyze_signal (recognize, jobs=1)": lambda: analyze_signal(
            signal, profile, phones="recognize", jobs=1
        ),
    }


def verdict(ok: bool) -> str:
    return "met" if ok else "NOT met"


def main() -> None:
    args = options(__doc__, repeat=3).parse_args()

    signal = long_signal(args.seconds)
    profile = load_profile("neutral")
    audio_s = signal.duration_s
    times = {name: best_time(run, args.repeat) for name, run in stages(signal, profile).items()}
    rapt_s = next(iter(times.values()))

    print(
        f"Input: {EXAMPLE.name} tiled to {audio_s:.1f} s; best of {args.repeat}; "
        f"cpu count {os.cpu_count()}\n"
    )
    print("| step | seconds | real time | × RAPT alone |")
    print("|---|---:|---:|---:|")
    for name, seconds in times.items():
        print(f"| {name} | {seconds:.3f} | {audio_s / seconds:.0f}x | {seconds / rapt_s:.2f} |")

    spectral_ratio = times["analyze_signal (spectral)"] / rapt_s
    rtf_one = audio_s / times["analyze_signal (recognize, jobs=1)"]
    rtf_default = audio_s / times["analyze_signal (recognize, default jobs)"]
    print("\nTargets:")
    print(
        f"- (a) analysis with spectral phones ≤ {SPECTRAL_MAX_RAPT_RATIO:g} × RAPT alone: "
        f"{spectral_ratio:.2f} × — {verdict(spectral_ratio <= SPECTRAL_MAX_RAPT_RATIO)}"
    )
    print(
        f"- (b) analysis with recognition ≥ {RECOGNIZE_MIN_RTF_PER_CORE:g}x real time per core "
        f"(jobs=1): {rtf_one:.0f}x — {verdict(rtf_one >= RECOGNIZE_MIN_RTF_PER_CORE)}"
    )
    print(
        f"- (b) analysis with recognition ≥ {RECOGNIZE_MIN_RTF_DEFAULT_JOBS:g}x real time with "
        f"default jobs ({os.cpu_count()} cores): {rtf_default:.0f}x — "
        f"{verdict(rtf_default >= RECOGNIZE_MIN_RTF_DEFAULT_JOBS)}"
    )


if __name__ == "__main__":
    main()
