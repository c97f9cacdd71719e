"""What several rules need to know about one recording, decided once before any rule runs.

The thinking rule must skip the pause after a question, the saccade and moistening rules
must plan around thinking, the human-like rules need what the face is doing (speaking,
listening, thinking) and where speech starts, and the emotion shapes the face and scales
several rules: each reads the same decisions from here instead of asking another rule's
module (which would recompute them, or cache them). They are made by
:func:`paraface.behavior.planning.plan_rules`; this module holds only their types, so that
every rule may import them."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from paraface.analysis.model import Pause
from paraface.behavior.expressiveness import Expressiveness
from paraface.behavior.model import KeyedCurve


@dataclass(frozen=True)
class ThinkingSpan:
    """A pause that gets a thinking look (behavior.thinking decides which)."""

    pause: Pause
    start_s: float  # the gaze leaves, so that it is at rest when the pause begins
    end_s: float  # back with the listener just after the look ends
    look_end_s: float  # the pause's end, or ``thinking.max_look_s`` after its start


@dataclass(frozen=True, eq=False)
class Plan:
    question_ends_s: tuple[float, ...]  # phrase ends that close on a terminal rise
    thinking: tuple[ThinkingSpan, ...]  # the pauses with thinking, and when the gaze is away
    onsets_s: tuple[float, ...]  # where speech starts after a pause (and the first word)
    activity: np.ndarray = field(repr=False)  # (10 ms frames,) SPEAKING / LISTENING / THINKING
    emotion: KeyedCurve | None  # each emotion's weight over time (None: no emotion)
    expressiveness: Expressiveness  # how the emotion and the voice's arousal scale the rules
