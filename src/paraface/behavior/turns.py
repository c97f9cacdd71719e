"""Random head turns and tilts (paper 3.1): now and then a slight yaw or roll to one side, so
the head is never monotonous. A turn never starts while a nod is rising: it waits for the
nod's peak, so the two never pull at the head at the same moment.

Offline the rising nods are known in advance; live (:class:`OnlineTurns`) a turn that comes
due while a nod rises waits for its stroke (a nod decided while a turn rises cannot be
foreseen, so those two may overlap). Both draw with :func:`turn_gap_s` and
:func:`draw_turn`."""

from __future__ import annotations

import numpy as np

from paraface.analysis.model import Analysis
from paraface.behavior.model import Behavior, LiveTimeline
from paraface.behavior.plan import Plan
from paraface.behavior.timing import prominent
from paraface.profile import Profile, TurnParams

MIN_MEAN_GAP_S = 1.0  # however high the rate, a second between turns on average


def turn_gap_s(rng: np.random.Generator, p: TurnParams) -> float:
    """The wait after a turn before the next: exponential, so that ``rate_per_min`` come a
    minute (less the turns' own mean length where ``rate_counts_turns``); inf at rate 0."""
    if p.rate_per_min <= 0:
        return np.inf
    mean = 60.0 / p.rate_per_min
    if p.rate_counts_turns > 0:
        turn = p.rise_s + 0.5 * (p.min_hold_s + max(p.min_hold_s, p.max_hold_s)) + p.fall_s
        mean = max(mean - turn, MIN_MEAN_GAP_S)
    return float(rng.exponential(mean))


def head_turns(
    analysis: Analysis, plan: Plan, profile: Profile, rng: np.random.Generator
) -> list[Behavior]:
    p = profile.turns
    if p.rate_per_min <= 0:
        return []
    rises = [
        (peak.time_s - profile.head.max_rise_s, peak.time_s) for peak in prominent(analysis, "max")
    ]
    behaviors = []
    t = turn_gap_s(rng, p)
    while True:
        turn = draw_turn(_after_nod_rises(t, p.rise_s, rises), p, rng)
        if turn.end_s > analysis.duration_s:
            break
        behaviors.append(turn)
        t = turn.end_s + turn_gap_s(rng, p)
    return behaviors


def draw_turn(t: float, p: TurnParams, rng: np.random.Generator) -> Behavior:
    """A turn (yaw) or tilt (roll) from ``t``: side, size and hold drawn (offline and live)."""
    tilt = bool(rng.random() < p.tilt_fraction)
    side = float(rng.choice([-1.0, 1.0]))
    size = float(rng.uniform(p.min_fraction, 1.0)) * (p.max_roll_deg if tilt else p.max_yaw_deg)
    hold = float(rng.uniform(p.min_hold_s, max(p.min_hold_s, p.max_hold_s)))
    channel = "head_roll" if tilt else "head_yaw"
    return Behavior(
        kind="head_tilt" if tilt else "head_turn",
        cause="random",
        start_s=t,
        stroke_s=t + p.rise_s,
        relax_s=t + p.rise_s + hold,
        end_s=t + p.rise_s + hold + p.fall_s,
        amplitude=side * size,
        targets={channel: side * size},
    )


def _after_nod_rises(t: float, rise_s: float, rises: list[tuple[float, float]]) -> float:
    for start, peak in rises:
        if t < peak and t + rise_s > start:
            t = peak
    return t


class OnlineTurns:
    """The live decider, asked every frame with the stroke of a nod rising now, if any."""

    def __init__(self, profile: Profile, rng: np.random.Generator) -> None:
        self.params, self._rng = profile.turns, rng
        self._next = turn_gap_s(rng, self.params)

    def frame(self, now: float, nod_rising_until: float | None, timeline: LiveTimeline) -> None:
        if now < self._next:
            return
        if nod_rising_until is not None:  # it waits for the nod's peak
            self._next = nod_rising_until
            return
        turn = timeline.schedule(draw_turn(now, self.params, self._rng), now)
        self._next = turn.end_s + turn_gap_s(self._rng, self.params)
