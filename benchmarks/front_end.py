"""The front end against known truth: breath pauses, accents among pitch blips, questions,
lip closures (issue 16's figures).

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

Accents: the example's WORLD resynthesis five times over with imposed +5 st accents (full
width at half maximum 70, 100 and 150 ms, at most 40 % of their voiced run so that the rise
is heard; falls 1-2 or 2-4 times as slow) and 10-30 ms blips of 2-3 st at the voiced
consonants of its forced alignment (at least 0.2 s from an accent). Printed: the prominent
maxima within 50 ms of an accent (offline), and the nods within 250 ms (live), with every
prominent accent nodding, for the default and the paper's preset. Needs pyworld.

Questions: the example's WORLD resynthesis, one phrase after another, its last 0.35 s of
voicing rising: six final rises of 4-8 st before pauses of 0.6-1.2 s, six continuation rises
of 1-3 st after a 1 st dip before pauses of 0.3-0.45 s (``phrase_end_rises``), shuffled.
Printed: the question ends found offline (within 0.15 s of a final rise's end) and the live
head raises (starting within the rule's pause plus 0.15 s after one); and what both find in
the TTS paragraphs, whose questions end on "winter" and "time".

Lip closures: the example and the LibriVox recordings with recognition (no transcript), by
the phone loop (``--phones recognize``, the default) and by words (``--phones words``),
against their forced alignment: the share of aligned P, B and M with a recognised one within
50 ms, and the recognised ones with none aligned within 50 ms, per 10 s; and live
(``paraface stream --phones recognize``, each recording streamed on its own), with how far
its frames leave behind the audio. Then the same on the TTS paragraphs, which are not
PocketSphinx's own test data (the LibriVox clips are), and on seven espeak-ng sentences
written without room noise (``CLEAN_SENTENCES``: exact zeros in their pauses and stop
closures; their truth is their own forced alignment).

Run: ``python benchmarks/front_end.py`` (the LibriVox recordings: ``apt-get install
pocketsphinx-testdata``; the TTS paragraphs: ``espeak-ng``).
"""

from __future__ import annotations

import itertools
import time
from pathlib import Path

import numpy as np

import paraface
from paraface.analysis.phones import align
from paraface.audio import ANALYSIS_RATE_HZ, Signal, from_array, load
from paraface.evaluate.constructed import (
    EXAMPLE_TEXT,
    inserted_breaths,
    match_events,
    spoken_words,
)
from paraface.profile import Profile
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
    return [(name, load(made[name]), spoken_words(name)) for name in TTS if name in made]


# espeak-ng sentences full of bilabials, in three of its voices
CLEAN_SENTENCES = (
    ("en", "Maybe we should meet by the bridge, said Paul, but the boat was already moving."),
    ("en", "My brother bought a map of Boston before the big move."),
    ("en", "Please bring the blue bowl back to the kitchen when you are done."),
    ("en", "Some people believe that time moves faster in the summer."),
    ("en", "The band played music by the lake until my mother came home."),
    ("en-us", "Remember to submit the report by Monday, because the boss will be impatient."),
    ("en-gb-x-rp", "We hope the weather improves, but maybe it will rain in the mountains."),
)


def clean_tts_recordings() -> list[Recording]:
    """:data:`CLEAN_SENTENCES` as espeak-ng writes them (exact zeros in its pauses and stop
    closures, no room noise), where espeak-ng is installed."""
    import shutil
    import subprocess
    import tempfile

    if shutil.which("espeak-ng") is None:
        return []
    made = []
    with tempfile.TemporaryDirectory() as folder:
        for k, (voice, text) in enumerate(CLEAN_SENTENCES):
            wav = Path(folder) / f"clean{k}.wav"
            speed = {"en": "160", "en-us": "150", "en-gb-x-rp": "170"}[voice]
            command = ["espeak-ng", "-v", voice, "-s", speed, "-w", str(wav), text]
            subprocess.run(command, check=True)
            made.append((f"clean{k}", load(wav), text))
    return made


def breath_signal(recordings: list[Recording]) -> tuple[np.ndarray, list]:
    phrases = []
    for _, signal, text in recordings:
        words, _ = align(signal, text)
        phrases.append((signal.samples, words[0].start_s, words[-1].end_s))
    return inserted_breaths(phrases * 4, BREATH_LENGTHS_S, BREATH_BELOW_DB)


def streamed(samples: np.ndarray, profile: Profile) -> StreamEngine:
    """The live engine after ``samples`` in 10 ms blocks, as fast as possible."""
    engine = StreamEngine(profile)
    for start in range(0, len(samples), 160):
        engine.push(samples[start : start + 160])
    return engine


