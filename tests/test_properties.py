"""Properties that hold for any input: runs reproduce their mask; a tidied phone tier
covers the recording without gaps or overlaps."""

from __future__ import annotations

import itertools

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from paraface.analysis.model import SILENCE, Interval
from paraface.analysis.phones import tidy
from paraface.analysis.runs import true_runs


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
