"""Extension beyond the paper: questions (Cosnier 1991, cited in paper 3.1). A terminal
pitch rise before a pause or the end raises the head at the end of the phrase and brings the
gaze to the listener.

Live (:class:`OnlineQuestions`) the rise is measured once the quiet after it has lasted
``question.min_pause_s`` (the offline rule's pause), on the smoothed track of the last
``window_s`` before the quiet; the raise starts then. A continuation rise is told from a
question's final one by the pause after it: within a turn speakers pause briefly, after a
question they wait for the answer."""

from __future__ import annotations

import bisect

import numpy as np

from paraface.analysis.model import Analysis
from paraface.behavior.model import Behavior, LiveTimeline
from paraface.behavior.plan import Plan
from paraface.profile import Profile, QuestionParams

QUESTION_PRIORITY = 2


def phrase_ends(analysis: Analysis, min_pause_s: float) -> list[float]:
    """Where speech stops: the start of each silent pause this long (a filled pause is a
    hesitation, not the end of a question), and the end of the last voiced stretch."""
    ends = [
        p.start_s for p in analysis.pauses if p.kind == "silent" and p.duration_s >= min_pause_s
    ]
    if analysis.contour.segments:
        ends.append(analysis.contour.segments[-1].end_s)
    return sorted(set(ends))


def terminal_rise_st(analysis: Analysis, end_s: float, window_s: float) -> float:
    """How far the contour climbs from its lowest point in the window to its last value."""
    segments = analysis.contour.segments
    last = bisect.bisect_left(segments, end_s, key=lambda s: s.start_s) - 1  # starts before
    if last < 0 or segments[last].end_s <= end_s - window_s:
        return 0.0
    seg = segments[last]
    t = np.linspace(max(seg.start_s, end_s - window_s), min(seg.end_s, end_s), 50)
    st = seg.spline(t)
    return float(st[-1] - st.min())


def is_question(rise: float, p: QuestionParams) -> bool:
    """A phrase end (before a pause of ``min_pause_s``) closes a question when the pitch
    rose at least ``min_rise_st``. Offline and live."""
    return rise >= p.min_rise_st


def question_ends(analysis: Analysis, profile: Profile) -> list[float]:
    """The phrase ends that close on a terminal rise."""
    p = profile.question
    return [
        end
        for end in phrase_ends(analysis, p.min_pause_s)
        if is_question(terminal_rise_st(analysis, end, p.window_s), p)
    ]


def questions(
    analysis: Analysis, plan: Plan, profile: Profile, rng: np.random.Generator
) -> list[Behavior]:
    p = profile.question
    behaviors = []
    for end in plan.question_ends_s:
        behaviors += question_behaviors(max(end - p.window_s, 0.0), end, p)
    return behaviors


def question_behaviors(start_s: float, end_s: float, p: QuestionParams) -> list[Behavior]:
    """The head raised by ``end_s`` and the gaze on the listener, held ``hold_s``, back in
    ``return_s``: offline the raise spans the rise, live it starts when the rise is heard."""
    relax = end_s + p.hold_s
    common = dict(
        cause="terminal_rise",
        start_s=start_s,
        stroke_s=end_s,
        relax_s=relax,
        end_s=relax + p.return_s,
    )
    return [
        Behavior(
            kind="head_raise",
            amplitude=p.head_raise_deg,
            targets={"head_pitch": p.head_raise_deg},
            **common,
        ),
        Behavior(
            kind="mutual_gaze",
            amplitude=0.0,
            targets={"eye_yaw": 0.0, "eye_pitch": 0.0},
            layer="override",
            priority=QUESTION_PRIORITY,
            **common,
        ),
    ]


class OnlineQuestions:
    def __init__(self, profile: Profile, min_voiced_frames: int) -> None:
        self.profile = profile
        self._min_voiced = min_voiced_frames

    def quiet_heard(
        self, now: float, quiet_from_s: float, smoothed_st: np.ndarray, timeline: LiveTimeline
    ) -> bool:
        """``smoothed_st``: the last ``window_s`` before the quiet (NaN where unvoiced).
        True when it ended on a terminal rise, which is then raised."""
        voiced = smoothed_st[~np.isnan(smoothed_st)]
        if voiced.size < self._min_voiced or not is_question(
            float(voiced[-1] - voiced.min()), self.profile.question
        ):
            return False
        stroke = now + self.profile.head.min_rise_s
        for b in question_behaviors(now, stroke, self.profile.question):
            timeline.schedule(b, quiet_from_s)
        return True
