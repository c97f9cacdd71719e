"""How a face moves against how people move, measured the same way on an animation and on a
capture: the head's spread and speed while speaking, its still moments, how its peaks sit
against the pitch accents, nods, blink rate and variety, and the gaze on the listener.

Definitions (2026-12-16, chosen here; the README's Evaluate section gives the bands):
- speaking: frames from the first word to the last, outside the silent pauses; the blink
  rate "while speaking" counts the blinks from the first word to the last, pauses included
  (the blinks at a pause's start belong to speaking);
- still: every head axis under 0.5 °/s for at least 0.4 s;
- head-motion peaks: maxima of the head's angular speed at least 5 °/s above their
  surroundings; near an accent: within 0.2 s of a prominent f0 maximum; chance: the share of
  speaking time that is within 0.2 s of one;
- a nod found in curves: a head-pitch peak at least 1.5° above its surroundings;
- blinks for their variety: peaks of lid closure at least 0.3 high, their closure and their
  width at half height;
- on the listener: the gaze within 5° of straight ahead."""

from __future__ import annotations

import numpy as np
from scipy import signal

from paraface.analysis.model import Analysis

STILL_DEG_S = 0.5
STILL_MIN_S = 0.4
PEAK_PROMINENCE_DEG_S = 5.0
NEAR_ACCENT_S = 0.2
NOD_PROMINENCE_DEG = 1.5
BLINK_PEAK = 0.3  # a blink for its variety, and for the rate while speaking
ON_LISTENER_DEG = 5.0


def speech_span(analysis: Analysis, n: int, fps: float) -> np.ndarray:
    """Frames from the first word to the last, its pauses included."""
    times = np.arange(n) / fps
    if analysis.speech_span_s is None:
        return np.zeros(n, dtype=bool)
    first_s, last_s = analysis.speech_span_s
    return (times >= first_s) & (times < last_s)


def speaking_frames(analysis: Analysis, n: int, fps: float) -> np.ndarray:
    times = np.arange(n) / fps
    inside = speech_span(analysis, n, fps)
    for pause in analysis.pauses:
        if pause.kind == "silent":
            inside &= ~((times >= pause.start_s) & (times < pause.end_s))
    return inside


def still_share(head_deg: np.ndarray, speaking: np.ndarray, fps: float) -> tuple[float, int]:
    """(still speaking frames, speaking frames)."""
    if len(head_deg) < 2:
        return 0.0, 0
    still = np.all(np.abs(np.diff(head_deg, axis=0)) * fps < STILL_DEG_S, axis=1)
    still = np.concatenate([still, [still[-1]]]) & speaking
    longest = np.zeros_like(still)
    min_frames = max(1, round(STILL_MIN_S * fps))
    edges = np.diff(np.concatenate([[0], still.astype(int), [0]]))
    for a, b in zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1), strict=True):
        if b - a >= min_frames:
            longest[a:b] = True
    return float(longest.sum()), int(speaking.sum())


def accent_times(analysis: Analysis) -> np.ndarray:
    return np.array([e.time_s for e in analysis.extrema if e.prominent and e.kind == "max"])


def peak_locking(
    speed: np.ndarray, speaking: np.ndarray, fps: float, accents: np.ndarray
) -> tuple[int, int, float]:
    """(peaks near an accent, peaks, the chance share) over the speaking frames."""
    peaks, _ = signal.find_peaks(speed, prominence=PEAK_PROMINENCE_DEG_S)
    peaks = peaks[speaking[peaks]] if peaks.size else peaks
    times = np.arange(len(speed)) / fps
    if accents.size == 0 or not speaking.any():
        return 0, int(peaks.size), float("nan")
    near = np.min(np.abs(times[:, None] - accents[None, :]), axis=1) <= NEAR_ACCENT_S
    hits = int(near[peaks].sum()) if peaks.size else 0
    return hits, int(peaks.size), float(near[speaking].mean())


def curve_nod_strokes(head_pitch: np.ndarray, fps: float) -> list[float]:
    peaks, _ = signal.find_peaks(np.asarray(head_pitch, float), prominence=NOD_PROMINENCE_DEG)
    return (peaks / fps).tolist()


def blink_shapes(closure: np.ndarray, fps: float) -> np.ndarray:
    """(blinks, 2): width at half height (s) and closure of each blink."""
    closure = np.asarray(closure, dtype=float)
    peaks, props = signal.find_peaks(closure, height=BLINK_PEAK, prominence=BLINK_PEAK)
    if not peaks.size:
        return np.zeros((0, 2))
    widths = signal.peak_widths(closure, peaks, rel_height=0.5)[0] / fps
    return np.column_stack([widths, props["peak_heights"]])


def on_listener(gaze_deg: np.ndarray, speaking: np.ndarray) -> tuple[float, int]:
    near = np.hypot(gaze_deg[:, 0], gaze_deg[:, 1]) <= ON_LISTENER_DEG
    return float((near & speaking).sum()), int(speaking.sum())


def span_blinks(closure: np.ndarray, fps: float, analysis: Analysis) -> tuple[int, float]:
    """(blinks, seconds) from the first word to the last; a partial blink counts."""
    span = speech_span(analysis, len(closure), fps)
    peaks, _ = signal.find_peaks(
        np.asarray(closure, float), height=BLINK_PEAK, prominence=BLINK_PEAK
    )
    return int(span[peaks].sum()) if peaks.size else 0, float(span.sum()) / fps
