"""Emotion on the face: each emotion a FACS prototype, its action units mapped to channels.

The prototypes follow Ekman & Friesen's EMFACS predictions (Ekman, Friesen & Hager 2002,
the FACS manual's table of emotion predictions), one common form of each:
happy AU6 + AU12, sad AU1 + AU4 + AU15 (+ AU17, a slight lid droop and head down), angry
AU4 + AU5 + AU7 + AU23, surprised AU1 + AU2 + AU5 + AU26, afraid AU1 + AU2 + AU4 + AU5 +
AU20 + AU26, disgusted AU9 + AU10 (+ AU4, AU15, AU17). The mapping of an action unit to
ARKit shapes is in :data:`ACTION_UNITS` (docs/emotion.md has both tables and the reasons).

An emotion is one ``expression`` behaviour per stretch of the track that shows it: its
weight over time is a curve (the track's keys, blended, in breakpoints), its targets the
prototype at full intensity. :mod:`paraface.synthesis.layers` adds it on top of everything
else and keeps the lips closed on P, B and M (an expression never parts them or opens the
jaw there).
"""

from __future__ import annotations

import numpy as np

from paraface.analysis.model import Analysis
from paraface.behavior.model import WEIGHT, Behavior, KeyedCurve
from paraface.behavior.plan import Plan
from paraface.channels import EMOTIONS
from paraface.emotion_track import EmotionTrack
from paraface.profile import Profile


def _both(name: str, value: float = 1.0) -> dict[str, float]:
    """An ARKit shape on both sides, or a paraface channel on both sides."""
    if name[0].islower() and name[-1] == "_":
        return {f"{name}left": value, f"{name}right": value}
    return {f"{name}Left": value, f"{name}Right": value}


ACTION_UNITS: dict[int, dict[str, float]] = {
    1: {"brow_inner_raise": 1.0},  # inner brow raiser (frontalis, medial)
    2: _both("brow_raise_"),  # outer brow raiser (frontalis, lateral)
    4: _both("brow_lower_"),  # brow lowerer (corrugator, depressor supercilii)
    5: _both("lid_wide_"),  # upper lid raiser
    6: {**_both("cheekSquint"), **_both("eyeSquint", 0.5)},  # cheek raiser (orbicularis oculi)
    7: _both("eyeSquint"),  # lid tightener
    9: {**_both("noseSneer"), **_both("cheekSquint", 0.3)},  # nose wrinkler
    10: _both("mouthUpperUp"),  # upper lip raiser
    12: _both("mouthSmile"),  # lip corner puller (zygomaticus major)
    14: _both("mouthDimple"),  # dimpler (buccinator)
    15: _both("mouthFrown"),  # lip corner depressor
    17: {"mouthShrugLower": 1.0},  # chin raiser (mentalis)
    20: _both("mouthStretch"),  # lip stretcher (risorius)
    23: _both("mouthPress", 0.6),  # lip tightener: ARKit has no own shape; a light press
    26: {"jaw_open": 0.3},  # jaw drop: a relaxed, slight opening
    43: _both("lid_close_", 0.6),  # lids drooping (AU43 at a low level)
    54: {"head_pitch": -10.0},  # head down
}

PROTOTYPES: dict[str, dict[int, float]] = {  # action unit -> its level at full intensity
    "happy": {6: 0.7, 12: 0.8},
    "sad": {1: 0.8, 4: 0.4, 15: 0.6, 17: 0.3, 43: 0.25, 54: 0.3},
    "angry": {4: 0.8, 5: 0.35, 7: 0.6, 23: 0.7},
    "surprised": {1: 0.7, 2: 0.8, 5: 0.7, 26: 0.6},
    "afraid": {1: 0.8, 2: 0.4, 4: 0.4, 5: 0.8, 20: 0.6, 26: 0.3},
    "disgusted": {9: 0.8, 10: 0.5, 4: 0.3, 15: 0.3, 17: 0.3},
}


