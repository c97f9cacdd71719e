"""The front end against known truth: breath pauses (issue 16's figures).

Breaths: the five LibriVox recordings of Debian's pocketsphinx-testdata and the bundled
example, four times over, joined by in-breaths (shaped noise, 0.2-0.8 s, 12-30 dB below the
speech, with 0.03-0.12 s of room noise either side; ``evaluate.constructed.inserted_breaths``).
The true pauses run from the last aligned word of one recording to the first of the next.
Printed: recall and precision of the pauses found (each covering at least half of the
other), the share with both boundaries within 0.1 s, offline and live (the stream engine,
10 ms blocks), for the default profile and the paper's preset.

False pauses on read speech: each of those recordings alone and the TTS paragraphs of
``corpus.py`` against their forced alignment; a pause found is false when less than half of
it lies in the alignment's silence (``SIL`` phones and gaps between words). Per minute.

Run: ``python benchmarks/front_end.py`` (the LibriVox recordings: ``apt-get install
pocketsphinx-testdata``; the TTS paragraphs: ``espeak-ng``).
"""

from __future__ import annotations

import itertools
import re
from pathlib import Path

import numpy as np

import paraface
from paraface.analysis.phones import align
from paraface.audio import ANALYSIS_RATE_HZ, Signal, from_array, load
from paraface.evaluate.constructed import EXAMPLE_TEXT, inserted_breaths, match_events
from paraface.stream import StreamEngine

EXAMPLE = Path(__file__).resolve().parent.parent / "examples" / "arctic_a0007.wav"
LIBRIVOX = Path("/usr/share/pocketsphinx/test/data/librivox")
BOUNDARY_S = 0.1
BREATH_LENGTHS_S = tuple(np.linspace(0.2, 0.8, 7))
BREATH_BELOW_DB = tuple(np.linspace(12.0, 30.0, 5))
PROFILES = ("neutral", "albrecht2002")


Recording = tuple[str, Signal, str]  # name, signal, transcript


def read_recordings() -> list[Recording]:
    """The LibriVox recordings this machine has, and the example."""
    found = []
    transcription = LIBRIVOX / "transcription"
    if transcription.exists():
        for line in transcription.read_text().splitlines():
            name = line.rsplit("(", 1)[1].strip(")")
            text = line.split("</s>")[0].replace("<s>", "").strip()
            found.append((name[-4:], load(LIBRIVOX / f"{name}.wav"), text))
    return [*found, ("example", load(EXAMPLE), EXAMPLE_TEXT)]


def tts_recordings() -> list[Recording]:
    """The benchmark corpus' TTS paragraphs, where espeak-ng is installed."""
    from corpus import TTS, corpus

    made = corpus()
    return [
        (name, load(made[name]), re.sub(r"<[^>]+>", " ", ssml))
        for name, ssml in TTS.items()
        if name in made
    ]


def breath_signal(recordings: list[Recording]) -> tuple[np.ndarray, list]:
    phrases = []
    for _, signal, text in recordings:
        words, _ = align(signal, text)
        phrases.append((signal.samples, words[0].start_s, words[-1].end_s))
    return inserted_breaths(phrases * 4, BREATH_LENGTHS_S, BREATH_BELOW_DB)


def streamed_pauses(samples: np.ndarray, profile: str) -> list[tuple[float, float]]:
    engine = StreamEngine(paraface.load_profile(profile))
    for start in range(0, len(samples), 160):
        engine.push(samples[start : start + 160])
    return [(a, b) for a, b in engine.pauses if b is not None]


def scores(truth: list, found: list) -> str:
    matched = match_events(truth, found)
    bounded = sum(
        1
        for t in truth
        if any(abs(f[0] - t[0]) <= BOUNDARY_S and abs(f[1] - t[1]) <= BOUNDARY_S for f in found)
    )
    return (
        f"recall {matched}/{len(truth)} ({matched / len(truth):.2f}), precision "
        f"{matched}/{len(found)} ({matched / max(len(found), 1):.2f}), both boundaries within "
        f"{BOUNDARY_S} s {bounded}/{len(truth)} ({bounded / len(truth):.2f})"
    )


def aligned_silence(signal: Signal, text: str) -> list[tuple[float, float]]:
    words, phones = align(signal, text)
    spans = [(p.start_s, p.end_s) for p in phones if p.label == "SIL"]
    spans += [(a.end_s, b.start_s) for a, b in itertools.pairwise(words) if b.start_s > a.end_s]
    return spans


def false_pauses(recordings: list[Recording], profile: str) -> str:
    false, minutes, listed = 0, 0.0, []
    for name, signal, text in recordings:
        silence = aligned_silence(signal, text)
        pauses = paraface.analyze(signal, profile=profile, phones="spectral").pauses
        for p in pauses:
            if p.kind != "silent":
                continue
            inside = sum(max(0.0, min(p.end_s, b) - max(p.start_s, a)) for a, b in silence)
            if inside < 0.5 * p.duration_s:
                false += 1
                listed.append(f"{name} {p.start_s:.2f}-{p.end_s:.2f} s")
        minutes += signal.duration_s / 60
    where = f" ({'; '.join(listed)})" if listed else ""
    return f"{false} false pauses in {minutes:.2f} min: {false / minutes:.2f} a minute{where}"


def main() -> None:
    recordings = read_recordings()
    samples, truth = breath_signal(recordings)
    signal = from_array(samples.astype(np.float32), sample_rate=ANALYSIS_RATE_HZ, name="breaths")
    print(f"Breaths: {len(truth)} in-breath pauses in {signal.duration_s:.1f} s")
    for profile in PROFILES:
        found = [
            (p.start_s, p.end_s)
            for p in paraface.analyze(signal, profile=profile, phones="spectral").pauses
            if p.kind == "silent"
        ]
        print(f"  {profile:13s} offline: {scores(truth, found)}")
        print(f"  {profile:13s} live:    {scores(truth, streamed_pauses(signal.samples, profile))}")
    print("False pauses on read speech (against the forced alignment):")
    for profile in PROFILES:
        print(f"  {profile:13s} {false_pauses([*recordings, *tts_recordings()], profile)}")


if __name__ == "__main__":
    main()
