"""Nods and brow raises on the accents the live analysis hears
(:class:`paraface.analysis.accents_online.OnlineAccents`): the live twin of
:func:`paraface.behavior.head.head_nods` and :func:`paraface.behavior.brows.brow_raises`.

The movements are the offline ones (:func:`~paraface.behavior.head.nod`,
:func:`~paraface.behavior.brows.brow_raise`); their span starts when the part moves
(:func:`~paraface.behavior.accents.live_span`) and comes back when the pitch falls. Where
every prominent accent moves a part (the paper's preset), it moves as the accent is heard.
Where only the most prominent do, the part draws the prominence it needs as offline
(:func:`~paraface.behavior.accents.prominence_needed`) and moves once the prominence heard,
the smaller of the rise and the fall so far, reaches it: offline's selection on offline's
measure, which the rise alone overstates (a rise of 8 st may fall by 1)."""

from __future__ import annotations

import math
from collections.abc import Callable
from functools import partial

import numpy as np

from paraface.analysis.accents_online import LiveAccent
from paraface.analysis.model import FRAME_PERIOD_S
from paraface.behavior.accents import (
    AccentSpan,
    AccentTiming,
    AwaitedProminence,
    live_span,
    moves_on,
    prominence_needed,
    relaxed,
)
from paraface.behavior.brows import brow_raise
from paraface.behavior.head import nod
from paraface.behavior.model import Behavior, LiveTimeline
from paraface.profile import Profile

Movement = Callable[[AccentSpan], Behavior]


class OnlineAccentMoves:
    def __init__(self, profile: Profile, rng: np.random.Generator) -> None:
        self.profile, self._rng = profile, rng
        head, brows = profile.head, profile.brows
        self._parts: tuple[tuple[Movement, AccentTiming], ...] = (
            (partial(nod, p=head), head),
            (partial(brow_raise, p=brows), brows),
        )
        self._open: list[tuple[Behavior, AccentTiming]] = []  # as scheduled, with their timing
        self._heard: LiveAccent | None = None  # the newest accent
        self._height = 0.0  # its height above the speaker's median f0
        self._waiting: AwaitedProminence[tuple[Movement, AccentTiming]] = AwaitedProminence()
        self._fell = False  # its pitch has fallen back: a part moving now comes straight back

    def accent(
        self, now: float, heard: LiveAccent, median_hz: float, timeline: LiveTimeline
    ) -> None:
        """A nod and a brow raise for ``heard``, sized by its height above ``median_hz``:
        now, or once it proves prominent enough (:meth:`prominence`)."""
        self.relax(now, timeline)
        self._heard, self._fell = heard, False
        self._height = 12.0 * math.log2(heard.f0_hz / median_hz) if median_hz > 0 else 0.0
        waiting = []
        for movement, timing in self._parts:
            if timing.select_width_st > 0:
                waiting.append(((movement, timing), prominence_needed(timing, self._rng)))
            elif moves_on(heard.rise_st, timing):
                self._move(now, movement, timing, timeline)
        self._waiting.restart(waiting)

    def prominence(
        self, now: float, prominence_st: float | None, settled: bool, timeline: LiveTimeline
    ) -> None:
        """The newest accent's prominence as far as heard (None while it is not prominent):
        the parts that wait for it move once it reaches what they need."""
        for movement, timing in self._waiting.reached(prominence_st, settled):
            self._move(now, movement, timing, timeline)

    def relax(self, now: float, timeline: LiveTimeline) -> None:
        """Bring the open movements back from now on (their future sync points only)."""
        self._fell = True
        open_now, self._open = self._open, []
        for b, timing in open_now:
            if b.relax_s > now:
                timeline.replace(b, relaxed(b, now, timing))

    def nod_rising_until(self, now: float) -> float | None:
        """The stroke of a nod still rising now (a head turn waits for it), else None."""
        for b, _ in self._open:
            if b.kind == "head_nod" and b.start_s <= now < b.stroke_s:
                return b.stroke_s
        return None

    def _move(
        self, now: float, movement: Movement, timing: AccentTiming, timeline: LiveTimeline
    ) -> None:
        assert self._heard is not None
        moved = timeline.schedule(
            movement(live_span(now, self._height, timing)), self._heard.frame * FRAME_PERIOD_S
        )
        if self._fell:
            timeline.replace(moved, relaxed(moved, now, timing))
        else:
            self._open.append((moved, timing))
