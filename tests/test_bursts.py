"""A recognised /p/ or /b/ whose release burst is an alveolar's becomes /t/ or /d/ and does
not close the lips; a real labial burst keeps its closure."""

from __future__ import annotations

import numpy as np

import paraface
from paraface.analysis.bursts import burst_high_share_db
from paraface.analysis.frames import compute_frames
from paraface.analysis.model import Interval
from paraface.audio import from_array
from paraface.evaluate.constructed import EXAMPLE_TEXT

RATE = 16_000


def _bilabials(analysis) -> list[tuple[float, str]]:
    return [(round(p.start_s, 2), p.label) for p in analysis.phones if p.label in "PBM"]


def test_the_examples_false_closures_on_t_and_d_are_gone(example_signal):
    """The recogniser hears P in "want to" (1.29 s) and in "degree" (2.94 s); the bursts
    there are alveolar. The P of "superlative" (2.30 s) stays, as in the alignment."""
    paper = paraface.analyze(example_signal, profile="albrecht2002")
    default = paraface.analyze(example_signal, profile="neutral")
    aligned = paraface.analyze(example_signal, transcript=EXAMPLE_TEXT)
    assert [t for t, label in _bilabials(paper) if label == "P"] == [1.29, 2.3, 2.94]
    assert [t for t, label in _bilabials(default) if label == "P"] == [2.3]
    relabelled = {round(p.start_s, 2): p.label for p in default.phones}
    assert relabelled[1.29] == "T" and relabelled[2.94] == "T"
    assert [label for _, label in _bilabials(aligned)] == ["P"]


def _burst(band_hz: tuple[float, float]) -> tuple[np.ndarray, Interval]:
    """A vowel-like tone, 60 ms of closure, a 10 ms noise burst in ``band_hz``, the tone."""
    from scipy.signal import butter, sosfilt

    t = np.arange(round(0.2 * RATE)) / RATE
    vowel = 0.3 * np.sin(2 * np.pi * 150 * t) + 0.1 * np.sin(2 * np.pi * 600 * t)
    noise = np.random.default_rng(0).normal(size=round(0.01 * RATE))
    burst = 0.3 * sosfilt(butter(4, band_hz, btype="band", fs=RATE, output="sos"), noise)
    closure = np.full(round(0.06 * RATE), 1e-4)
    samples = np.concatenate((vowel, closure, burst, vowel)).astype(np.float32)
    return samples, Interval(0.2, 0.27, "P")


def test_a_high_burst_reads_alveolar_and_a_low_one_labial():
    for band, alveolar in (((4000.0, 7000.0), True), ((300.0, 1500.0), False)):
        samples, phone = _burst(band)
        frames = compute_frames(from_array(samples, sample_rate=RATE), window_s=0.025)
        share = burst_high_share_db(frames, phone)
        assert share is not None
        assert (share > -10.0) == alveolar, (band, share)
