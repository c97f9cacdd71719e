"""Beyond the paper: speakers look away as a phrase starts and back at the listener as it
ends (Ho, Foulsham & Kingstone 2015; gaze aversion grows with the planning a phrase needs,
Glenberg et al. 1998). At each speech onset after a pause, with ``gaze.avert_probability``,
the gaze goes ``avert_deg`` to one side and a little down, held ``avert_min_s`` to
``avert_max_s`` and never past the phrase's end; it overrides the saccades.

Decided at the onset, from the past alone, so offline (:func:`gaze_aversions`) and live
(:class:`OnlineAversion`) decide alike; live the phrase's end is known only when the next
pause is heard, which ends the look early."""

from __future__ import annotations

import dataclasses
from bisect import bisect_right

import numpy as np

from paraface.analysis.model import Analysis
from paraface.behavior.model import Behavior, LiveTimeline
from paraface.behavior.plan import Plan
from paraface.behavior.thinking import THINKING_PRIORITY, saccade_duration_s
from paraface.profile import Profile

DOWN_SHARE = 0.5  # the look goes down by up to this share of its size, besides to the side
BACK_BEFORE_END_S = 0.2  # the gaze is back with the listener this long before the phrase ends


def draw_aversion(onset_s: float, profile: Profile, rng: np.random.Generator) -> Behavior | None:
    """The look away at a phrase start at ``onset_s``, or None (drawn not to)."""
    p = profile.gaze
    if p.avert_probability <= 0 or rng.random() >= p.avert_probability:
        return None
    size = p.avert_deg * float(rng.uniform(0.6, 1.0))
    yaw = float(rng.choice([-1.0, 1.0])) * size
    pitch = -size * DOWN_SHARE * float(rng.uniform(0.0, 1.0))
    hold = float(rng.uniform(p.avert_min_s, max(p.avert_min_s, p.avert_max_s)))
    shift = saccade_duration_s(profile, float(np.hypot(yaw, pitch)))
    return Behavior(
        kind="gaze_avert",
        cause="phrase_start",
        start_s=onset_s,
        stroke_s=onset_s + shift,
        relax_s=onset_s + shift + hold,
        end_s=onset_s + 2 * shift + hold,
        amplitude=float(np.hypot(yaw, pitch)),
        targets={"eye_yaw": yaw, "eye_pitch": pitch},
        layer="override",
        priority=THINKING_PRIORITY,
    )


def ended_by(look: Behavior, phrase_end_s: float) -> Behavior:
    """The look brought back before the phrase ends."""
    return returned_at(look, phrase_end_s - BACK_BEFORE_END_S)


def returned_at(look: Behavior, back_s: float) -> Behavior:
    """The look's return started by ``back_s`` (its future sync points only: never before
    the stroke, never later than drawn)."""
    back = max(back_s, look.stroke_s)
    if back >= look.relax_s:
        return look
    shift = look.end_s - look.relax_s
    return dataclasses.replace(look, relax_s=back, end_s=back + shift)


def gaze_aversions(
    analysis: Analysis, plan: Plan, profile: Profile, rng: np.random.Generator
) -> list[Behavior]:
    starts = sorted(p.start_s for p in analysis.pauses)
    looks = []
    for onset in plan.onsets_s:
        look = draw_aversion(onset, profile, rng)
        if look is None:
            continue
        later = bisect_right(starts, onset)
        looks.append(ended_by(look, starts[later]) if later < len(starts) else look)
    return looks


class OnlineAversion:
    def __init__(self, profile: Profile, rng: np.random.Generator) -> None:
        self.profile, self._rng = profile, rng
        self._open: Behavior | None = None

    def onset(self, now: float, timeline: LiveTimeline) -> None:
        look = draw_aversion(now, self.profile, self._rng)
        self._open = timeline.schedule(look, now) if look is not None else None

    def pause_heard(self, now: float, timeline: LiveTimeline) -> None:
        if self._open is not None:
            ended = returned_at(self._open, now)
            if ended is not self._open and self._open.relax_s > now:
                timeline.replace(self._open, ended)
            self._open = None
