"""Eyebrows on pitch accents (paper 3.1), by the same method as the nods. Only the left
brow's degree follows the accent's size (Cave et al. 1996); the duration is set by the time
from the preceding minimum to the maximum alone, so it does not grow with the size."""

from __future__ import annotations

import numpy as np

from paraface.analysis.model import Analysis
from paraface.behavior.accents import AccentSpan, accent_spans, selected
from paraface.behavior.model import Behavior
from paraface.behavior.plan import Plan
from paraface.behavior.timing import size_fraction
from paraface.profile import BrowParams, Profile


def brow_raise(span: AccentSpan, p: BrowParams) -> Behavior:
    """Both brows over ``span``: the left one grows with the accent's height above the
    median, the right one rises by a fixed amount."""
    left = p.left_max * size_fraction(span.height_st, p.full_scale_st, p.left_min_fraction)
    targets = {"brow_raise_left": left, "brow_raise_right": p.right}
    return span.behavior("brow_raise", left, targets)


def brow_raises(
    analysis: Analysis, plan: Plan, profile: Profile, rng: np.random.Generator
) -> list[Behavior]:
    p = profile.brows
    spans = accent_spans(analysis, p, snap_window_s=profile.head.snap_window_s)
    return [brow_raise(span, p) for span in spans if selected(span.prominence_st, p, rng)]
