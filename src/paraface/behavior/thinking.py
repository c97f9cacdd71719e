"""Thinking and word search (paper 3.2): in long silent pauses and in every filled pause the
gaze rests on a fixed point, either up with raised brows or down with a slight frown.

The decision (which pauses) is :func:`thinking_spans` offline and :class:`OnlineThinking`
live, where a pause's length is known only as it goes on: thinking begins once the quiet has
lasted ``thinking.min_pause_s`` (or a held vowel the filled-pause minimum) and ends when
speech resumes. Both draw the look with :func:`draw_look` and make it with :func:`look`."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from paraface.analysis.model import Analysis
from paraface.behavior.model import Behavior, LiveTimeline
from paraface.behavior.plan import Plan, ThinkingSpan
from paraface.profile import Profile, ThinkingParams

THINKING_PRIORITY = 1
MIN_YAW_FRACTION = 0.3  # the fixed point lies at least this share of max_yaw_deg to one side
HELD_S = 3600.0  # live: a look is held until speech resumes, which shortens it


@dataclass(frozen=True)
class Look:
    """The random part of one thinking look: up (brows raised) or down (a frown), and how
    far to the side (degrees, + the character's left)."""

    up: bool
    yaw_deg: float


def saccade_duration_s(profile: Profile, magnitude_deg: float) -> float:
    """Eyes Alive: 25 ms + 2.4 ms per degree."""
    return profile.gaze.duration_base_s + profile.gaze.duration_per_deg_s * magnitude_deg


def gaze_shift_s(profile: Profile) -> float:
    """How long the eyes take to reach the furthest thinking point, and to come back."""
    p = profile.thinking
    furthest = float(np.hypot(max(p.up_pitch_deg, p.down_pitch_deg), p.max_yaw_deg))
    return saccade_duration_s(profile, furthest)


def draw_look(rng: np.random.Generator, p: ThinkingParams) -> Look:
    up = bool(rng.random() < p.up_probability)
    yaw = float(rng.choice([-1.0, 1.0]) * rng.uniform(MIN_YAW_FRACTION, 1.0) * p.max_yaw_deg)
    return Look(up, yaw)


def look(
    drawn: Look,
    cause: str,
    gaze: tuple[float, float, float, float],
    brows_from_s: float,
    p: ThinkingParams,
) -> list[Behavior]:
    """The gaze on its fixed point over ``gaze`` (start, at rest, leaving, back) and the
    brows (raised if up, a frown if down) from ``brows_from_s`` until the gaze leaves."""
    start, stroke, relax, end = gaze
    pitch = p.up_pitch_deg if drawn.up else -p.down_pitch_deg
    kind, amount = ("brow_raise", p.up_brow_raise) if drawn.up else ("brow_lower", p.down_frown)
    face = {f"{kind}_{side}": amount for side in ("left", "right")}
    if not drawn.up:  # the thinking frown: lids tightened (AU7), lips pressed (AU24)
        for side in ("Left", "Right"):
            face |= {f"eyeSquint{side}": p.down_squint, f"mouthPress{side}": p.down_press}
        face = {c: v for c, v in face.items() if v > 0 or c.startswith("brow")}
    return [
        Behavior(
            kind="thinking",
            cause=cause,
            start_s=start,
            stroke_s=stroke,
            relax_s=relax,
            end_s=end,
            amplitude=float(np.hypot(pitch, drawn.yaw_deg)),
            targets={"eye_pitch": pitch, "eye_yaw": drawn.yaw_deg},
            layer="override",
            priority=THINKING_PRIORITY,
        ),
        Behavior(
            kind=kind,
            cause="thinking",
            start_s=brows_from_s,
            stroke_s=min(brows_from_s + p.brow_onset_s, relax),
            relax_s=relax,
            end_s=relax + p.brow_onset_s,
            amplitude=amount,
            targets=face,
            layer="add",
        ),
    ]


def thinking_spans(
    analysis: Analysis, profile: Profile, question_ends_s: tuple[float, ...]
) -> list[ThinkingSpan]:
    """Which pauses get thinking, and when the gaze is away: deterministic, so the saccade
    and moistening rules can plan around it without sharing random draws. The pause after a
    question is for the listener's answer: the gaze stays with them (extension, Cosnier)."""
    p = profile.thinking
    shift = gaze_shift_s(profile)
    questions = set(question_ends_s)
    spans = []
    for pause in analysis.pauses:
        if pause.kind == "filled" or (
            pause.duration_s >= p.min_pause_s and pause.start_s not in questions
        ):
            end = min(pause.end_s, pause.start_s + p.max_look_s)
            spans.append(ThinkingSpan(pause, max(pause.start_s - shift, 0.0), end + shift, end))
    return spans


def thinking(
    analysis: Analysis, plan: Plan, profile: Profile, rng: np.random.Generator
) -> list[Behavior]:
    p = profile.thinking
    behaviors = []
    for span in plan.thinking:
        pause = span.pause
        cause = "filled_pause" if pause.kind == "filled" else "pause"
        gaze = (span.start_s, pause.start_s, span.look_end_s, span.end_s)
        behaviors += look(draw_look(rng, p), cause, gaze, pause.start_s, p)
    return behaviors


class OnlineThinking:
    """The live decider: a look begins when the quiet reaches ``min_pause_s`` (not in the
    listener's pause after a question) or a held vowel is heard, and is held until
    :meth:`speech_resumed`."""

    def __init__(self, profile: Profile, rng: np.random.Generator) -> None:
        self.profile, self._rng = profile, rng
        self.open: list[Behavior] = []  # the gaze and brows of the look under way
        self._answer_pause = False

    @property
    def active(self) -> bool:
        return bool(self.open)

    def quiet(self, now: float, quiet_s: float, timeline: LiveTimeline) -> bool:
        """Begins a look when the quiet is long enough; ends it after ``max_look_s``. True
        when a look ended."""
        p = self.profile.thinking
        if quiet_s >= p.min_pause_s and not self.open and not self._answer_pause:
            if quiet_s < p.min_pause_s + p.max_look_s:
                self._begin(now, "pause", now, timeline)
            return False
        if self.open and self.open[0].start_s + p.max_look_s <= now:
            return self.speech_resumed(now, timeline)
        return False

    def filled_pause(self, now: float, cause_s: float, timeline: LiveTimeline) -> None:
        if not self.open:
            self._begin(now, "filled_pause", cause_s, timeline)

    def question_asked(self) -> None:
        """The pause that follows is for the listener's answer: no thinking in it."""
        self._answer_pause = True

    def speech_resumed(self, now: float, timeline: LiveTimeline) -> bool:
        """Ends the look (its future sync points only); True if there was one."""
        self._answer_pause = False
        if not self.open:
            return False
        shift, onset = gaze_shift_s(self.profile), self.profile.thinking.brow_onset_s
        for b in self.open:
            if b.relax_s > now:
                relax = max(now, b.stroke_s)
                back = shift if b.kind == "thinking" else onset
                timeline.replace(b, dataclasses.replace(b, relax_s=relax, end_s=relax + back))
        self.open = []
        return True

    def _begin(self, now: float, cause: str, cause_s: float, timeline: LiveTimeline) -> None:
        shift = gaze_shift_s(self.profile)
        gaze = (now, now + shift, now + HELD_S, now + HELD_S + shift)
        made = look(
            draw_look(self._rng, self.profile.thinking), cause, gaze, now, self.profile.thinking
        )
        self.open = [timeline.schedule(b, cause_s) for b in made]
