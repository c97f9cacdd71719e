"""Curve shapes: every movement eases in and out (minimum jerk), so no angle ever jumps."""

from __future__ import annotations

from functools import lru_cache
from typing import TypeVar

import numpy as np

from paraface.behavior.model import Behavior
from paraface.synthesis.coarticulation import NEIGHBOURS

T = TypeVar("T", float, np.ndarray)
_VISEME_MEMORY_S = 0.5  # far past a closure's ease (closure_ramp_s, 0.03 s)


def _jerk_polynomial(x: T) -> T:
    """10x^3 - 15x^4 + 6x^5, for floats and arrays alike."""
    return x * x * x * (10.0 + x * (-15.0 + 6.0 * x))


def minimum_jerk(x: np.ndarray) -> np.ndarray:
    """0 -> 1 with zero velocity and acceleration at both ends (Flash & Hogan 1985)."""
    return _jerk_polynomial(np.minimum(np.maximum(x, 0.0), 1.0))


def _ramp(times: np.ndarray, a: float, b: float) -> np.ndarray:
    if b <= a:
        return (times >= a).astype(float)
    return minimum_jerk((times - a) / (b - a))


def pulse(b: Behavior, times: np.ndarray) -> tuple[slice, np.ndarray]:
    """0 before start, up to 1 at the stroke, held until relax, back to 0 at the end: the
    frames inside the behaviour (a slice of the sorted ``times``) and the envelope there.
    Only those frames are stored: an hour holds thousands of blinks."""
    lo, hi = np.searchsorted(times, (b.start_s, b.end_s), side="left")
    hi = max(hi, lo) + int(hi < times.size and times[hi] == b.end_s)
    t = times[lo:hi]
    up = _ramp(t, b.start_s, b.stroke_s)
    down = 1.0 - _ramp(t, b.relax_s, b.end_s)
    return slice(lo, hi), np.where(t < b.relax_s, up, down)


def sequence(behaviors: list[Behavior], channel: str, times: np.ndarray) -> np.ndarray:
    """``track`` and ``move`` behaviours of one channel, in order of start: each eases from
    wherever the channel is when it starts, so there is never a jump."""
    ordered = sorted(behaviors, key=lambda b: b.start_s)
    rows = [
        (b.start_s, b.stroke_s, b.relax_s, b.end_s, b.targets[channel], b.layer == "move")
        for b in ordered
    ]
    swings = [0.0 if b.layer == "move" else swing_gain(b.overshoot) for b in ordered]
    origins = [0.0] * len(rows)  # where the channel is when each one starts
    for k in range(1, len(rows)):
        t = rows[k][0]
        start, stroke, relax, end, target, moves = rows[k - 1]
        if t < relax:
            origins[k] = origins[k - 1] + (target - origins[k - 1]) * _ease_scalar(t, start, stroke)
        else:
            rest = target if moves else 0.0
            origins[k] = target + (rest - target) * _ease_scalar(t, relax, end)
            if swings[k - 1]:
                origins[k] -= swings[k - 1] * target * _swing_scalar(t, relax, end)
    table = np.array(rows, dtype=float)
    starts, strokes, relaxes, ends, targets = table[:, :5].T
    rests = np.where(table[:, 5] > 0, targets, 0.0)
    origins = np.array(origins)
    i = np.searchsorted(starts, times, side="right") - 1
    active = i >= 0
    i = np.maximum(i, 0)
    up = origins[i] + (targets[i] - origins[i]) * _ramps(times, starts[i], strokes[i])
    down = targets[i] + (rests[i] - targets[i]) * _ramps(times, relaxes[i], ends[i])
    if any(swings):
        swing = np.array(swings)[i] * targets[i]
        down = down - swing * _swings(times, relaxes[i], ends[i])
    return np.where(active, np.where(times < relaxes[i], up, down), 0.0)


