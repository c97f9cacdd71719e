"""What several rules need to know about one recording, decided once before any rule runs.

The thinking rule must skip the pause after a question, and the saccade and moistening
rules must plan around thinking: each reads the same decisions from here instead of asking
another rule's module (which would recompute them, or cache them per analysis)."""

from __future__ import annotations

from dataclasses import dataclass

from paraface.analysis.model import Analysis
from paraface.behavior.question import question_ends
from paraface.behavior.thinking import ThinkingSpan, thinking_spans
from paraface.profile import Profile


@dataclass(frozen=True)
class Plan:
    question_ends_s: tuple[float, ...]  # phrase ends that close on a terminal rise
    thinking: tuple[ThinkingSpan, ...]  # the pauses with thinking, and when the gaze is away


def plan_rules(analysis: Analysis, profile: Profile) -> Plan:
    questions = tuple(question_ends(analysis, profile))
    return Plan(questions, tuple(thinking_spans(analysis, profile, questions)))
