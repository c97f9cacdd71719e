"""Blinks at every pause start, involuntary ones so no gap exceeds 4.8 s, Pelachaud's phases."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import (
    RATE,
    behaviors_of,
    curve_at,
    insert_silences,
    long_voiced_centres,
    perform,
    world,
)

from paraface.audio import from_array

BLINK_S = 0.125 + 1 / 24 + 1 / 12


@pytest.fixture(scope="module")
def paused(example_signal):
    """The example three times over, with silences of 0.2-2 s inserted at known places."""
    samples = np.concatenate([example_signal.samples] * 3)
    centres = [c * 0.01 for c in long_voiced_centres(world().voiced, min_frames=16)]
    cuts = [centres[0], centres[3], 4.0 + centres[1], 4.0 + centres[5], 8.0 + centres[2]]
    lengths = [0.2, 0.4, 2.0, 0.8, 1.2]
    noisy, truth = insert_silences(samples, cuts, lengths, -60.0)
    return perform(from_array(noisy, sample_rate=RATE, name="paused")), truth


def test_every_pause_starts_with_a_blink(paused):
    performance, truth = paused
    assert len(performance.analysis.pauses) >= len(truth)  # the joins are pauses too
    starts = np.array([b.start_s for b in behaviors_of(performance, "blink")])
    for pause in performance.analysis.pauses:
        assert pause.duration_s >= 0.15
        assert np.min(np.abs(starts - pause.start_s)) <= 0.06
    for start, _ in truth:
        assert np.min(np.abs(starts - start)) <= 0.06


def test_no_gap_between_blinks_exceeds_the_involuntary_limit(paused):
    performance, _ = paused
    starts = np.array([b.start_s for b in behaviors_of(performance, "blink")])
    assert performance.analysis.duration_s > 15.0
    assert np.diff(starts).max() <= 4.8 + BLINK_S
    assert starts[0] <= 4.8 + BLINK_S
    assert behaviors_of(performance, "blink", "involuntary")
    # involuntary blinks are irregular: not all gaps the same
    assert np.std(np.diff(starts)) > 0.2


def test_blink_phases_keep_their_lengths_within_the_snapping_window(paused, paper):
    performance, _ = paused
    window = paper.blinks.snap_window_s
    for blink in behaviors_of(performance, "blink"):
        assert blink.stroke_s - blink.start_s == pytest.approx(1 / 8, abs=2 * window)
        assert blink.relax_s - blink.stroke_s == pytest.approx(1 / 24, abs=2 * window)
        assert blink.end_s - blink.relax_s == pytest.approx(1 / 12, abs=1e-5)


def test_blink_phase_starts_lie_on_phone_boundaries_when_close(paused, paper):
    performance, _ = paused
    boundaries = np.array(sorted({p.start_s for p in performance.analysis.phones}))
    window = paper.blinks.snap_window_s
    on, near = 0, 0
    for blink in behaviors_of(performance, "blink"):
        for t in (blink.start_s, blink.stroke_s, blink.relax_s):
            gap = np.min(np.abs(boundaries - t))
            if gap <= window / 2:
                near += 1
                on += gap < 1e-6
    assert near > 0
    assert on / near >= 0.8  # the rest were kept off a boundary to keep the blink's shape


def test_lids_close_fully_at_each_apex_and_open_between(paused):
    performance, _ = paused
    for blink in behaviors_of(performance, "blink"):
        for side in ("left", "right"):  # both eyes blink, together
            apex = curve_at(performance, f"lid_close_{side}", blink.stroke_s, blink.relax_s)
            if apex.size:
                assert apex.min() >= 0.99, side
    ch = performance.animation.channels
    np.testing.assert_array_equal(ch["lid_close_left"], ch["lid_close_right"])
    closed = performance.animation.channels["lid_close_left"] > 0.9
    assert closed.mean() < 0.1
