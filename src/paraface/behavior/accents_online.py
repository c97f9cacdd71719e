"""Nods and brow raises on the accents the live analysis hears
(:class:`paraface.analysis.accents_online.OnlineAccents`): the live twin of
:func:`paraface.behavior.head.head_nods` and :func:`paraface.behavior.brows.brow_raises`.

The movements are the offline ones (:func:`~paraface.behavior.head.nod`,
:func:`~paraface.behavior.brows.brow_raise`), each only where the accent moves that part
(:func:`~paraface.behavior.accents.moves_on`); their span starts when the accent is heard
(:func:`~paraface.behavior.accents.live_span`) and comes back when the pitch falls."""

from __future__ import annotations

import math

import numpy as np

from paraface.analysis.accents_online import LiveAccent
from paraface.analysis.model import FRAME_PERIOD_S
from paraface.behavior.accents import AccentTiming, live_span, moves_on, relaxed, selected
from paraface.behavior.brows import brow_raise
from paraface.behavior.head import nod
from paraface.behavior.model import Behavior, LiveTimeline
from paraface.profile import Profile


class OnlineAccentMoves:
    def __init__(self, profile: Profile, rng: np.random.Generator) -> None:
        self.profile, self._rng = profile, rng
        self._open: list[tuple[Behavior, AccentTiming]] = []  # as scheduled, with their timing

    def accent(
        self, now: float, heard: LiveAccent, median_hz: float, timeline: LiveTimeline
    ) -> None:
        """A nod and a brow raise for ``heard``, sized by its height above ``median_hz``."""
        self.relax(now, timeline)
        height = 12.0 * math.log2(heard.f0_hz / median_hz) if median_hz > 0 else 0.0
        head, brows = self.profile.head, self.profile.brows
        cause_s = heard.frame * FRAME_PERIOD_S
        nods = moves_on(heard.rise_st, head) and selected(heard.rise_st, head, self._rng)
        if nods:
            moved = timeline.schedule(nod(live_span(now, height, head), head), cause_s)
            self._open.append((moved, head))
        if moves_on(heard.rise_st, brows) and selected(heard.rise_st, brows, self._rng):
            raised = timeline.schedule(brow_raise(live_span(now, height, brows), brows), cause_s)
            self._open.append((raised, brows))

    def relax(self, now: float, timeline: LiveTimeline) -> None:
        """Bring the open movements back from now on (their future sync points only)."""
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
