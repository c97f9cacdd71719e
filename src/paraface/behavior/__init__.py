"""Behaviour generators (paper 3.1-3.4 and one extension): Analysis -> Schedule.

Each generator is ``(analysis, plan, profile, rng) -> [Behavior]``: the plan holds what
several rules need (questions, thinking spans), decided once up front. Every generator draws
from its own child of one seeded generator, spawned in the fixed order below, so a change of seed
changes only the random parts and one rule's draws never shift another's.
"""

from __future__ import annotations

import hashlib
from collections.abc import Callable, Collection

import numpy as np

from paraface.analysis.model import Analysis
from paraface.behavior.aversion import gaze_aversions
from paraface.behavior.blinks import blinks
from paraface.behavior.brows import brow_raises
from paraface.behavior.effort import effort
from paraface.behavior.expressions import expressions
from paraface.behavior.expressiveness import scale_by_expressiveness
from paraface.behavior.gaze import saccades
from paraface.behavior.head import head_nods
from paraface.behavior.lipsync import lip_sync
from paraface.behavior.model import Behavior, Schedule, sort_schedule
from paraface.behavior.moistening import lip_moistening
from paraface.behavior.motion import head_motion
from paraface.behavior.plan import Plan
from paraface.behavior.planning import plan_rules
from paraface.behavior.question import questions
from paraface.behavior.thinking import thinking
from paraface.behavior.turns import head_turns
from paraface.emotion_track import EmotionTrack
from paraface.profile import Profile

Generator = Callable[[Analysis, Plan, Profile, np.random.Generator], list[Behavior]]

GENERATORS: dict[str, Generator] = {
    "head_nods": head_nods,  # 3.1
    "head_turns": head_turns,  # 3.1
    "brow_raises": brow_raises,  # 3.1
    "thinking": thinking,  # 3.2
    "blinks": blinks,  # 3.3
    "lip_moistening": lip_moistening,  # 3.3
    "saccades": saccades,  # 3.4
    "questions": questions,  # extension (Cosnier)
    "lip_sync": lip_sync,  # the paper's reference [1], coarticulation after [7]
    # beyond the paper (off in the albrecht2002 preset); new rules only ever go at the end,
    # so the draws of the ones above stay as they were
    "gaze_aversions": gaze_aversions,  # Ho et al. 2015
    "head_motion": head_motion,  # Hadar et al. 1983, Yehia et al. 2002
    "expressions": expressions,  # the emotion the user set (FACS prototypes)
    "effort": effort,  # loud accents tighten the face
}

__all__ = ["GENERATORS", "Behavior", "Schedule", "generate_behaviors"]


def generate_behaviors(
    analysis: Analysis,
    profile: Profile,
    *,
    seed: int = 0,
    rules: Collection[str] | None = None,
    emotion: EmotionTrack | None = None,
) -> Schedule:
    """Run every rule (or only those named in ``rules``, keys of :data:`GENERATORS`: for
    example ``{"lip_sync"}`` for the mouth alone). A rule's random draws are the same
    whichever others run. ``emotion`` is what the face shows and how it moves with it;
    the voice's arousal (in the analysis) scales the rules too."""
    unknown = set(rules or ()) - set(GENERATORS)
    if unknown:
        raise ValueError(f"unknown rules {sorted(unknown)}; known: {', '.join(GENERATORS)}")
    streams = np.random.default_rng(draw_seed(analysis, profile, seed)).spawn(len(GENERATORS))
    plan = plan_rules(analysis, profile, emotion)
    behaviors: list[Behavior] = []
    for (name, generator), rng in zip(GENERATORS.items(), streams, strict=True):
        if rules is None or name in rules:
            behaviors += generator(analysis, plan, profile, rng)
    return scale_by_expressiveness(sort_schedule(behaviors), plan.expressiveness)


def draw_seed(analysis: Analysis, profile: Profile, seed: int) -> int | list[int]:
    """The seed, combined with the recording's content where the profile asks for it
    (``draws.per_recording``): two lines of a batch then share no draws, and the same input
    and seed still give the same bytes. The content is taken at the precision the analysis
    file writes (f0 to 0.01 Hz, loudness to 1e-4): a difference in the last bits of a float,
    from another BLAS or filter implementation, must not reshuffle every draw."""
    f0 = (np.round(analysis.pitch.f0_hz, 2) + 0.0).tobytes()
    return _seeded_by(seed, profile, f0, (np.round(analysis.loudness.value, 4) + 0.0).tobytes())


def stream_seed(samples: np.ndarray, profile: Profile, seed: int) -> int | list[int]:
    """The live mode's :func:`draw_seed` where the whole recording is known before it is
    streamed (a file): the seed with the samples at 16-bit precision, so lines streamed one
    by one do not share their eye darts. A live source is not known ahead: its seed alone."""
    pcm = np.round(np.clip(samples, -1.0, 1.0) * 32767.0).astype("<i2")
    return _seeded_by(seed, profile, pcm.tobytes())


def _seeded_by(seed: int, profile: Profile, *content: bytes) -> int | list[int]:
    """The seed alone, or where the profile draws per recording the seed and 64 bits of the
    content's SHA-256 (a seed list for NumPy's generators)."""
    if profile.draws.per_recording <= 0:
        return seed
    digest = hashlib.sha256()
    for part in content:
        digest.update(part)
    return [seed, int.from_bytes(digest.digest()[:8], "little")]
