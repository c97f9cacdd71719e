"""Phones and words: forced alignment, recognition, TextGrid input and spectral boundaries."""

from __future__ import annotations

import itertools
import shutil
import subprocess

import numpy as np
import pytest
from conftest import EXAMPLE, EXAMPLE_TEXT, RATE, insert_silences

import paraface
from paraface.analysis.frames import compute_frames
from paraface.analysis.model import PHONE_LABELS, SILENCE, Interval, Pause
from paraface.analysis.pauses import edge_quiet, silent_mask, silent_pauses
from paraface.analysis.phones import (
    _align_decoder,
    _recognize_phones_chunk,
    _recognize_words_chunk,
    _Splice,
    align,
    decoder_settings,
    heard_spans,
    normalise_words,
    recognize_phones,
    silence_pauses,
    start_phone_recognition,
)
from paraface.analysis.spectral import spectral_segments
from paraface.analysis.textgrid import read_alignment
from paraface.audio import from_array, load
from paraface.errors import InputError


def _expected_phones(text: str) -> list[list[str]]:
    """Each word's dictionary pronunciations (alternatives included), stress digits dropped."""
    decoder = _align_decoder()
    out = []
    for word in text.split():
        variants = [decoder.lookup_word(word)]
        k = 2
        while (alt := decoder.lookup_word(f"{word}({k})")) is not None:
            variants.append(alt)
            k += 1
        out.append([v.split() for v in variants])
    return out


@pytest.fixture(scope="module")
def paused(example_signal):
    at = [0.74, 1.14, 1.72]  # after "you", "always", "see": each before a vowel or glide
    samples, truth = insert_silences(example_signal.samples, at, [0.3, 0.6, 0.4], -60.0)
    return from_array(samples, sample_rate=RATE, name="paused"), truth


def test_alignment_gives_the_transcript_phones_in_order(example_signal):
    words, phones = align(example_signal, EXAMPLE_TEXT)
    assert [w.label for w in words] == EXAMPLE_TEXT.split()
    spoken = [p for p in phones if p.label != SILENCE]
    cursor = 0
    for word, variants in zip(words, _expected_phones(EXAMPLE_TEXT), strict=True):
        inside = [p.label for p in spoken if word.start_s <= p.start_s < word.end_s]
        assert inside in variants
        cursor += len(inside)
    assert cursor == len(spoken)
    assert all(a.end_s == b.start_s for a, b in itertools.pairwise(phones))


def test_alignment_silences_match_detected_pauses(paused, paper):
    signal, _ = paused
    frames = compute_frames(signal, window_s=paper.loudness.window_s)
    pauses = silent_pauses(signal, frames, silent_mask(frames, paper.pauses), paper.pauses)
    _, phones = align(signal, EXAMPLE_TEXT)
    silences = [p for p in phones[1:-1] if p.label == SILENCE]
    assert len(pauses) == 3
    for pause in pauses:
        match = min(silences, key=lambda s: abs(s.start_s - pause.start_s))
        assert abs(match.start_s - pause.start_s) <= 0.03
        assert abs(match.end_s - pause.end_s) <= 0.03


def test_recognition_boundaries_agree_with_alignment(paused, paper):
    signal, _ = paused
    frames = compute_frames(signal, window_s=paper.loudness.window_s)
    pauses = silent_pauses(signal, frames, silent_mask(frames, paper.pauses), paper.pauses)
    recognised = recognize_phones(signal, pauses, paper.phones, jobs=1)
    _, aligned = align(signal, EXAMPLE_TEXT)
    reference = np.array([p.start_s for p in aligned[1:]])
    ours = np.array([p.start_s for p in recognised[1:]])
    near = np.min(np.abs(ours[:, None] - reference[None, :]), axis=1) <= 0.02
    assert near.mean() >= 0.75
    assert all(p.label in PHONE_LABELS for p in recognised)
    assert recognised[0].start_s == 0.0 and recognised[-1].end_s == pytest.approx(signal.duration_s)


def test_recognised_pauses_are_silence_from_edge_to_edge(paused, paper):
    """Pause interiors are not decoded, and each pause is silence exactly where the energy
    detector put it, with no phantom phone at its start."""
    signal, _ = paused
    frames = compute_frames(signal, window_s=paper.loudness.window_s)
    pauses = silent_pauses(signal, frames, silent_mask(frames, paper.pauses), paper.pauses)
    pad = paper.phones.chunk_pad_s
    heard = heard_spans((0.0, signal.duration_s), pauses, pad)
    assert len(heard) == len(pauses) + 1
    for pause, before, after in zip(pauses, heard, heard[1:], strict=False):
        assert before[1] == pytest.approx(pause.start_s + pad)
        assert after[0] == pytest.approx(pause.end_s - pad)
    phones = recognize_phones(signal, pauses, paper.phones, jobs=1)
    for pause in pauses:
        inside = [p for p in phones if p.end_s > pause.start_s and p.start_s < pause.end_s]
        assert [p.label for p in inside] == [SILENCE]
        assert inside[0].start_s <= pause.start_s + 0.015
        assert inside[0].end_s >= pause.end_s


