"""Lip moistening (paper 3.3): the tongue wets the lips in the pauses that best match an
average moistening frequency, more slowly in thinking pauses.

Offline, the pause nearest each drawn time is chosen, which needs the future; live
(:class:`OnlineMoistening`), it is the first pause long enough once the spacing drawn after
the last one has passed. Both draw the spacing with :func:`moisten_interval_s` and make the
pass with :func:`moisten`.

The paper's pass (``moistening.lick`` 0) pushes the tongue out and back through the lips
at rest, which reads as a tongue shown, not a lick. The lick (``lick`` 1) is what a person
does: the lips part a little, the tongue tip comes to the lip line (``tongue_out`` at the
profile's amplitude, about 0.3) and travels along it from one corner to the other, and as
it withdraws the lips press and roll in, spreading the moisture. One sampled movement of
all these channels (:data:`LICK`), never scaled by loudness (it happens in a pause)."""

from __future__ import annotations

import numpy as np

from paraface.analysis.model import FRAME_PERIOD_S, Analysis, Pause
from paraface.behavior.model import Behavior, Curve, LiveTimeline
from paraface.behavior.plan import Plan
from paraface.easing import smoothstep
from paraface.profile import MoisteningParams, Profile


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
    if p.lick > 0:
        return _lick(start, duration, "thinking" if slow else "pause", p)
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


# channel: (size at lick 1, rise from, full at, falls from, rest at), times as shares of
# the pass. "tongue_out" takes the profile's amplitude instead; sideways the tip goes from
# the own right corner to the left one while it is at the lips.
LICK: dict[str, tuple[float, float, float, float, float]] = {
    "jaw_open": (0.05, 0.0, 0.15, 0.7, 0.85),
    "mouthLowerDownLeft": (0.18, 0.0, 0.15, 0.7, 0.85),
    "mouthLowerDownRight": (0.18, 0.0, 0.15, 0.7, 0.85),
    "mouthUpperUpLeft": (0.08, 0.0, 0.15, 0.7, 0.85),
    "mouthUpperUpRight": (0.08, 0.0, 0.15, 0.7, 0.85),
    "tongue_out": (1.0, 0.1, 0.28, 0.68, 0.8),
    "tongue_right": (0.8, 0.22, 0.36, 0.36, 0.5),
    "tongue_left": (0.8, 0.44, 0.58, 0.58, 0.72),
    "mouthPressLeft": (0.45, 0.7, 0.82, 0.88, 1.0),
    "mouthPressRight": (0.45, 0.7, 0.82, 0.88, 1.0),
    "mouthRollLower": (0.3, 0.7, 0.82, 0.88, 1.0),
    "mouthRollUpper": (0.15, 0.7, 0.82, 0.88, 1.0),
}


def _lick(start: float, duration: float, cause: str, p: MoisteningParams) -> Behavior:
    """The lick as one sampled movement from ``start`` over ``duration``."""
    share = np.arange(round(duration / FRAME_PERIOD_S) + 1) * FRAME_PERIOD_S / duration
    values = {}
    for channel, (size, rise, full, fall, rest) in LICK.items():
        size = p.amplitude if channel == "tongue_out" else size * p.lick
        up = smoothstep((share - rise) / (full - rise))
        down = 1.0 - smoothstep((share - fall) / (rest - fall))
        values[channel] = size * np.minimum(up, down)
    return Behavior(
        kind="lip_moisten",
        cause=cause,
        start_s=start,
        stroke_s=start + LICK["tongue_out"][2] * duration,
        relax_s=start + LICK["tongue_out"][3] * duration,
        end_s=start + duration,
        amplitude=p.amplitude,
        targets=dict.fromkeys(LICK, 1.0),
        layer="curve",
        curve=Curve(FRAME_PERIOD_S, values, start_s=start),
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