def still_needed(behaviors: list[Behavior], t: float) -> list[Behavior]:
    """The behaviours that shape the curves from ``t`` on, in their order, so a live
    schedule stays small. Pulses count until they are over. Of the ``track`` and ``move``
    ones of a channel (:func:`sequence`), the one that started last by ``t`` holds the
    channel until a later one starts, a finished move too (it holds the eyes where it took
    them; a finished nod has brought the head back to rest). Each eases from where the one
    before it left the channel, so while one rises the one before it stays, and the one
    before that too if it started while that one rose. Exact where the movements that share
    a channel share all their channels, as every live rule's do (a nod, both brows, both
    eyes). Visemes blend with their ``NEIGHBOURS`` nearest each side: those before the one
    under ``t`` are kept, and any that ended within ``_VISEME_MEMORY_S`` (a closure eases
    the lips shut and open around it)."""
    needed = {id(b) for b in behaviors if b.end_s >= t and b.layer not in ("track", "move")}
    visemes = sorted((b for b in behaviors if b.layer == "coarticulate"), key=lambda b: b.start_s)
    under = sum(b.start_s <= t for b in visemes) - 1
    needed.update(
        id(b)
        for k, b in enumerate(visemes)
        if k >= under - NEIGHBOURS or b.end_s >= t - _VISEME_MEMORY_S
    )
    steps = [b for b in behaviors if b.layer in ("track", "move")]
    for channel in {c for b in steps for c in b.targets}:
        chain = sorted((b for b in steps if channel in b.targets), key=lambda b: b.start_s)
        holder = max(0, sum(b.start_s <= t for b in chain) - 1)  # starts are sorted
        resting = chain[holder].layer == "track" and chain[holder].end_s < t  # back at 0
        needed.update(id(b) for b in chain[holder + resting :])
        origin_counts = t < chain[-1].stroke_s  # whether this one's origin shapes a curve
        for k in range(len(chain) - 1, 0, -1):
            later, earlier = chain[k], chain[k - 1]
            if origin_counts and (later.start_s < earlier.end_s or earlier.layer == "move"):
                needed.add(id(earlier))
            origin_counts = (k - 1 >= holder and t < earlier.stroke_s) or (
                origin_counts and later.start_s < earlier.stroke_s
            )
    return [b for b in behaviors if id(b) in needed]


def _ramps(times: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``_ramp`` with a window per frame."""
    span = b - a
    timed = span > 0
    x = np.where(timed, (times - a) / np.where(timed, span, 1.0), times >= a)
    return minimum_jerk(x)


def _swing(x: T) -> T:
    """The overshoot on the way back to rest: 0 until halfway, a smooth bump that is 1 at
    three quarters and 0, with zero slope, at the end (a second-order settle)."""
    phase = np.clip(2.0 * x - 1.0, 0.0, 1.0)
    return np.sin(np.pi * phase) ** 2


@lru_cache(maxsize=64)
def swing_gain(overshoot: float) -> float:
    """How much of :func:`_swing` to subtract from the eased return so that it dips exactly
    ``overshoot`` (a share of the movement) below rest (found by bisection, once)."""
    if overshoot <= 0:
        return 0.0
    x = np.linspace(0.5, 1.0, 2001)
    back = 1.0 - _jerk_polynomial(x)
    low, high = 0.0, 10.0
    for _ in range(60):
        gain = 0.5 * (low + high)
        low, high = (gain, high) if np.min(back - gain * _swing(x)) > -overshoot else (low, gain)
    return 0.5 * (low + high)


def _swings(times: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    span = b - a
    timed = span > 0
    return _swing(np.where(timed, (times - a) / np.where(timed, span, 1.0), 1.0))


def _swing_scalar(t: float, a: float, b: float) -> float:
    return float(_swing((t - a) / (b - a))) if b > a else 0.0


def _ease_scalar(t: float, a: float, b: float) -> float:
    if b <= a:
        return float(t >= a)
    return _jerk_polynomial(min(max((t - a) / (b - a), 0.0), 1.0))  # no NumPy per scalar