def test_the_quiet_before_and_after_the_speech_is_not_decoded(example_signal, paper):
    frames = compute_frames(example_signal, window_s=paper.loudness.window_s)
    quiet = silent_mask(frames, paper.pauses)
    edges = edge_quiet(quiet, example_signal.duration_s, 0.2)
    _, aligned = align(example_signal, EXAMPLE_TEXT)
    spoken = [p for p in aligned if p.label != SILENCE]
    assert len(edges) == 2
    heard = heard_spans((0.0, example_signal.duration_s), edges, 0.1)
    speech = max(heard, key=lambda span: span[1] - span[0])
    # the recogniser hears 0.2-0.4 s of quiet on either side of the speech, and no more
    assert 0.2 <= spoken[0].start_s - speech[0] <= 0.4
    assert 0.2 <= speech[1] - spoken[-1].end_s <= 0.4
    unheard = sum(e.duration_s for e in edges)
    assert unheard >= 0.2
    # all but the edges, except the 0.1 s pad each keeps next to the speech
    assert sum(b - a for a, b in heard) == pytest.approx(example_signal.duration_s - unheard + 0.2)


def test_phones_in_a_pause_become_silence():
    phones = [Interval(0.0, 0.5, "AA"), Interval(0.5, 0.61, "F"), Interval(0.61, 1.0, "M")]
    pauses = [Pause(0.6, 0.9, "silent")]
    assert silence_pauses(phones, pauses) == [
        Interval(0.0, 0.5, "AA"),
        Interval(0.5, 0.6, "F"),
        Interval(0.6, 0.9, SILENCE),
        Interval(0.9, 1.0, "M"),
    ]
    # what a pause leaves of a phone is dropped when shorter than 15 ms
    assert silence_pauses([Interval(0.0, 0.61, "F")], [Pause(0.6, 0.9, "silent")]) == [
        Interval(0.0, 0.6, "F"),
        Interval(0.6, 0.9, SILENCE),
    ]
    assert silence_pauses([Interval(0.59, 0.7, "F")], [Pause(0.6, 0.9, "silent")]) == [
        Interval(0.6, 0.9, SILENCE)
    ]
    assert silence_pauses(phones, [Pause(0.6, 0.9, "filled")]) == phones


@pytest.mark.parametrize(("recognizer", "jobs"), [("recognize", 2), ("recognize", 3), ("words", 2)])
def test_parallel_recognition_equals_serial(example_signal, paper, recognizer, jobs):
    # 12 s: three chunks cut in the silences, each at its own level with its own noise, so
    # a decoder that carried anything over from the chunk before would decode differently
    noise = np.random.default_rng(3).normal(0.0, 1.0, example_signal.samples.size)
    long = np.concatenate(
        [
            gain * example_signal.samples + hiss * noise
            for gain, hiss in ((1.0, 0.0), (0.3, 3e-3), (0.7, 1e-3))
        ]
    )
    signal = from_array(long, sample_rate=RATE)
    frames = compute_frames(signal, window_s=paper.loudness.window_s)
    pauses = silent_pauses(signal, frames, silent_mask(frames, paper.pauses), paper.pauses)
    assert len(pauses) == 2
    serial = start_phone_recognition(signal, pauses, paper.phones, recognizer=recognizer, jobs=1)()
    if recognizer == "words":  # the first copy is the clean example
        assert " ".join(w.label for w in serial[0][:11]) == EXAMPLE_TEXT
    parallel = start_phone_recognition(
        signal, pauses, paper.phones, recognizer=recognizer, jobs=jobs
    )
    assert parallel() == serial


def test_word_recognition_hears_the_example_and_gives_its_words_phones(example_signal):
    """The example is a clean studio sentence: recognised as spoken, each word's phones one
    of its dictionary pronunciations, the word boundaries within 30 ms of the forced
    alignment's, and the lips close only for the /p/ of "superlative" (the phone loop also
    closes them on the /n/ of "and")."""
    analysis = paraface.analyze(example_signal, phones="words")
    assert analysis.phone_source == "words"
    assert [w.label for w in analysis.words] == EXAMPLE_TEXT.split()
    spoken = [p for p in analysis.phones if p.label != SILENCE]
    for word, variants in zip(analysis.words, _expected_phones(EXAMPLE_TEXT), strict=True):
        assert [p.label for p in spoken if word.start_s <= p.start_s < word.end_s] in variants
    aligned, _ = align(example_signal, EXAMPLE_TEXT)
    for ours, theirs in zip(analysis.words, aligned, strict=True):
        assert abs(ours.start_s - theirs.start_s) <= 0.03 + 1e-9  # three 10 ms frames
        assert abs(ours.end_s - theirs.end_s) <= 0.03 + 1e-9
    assert [p.label for p in analysis.phones if p.label in "PBM"] == ["P"]
    looped = paraface.analyze(example_signal, phones="recognize")
    assert looped.words == () and "M" in [p.label for p in looped.phones]


