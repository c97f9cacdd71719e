"""Head nods on pitch accents (paper 3.1): raised at each prominent maximum by up to 3 deg,
growing with the accent, and rotated back toward neutral at the next prominent minimum.
Offline the spans come from :func:`paraface.behavior.accents.accent_spans`, live from
:class:`paraface.behavior.accents_online.OnlineAccentMoves`; both make the nod here."""

from __future__ import annotations

import numpy as np

from paraface.analysis.model import Analysis
from paraface.behavior.accents import AccentSpan, accent_spans, selected
from paraface.behavior.model import Behavior
from paraface.behavior.plan import Plan
from paraface.behavior.timing import size_fraction
from paraface.profile import HeadParams, Profile


def nod(span: AccentSpan, p: HeadParams) -> Behavior:
    """The head raised over ``span``, by more the higher the accent stands above the median."""
    degrees = p.max_nod_deg * size_fraction(span.height_st, p.full_scale_st, p.min_fraction)
    return span.behavior("head_nod", degrees, {"head_pitch": degrees}, p.overshoot)


def head_nods(
    analysis: Analysis, plan: Plan, profile: Profile, rng: np.random.Generator
) -> list[Behavior]:
    p = profile.head
    spans = accent_spans(analysis, p, snap_window_s=p.snap_window_s)
    return [nod(span, p) for span in spans if selected(span.prominence_st, p, rng)]
