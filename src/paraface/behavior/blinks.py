"""Blinks (paper 3.3): one at the beginning of each pause, and an involuntary one wherever
the time between blinks would exceed 4.8 s. Each closes in 1/8 s, stays closed 1/24 s and
opens in 1/12 s; the closing start, apex and opening each move to the nearest phone boundary
within a small window, as long as no phase changes much, so a blink keeps its shape.

Live (:class:`OnlineBlinks`) a pause blink waits until the quiet has lasted the look-ahead,
and an involuntary one comes when the drawn interval since the last blink has passed; both
modes draw with :func:`since_last_blink_s` and :func:`involuntary_interval_s`."""

from __future__ import annotations

from itertools import pairwise
from typing import TYPE_CHECKING

import numpy as np

from paraface.analysis.model import Analysis
from paraface.behavior.model import Behavior, LiveTimeline
from paraface.behavior.timing import snap
from paraface.profile import BlinkParams, Profile

if TYPE_CHECKING:
    from paraface.behavior.plan import Plan

BLINK_PRIORITY = 3


def since_last_blink_s(rng: np.random.Generator, p: BlinkParams) -> float:
    """The character was alive before the recording: its last blink lies a random time back."""
    return float(rng.uniform(0.0, p.max_interval_s - p.involuntary_min_interval_s))


def involuntary_interval_s(rng: np.random.Generator, p: BlinkParams) -> float:
    """An irregular interval between involuntary blinks, at most ``max_interval_s``."""
    return float(rng.uniform(p.involuntary_min_interval_s, p.max_interval_s))


def blinks(
    analysis: Analysis, plan: Plan, profile: Profile, rng: np.random.Generator
) -> list[Behavior]:
    p = profile.blinks
    length = p.close_s + p.closed_s + p.open_s
    last_start = analysis.duration_s - length
    punctuators: list[float] = []
    for pause in analysis.pauses:
        t = pause.start_s
        if t <= last_start and (not punctuators or t - punctuators[-1] >= p.min_gap_s):
            punctuators.append(t)
    bounds = analysis.phone_boundaries_s
    starts = {t: "pause" for t in punctuators}
    for t in _involuntary(punctuators, analysis.duration_s, p, rng):
        starts[t] = "involuntary"
    return [blink(t, cause, bounds, p) for t, cause in sorted(starts.items())]


def _involuntary(
    punctuators: list[float], duration_s: float, p: BlinkParams, rng: np.random.Generator
) -> list[float]:
    """Fill every gap longer than ``max_interval_s`` with blinks at irregular times."""
    length = p.close_s + p.closed_s + p.open_s
    anchors = [-since_last_blink_s(rng, p)]
    anchors += [*punctuators, duration_s - length + p.max_interval_s]
    added = []
    for prev, nxt in pairwise(anchors):
        while nxt - prev > p.max_interval_s:
            t = prev + involuntary_interval_s(rng, p)
            if nxt - t < p.involuntary_min_interval_s:
                t = 0.5 * (prev + nxt)
            if t > duration_s - length:
                break
            added.append(t)
            prev = t
    return [t for t in added if t >= 0.0]


def blink(start: float, cause: str, bounds: list[float], p: BlinkParams) -> Behavior:
    """One blink from ``start``, its phases snapped to phone ``bounds`` where they bend little
    (live there are none, so the nominal shape)."""
    nominal = (p.close_s, p.closed_s, p.open_s)
    points = [start, start + p.close_s, start + p.close_s + p.closed_s]
    for i, t in enumerate(points):
        moved = snap(t, bounds, p.snap_window_s)
        trial = [*points[:i], moved, *(x + moved - t for x in points[i + 1 :])]
        phases = np.diff([*trial, trial[-1] + p.open_s])
        if np.all(np.abs(phases - nominal) <= p.max_phase_change * np.asarray(nominal)):
            points = trial
    close_start, apex, opening = points
    return Behavior(
        kind="blink",
        cause=cause,
        start_s=close_start,
        stroke_s=apex,
        relax_s=opening,
        end_s=opening + p.open_s,
        amplitude=1.0,
        targets={
            "lid_close_left": 1.0,
            "lid_close_right": 1.0,
            "lid_wide_left": 0.0,
            "lid_wide_right": 0.0,
        },
        layer="override",
        priority=BLINK_PRIORITY,
    )


class OnlineBlinks:
    """The live decider: :meth:`pause_heard` when a pause has begun, :meth:`frame` every
    10 ms for the involuntary ones."""

    def __init__(self, profile: Profile, rng: np.random.Generator) -> None:
        self.params, self._rng = profile.blinks, rng
        self._last = -since_last_blink_s(rng, self.params)
        self._interval = involuntary_interval_s(rng, self.params)

    def pause_heard(self, now: float, quiet_from_s: float, timeline: LiveTimeline) -> None:
        if now - self._last >= self.params.min_gap_s:
            self._blink(now, "pause", quiet_from_s, timeline)

    def frame(self, now: float, timeline: LiveTimeline) -> None:
        if now - self._last >= self._interval:
            self._blink(now, "involuntary", now, timeline)

    def _blink(self, now: float, cause: str, cause_s: float, timeline: LiveTimeline) -> None:
        self._last = now
        self._interval = involuntary_interval_s(self._rng, self.params)
        timeline.schedule(blink(now, cause, [], self.params), cause_s)
