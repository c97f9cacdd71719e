"""How far the live mode reproduces the offline one, on the same audio.

For each corpus, with the paper's preset (every prominent accent moves, so the accent
deciders alone are compared), the offline pipeline (``--phones spectral``: lip sync plays
no part here) and the stream engine (10 ms blocks, as fast as possible) run on the same
samples. For nods,
accent brow raises and pause blinks it prints the share of the offline behaviours with a
streamed one starting within 150 ms of them (an offline nod's or raise's time is its
stroke, the accent's peak; a blink's its start), and the reverse share; and for the
streamed ones the wait from the audio behind them to their start (the algorithm's part of
the latency; ``stream_latency.py`` times the rest on the clock).

Corpora: the example; the example four times over; the five LibriVox recordings of
Debian's pocketsphinx-testdata joined with 0.5 s of room noise (-60 dBFS) between them
(skipped when not installed); and, with pyworld, the example's WORLD resynthesis five times
over with imposed +5 st accents (40-150 ms wide, fast and slow falls), whose truth is known.

Then the default preset, which moves only on the most prominent accents, drawn: its nods,
brow raises and efforts per minute live and offline, the mean over seeds 0-7, on the
LibriVox recordings and on the TTS paragraphs of ``corpus.py`` (espeak-ng), and how long
after its accent's peak a live nod or raise starts.

Run: ``python benchmarks/live_agreement.py``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

import paraface
from paraface.audio import ANALYSIS_RATE_HZ, from_array, load
from paraface.evaluate.constructed import room_noise
from paraface.profile import load_profile
from paraface.stream import StreamEngine

EXAMPLE = "examples/arctic_a0007.wav"
LIBRIVOX = Path("/usr/share/pocketsphinx/test/data/librivox")
MATCH_S = 0.15
NEAR_TRUTH_S = 0.25
KINDS = (("head_nod", "accent"), ("brow_raise", "accent"), ("blink", "pause"))


PROFILE = "albrecht2002"  # every prominent accent moves: the deciders alone are compared
# (the default draws which accents move, apart in each mode)


def stream(samples: np.ndarray) -> StreamEngine:
    engine = StreamEngine(load_profile(PROFILE))
    for start in range(0, len(samples), 160):
        engine.push(samples[start : start + 160])
    return engine


def share(reference: list[float], found: list[float], tolerance_s: float) -> tuple[int, int]:
    found_a = np.asarray(found)
    hits = sum(1 for t in reference if found_a.size and np.min(np.abs(found_a - t)) <= tolerance_s)
    return hits, len(reference)


def percent(hits: int, total: int) -> str:
    return f"{hits}/{total} ({100 * hits / total:.0f} %)" if total else "0/0"


def compare(name: str, samples: np.ndarray) -> None:
    signal = from_array(samples, sample_rate=ANALYSIS_RATE_HZ)
    offline = paraface.animate(signal, phones="spectral", profile=PROFILE)
    engine = stream(samples)
    print(f"{name}: {len(samples) / ANALYSIS_RATE_HZ:.1f} s")
    for kind, cause in KINDS:
        ref = [
            b.start_s if kind == "blink" else b.stroke_s
            for b in offline.schedule
            if (b.kind, b.cause) == (kind, cause)
        ]
        got = [
            (b.start_s, b.start_s - c)
            for b, c in zip(engine.behaviors, engine.causes, strict=True)
            if (b.kind, b.cause) == (kind, cause)
        ]
        starts = [s for s, _ in got]
        waits = 1000 * np.array([w for _, w in got]) if got else np.zeros(1)
        print(
            f"  {kind}/{cause}: offline {len(ref)}, live {len(got)}; offline reproduced "
            f"{percent(*share(ref, starts, MATCH_S))}, live near an offline one "
            f"{percent(*share(starts, ref, MATCH_S))}; wait median {np.median(waits):.0f} ms, "
            f"max {waits.max():.0f} ms"
        )


def librivox() -> np.ndarray | None:
    files = sorted(LIBRIVOX.glob("*.wav"))
    if not files:
        return None
    room = room_noise(0.5, 0).astype(np.float32)
    pieces = []
    for f in files:
        pieces += [load(f).samples, room]
    return np.concatenate(pieces)


def imposed() -> None:
    try:
        from paraface.evaluate.constructed import (
            EXAMPLE as PACKAGED,
        )
        from paraface.evaluate.constructed import (
            _world,
            imposed_accents,
            synthesized,
            tiled,
        )

        world = tiled(_world(PACKAGED), 5)
    except paraface.InputError:
        print("imposed accents: skipped (pip install pyworld)")
        return
    for label, falls in (("fast", (1.0, 1.5, 2.0)), ("slow", (2.0, 3.0, 4.0))):
        f0, peaks = imposed_accents(world, (0.04, 0.07, 0.1, 0.15), falls)
        signal = synthesized(world, f0, "imposed")
        live = [b.start_s for b in stream(signal.samples).behaviors if b.kind == "head_nod"]
        offline = [
            b.stroke_s
            for b in paraface.animate(signal, phones="spectral", profile=PROFILE).schedule
            if b.kind == "head_nod"
        ]
        print(
            f"imposed accents, {label} falls (x{falls[0]:g}-{falls[-1]:g}): {len(peaks)} peaks; "
            f"live nods {len(live)}, within {1000 * NEAR_TRUTH_S:.0f} ms of "
            f"{percent(*share(peaks, live, NEAR_TRUTH_S))} of the peaks, "
            f"{percent(*share(live, peaks, NEAR_TRUTH_S))} of them near one; offline nods "
            f"{len(offline)}, on {percent(*share(peaks, offline, 0.05))} of the peaks"
        )


DEFAULT = "neutral"
SEEDS = 8
DRAWN = ("head_nod", "brow_raise", "effort")


def default_rates(name: str, samples: np.ndarray) -> None:
    """The default's accent movements per minute in both modes, over ``SEEDS`` seeds."""
    signal = from_array(samples, sample_rate=ANALYSIS_RATE_HZ)
    minutes = signal.duration_s / 60
    counts = {(mode, kind): 0 for mode in ("offline", "live") for kind in DRAWN}
    waits = []
    for seed in range(SEEDS):
        offline = paraface.animate(signal, phones="spectral", profile=DEFAULT, seed=seed)
        engine = StreamEngine(load_profile(DEFAULT), seed=seed)
        for start in range(0, len(samples), 160):
            engine.push(samples[start : start + 160])
        for b in offline.schedule:
            if b.kind in DRAWN and b.cause in ("accent", "loud_accent"):
                counts["offline", b.kind] += 1
        for b, cause_s in zip(engine.behaviors, engine.causes, strict=True):
            if b.kind in DRAWN and b.cause in ("accent", "loud_accent"):
                counts["live", b.kind] += 1
                if b.cause == "accent":
                    waits.append(1000 * (b.start_s - cause_s))
    cells = [
        f"{kind} {counts['live', kind] / SEEDS / minutes:.1f} live, "
        f"{counts['offline', kind] / SEEDS / minutes:.1f} offline"
        for kind in DRAWN
    ]
    wait = np.array(waits) if waits else np.zeros(1)
    print(
        f"{DEFAULT}, {name} ({signal.duration_s:.1f} s, per minute, seeds 0-{SEEDS - 1}): "
        + "; ".join(cells)
        + f"; live start after the peak: median {np.median(wait):.0f} ms, "
        f"90th percentile {np.percentile(wait, 90):.0f} ms, max {wait.max():.0f} ms"
    )


def tts() -> np.ndarray | None:
    from corpus import TTS, corpus

    made = corpus()
    pieces = [load(made[name]).samples for name in TTS if name in made]
    return np.concatenate(pieces) if pieces else None


def main() -> None:
    one = load(EXAMPLE).samples
    compare("example", one)
    compare("example x4", np.tile(one, 4))
    read = librivox()
    if read is None:
        print("librivox: skipped (apt-get install pocketsphinx-testdata)")
    else:
        compare("librivox, 5 recordings joined", read)
    imposed()
    for name, samples in (("librivox", read), ("TTS paragraphs", tts())):
        if samples is not None:
            default_rates(name, samples)


if __name__ == "__main__":
    main()
