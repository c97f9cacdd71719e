"""The plan of one recording (:class:`paraface.behavior.plan.Plan`), decided from its
analysis, profile and emotion before any rule runs."""

from __future__ import annotations

import numpy as np

from paraface.analysis.model import FRAME_PERIOD_S, Analysis
from paraface.behavior.activity import activity, speech_onsets
from paraface.behavior.expressions import emotion_curve
from paraface.behavior.expressiveness import expressiveness
from paraface.behavior.plan import Plan
from paraface.behavior.question import question_ends
from paraface.behavior.thinking import thinking_spans
from paraface.emotion_track import EmotionTrack
from paraface.profile import Profile


def plan_rules(analysis: Analysis, profile: Profile, emotion: EmotionTrack | None = None) -> Plan:
    questions = tuple(question_ends(analysis, profile))
    thinking = tuple(thinking_spans(analysis, profile, questions))
    onsets = tuple(speech_onsets(analysis, profile.motion.onset_min_pause_s))
    doing = activity(analysis, thinking)
    felt = emotion_curve(emotion, profile)
    frames = np.arange(len(doing)) * FRAME_PERIOD_S
    shaped = expressiveness(felt, analysis.arousal, profile.emotion, times_s=frames)
    return Plan(questions, thinking, onsets, doing, felt, shaped)
