"""Pitch tracking against a contour we chose and imposed by WORLD resynthesis."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import semitone_contour, synthesize, world

from paraface.analysis.pitch import remove_octave_jumps, track_pitch


def _wobbly_contour(n: int) -> np.ndarray:
    t = np.arange(n) * 0.01
    return 6.0 - 3.0 * t / t[-1] + 2.0 * np.sin(2 * np.pi * 0.7 * t)


@pytest.mark.parametrize("tracker", ["rapt", "praat"])
def test_resynthesised_contour_is_tracked(tracker, neutral):
    w = world()
    truth = semitone_contour(_wobbly_contour(len(w.f0)), w.voiced)
    track = track_pitch(synthesize(truth, w.sp, w.ap), neutral.pitch, tracker=tracker)
    est = track.f0_hz[: len(truth)]
    truth = truth[: len(est)]
    both = (est > 0) & (truth > 0)
    gross_error = np.mean(np.abs(est[both] / truth[both] - 1.0) > 0.2)
    voicing_error = np.mean((est > 0) != (truth > 0))
    assert gross_error <= 0.02
    assert voicing_error <= 0.08
    # the second pass is bounded by the speaker's own range, which brackets the truth
    assert track.floor_hz <= truth[truth > 0].min()
    assert track.ceiling_hz >= truth[truth > 0].max()
    assert track.tracker == tracker


def test_isolated_octave_jumps_are_folded_back(neutral):
    f0 = np.full(100, 120.0)
    f0[40:43] = 240.0  # a 30 ms octave-up error
    f0[70] = 60.0  # a single octave-down frame
    f0[80] = 400.0  # a spike that is no octave: unvoiced
    cleaned = remove_octave_jumps(f0, neutral.pitch)
    assert np.allclose(cleaned[40:43], 120.0)
    assert cleaned[70] == pytest.approx(120.0)
    assert cleaned[80] == 0.0
    assert np.allclose(np.delete(cleaned, 80), 120.0)


def test_a_long_genuine_excursion_is_kept(neutral):
    f0 = np.full(100, 120.0)
    f0[30:60] = 240.0  # 300 ms: longer than any isolated jump
    assert np.array_equal(remove_octave_jumps(f0, neutral.pitch), f0)
