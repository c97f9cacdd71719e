"""Relative loudness: follows level changes, stays 0..1, robust to DC, clipping and noise."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import RATE

from paraface.analysis.frames import compute_frames
from paraface.analysis.loudness import relative_loudness
from paraface.audio import from_array


def _loudness(samples, profile):
    signal = from_array(samples, sample_rate=RATE)
    frames = compute_frames(signal, window_s=profile.loudness.window_s)
    return relative_loudness(
        frames, profile.loudness, digital_silence_dbfs=profile.pauses.digital_silence_dbfs
    )


def _at(loudness, t_s):
    return float(loudness.value[round(t_s / 0.01)])


def test_a_passage_12_db_quieter_reads_12_db_lower(example_signal, paper):
    x = example_signal.samples.astype(np.float64)
    quiet = np.concatenate([x, x * 10 ** (-12 / 20)])
    loud = _loudness(quiet, paper)
    assert loud.value.min() >= 0.0 and loud.value.max() == pytest.approx(1.0)
    first = np.median(loud.value[50:350])
    second = np.median(loud.value[450:750])
    drop_db = (first - second) * paper.loudness.dynamic_range_db
    assert drop_db == pytest.approx(12.0, abs=2.0)


@pytest.mark.parametrize("damage", ["dc", "clip", "noise"])
def test_damage_leaves_the_curve_nearly_unchanged(example_signal, paper, damage):
    x = example_signal.samples.astype(np.float64)
    clean = _loudness(x, paper).value
    if damage == "dc":
        y = x + 0.2
    elif damage == "clip":
        y = np.clip(x * 3.0, -0.6, 0.6)  # the loudest peaks flattened
    else:
        y = x + np.random.default_rng(0).normal(0, 10 ** (-50 / 20), len(x))
    damaged = _loudness(y, paper).value
    speech = slice(50, 340)
    assert np.median(np.abs(damaged[speech] - clean[speech])) < 0.08
    assert np.corrcoef(damaged[speech], clean[speech])[0, 1] > 0.8


def test_the_curve_passes_through_the_spline_maxima(example_signal, paper):
    loud = _loudness(example_signal.samples, paper)
    peaks = np.rint(loud.peak_times_s / 0.01).astype(int)
    assert len(peaks) >= 8  # about one per syllable
    top = loud.spline_db[peaks].max()
    expected = np.clip(
        (loud.spline_db[peaks] - (top - paper.loudness.dynamic_range_db))
        / paper.loudness.dynamic_range_db,
        0,
        1,
    )
    assert np.allclose(loud.value[peaks], expected, atol=1e-9)


def test_silence_has_no_loudness(paper):
    assert np.all(_loudness(np.zeros(RATE), paper).value == 0.0)
