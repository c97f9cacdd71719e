"""Nods and brow raises on imposed pitch accents (paper 3.1), and their loudness scaling (3.5)."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import (
    RATE,
    accented_contour,
    behaviors_of,
    flat_contour,
    perform,
    semitone_contour,
    synthesize,
    world,
)

from paraface.audio import from_array
from paraface.synthesis.intensity import loudness_at

NO_LOUDNESS = {"intensity.pitch_expressions": 0.0}


def _accented(sizes, name="accents"):
    w = world()
    f0, centres = accented_contour(sizes)
    return synthesize(f0, w.sp, w.ap, name=name), [c * 0.01 for c in centres]


def _value_at(performance, channel, time_s):
    frame = round(time_s * performance.animation.fps)
    return float(performance.animation.channels[channel][frame])


@pytest.fixture(scope="module")
def accents():
    signal, times = _accented(np.linspace(4.0, 6.0, 7))
    return perform(signal), times


def test_each_imposed_accent_gets_a_head_raise_peaking_within_100_ms(accents):
    performance, times = accents
    nods = behaviors_of(performance, "head_nod", "accent")
    head = performance.animation.channels["head_pitch"]
    t = performance.animation.times_s
    for accent in times:
        assert min(abs(n.stroke_s - accent) for n in nods) <= 0.1
        near = (t >= accent - 0.25) & (t <= accent + 0.25)
        peak = t[near][np.argmax(head[near])]
        assert abs(peak - accent) <= 0.1
        assert head[near].max() >= 0.5
    assert len(nods) == len(times)


def test_head_pitch_stays_within_3_degrees_and_follows_the_max_nod_setting(accents, example_signal):
    performance, _ = accents
    assert performance.animation.channels["head_pitch"].max() <= 3.0 + 1e-9
    assert perform(example_signal).animation.channels["head_pitch"].max() <= 3.0 + 1e-9
    smaller, _ = _accented(np.linspace(4.0, 6.0, 7))
    capped = perform(smaller, {"head.max_nod_deg": 1.5}).animation.channels["head_pitch"]
    assert 0.5 <= capped.max() <= 2.0  # 1.5 for the nods, 2 for a question's raise


def test_nods_start_and_end_on_phone_boundaries(accents, paper):
    performance, _ = accents
    boundaries = np.array(sorted({p.start_s for p in performance.analysis.phones}))
    snapped = 0
    for nod in behaviors_of(performance, "head_nod"):
        for t in (nod.start_s, nod.end_s):
            snapped += np.min(np.abs(boundaries - t)) < 1e-6
    assert snapped >= 0.8 * 2 * len(behaviors_of(performance, "head_nod"))


def test_a_flat_contour_gets_no_head_raise(paper):
    w = world()
    flat = synthesize(semitone_contour(flat_contour(len(w.f0)), w.voiced), w.sp, w.ap)
    performance = perform(flat)
    assert behaviors_of(performance, "head_nod") == []
    assert behaviors_of(performance, "brow_raise", "accent") == []
    assert np.abs(performance.animation.channels["head_pitch"]).max() < 1e-6


@pytest.fixture(scope="module")
def scaled_accents():
    """The same four accents at three sizes: only the size changes, not time or loudness."""
    runs = []
    for size in (3.85, 4.7, 5.5):
        signal, times = _accented([size] * 4)
        runs.append(perform(signal, NO_LOUDNESS))
    return runs, times


def _by_accent(performance, kind, times):
    found = behaviors_of(performance, kind, "accent")
    chosen = [min(found, key=lambda b, a=a: abs(b.stroke_s - a)) for a in times]
    assert all(abs(b.stroke_s - a) <= 0.05 for b, a in zip(chosen, times, strict=True))
    return chosen


def test_left_brow_follows_accent_size_and_right_brow_does_not(scaled_accents):
    runs, times = scaled_accents
    left, right, nods = [], [], []
    for performance in runs:
        raises = _by_accent(performance, "brow_raise", times)
        left.append([_value_at(performance, "brow_raise_left", b.stroke_s) for b in raises])
        right.append([_value_at(performance, "brow_raise_right", b.stroke_s) for b in raises])
        nods.append(
            [
                _value_at(performance, "head_pitch", n.stroke_s)
                for n in _by_accent(performance, "head_nod", times)
            ]
        )
    left, right, nods = np.array(left), np.array(right), np.array(nods)
    assert np.all(np.diff(left, axis=0) > 0.02)  # each accent: bigger, higher left brow
    assert np.ptp(right) < 0.02  # the right brow rises the same every time
    assert np.all(np.diff(nods, axis=0) > 0.05)  # the nod grows with the accent too


def test_brow_raise_duration_does_not_grow_with_its_size(scaled_accents, paper):
    """Cave et al.: the duration of a raise is not correlated with its magnitude; it is the
    time from the preceding minimum to the maximum (paper 3.1)."""
    runs, times = scaled_accents
    window, brows = paper.head.snap_window_s, paper.brows
    for performance in runs:
        a = performance.analysis
        for b in _by_accent(performance, "brow_raise", times):
            (segment,) = [s for s in a.contour.segments if s.start_s <= b.stroke_s <= s.end_s]
            lows = [
                e.time_s
                for e in a.extrema
                if e.kind == "min" and segment.start_s <= e.time_s < b.stroke_s
            ]
            rise = b.stroke_s - (lows[-1] if lows else segment.start_s)
            expected = min(max(rise, brows.min_rise_s), brows.max_rise_s)
            assert b.stroke_s - b.start_s == pytest.approx(expected, abs=window)
    durations = [[b.stroke_s - b.start_s for b in _by_accent(p, "brow_raise", times)] for p in runs]
    assert np.median(np.abs(np.subtract(durations[0], durations[-1]))) <= 0.03


def test_loudness_scales_each_channel_by_its_own_weight():
    """Equal accents, the second half 12 dB louder: with weights 1.0 (head) and 0.4 (brows),
    each channel's gain is 1 - w (1 - L) at the accent, so the head grows more."""
    signal, _ = _accented([5.0] * 7, name="louder")
    ramp = np.clip((np.arange(signal.samples.size) / RATE - 2.2) / 0.2, 0.0, 1.0)
    louder = from_array(signal.samples * (1.0 + 3.0 * ramp), sample_rate=RATE, name="louder")
    weights = {
        "intensity.pitch_expressions": 1.0,
        "intensity.head_pitch": 1.0,
        "intensity.brow_raise": 0.4,
    }
    flat = perform(louder, {**weights, "intensity.head_pitch": 0.0, "intensity.brow_raise": 0.0})
    scaled = perform(louder, weights)
    strokes = [b.stroke_s for b in behaviors_of(scaled, "head_nod", "accent")]
    quiet = [t for t in strokes if t < 2.0]
    loud = [t for t in strokes if t > 2.6]
    assert quiet and loud
    gains = {}
    for channel, weight in (("head_pitch", 1.0), ("brow_raise_left", 0.4)):
        for t in quiet + loud:
            measured = _value_at(scaled, channel, t) / _value_at(flat, channel, t)
            expected = 1.0 - weight * (1.0 - loudness_at(scaled.analysis, t))
            assert measured == pytest.approx(expected, abs=0.02)
        gains[channel] = [
            _value_at(scaled, channel, t) / _value_at(flat, channel, t)
            for t in (quiet[0], loud[-1])
        ]
    level = [loudness_at(scaled.analysis, t) for t in (quiet[0], loud[-1])]
    assert level[1] - level[0] >= 0.15  # the louder passage is louder
    head_ratio = gains["head_pitch"][1] / gains["head_pitch"][0]
    brow_ratio = gains["brow_raise_left"][1] / gains["brow_raise_left"][0]
    expected_head = (1 - 1.0 * (1 - level[1])) / (1 - 1.0 * (1 - level[0]))
    expected_brow = (1 - 0.4 * (1 - level[1])) / (1 - 0.4 * (1 - level[0]))
    assert head_ratio == pytest.approx(expected_head, rel=0.03)
    assert brow_ratio == pytest.approx(expected_brow, rel=0.03)
    assert head_ratio > brow_ratio > 1.0
