"""Lip moistening (paper 3.3): the tongue wets the lips in the pauses that best match an
average moistening frequency, more slowly in thinking pauses.

Offline, the pause nearest each drawn time is chosen, which needs the future; live
(:class:`OnlineMoistening`), it is the first pause long enough once the spacing drawn after
the last one has passed. Both draw the spacing with :func:`moisten_interval_s` and make the
pass with :func:`moisten`."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from paraface.analysis.model import Analysis, Pause
from paraface.behavior.model import Behavior, LiveTimeline
from paraface.profile import MoisteningParams, Profile

if TYPE_CHECKING:
    from paraface.behavior.plan import Plan


def moisten_interval_s(rng: np.random.Generator, p: MoisteningParams) -> float:
    """The time wanted from one moistening to the next: the mean, jittered."""
    return p.mean_interval_s * float(rng.uniform(1.0 - p.interval_jitter, 1.0 + p.interval_jitter))


def min_pause_s(p: MoisteningParams) -> float:
    """The shortest pause that holds a moistening: its delay and half the pass at least."""
    return max(p.min_pause_s, p.delay_s + 0.5 * p.duration_s)


def min_spacing_s(p: MoisteningParams) -> float:
    """No two moistenings closer than half the shortest drawn interval."""
    return 0.5 * p.mean_interval_s * (1.0 - p.interval_jitter)


def lip_moistening(
    analysis: Analysis, plan: Plan, profile: Profile, rng: np.random.Generator
) -> list[Behavior]:
    p = profile.moistening
    thinking = {span.pause for span in plan.thinking}
    candidates = [pause for pause in analysis.pauses if pause.duration_s >= min_pause_s(p)]
    chosen: list[Pause] = []
    last = 0.0
    spacing = min_spacing_s(p)
    while later := [c for c in candidates if c.start_s > last + spacing]:
        wanted = last + moisten_interval_s(rng, p)
        best = min(later, key=lambda c: abs(c.start_s - wanted))
        chosen.append(best)
        last = best.start_s
    return [moisten(pause, pause in thinking, profile) for pause in chosen]


def moisten(pause: Pause, slow: bool, profile: Profile) -> Behavior:
    """The tongue's pass over the lips inside ``pause``, slower while thinking."""
    p = profile.moistening
    start = pause.start_s + p.delay_s
    duration = p.duration_s * (p.thinking_slowdown if slow else 1.0)
    duration = min(duration, pause.end_s - start)
    return Behavior(
        kind="lip_moisten",
        cause="thinking" if slow else "pause",
        start_s=start,
        stroke_s=start + 0.35 * duration,
        relax_s=start + 0.65 * duration,
        end_s=start + duration,
        amplitude=p.amplitude,
        targets={"tongue_out": p.amplitude},
    )


class OnlineMoistening:
    """The live decider, asked every frame of a pause with how long its quiet has lasted."""

    def __init__(self, profile: Profile, rng: np.random.Generator) -> None:
        self.profile, self._rng = profile, rng
        self._last = 0.0
        self._due = moisten_interval_s(rng, profile.moistening)

    def quiet(self, now: float, quiet_s: float, thinking: bool, timeline: LiveTimeline) -> None:
        p = self.profile.moistening
        needed = min_pause_s(p)
        if not needed - 1e-9 <= quiet_s < needed + 0.01 - 1e-9:  # once, when it qualifies
            return
        pause_start = now - quiet_s
        spacing = min_spacing_s(p)
        if pause_start <= self._last + spacing:
            return
        if pause_start < self._last + self._due - spacing:
            return
        start = max(pause_start, now - p.delay_s)  # the shape starts delay_s after now
        pause = Pause(start_s=start, end_s=start + 3600.0, kind="silent")
        timeline.schedule(moisten(pause, thinking, self.profile), now)
        self._last = pause_start
        self._due = moisten_interval_s(self._rng, p)
