"""``animate()`` as the algorithm reads: analyse, generate behaviours (snapped to phones),
scale by loudness, layer and shape, sample."""

from __future__ import annotations

from collections.abc import Collection
from dataclasses import dataclass

from paraface.analysis.model import Analysis
from paraface.behavior import Schedule, generate_behaviors
from paraface.channels import DEFAULT_FPS
from paraface.emotion_track import EmotionTrack
from paraface.profile import Profile
from paraface.synthesis import Animation, sample, scale_by_loudness
from paraface.synthesis.serialize import animation_to_json


@dataclass(frozen=True, eq=False)
class Performance:
    """Everything one recording gives: its analysis, the behaviour schedule, the curves."""

    analysis: Analysis
    schedule: Schedule
    animation: Animation
    profile: Profile
    seed: int

    def at_fps(self, fps: float) -> Animation:
        """The curves at ``fps``: as they are at their own rate, else sampled again from the
        schedule (formats with a fixed rate: Live Link 30/60, FAP 25, the cue grid)."""
        if self.animation.fps == fps:
            return self.animation
        return sample(self.schedule, self.profile, duration_s=self.analysis.duration_s, fps=fps)

    def to_json(self) -> str:
        return animation_to_json(
            self.animation, self.schedule, seed=self.seed, profile=self.profile.name
        )


def perform(
    analysis: Analysis,
    profile: Profile,
    *,
    fps: float = DEFAULT_FPS,
    seed: int = 0,
    rules: Collection[str] | None = None,
    emotion: EmotionTrack | None = None,
) -> Performance:
    schedule = generate_behaviors(analysis, profile, seed=seed, rules=rules, emotion=emotion)
    schedule = scale_by_loudness(schedule, analysis, profile)
    animation = sample(schedule, profile, duration_s=analysis.duration_s, fps=fps)
    return Performance(analysis, schedule, animation, profile, seed)
