"""Accents imposed on a flat contour are found as prominent maxima; a flat contour has none."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from conftest import accented_contour, flat_contour, semitone_contour, synthesize, world

from paraface.analysis.contour import (
    contour_semitones,
    find_extrema,
    fit_contour,
    speaker_stats,
)
from paraface.analysis.pitch import track_pitch


def _analyse(f0_hz, paper):
    w = world()
    track = track_pitch(synthesize(f0_hz, w.sp, w.ap), paper.pitch)
    measured = contour_semitones(track.f0_hz, paper.contour)
    contour = fit_contour(measured, paper.contour)
    stats = speaker_stats(track, paper.contour)
    return (
        track,
        contour,
        stats,
        find_extrema(measured, contour, stats.prominence_threshold_st, paper.contour),
    )


def test_imposed_accents_are_prominent_maxima_within_50_ms(paper):
    f0, accents = accented_contour(np.linspace(4.0, 6.0, 7))
    assert len(accents) >= 4
    _, _, _, extrema = _analyse(f0, paper)
    prominent_max = np.array([e.time_s for e in extrema if e.kind == "max" and e.prominent])
    for centre in accents:
        assert np.min(np.abs(prominent_max - centre * 0.01)) <= 0.05
    assert len(prominent_max) == len(accents)  # and nothing else is prominent


def test_flat_contour_has_no_prominent_maximum(paper):
    w = world()
    _, contour, stats, extrema = _analyse(
        semitone_contour(flat_contour(len(w.f0)), w.voiced), paper
    )
    assert contour.segments
    assert not [e for e in extrema if e.prominent]
    assert stats.prominence_threshold_st == pytest.approx(paper.contour.prominence_min_st)


def test_spline_follows_the_contour_and_splits_at_long_gaps(paper):
    w = world()
    truth = semitone_contour(flat_contour(len(w.f0)), w.voiced)
    track, contour, _, _ = _analyse(truth, paper)
    times = np.flatnonzero(track.voiced) * 0.01
    spline_hz = contour.hz_at(times)
    inside = ~np.isnan(spline_hz)
    assert inside.mean() > 0.9
    truth_hz = truth[np.flatnonzero(track.voiced)][inside]
    ratio = spline_hz[inside][truth_hz > 0] / truth_hz[truth_hz > 0]
    assert np.median(np.abs(12 * np.log2(ratio))) < 0.3  # semitones
    gaps = [b.start_s - a.end_s for a, b in itertools.pairwise(contour.segments)]
    assert all(g > paper.contour.max_gap_s for g in gaps)


def test_extremum_values_come_from_the_raw_data(paper, example_signal):
    track = track_pitch(example_signal, paper.pitch)
    measured = contour_semitones(track.f0_hz, paper.contour)
    contour = fit_contour(measured, paper.contour)
    extrema = find_extrema(measured, contour, 1.5, paper.contour)
    assert len(extrema) >= 6
    for e in extrema:
        frame = round(e.time_s / 0.01)
        assert track.f0_hz[frame] == pytest.approx(e.f0_hz, rel=1e-6)
