"""What the face is doing, frame by frame: speaking, listening (before the first word,
after the last, in pauses) or thinking. The rates of the human-like motion depend on it:
blinks (Bentivoglio et al. 1997: about 26 a minute in conversation, 17 at rest), the gaze
(Eyes Alive's talking and listening modes) and the head's sway."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from paraface.analysis.model import FRAME_PERIOD_S, Analysis, n_frames_for
from paraface.behavior.plan import ThinkingSpan

SPEAKING, LISTENING, THINKING = 0, 1, 2


def activity(analysis: Analysis, thinking: Sequence[ThinkingSpan]) -> np.ndarray:
    """One state per 10 ms frame of the recording."""
    states = np.full(n_frames_for(analysis.duration_s), LISTENING, dtype=np.int8)
    if analysis.speech_span_s is None:
        return states
    first_s, last_s = analysis.speech_span_s
    states[_frame(first_s) : _frame(last_s)] = SPEAKING
    for pause in analysis.pauses:
        if pause.kind == "silent":
            states[_frame(pause.start_s) : _frame(pause.end_s)] = LISTENING
    for span in thinking:
        states[_frame(span.pause.start_s) : _frame(span.look_end_s)] = THINKING
    return states


def speech_onsets(analysis: Analysis, min_pause_s: float) -> list[float]:
    """Where speech starts: the first word, and the end of each silent pause this long."""
    if analysis.speech_span_s is None:
        return []
    onsets = [analysis.speech_span_s[0]]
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