def streamed_pauses(samples: np.ndarray, profile: str) -> list[tuple[float, float]]:
    engine = streamed(samples, paraface.load_profile(profile))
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


ACCENT_WIDTHS_S = (0.07, 0.1, 0.15)
FALLS = (("fast", (1.0, 1.5, 2.0)), ("slow", (2.0, 3.0, 4.0)))
ACCENT_MATCH_S = 0.05
LIVE_MATCH_S = 0.25
EVERY_ACCENT = {"head.select_mid_st": 0.0, "head.select_width_st": 0.0}


def blipped_accents(falls: tuple[float, ...]) -> tuple[Signal, list[float], int] | None:
    """The resynthesis with accents and blips, the accents' times, the number of blips."""
    from paraface.evaluate.constructed import blipped_accents as made

    try:
        return made(5, ACCENT_WIDTHS_S, falls)
    except paraface.InputError:
        return None


def precision_recall(truth: list[float], found: list[float], tolerance_s: float) -> str:
    from paraface.evaluate.constructed import match_times

    matched = match_times(truth, found, tolerance_s)
    return (
        f"precision {matched}/{len(found)} ({matched / max(len(found), 1):.2f}), "
        f"recall {matched}/{len(truth)} ({matched / len(truth):.2f})"
    )


def accents() -> None:
    for label, falls in FALLS:
        made = blipped_accents(falls)
        if made is None:
            print("Accents: skipped (pip install pyworld)")
            return
        signal, peaks, n_blips = made
        print(f"Accents, {label} falls: {len(peaks)} accents, {n_blips} blips")
        for name in PROFILES:
            profile = paraface.load_profile(name, EVERY_ACCENT)
            analysis = paraface.analyze(signal, profile=profile, phones="spectral")
            maxima = [e.time_s for e in analysis.extrema if e.kind == "max" and e.prominent]
            engine = streamed(signal.samples, profile)
            nods = [b.start_s for b in engine.behaviors if b.kind == "head_nod"]
            print(f"  {name:13s} offline: {precision_recall(peaks, maxima, ACCENT_MATCH_S)}")
            print(f"  {name:13s} live:    {precision_recall(peaks, nods, LIVE_MATCH_S)}")


def question_phrases() -> tuple[Signal, list[float]] | None:
    try:
        from paraface.evaluate.constructed import EXAMPLE as PACKAGED
        from paraface.evaluate.constructed import _world, phrase_end_rises

        world = _world(PACKAGED)
    except paraface.InputError:
        return None
    sizes, pauses = np.linspace(4, 8, 6), np.linspace(0.6, 1.2, 6)
    finals = [("final", s, p) for s, p in zip(sizes, pauses, strict=True)]
    sizes, pauses = np.linspace(1, 3, 6), np.linspace(0.45, 0.3, 6)
    continuations = [("continuation", s, p) for s, p in zip(sizes, pauses, strict=True)]
    rises = [*finals, *continuations]
    shuffled = [rises[i] for i in np.random.default_rng(1).permutation(len(rises))]
    signal, truth = phrase_end_rises(world, shuffled)
    return signal, [t for t, kind in truth if kind == "final"]


def live_raises(samples: np.ndarray, profile: Profile) -> list[float]:
    return [b.start_s for b in streamed(samples, profile).behaviors if b.kind == "head_raise"]


def after_within(ends: list[float], starts: list[float], wait_s: float) -> int:
    """How many ``ends`` have one of ``starts`` (each used once) within ``wait_s`` after."""
    used: set[float] = set()
    for end in ends:
        hit = next((s for s in starts if end <= s <= end + wait_s and s not in used), None)
        if hit is not None:
            used.add(hit)
    return len(used)


def questions() -> None:
    from paraface.behavior.question import question_ends
    from paraface.evaluate.constructed import match_times

    made = question_phrases()
    if made is None:
        print("Questions: skipped (pip install pyworld)")
        return
    signal, finals = made
    print(f"Questions: {len(finals)} final rises, {len(finals)} continuation rises")
    for name in PROFILES:
        profile = paraface.load_profile(name)
        found = question_ends(paraface.analyze(signal, profile=profile, phones="spectral"), profile)
        live = live_raises(signal.samples, profile)
        hits = match_times(finals, found, ACCENT_MATCH_S * 3)
        live_hits = after_within(finals, live, profile.question.min_pause_s + 0.15)
        print(
            f"  {name:13s} offline: precision {hits}/{len(found)}, recall {hits}/{len(finals)}; "
            f"live: precision {live_hits}/{len(live)}, recall {live_hits}/{len(finals)}"
        )
    for tts_name, tts_signal, words in tts_recordings():
        for name in PROFILES:
            profile = paraface.load_profile(name)
            analysis = paraface.analyze(tts_signal, profile=profile, transcript=words)
            found = [f"{t:.2f}" for t in question_ends(analysis, profile)]
            live = [f"{t:.2f}" for t in live_raises(tts_signal.samples, profile)]
            print(f"  {tts_name} {name:13s} offline at {found} s; live raises at {live} s")


