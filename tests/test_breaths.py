"""Audible in-breaths between phrases are pauses (offline and live); sibilants and the short
noise of an /f/ or a stop's release are not."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import RATE, streamed
from scipy.signal import butter, sosfilt

import paraface
from paraface.analysis.phones import align
from paraface.audio import from_array
from paraface.evaluate.constructed import EXAMPLE_TEXT, inserted_breaths, match_events

LENGTHS_S = (0.25, 0.5, 0.8)
BELOW_DB = (12.0, 20.0, 28.0)


@pytest.fixture(scope="module")
def phrase(example_signal):
    """The example with where its aligned words start and end."""
    words, _ = align(example_signal, EXAMPLE_TEXT)
    return example_signal.samples, words[0].start_s, words[-1].end_s


@pytest.fixture(scope="module")
def breaths(phrase):
    samples, truth = inserted_breaths([phrase] * 4, LENGTHS_S, BELOW_DB)
    return from_array(samples.astype(np.float32), sample_rate=RATE, name="breaths"), truth


def silent_pauses(signal, profile: str) -> list:
    return [
        p
        for p in paraface.analyze(signal, profile=profile, phones="spectral").pauses
        if p.kind == "silent"
    ]


def test_in_breaths_are_pauses_with_their_boundaries_at_the_speech(breaths):
    signal, truth = breaths
    found = silent_pauses(signal, "neutral")
    assert len(found) == len(truth) == 3
    for (start, end), pause in zip(truth, found, strict=True):
        assert pause.breath
        assert abs(pause.start_s - start) <= 0.1
        assert abs(pause.end_s - end) <= 0.1


def test_the_paper_preset_hears_no_breath(breaths):
    """albrecht2002 keeps the paper's energy rule: a breath 12-20 dB down is speech to it,
    so at most the quiet on either side of it is a pause, none of them whole."""
    signal, truth = breaths
    found = silent_pauses(signal, "albrecht2002")
    assert match_events(truth, [(p.start_s, p.end_s) for p in found]) < len(truth)


def test_live_pauses_are_the_offline_ones(breaths):
    signal, truth = breaths
    engine, _ = streamed(signal.samples, paraface.load_profile("neutral"))
    live = [(a, b) for a, b in engine.pauses if b is not None]
    assert len(live) == len(truth)
    offline = silent_pauses(signal, "neutral")
    for (start, end), pause in zip(live, offline, strict=True):
        assert abs(start - pause.start_s) <= 0.08
        assert abs(end - pause.end_s) <= 0.03


def _noise(seed: int, seconds: float, band_hz: tuple[float, float], rms: float) -> np.ndarray:
    sos = butter(4, band_hz, btype="band", fs=RATE, output="sos")
    x = sosfilt(sos, np.random.default_rng(seed).normal(size=round(seconds * RATE)))
    return x * rms / np.sqrt(np.mean(x**2))


def _joined_by(phrase, middle: np.ndarray, quiet_s: float) -> tuple[np.ndarray, float]:
    """The phrase's speech (its own quiet cut off), ``middle`` between ``quiet_s`` of room
    noise, the speech again; and where the first speech ends."""
    samples, first, last = phrase
    speech = samples[round(first * RATE) : round(last * RATE)]
    room = np.random.default_rng(5).normal(0.0, 1e-3, round(quiet_s * RATE))
    joined = np.concatenate((speech, room, middle, room, speech)).astype(np.float32)
    return joined, len(speech) / RATE


def _speech_rms(phrase) -> float:
    return float(np.sqrt(np.mean(phrase[0].astype(np.float64) ** 2)))


@pytest.mark.parametrize(
    ("name", "seconds", "band_hz", "below_db", "quiet_s"),
    [
        ("a held /s/", 0.3, (4000.0, 7500.0), 14.0, 0.04),
        ("an /f/ between stop closures", 0.1, (800.0, 6000.0), 20.0, 0.05),
    ],
)
def test_fricatives_are_not_breaths(phrase, name, seconds, band_hz, below_db, quiet_s):
    """Between two phrases with too little quiet for a pause: a sibilant, however long, and
    broadband noise shorter than a breath keep the phrases joined."""
    middle = _noise(3, seconds, band_hz, _speech_rms(phrase) * 10 ** (-below_db / 20))
    joined, junction = _joined_by(phrase, middle, quiet_s)
    signal = from_array(joined, sample_rate=RATE, name=name)
    near = [p for p in silent_pauses(signal, "neutral") if abs(p.start_s - junction) < 0.6]
    assert near == [], name


def test_the_example_gains_no_pause(example_signal):
    """A fluent read sentence: its voiceless consonants and stop releases make no breath."""
    assert silent_pauses(example_signal, "neutral") == []


def test_digital_silence_is_silence_not_breath(phrase):
    """Zeros between two phrases: a pause, and no breath in it."""
    samples, first, last = phrase
    speech = samples[round(first * RATE) : round(last * RATE)]
    joined = np.concatenate((speech, np.zeros(RATE // 2), speech)).astype(np.float32)
    (pause,) = silent_pauses(from_array(joined, sample_rate=RATE, name="zeros"), "neutral")
    assert not pause.breath
    assert abs(pause.start_s - len(speech) / RATE) <= 0.1  # the aligned word ends late
    assert abs(pause.end_s - (len(speech) / RATE + 0.5)) <= 0.1
