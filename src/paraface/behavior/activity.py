"""What the face is doing, frame by frame: speaking, listening (before the first word,
after the last, in pauses) or thinking. The rates of the human-like motion depend on it:
blinks (Bentivoglio et al. 1997: about 26 a minute in conversation, 17 at rest), the gaze
(Eyes Alive's talking and listening modes) and the head's sway."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from paraface.analysis.model import FRAME_PERIOD_S, SILENCE, Analysis

if TYPE_CHECKING:
    from paraface.behavior.plan import Plan

SPEAKING, LISTENING, THINKING = 0, 1, 2


def activity(analysis: Analysis, plan: Plan) -> np.ndarray:
    """One state per 10 ms frame of the recording."""
    n = int(np.floor(analysis.duration_s / FRAME_PERIOD_S + 1e-9)) + 1
    states = np.full(n, LISTENING, dtype=np.int8)
    spoken = [p for p in analysis.phones if p.label != SILENCE]
    if not spoken:
        return states
    first, last = _frame(spoken[0].start_s), _frame(spoken[-1].end_s)
    states[first:last] = SPEAKING
    for pause in analysis.pauses:
        if pause.kind == "silent":
            states[_frame(pause.start_s) : _frame(pause.end_s)] = LISTENING
    for span in plan.thinking:
        states[_frame(span.pause.start_s) : _frame(span.look_end_s)] = THINKING
    return states


def speech_onsets(analysis: Analysis, min_pause_s: float) -> list[float]:
    """Where speech starts: the first word, and the end of each silent pause this long."""
    spoken = [p for p in analysis.phones if p.label != SILENCE]
    if not spoken:
        return []
    onsets = [spoken[0].start_s]
    onsets += [
        p.end_s
        for p in analysis.pauses
        if p.kind == "silent" and p.duration_s >= min_pause_s and p.end_s > onsets[0]
    ]
    return sorted(onsets)


def state_at(states: np.ndarray, time_s: float) -> int:
    return int(states[min(max(_frame(time_s), 0), len(states) - 1)])


def _frame(time_s: float) -> int:
    return round(time_s / FRAME_PERIOD_S)
