"""Restless eyes (paper 3.4): Eyes Alive saccade magnitudes and durations; lids follow gaze."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from conftest import behaviors_of, perform
from scipy import stats

from paraface.behavior.gaze import magnitude_cdf, saccades
from paraface.behavior.planning import plan_rules


@pytest.fixture(scope="module")
def example_performance(example_signal):
    return perform(example_signal)


@pytest.fixture(scope="module")
def long_saccades(example_performance, paper):
    """Ten minutes of speech without pauses: only the saccade rule's draws."""
    minutes = dataclasses.replace(example_performance.analysis, duration_s=600.0, pauses=())
    found = saccades(minutes, plan_rules(minutes, paper), paper, np.random.default_rng(7))
    return [s for s in found if s.cause == "random"]


def test_saccade_magnitudes_fit_the_eyes_alive_distribution(long_saccades, paper):
    magnitudes = np.array([s.amplitude for s in long_saccades])
    assert len(magnitudes) >= 300
    fit = stats.kstest(magnitudes, lambda a: magnitude_cdf(paper.gaze, a))
    assert fit.pvalue > 0.01  # not rejected at the 1 % level
    # and the test has the power to reject a wrong model: half the scale
    wrong = dataclasses.replace(paper.gaze, magnitude_scale_deg=3.45)
    assert stats.kstest(magnitudes, lambda a: magnitude_cdf(wrong, a)).pvalue < 1e-3
    assert np.mean(magnitudes < 15.0) >= 0.99  # Eyes Alive: about 90 % under 15 deg


def test_saccade_durations_and_fixations(long_saccades, paper):
    g = paper.gaze
    for s in long_saccades:
        assert s.stroke_s - s.start_s == pytest.approx(0.025 + 0.0024 * s.amplitude, abs=1e-9)
    starts = np.array([s.start_s for s in long_saccades])
    ends = np.array([s.end_s for s in long_saccades])
    fixations = starts[1:] - ends[:-1]
    assert fixations.min() >= g.min_fixation_s - 1e-9
    assert np.mean(fixations) == pytest.approx(g.mean_fixation_s, rel=0.15)


def test_consecutive_positions_stay_close_and_within_range(long_saccades, paper):
    positions = np.array([[s.targets["eye_yaw"], s.targets["eye_pitch"]] for s in long_saccades])
    steps = np.hypot(*np.diff(positions, axis=0).T)
    magnitudes = np.array([s.amplitude for s in long_saccades])
    np.testing.assert_allclose(steps, magnitudes[1:], atol=1e-9)  # a saccade is its move
    assert np.hypot(*positions.T).max() <= paper.gaze.max_eccentricity_deg + 1e-9
    assert np.median(np.hypot(*positions.T)) <= 10.0  # pulled back toward the listener


def test_lids_follow_vertical_gaze(example_performance, paper):
    ch = example_performance.animation.channels
    t = example_performance.animation.times_s
    blinking = np.zeros(t.size, dtype=bool)
    for blink in behaviors_of(example_performance, "blink"):
        blinking |= (t >= blink.start_s) & (t <= blink.end_s)
    pitch = ch["eye_pitch"][~blinking]
    assert np.ptp(pitch) > 2.0  # the eyes do move vertically
    k_down, k_up = paper.lids.close_per_deg_down, paper.lids.wide_per_deg_up
    np.testing.assert_allclose(
        ch["lid_close_left"][~blinking], k_down * np.maximum(-pitch, 0), atol=1e-9
    )
    np.testing.assert_allclose(
        ch["lid_wide_right"][~blinking], k_up * np.maximum(pitch, 0), atol=1e-9
    )


def test_a_blink_wins_over_wide_lids(example_performance):
    ch = example_performance.animation.channels
    for blink in behaviors_of(example_performance, "blink"):
        frame = round(0.5 * (blink.stroke_s + blink.relax_s) * example_performance.animation.fps)
        assert ch["lid_close_left"][frame] >= 0.99
        assert ch["lid_wide_left"][frame] <= 0.01
