"""Pitch tracking against a contour we chose and imposed by WORLD resynthesis."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import RATE, semitone_contour, synthesize, world

from paraface.analysis.pitch import (
    remove_octave_jumps,
    start_pitch_tracking,
    track_pitch,
    trim_voicing_edges,
)
from paraface.audio import Signal, from_array
from paraface.profile import load_profile


def _wobbly_contour(n: int) -> np.ndarray:
    t = np.arange(n) * 0.01
    return 6.0 - 3.0 * t / t[-1] + 2.0 * np.sin(2 * np.pi * 0.7 * t)


def _errors(track, truth: np.ndarray) -> tuple[float, float]:
    """Gross error (more than 20 % off where both are voiced) and voicing error rates."""
    est = track.f0_hz[: len(truth)]
    truth = truth[: len(est)]
    both = (est > 0) & (truth > 0)
    gross_error = np.mean(np.abs(est[both] / truth[both] - 1.0) > 0.2)
    return float(gross_error), float(np.mean((est > 0) != (truth > 0)))


def _brackets(track, truth: np.ndarray) -> bool:
    voiced = truth[truth > 0]
    return track.floor_hz <= voiced.min() and track.ceiling_hz >= voiced.max()


@pytest.mark.parametrize("tracker", ["rapt", "praat"])
def test_resynthesised_contour_is_tracked(tracker, paper):
    w = world()
    truth = semitone_contour(_wobbly_contour(len(w.f0)), w.voiced)
    track = track_pitch(synthesize(truth, w.sp, w.ap), paper.pitch, tracker=tracker)
    gross_error, voicing_error = _errors(track, truth)
    assert gross_error <= 0.02
    assert voicing_error <= 0.08
    # the second pass is bounded by the speaker's own range, which brackets the truth
    assert _brackets(track, truth)
    assert track.tracker == tracker


@pytest.fixture(scope="module")
def long_recording() -> tuple[Signal, np.ndarray]:
    """28 s: the example resynthesised with the wobbly contour moved up and down in turn."""
    w = world()
    pieces, truths = [], []
    for shift in (-4.0, 0.0, 5.0, 0.0, -4.0, 5.0, 0.0):
        truth = semitone_contour(_wobbly_contour(len(w.f0)) + shift, w.voiced)
        samples = synthesize(truth, w.sp, w.ap).samples
        pieces.append(samples)
        truths.append(truth[: len(samples) // 160])
    return from_array(np.concatenate(pieces), sample_rate=RATE), np.concatenate(truths)


def test_a_long_recording_learns_its_range_from_excerpts(long_recording, paper):
    signal, truth = long_recording
    assert signal.duration_s >= 2 * paper.pitch.range_sample_s  # the first pass: excerpts
    whole = load_profile("albrecht2002", {"pitch.range_sample_s": 0}).pitch
    reference = track_pitch(signal, whole)
    track = track_pitch(signal, paper.pitch)
    assert track.floor_hz == pytest.approx(reference.floor_hz, rel=0.03)
    assert track.ceiling_hz == pytest.approx(reference.ceiling_hz, rel=0.03)
    assert _brackets(track, truth)
    gross_error, voicing_error = _errors(track, truth)
    assert gross_error <= 0.02
    assert voicing_error <= 0.08
    assert _errors(track, truth) == pytest.approx(_errors(reference, truth), abs=0.005)


def test_a_worker_process_tracks_exactly_as_this_one(long_recording, paper):
    signal, _ = long_recording
    here = track_pitch(signal, paper.pitch)
    there = start_pitch_tracking(signal, paper.pitch, jobs=2)()
    assert there.f0_hz.tobytes() == here.f0_hz.tobytes()
    assert (there.floor_hz, there.ceiling_hz) == (here.floor_hz, here.ceiling_hz)


def test_a_worker_process_error_is_raised_here(long_recording, paper):
    pending = start_pitch_tracking(long_recording[0], paper.pitch, tracker="nosuch", jobs=2)
    with pytest.raises(ValueError, match="unknown pitch tracker 'nosuch'"):
        pending()


def test_excerpts_that_miss_the_speech_fall_back_to_the_whole_recording(paper):
    w = world()
    truth = semitone_contour(_wobbly_contour(len(w.f0)), w.voiced)
    speech = synthesize(truth, w.sp, w.ap).samples
    lead = np.zeros(round(7.0 * RATE))  # excerpts at 0, 5.8, 11.6 s... hear 0.8 s of it
    samples = np.concatenate([lead, speech, np.zeros(round(20.0 * RATE))])
    track = track_pitch(from_array(samples, sample_rate=RATE), paper.pitch)
    shifted = np.concatenate([np.zeros(700), truth])
    assert _brackets(track, shifted)
    assert _errors(track, shifted)[0] <= 0.02


def test_isolated_octave_jumps_are_folded_back(paper):
    f0 = np.full(100, 120.0)
    f0[40:43] = 240.0  # a 30 ms octave-up error
    f0[70] = 60.0  # a single octave-down frame
    f0[80] = 400.0  # a spike that is no octave: unvoiced
    cleaned = remove_octave_jumps(f0, paper.pitch)
    assert np.allclose(cleaned[40:43], 120.0)
    assert cleaned[70] == pytest.approx(120.0)
    assert cleaned[80] == 0.0
    assert np.allclose(np.delete(cleaned, 80), 120.0)


def test_a_long_genuine_excursion_is_kept(paper):
    f0 = np.full(100, 120.0)
    f0[30:60] = 240.0  # 300 ms: longer than any isolated jump
    assert np.array_equal(remove_octave_jumps(f0, paper.pitch), f0)


def test_jumps_near_a_run_edge_unvoice_the_frames_beyond_them():
    """A run that ends 100 -> 101 -> 115 -> 116 Hz: the 2.3 st step two frames before its end
    is faster than a voice moves, so both frames after it go; a smooth run keeps its edges,
    and a jump in the middle of a run (an accent's rise, far from either edge) stays."""
    smooth = np.array([0.0, *np.linspace(100.0, 110.0, 12), 0.0])
    assert np.array_equal(trim_voicing_edges(smooth, 2.0), smooth)
    tail = np.array([0.0, *[100.0] * 8, 101.0, 115.0, 116.0, 0.0])
    trimmed = trim_voicing_edges(tail, 2.0)
    assert np.array_equal(trimmed[:10], tail[:10]) and not trimmed[10:].any()
    head = np.array([0.0, 150.0, 149.0, *np.linspace(100.0, 104.0, 9), 0.0])
    trimmed = trim_voicing_edges(head, 2.0)
    assert not trimmed[:3].any() and np.array_equal(trimmed[3:], head[3:])
    middle = np.array([0.0, *[100.0] * 8, *[120.0] * 8, 0.0])
    assert np.array_equal(trim_voicing_edges(middle, 2.0), middle)
