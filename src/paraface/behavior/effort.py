"""Effort on loud accents: a stressed syllable said with force tightens the face a little,
the brows drawn down (AU4) and the lids tightened (AU7), for as long as the syllable's
pitch peak lasts. Only the accents that are both clearly prominent and near the loudest
the speaker gets, so it stays rare (a few a minute on read speech; docs/emotion.md).
Offline the loud level is the whole recording's, live the history's (:class:`OnlineEffort`),
by the same rule (:func:`said_loud`)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from paraface.analysis.model import FRAME_PERIOD_S, Analysis
from paraface.behavior.accents import AwaitedProminence
from paraface.behavior.model import Behavior, LiveTimeline
from paraface.behavior.plan import Plan
from paraface.profile import EffortParams, Profile

if TYPE_CHECKING:
    from paraface.analysis.accents_online import LiveAccent

SYLLABLE_FRAMES = 6  # 60 ms each side of a pitch peak


def loud_level_db(power_db: np.ndarray) -> float:
    """The speaker's loud level: the 95th percentile of the frames' power."""
    return float(np.percentile(power_db, 95))


def said_loud(power_db: np.ndarray, frame: int, loud_db: float, p: EffortParams) -> bool:
    """Whether the syllable around ``frame`` (its power within 60 ms, where one syllable's
    pitch peak and loudness peak lie) comes within ``max_below_loud_db`` of ``loud_db``."""
    near = power_db[max(frame - SYLLABLE_FRAMES, 0) : frame + SYLLABLE_FRAMES + 1]
    return bool(near.size) and float(near.max()) >= loud_db - p.max_below_loud_db


def loud_accents(analysis: Analysis, p: EffortParams) -> list[float]:
    """The times of prominent maxima at least ``min_prominence_st`` high said loud."""
    power = analysis.loudness.power_db
    if power.size == 0:
        return []
    loud = loud_level_db(power)
    return [
        e.time_s
        for e in analysis.extrema
        if e.kind == "max"
        and e.prominent
        and e.prominence_st >= p.min_prominence_st
        and said_loud(power, round(e.time_s / FRAME_PERIOD_S), loud, p)
    ]


def makes_effort(p: EffortParams) -> bool:
    return p.squint > 0 or p.brow_lower > 0


def tightening(stroke_s: float, start_s: float, until_s: float, p: EffortParams) -> Behavior:
    """The face tightened from ``start_s``, full at ``stroke_s``, gone by ``until_s`` at
    the latest."""
    end = min(stroke_s + p.hold_s + p.fall_s, until_s)
    targets = {}
    for side, own in (("Left", "left"), ("Right", "right")):
        targets |= {f"eyeSquint{side}": p.squint, f"brow_lower_{own}": p.brow_lower}
    return Behavior(
        kind="effort",
        cause="loud_accent",
        start_s=start_s,
        stroke_s=stroke_s,
        relax_s=min(stroke_s + p.hold_s, end),
        end_s=end,
        amplitude=p.squint,
        targets=targets,
        layer="add",
    )


def effort(
    analysis: Analysis, plan: Plan, profile: Profile, rng: np.random.Generator
) -> list[Behavior]:
    p = profile.effort
    if not makes_effort(p):
        return []
    return [
        tightening(t, max(t - p.rise_s, 0.0), analysis.duration_s, p)
        for t in loud_accents(analysis, p)
    ]


class OnlineEffort:
    """Live: an accent that proves at least ``min_prominence_st`` prominent as its fall is
    heard (the smaller of rise and fall, as offline), said within ``max_below_loud_db`` of
    the loud level of the speaker's history, tightens the face from then on."""

    def __init__(self, profile: Profile) -> None:
        self.params = profile.effort
        self._heard: AwaitedProminence[LiveAccent] = AwaitedProminence()

    def accent(self, heard: LiveAccent) -> None:
        p = self.params
        self._heard.restart([(heard, p.min_prominence_st)] if makes_effort(p) else [])

    def due(self, prominence_st: float | None, settled: bool) -> LiveAccent | None:
        """The newest accent once it is prominent enough for an effort (then only once)."""
        reached = self._heard.reached(prominence_st, settled)
        return reached[0] if reached else None

    def loud(
        self, now: float, heard: LiveAccent, power_db: np.ndarray, first: int,
        timeline: LiveTimeline,
    ) -> None:  # fmt: skip
        """``power_db``: the history's power, its frame 0 being analysis frame ``first``."""
        p = self.params
        if power_db.size and said_loud(power_db, heard.frame - first, loud_level_db(power_db), p):
            timeline.schedule(
                tightening(now + p.rise_s, now, np.inf, p), heard.frame * FRAME_PERIOD_S
            )