def prototype(emotion: str, scale: float = 1.0) -> dict[str, float]:
    """The channels of ``emotion`` at full intensity: its action units' shapes summed."""
    targets: dict[str, float] = {}
    for unit, level in PROTOTYPES[emotion].items():
        for channel, value in ACTION_UNITS[unit].items():
            targets[channel] = targets.get(channel, 0.0) + value * level * scale
    targets[f"emotion_{emotion}"] = 1.0  # the weight itself, for rigs with their own poses
    return targets


def emotion_curve(emotion: EmotionTrack | None, profile: Profile) -> KeyedCurve | None:
    """Each emotion's weight over time, in the track's breakpoints (None: no emotion)."""
    if emotion is None:
        return None
    times, weights = emotion.breakpoints(profile.emotion.onset_s)
    return KeyedCurve(times, weights)


def shown(weights: np.ndarray) -> np.ndarray:
    """Where an emotion's weight is above 0 (a smoothstep's tail counts as 0)."""
    return weights > 1e-6


def expression(
    emotion: str, sync: tuple[float, float, float, float], curve: KeyedCurve, profile: Profile
) -> Behavior:
    """The emotion's prototype at full intensity, moving along ``curve`` (its weight)."""
    start, stroke, relax, end = sync
    return Behavior(
        kind="expression",
        cause=emotion,
        start_s=start,
        stroke_s=stroke,
        relax_s=relax,
        end_s=end,
        amplitude=float(curve.values[WEIGHT].max()),
        targets=prototype(emotion, profile.emotion.shape_scale),
        layer="expression",
        curve=curve,
    )


def expression_behaviors(curve: KeyedCurve, profile: Profile, until_s: float) -> list[Behavior]:
    """Offline: one ``expression`` per stretch where an emotion's weight is above 0 (what
    BML and the TextGrid list), each with the breakpoints of its stretch; nothing after
    ``until_s``, the recording's end."""
    made = []
    for emotion in EMOTIONS:
        w, times = curve.values[emotion], curve.times_s
        edges = np.flatnonzero(np.diff(np.concatenate([[0], shown(w).view(np.int8), [0]])))
        for first, stop in edges.reshape(-1, 2):
            lo, hi = max(first - 1, 0), min(stop, w.size - 1) + 1  # and the zeros around it
            start = 0.0 if first == 0 else float(times[lo])
            if start >= until_s:
                continue
            end = until_s if stop == w.size else min(float(times[hi - 1]), until_s)
            peak = np.flatnonzero(w[lo:hi] >= w[first:stop].max() - 1e-9) + lo
            stroke = min(max(float(times[peak[0]]), start), end)
            # relax is where the weight starts its last fall; a peak still held at the
            # track's last breakpoint holds to the end (a realizer fades from relax to end)
            held = peak[-1] == w.size - 1
            relax = end if held else min(max(float(times[peak[-1]]), start), end)
            stretch = KeyedCurve(times[lo:hi], {WEIGHT: w[lo:hi]})
            made.append(expression(emotion, (start, stroke, relax, end), stretch, profile))
    return made


def held_expressions(curve: KeyedCurve, profile: Profile) -> list[Behavior]:
    """Live: one ``expression`` per emotion the track ever shows, from the start for ever,
    along the whole track (its zeros too): a track of many changes stays a few behaviours
    for the frames to compose, not one per stretch."""
    always = (0.0, 0.0, np.inf, np.inf)
    return [
        expression(e, always, KeyedCurve(curve.times_s, {WEIGHT: curve.values[e]}), profile)
        for e in EMOTIONS
        if shown(curve.values[e]).any()
    ]


def expressions(
    analysis: Analysis, plan: Plan, profile: Profile, rng: np.random.Generator
) -> list[Behavior]:
    """The rule: the emotion the user set, over the recording."""
    if plan.emotion is None:
        return []
    return expression_behaviors(plan.emotion, profile, analysis.duration_s)
