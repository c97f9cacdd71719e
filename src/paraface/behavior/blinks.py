"""Blinks (paper 3.3): one at the beginning of each pause, and an involuntary one wherever
the time between blinks would exceed 4.8 s. Each closes in 1/8 s, stays closed 1/24 s and
opens in 1/12 s; the closing start, apex and opening each move to the nearest phone boundary
within a small window, as long as no phase changes much, so a blink keeps its shape.

Beyond the paper (the ``blinks`` keys at 0 in albrecht2002): blinks vary in duration and
closure (:func:`draw_variation`), and the involuntary ones are a renewal process whose mean
interval depends on whether the face speaks, listens or thinks (:class:`BlinkClock`): a
blink, involuntary or at a pause, starts a new gamma-distributed interval, measured in
"time at the current rate", so a change of state changes the rate at once.

Live (:class:`OnlineBlinks`) a pause blink waits until the quiet has lasted the look-ahead,
and an involuntary one comes when the drawn interval since the last blink has passed; both
modes draw with the same functions."""

from __future__ import annotations

from itertools import pairwise

import numpy as np

from paraface.analysis.model import FRAME_PERIOD_S, Analysis
from paraface.behavior.model import Behavior, LiveTimeline
from paraface.behavior.plan import Plan
from paraface.behavior.timing import snap
from paraface.profile import BlinkParams, Profile

BLINK_PRIORITY = 3


def since_last_blink_s(rng: np.random.Generator, p: BlinkParams) -> float:
    """The character was alive before the recording: its last blink lies a random time back."""
    return float(rng.uniform(0.0, p.max_interval_s - p.involuntary_min_interval_s))


def involuntary_interval_s(rng: np.random.Generator, p: BlinkParams) -> float:
    """An irregular interval between involuntary blinks, at most ``max_interval_s``."""
    return float(rng.uniform(p.involuntary_min_interval_s, p.max_interval_s))


def varies(p: BlinkParams) -> bool:
    return p.duration_spread > 0 or p.partial_probability > 0


def draw_variation(rng: np.random.Generator, p: BlinkParams) -> tuple[float, float]:
    """(duration factor, closure) of one blink: the paper's (1, 1) when nothing varies."""
    if not varies(p):
        return 1.0, 1.0
    scale = float(np.exp(rng.normal(0.0, p.duration_spread))) if p.duration_spread > 0 else 1.0
    partial = p.partial_probability > 0 and rng.random() < p.partial_probability
    closure = float(rng.uniform(p.partial_min_closure, 1.0)) if partial else 1.0
    return scale, closure


class BlinkClock:
    """The involuntary blinks' renewal process: the next one comes when the time since the
    last blink, each 10 ms frame counted as 1 / (mean interval of the face's state then),
    reaches a unit-mean gamma draw."""

    def __init__(self, p: BlinkParams, rng: np.random.Generator) -> None:
        self.p, self._rng = p, rng
        self._means = np.array(
            [p.speaking_interval_s, p.listening_interval_s, p.thinking_interval_s]
        )
        self._due = self._draw()
        self._elapsed = float(rng.uniform(0.0, self._due))  # alive before the recording

    def _draw(self) -> float:
        k = self.p.interval_shape
        return float(self._rng.gamma(k, 1.0 / k))

    def blinked(self) -> None:
        self._elapsed, self._due = 0.0, self._draw()

    def advance(self, states: np.ndarray, factor: np.ndarray | float = 1.0) -> int | None:
        """Count ``states`` (one per 10 ms frame, from now); the index of the frame where the
        next involuntary blink falls, or None (the time is counted either way). ``factor``
        multiplies the rate frame by frame (the emotion's and the arousal's)."""
        rate = FRAME_PERIOD_S / self._means[states] * factor
        total = self._elapsed + np.cumsum(rate)
        hit = int(np.searchsorted(total, self._due))
        if hit < len(states):
            self._elapsed = 0.0
            return hit
        self._elapsed = float(total[-1]) if total.size else self._elapsed
        return None


def renews(p: BlinkParams) -> bool:
    """Whether involuntary blinks come from :class:`BlinkClock` (else the 4.8 s rule)."""
    return min(p.speaking_interval_s, p.listening_interval_s, p.thinking_interval_s) > 0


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
    if renews(p):
        rate = plan.expressiveness.blinks  # the plan keeps the factors on this frame grid
        involuntary = _renewed(punctuators, plan.activity, rate, last_start, p, rng)
    else:
        involuntary = _involuntary(punctuators, analysis.duration_s, p, rng)
    for t in involuntary:
        starts[t] = "involuntary"
    made = []
    for t, cause in sorted(starts.items()):
        scale, closure = draw_variation(rng, p)
        made.append(blink(t, cause, bounds, p, scale=scale, closure=closure))
    return made