BILABIALS = frozenset(("P", "B", "M"))
CLOSURE_MATCH_S = 0.05


def _near(a: tuple[float, float], spans: list[tuple[float, float]]) -> bool:
    return any(s < a[1] + CLOSURE_MATCH_S and e > a[0] - CLOSURE_MATCH_S for s, e in spans)


Spans = list[tuple[float, float]]


def _aligned_bilabials(signal: Signal, text: str) -> Spans:
    phones = paraface.analyze(signal, transcript=text).phones
    return [(p.start_s, p.end_s) for p in phones if p.label in BILABIALS]


def _scored(aligned: Spans, found: Spans) -> tuple[int, int, int]:
    """``(aligned, closed, wrong)``: the aligned bilabials, those with a found one within
    ``CLOSURE_MATCH_S``, and the found ones with no aligned one that near."""
    closed = sum(1 for span in aligned if _near(span, found))
    return len(aligned), closed, sum(1 for span in found if not _near(span, aligned))


def closure_scores(recordings: list[Recording], profile: str, mode: str) -> tuple[int, int, int]:
    """``(aligned, closed, wrong)`` over ``recordings`` with recognition by ``mode``."""
    scores = np.zeros(3, dtype=int)
    for _, signal, text in recordings:
        phones = paraface.analyze(signal, profile=profile, phones=mode).phones
        found = [(p.start_s, p.end_s) for p in phones if p.label in BILABIALS]
        scores += _scored(_aligned_bilabials(signal, text), found)
    total, closed, wrong = (int(n) for n in scores)
    return total, closed, wrong


def live_closure_scores(
    recordings: list[Recording], profile: str
) -> tuple[int, int, int, np.ndarray, float]:
    """``(aligned, closed, wrong, lateness, seconds)`` of ``paraface stream --phones
    recognize`` over ``recordings``, each streamed on its own in 10 ms blocks as fast as
    possible: the bilabial visemes it made; how far each frame left behind the audio pushed
    (stream time); the processing time."""
    scores = np.zeros(3, dtype=int)
    late: list[float] = []
    took = 0.0
    for _, signal, text in recordings:
        engine = StreamEngine(paraface.load_profile(profile), phones="recognize")
        samples = signal.samples.astype(np.float32)
        start = time.perf_counter()
        for at in range(0, len(samples), 160):
            frames = engine.push(samples[at : at + 160])
            late += [(at + 160) / signal.sample_rate - f.time_s for f in frames]
        engine.finish()
        took += time.perf_counter() - start
        found = [
            (b.start_s, b.end_s)
            for b in engine.behaviors
            if b.kind == "viseme" and b.cause in BILABIALS
        ]
        scores += _scored(_aligned_bilabials(signal, text), found)
    total, closed, wrong = (int(n) for n in scores)
    return total, closed, wrong, np.array(late), took


def closures() -> None:
    for title, recordings in (
        ("the example and LibriVox", read_recordings()),
        ("the TTS paragraphs", tts_recordings()),
        ("espeak-ng sentences without room noise", clean_tts_recordings()),
    ):
        if not recordings:
            continue
        seconds = sum(signal.duration_s for _, signal, _ in recordings)
        print(f"Lip closures on {title} ({seconds:.1f} s):")
        for mode in ("recognize", "words"):
            for profile in PROFILES:
                total, closed, wrong = closure_scores(recordings, profile, mode)
                print(
                    f"  --phones {mode:9s} {profile:13s} closed {closed}/{total} "
                    f"({closed / total:.2f}) (target 0.90); without an aligned bilabial "
                    f"{wrong}, {10 * wrong / seconds:.2f} per 10 s (target 1)"
                )
        for profile in PROFILES:
            total, closed, wrong, late, took = live_closure_scores(recordings, profile)
            print(
                f"  live, --phones recognize {profile:13s} closed {closed}/{total} "
                f"({closed / total:.2f}); without an aligned bilabial {wrong}, "
                f"{10 * wrong / seconds:.2f} per 10 s; frames behind the audio: median "
                f"{1000 * np.median(late):.0f} ms, 95th percentile "
                f"{1000 * np.percentile(late, 95):.0f} ms; {seconds / took:.1f} x real time"
            )


def main() -> None:
    closures()
    questions()
    accents()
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