def test_word_recognition_survives_a_line_cut_off_mid_word(example_signal):
    """A line cut from the example repeated, ending inside "always": the recogniser's own
    second pass could not end that utterance (PocketSphinx raised); the words it heard are
    aligned as a transcript instead."""
    tiled = np.tile(example_signal.samples, 2)[round(1.9 * RATE) : round(5.25 * RATE)]
    analysis = paraface.analyze(from_array(tiled, sample_rate=RATE), phones="words", jobs=1)
    heard = [w.label for w in analysis.words]
    assert heard[:4] == ["in", "the", "superlative", "degree"] and "and" in heard
    assert [p.label for p in analysis.phones if p.label in "PBM"] == ["P"]


def test_a_transcript_that_cannot_fit_is_one_clear_error_and_the_aligner_recovers(
    example_signal,
):
    """Twenty "superlative"s in half a second: no path through the words, an InputError
    naming the recording, and the next alignment is as from a fresh aligner."""
    before = align(example_signal, EXAMPLE_TEXT)
    short = from_array(example_signal.samples[: RATE // 2], sample_rate=RATE, name="short")
    with pytest.raises(InputError, match="forced alignment failed"):
        align(short, "superlative " * 20)
    assert align(example_signal, EXAMPLE_TEXT) == before


def test_an_alignment_does_not_depend_on_what_the_aligner_heard_before(example_signal):
    first = align(example_signal, EXAMPLE_TEXT)
    hiss = np.random.default_rng(5).normal(0.0, 3e-3, example_signal.samples.size)
    align(from_array(0.2 * example_signal.samples + hiss, sample_rate=RATE), EXAMPLE_TEXT)
    assert align(example_signal, EXAMPLE_TEXT) == first


def test_a_chunk_without_words_is_decoded_by_the_phone_loop(paper):
    hiss = 1e-3 * np.random.default_rng(0).standard_normal(2 * RATE)
    splice = _Splice(from_array(hiss.astype(np.float32), sample_rate=RATE), [(0.0, 2.0)])
    settings = decoder_settings(paper.phones)
    decoded = _recognize_words_chunk(splice, settings, min_closures_expected=0.1)
    assert decoded == _recognize_phones_chunk(splice, settings)


def test_unknown_transcript_words_are_named(example_signal):
    with pytest.raises(InputError, match="not in the pronunciation dictionary: qzxv"):
        align(example_signal, "and you qzxv")


def test_textgrid_tiers_are_read(tmp_path, example_signal):
    from praatio import textgrid

    words, phones = align(example_signal, EXAMPLE_TEXT)
    grid = textgrid.Textgrid()
    grid.addTier(
        textgrid.IntervalTier("words", [(w.start_s, w.end_s, w.label) for w in words], 0, 4.0)
    )
    grid.addTier(
        textgrid.IntervalTier(
            "phones",
            [(p.start_s, p.end_s, "" if p.label == SILENCE else p.label + "1") for p in phones],
            0,
            4.0,
        )
    )
    path = tmp_path / "a.TextGrid"
    grid.save(str(path), format="long_textgrid", includeBlankSpaces=True)
    read_words, read_phones, _ = read_alignment(path, 4.0)
    assert [w.label for w in read_words] == EXAMPLE_TEXT.split()
    assert [p.label for p in read_phones] == [p.label for p in phones]  # digits gone, "" is SIL


@pytest.mark.parametrize("with_words", [True, False])
def test_an_alignment_longer_than_the_recording_is_cut_and_its_end_told(tmp_path, with_words):
    from praatio import textgrid

    grid = textgrid.Textgrid()
    phones = [(0.0, 0.4, "HH"), (0.4, 1.1, "AY1"), (1.1, 2.5, "")]
    grid.addTier(textgrid.IntervalTier("phones", phones, 0, 2.5))
    if with_words:
        grid.addTier(textgrid.IntervalTier("words", [(0.0, 1.1, "hi"), (1.1, 2.5, "")], 0, 2.5))
    path = tmp_path / "long.TextGrid"
    grid.save(str(path), format="long_textgrid", includeBlankSpaces=True)
    words, read_phones, end_s = read_alignment(path, 0.8)
    assert end_s == pytest.approx(2.5)
    assert [(p.label, p.end_s) for p in read_phones] == [("HH", 0.4), ("AY", 0.8)]
    assert [(w.label, w.end_s) for w in words] == ([("hi", 0.8)] if with_words else [])


def test_textgrid_with_foreign_labels_is_refused(tmp_path):
    from praatio import textgrid

    grid = textgrid.Textgrid()
    grid.addTier(textgrid.IntervalTier("phones", [(0.0, 1.0, "ʃ")], 0, 1.0))
    path = tmp_path / "ipa.TextGrid"
    grid.save(str(path), format="long_textgrid", includeBlankSpaces=True)
    with pytest.raises(InputError, match="not an ARPAbet label"):
        read_alignment(path, 1.0)


def test_spectral_boundaries_fall_near_aligned_ones(paused, paper):
    signal, _ = paused
    frames = compute_frames(signal, window_s=paper.loudness.window_s)
    silent = silent_mask(frames, paper.pauses)
    pauses = silent_pauses(signal, frames, silent, paper.pauses)
    segments = spectral_segments(frames, silent, pauses, paper.phones, duration_s=signal.duration_s)
    _, aligned = align(signal, EXAMPLE_TEXT)
    reference = np.array([p.start_s for p in aligned[1:]])
    ours = np.array([p.start_s for p in segments[1:]])
    near = np.min(np.abs(ours[:, None] - reference[None, :]), axis=1) <= 0.03
    assert near.mean() >= 0.5  # a coarse detector: half its boundaries on a phone boundary
    assert 0.5 * len(reference) <= len(ours) <= 1.5 * len(reference)
    assert {p.label for p in segments} == {"SIL", "SPN"}


def test_threads_each_get_their_own_decoder():
    """A PocketSphinx decoder hears one utterance at a time: threads that shared the cached
    one (a Dask worker runs tasks in threads) failed with "Failed to start utterance
    processing". Each thread builds its own, and all hear the same phones."""
    from concurrent.futures import ThreadPoolExecutor

    alone = paraface.analyze(EXAMPLE, jobs=1).phones
    with ThreadPoolExecutor(4) as pool:
        heard = list(pool.map(lambda _: paraface.analyze(EXAMPLE, jobs=1).phones, range(8)))
    assert all(phones == alone for phones in heard)


def test_recognised_words_stop_where_a_silent_pause_starts():
    """The recogniser lets a word run into the quiet after it (and start in the quiet
    before it); its phones are cut at the pause, and so is the word."""
    from paraface.analysis.phones import words_outside_pauses

    pauses = [Pause(1.0, 2.0, "silent"), Pause(3.0, 3.5, "filled")]
    words = [
        Interval(0.6, 1.09, "degree"),  # runs 90 ms into the pause
        Interval(1.96, 2.3, "and"),  # starts 40 ms before its end
        Interval(1.2, 1.21, "uh"),  # inside the pause: nothing left
        Interval(2.9, 3.2, "um"),  # a filled pause is speech
    ]
    assert words_outside_pauses(words, pauses) == [
        Interval(0.6, 1.0, "degree"),
        Interval(2.0, 2.3, "and"),
        Interval(2.9, 3.2, "um"),
    ]


@pytest.mark.skipif(shutil.which("espeak-ng") is None, reason="needs espeak-ng")
def test_synthetic_speech_with_digital_silence_is_heard(tmp_path):
    """espeak-ng writes exact zeros in its pauses and stop closures, a log spectrum the
    model never heard: undithered, "My brother bought a map of Boston before the big move"
    was recognised as "drop the ball often before two". Dithered, the words are heard."""
    wav = tmp_path / "tts.wav"
    text = "My brother bought a map of Boston before the big move."
    subprocess.run(["espeak-ng", "-s", "160", "-w", str(wav), text], check=True)
    signal = load(wav)
    assert np.mean(signal.samples == 0.0) > 0.05  # digital silence there is
    heard = {w.label for w in paraface.analyze(signal, phones="words").words}
    assert len(heard & {"my", "brother", "bought", "boston", "before"}) >= 4


@pytest.mark.skipif(shutil.which("espeak-ng") is None, reason="needs espeak-ng")
def test_a_transcript_of_synthetic_speech_aligns(tmp_path):
    """This espeak-ng sentence lost its one path through the words at the aligner's default
    beams ("the transcript does not fit"); the wider second try aligns it, every word in
    order and each bilabial word with its closure."""
    wav = tmp_path / "tts.wav"
    text = "The band played music by the lake until my mother came home."
    subprocess.run(["espeak-ng", "-s", "160", "-w", str(wav), text], check=True)
    signal = load(wav)
    words, phones = align(signal, text)
    assert [w.label for w in words] == normalise_words(text)
    for word in words:
        if word.label in ("band", "played", "music", "by", "my", "mother", "came", "home"):
            inside = [p.label for p in phones if word.start_s <= p.start_s < word.end_s]
            assert set(inside) & {"P", "B", "M"}, word.label