def _renewed(
    punctuators: list[float],
    states: np.ndarray,
    rate: np.ndarray,
    last_start: float,
    p: BlinkParams,
    rng: np.random.Generator,
) -> list[float]:
    """Involuntary blink times from the clock; each pause blink restarts it."""
    clock = BlinkClock(p, rng)
    resets = [round(t / FRAME_PERIOD_S) for t in punctuators]
    found: list[float] = []
    frame, end = 0, min(len(states), int(last_start / FRAME_PERIOD_S) + 1)
    for stop in [*resets, end]:
        stop = min(stop, end)
        while frame < stop:
            hit = clock.advance(states[frame:stop], rate[frame:stop])
            if hit is None:
                frame = stop
                break
            frame += hit
            found.append(frame * FRAME_PERIOD_S)
            clock.blinked()
            frame += max(1, round(p.min_gap_s / FRAME_PERIOD_S))  # no blink right after one
        if stop < end:
            clock.blinked()
    return _apart(found, punctuators, p.min_gap_s)


def _apart(times: list[float], sorted_others: list[float], gap_s: float) -> list[float]:
    """The times at least ``gap_s`` from each of the others: the nearest lies on one side."""
    if not sorted_others:
        return times
    others, at = np.asarray(sorted_others), np.asarray(times, dtype=float)
    after = np.searchsorted(others, at)
    before = np.maximum(after - 1, 0)
    after = np.minimum(after, len(others) - 1)
    keep = (np.abs(at - others[before]) >= gap_s) & (np.abs(at - others[after]) >= gap_s)
    return [t for t, kept in zip(times, keep, strict=True) if kept]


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


def blink(
    start: float,
    cause: str,
    bounds: list[float],
    p: BlinkParams,
    *,
    scale: float = 1.0,
    closure: float = 1.0,
) -> Behavior:
    """One blink from ``start``, its phases (``scale`` times the profile's) snapped to phone
    ``bounds`` where they bend little (live there are none, so the nominal shape); the lids
    close to ``closure`` (1: fully)."""
    nominal = (p.close_s * scale, p.closed_s * scale, p.open_s * scale)
    points = [start, start + nominal[0], start + nominal[0] + nominal[1]]
    for i, t in enumerate(points):
        moved = snap(t, bounds, p.snap_window_s)
        trial = [*points[:i], moved, *(x + moved - t for x in points[i + 1 :])]
        phases = np.diff([*trial, trial[-1] + nominal[2]])
        if np.all(np.abs(phases - nominal) <= p.max_phase_change * np.asarray(nominal)):
            points = trial
    close_start, apex, opening = points
    return Behavior(
        kind="blink",
        cause=cause,
        start_s=close_start,
        stroke_s=apex,
        relax_s=opening,
        end_s=opening + nominal[2],
        amplitude=closure,
        targets={
            "lid_close_left": closure,
            "lid_close_right": closure,
            "lid_wide_left": 0.0,
            "lid_wide_right": 0.0,
        },
        layer="override",
        priority=BLINK_PRIORITY,
    )


class OnlineBlinks:
    """The live decider: :meth:`pause_heard` when a pause has begun, :meth:`frame` every
    10 ms (with what the face is doing) for the involuntary ones."""

    def __init__(self, profile: Profile, rng: np.random.Generator) -> None:
        self.params, self._rng = profile.blinks, rng
        self._clock = BlinkClock(self.params, rng) if renews(self.params) else None
        self._last = -since_last_blink_s(rng, self.params)
        self._interval = involuntary_interval_s(rng, self.params)

    def pause_heard(self, now: float, quiet_from_s: float, timeline: LiveTimeline) -> None:
        if now - self._last >= self.params.min_gap_s:
            self._blink(now, "pause", quiet_from_s, timeline)

    def frame(self, now: float, state: int, timeline: LiveTimeline, rate: float = 1.0) -> None:
        if self._clock is not None:
            due = self._clock.advance(np.array([state]), rate) == 0
            if due and now - self._last >= self.params.min_gap_s:
                self._blink(now, "involuntary", now, timeline)
        elif now - self._last >= self._interval:
            self._blink(now, "involuntary", now, timeline)

    def _blink(self, now: float, cause: str, cause_s: float, timeline: LiveTimeline) -> None:
        self._last = now
        if self._clock is not None:
            self._clock.blinked()
        else:
            self._interval = involuntary_interval_s(self._rng, self.params)
        scale, closure = draw_variation(self._rng, self.params)
        timeline.schedule(blink(now, cause, [], self.params, scale=scale, closure=closure), cause_s)
