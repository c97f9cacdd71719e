"""Properties that hold for any input: runs reproduce their mask; a tidied phone tier
covers the recording without gaps or overlaps; a live schedule that forgets what is over
draws the same curves from then on."""

from __future__ import annotations

import itertools

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from paraface.analysis.model import SILENCE, Interval
from paraface.analysis.phones import tidy
from paraface.analysis.runs import true_runs
from paraface.behavior.model import Behavior
from paraface.synthesis.shapes import sequence, still_needed


@given(st.lists(st.booleans(), max_size=200))
def test_runs_rebuild_the_mask(bits):
    mask = np.array(bits, dtype=bool)
    rebuilt = np.zeros(len(mask), dtype=bool)
    for a, b in true_runs(mask):
        assert a < b
        rebuilt[a:b] = True
    assert np.array_equal(rebuilt, mask)


intervals = st.lists(
    st.tuples(
        st.floats(0, 10, allow_nan=False),
        st.floats(0.001, 2, allow_nan=False),
        st.sampled_from(["AA", "B", SILENCE]),
    ),
    max_size=30,
)


@given(intervals, st.floats(0.5, 12, allow_nan=False))
def test_tidy_covers_the_recording(items, duration):
    phones = sorted((Interval(s, s + d, label) for s, d, label in items), key=lambda p: p.start_s)
    tier = tidy(phones, duration)
    assert tier[0].start_s == 0.0 and tier[-1].end_s == duration
    for a, b in itertools.pairwise(tier):
        assert a.end_s == b.start_s
        assert not (a.label == SILENCE == b.label)
    assert all(p.end_s > p.start_s for p in tier)


def _duration(longest_s: float) -> st.SearchStrategy[float]:
    """0, or at least a millisecond: a behaviour's phases are frames long, never 1e-300 s."""
    return st.one_of(st.just(0.0), st.floats(0.001, longest_s))


movements = st.lists(
    st.tuples(
        st.floats(0, 3, allow_nan=False),  # start
        _duration(0.4),  # rise
        _duration(0.5),  # hold
        _duration(0.4),  # return
        st.floats(-5, 5, allow_nan=False),  # target
        st.sampled_from(["track", "move"]),
    ),
    min_size=1,
    max_size=8,
)


@settings(max_examples=400)  # ties, instant phases and chains of overlaps are rare draws
@given(movements, st.floats(0, 4, allow_nan=False))
def test_what_a_live_schedule_forgets_never_changes_a_curve(items, now):
    """Overlapping nods and gaze moves, each easing from where the one before left the
    channel: keeping only what :func:`still_needed` keeps at ``now`` gives the same values
    at and after ``now`` as the whole schedule."""
    behaviors = [
        Behavior(
            kind="head_nod" if layer == "track" else "saccade",
            cause="accent",
            start_s=start,
            stroke_s=start + rise,
            relax_s=start + rise + hold,
            end_s=start + rise + hold + back,
            amplitude=abs(target),
            targets={"head_pitch": target},
            layer=layer,
        )
        for start, rise, hold, back, target, layer in items
    ]
    times = now + np.linspace(0.0, 2.0, 201)
    kept = still_needed(behaviors, now)
    assert all(b in behaviors for b in kept)
    whole = sequence(behaviors, "head_pitch", times)
    forgetful = sequence(kept, "head_pitch", times) if kept else np.zeros_like(times)
    np.testing.assert_allclose(forgetful, whole, atol=1e-9)
