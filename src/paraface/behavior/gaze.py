"""Random eye movement (paper 3.4): saccades during speech with fixations between them.

Magnitudes follow Lee, Badler & Badler (2002, "Eyes Alive"): occurrence proportional to
exp(-A / 6.9 deg), cut at ``max_magnitude_deg``; durations 25 ms + 2.4 ms per degree. The
paper asks that consecutive positions not differ too much: the magnitudes are small, and the
direction is drawn toward the listener the further the eyes have wandered (a von Mises
distribution around the way back), which keeps the gaze within ``max_eccentricity_deg``
without changing the magnitude distribution. Saccades stop while thinking; when speech
resumes the eyes come back to the listener. Live (:class:`OnlineSaccades`) they are drawn
the same way as the time comes.
"""

from __future__ import annotations

import numpy as np

from paraface.analysis.model import Analysis
from paraface.behavior.activity import SPEAKING, state_at
from paraface.behavior.model import Behavior, LiveTimeline
from paraface.behavior.plan import Plan
from paraface.behavior.thinking import gaze_shift_s, saccade_duration_s
from paraface.profile import GazeParams, Profile


def saccade_magnitudes(
    p: GazeParams, rng: np.random.Generator, n: int, *, listening: bool = False
) -> np.ndarray:
    """Draws from the truncated exponential of Eyes Alive (inverse transform); listening,
    with the listening mode's scale."""
    scale = p.listening_magnitude_scale_deg if listening else p.magnitude_scale_deg
    cut = 1.0 - np.exp(-p.max_magnitude_deg / scale)
    return -scale * np.log1p(-rng.uniform(0.0, cut, n))


def magnitude_cdf(p: GazeParams, a: np.ndarray) -> np.ndarray:
    """The model's cumulative distribution, for checking the draws (Kolmogorov-Smirnov)."""
    cut = 1.0 - np.exp(-p.max_magnitude_deg / p.magnitude_scale_deg)
    a = np.clip(np.asarray(a, dtype=float), 0.0, p.max_magnitude_deg)
    return (1.0 - np.exp(-a / p.magnitude_scale_deg)) / cut


def saccades(
    analysis: Analysis, plan: Plan, profile: Profile, rng: np.random.Generator
) -> list[Behavior]:
    p = profile.gaze
    away = plan.thinking
    free = _free_spans(analysis.duration_s, [(s.start_s, s.end_s) for s in away])
    behaviors = []
    for start, end in free:
        position = np.zeros(2)  # (yaw, pitch); every span starts looking at the listener
        t = start + fixation_s(p, rng, listening=_listening(plan, start))
        while True:
            listening = _listening(plan, t)
            move = saccade(t, position, profile, rng, until_s=end, listening=listening)
            if move is None:
                break
            position = _position(move)
            behaviors.append(move)
            t += saccade_duration_s(profile, move.amplitude) + fixation_s(
                p, rng, listening=listening
            )
    for span in away:
        # the thinking override hands the gaze back to the listener as it fades
        behaviors.append(
            gaze_move(
                span.look_end_s, span.end_s - span.look_end_s, np.zeros(2), 0.0, "gaze_return"
            )
        )
    return behaviors


def _free_spans(duration_s: float, taken: list[tuple[float, float]]) -> list[tuple[float, float]]:
    spans, t = [], 0.0
    for a, b in sorted(taken):
        if a > t:
            spans.append((t, a))
        t = max(t, b)
    if t < duration_s:
        spans.append((t, duration_s))
    return spans


def _listening(plan: Plan, t: float) -> bool:
    return state_at(plan.activity, t) != SPEAKING


def fixation_s(p: GazeParams, rng: np.random.Generator, *, listening: bool = False) -> float:
    """How long the eyes rest before the next saccade (offline and live draw the same way);
    listening, the listening mode's mean."""
    mean = p.listening_mean_fixation_s if listening else p.mean_fixation_s
    return p.min_fixation_s + float(rng.exponential(max(mean - p.min_fixation_s, 1e-3)))


def saccade_direction(
    position: np.ndarray, magnitude: float, p: GazeParams, rng: np.random.Generator
) -> np.ndarray:
    """A unit vector; concentrated toward the listener as the eyes wander, never outside."""
    distance = float(np.hypot(*position))
    home = float(np.arctan2(-position[1], -position[0])) if distance > 0 else 0.0
    kappa = p.centre_pull * distance / p.max_eccentricity_deg
    for _ in range(32):
        angle = float(rng.vonmises(home, kappa)) if kappa > 0 else float(rng.uniform(-np.pi, np.pi))
        step = np.array([np.cos(angle), np.sin(angle)])
        if np.hypot(*(position + magnitude * step)) <= p.max_eccentricity_deg:
            return step
    return np.array([np.cos(home), np.sin(home)])


def gaze_move(
    t: float, duration: float, position: np.ndarray, magnitude: float, cause: str
) -> Behavior:
    """A saccade to ``position`` (yaw, pitch in degrees) that the eyes then hold."""
    end = t + duration
    return Behavior(
        kind="saccade",
        cause=cause,
        start_s=t,
        stroke_s=end,
        relax_s=end,
        end_s=end,
        amplitude=magnitude,
        targets={"eye_yaw": float(position[0]), "eye_pitch": float(position[1])},
        layer="move",
    )


def saccade(
    t: float,
    position: np.ndarray,
    profile: Profile,
    rng: np.random.Generator,
    *,
    until_s: float = np.inf,
    listening: bool = False,
) -> Behavior | None:
    """One random saccade from ``position`` (yaw, pitch) at ``t``: the magnitude is drawn,
    and if the move would end after ``until_s`` there is none (and no direction is drawn)."""
    p = profile.gaze
    magnitude = float(saccade_magnitudes(p, rng, 1, listening=listening)[0])
    duration = saccade_duration_s(profile, magnitude)
    if t + duration > until_s:
        return None
    target = position + magnitude * saccade_direction(position, magnitude, p, rng)
    return gaze_move(t, duration, target, magnitude, "random")


def _position(move: Behavior) -> np.ndarray:
    return np.array([move.targets["eye_yaw"], move.targets["eye_pitch"]])


class OnlineSaccades:
    """The live decider: a saccade when the drawn fixation has passed, none while thinking;
    after a look the eyes come back to the listener and rest before the next."""

    def __init__(self, profile: Profile, rng: np.random.Generator) -> None:
        self.profile, self._rng = profile, rng
        self._position = np.zeros(2)
        self._next = fixation_s(profile.gaze, rng)

    def frame(self, now: float, thinking: bool, listening: bool, timeline: LiveTimeline) -> None:
        if not thinking and now >= self._next:
            move = saccade(now, self._position, self.profile, self._rng, listening=listening)
            if move is None:  # never: there is no time limit live
                return
            self._position = _position(move)
            timeline.schedule(move, now)
            self._next = move.end_s + fixation_s(self.profile.gaze, self._rng, listening=listening)

    def look_ended(self, now: float, timeline: LiveTimeline) -> None:
        shift = gaze_shift_s(self.profile)
        timeline.schedule(gaze_move(now, shift, np.zeros(2), 0.0, "gaze_return"), now)
        self._position = np.zeros(2)
        self._next = now + shift + fixation_s(self.profile.gaze, self._rng)
