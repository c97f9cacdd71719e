"""The timing shared by nods and brow raises (paper 3.1): up from the preceding minimum to a
prominent maximum, back down at the next prominent minimum, both ends on phone boundaries.

Such movements form a sequence on their channel (layer ``track``): each new one starts from
wherever the last one has got to, so a second accent before the head is back down raises
it from there instead of hiding under the first."""

from __future__ import annotations

import bisect
import dataclasses
import math
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Generic, Protocol, TypeVar

import numpy as np

from paraface.analysis.model import Analysis
from paraface.behavior.model import Behavior
from paraface.behavior.timing import (
    accent_height,
    following,
    preceding,
    prominent,
    snap,
)


@dataclass(frozen=True)
class AccentSpan:
    height_st: float  # above the speaker's median f0
    start_s: float
    stroke_s: float
    relax_s: float
    end_s: float
    prominence_st: float = 0.0  # how far the pitch rose (and fell) around it

    def behavior(
        self, kind: str, amplitude: float, targets: dict[str, float], overshoot: float = 0.0
    ) -> Behavior:
        """The movement on this span: pitch-related, so loudness scales it by its weights
        times ``intensity.pitch_expressions``."""
        return Behavior(
            kind=kind,
            cause="accent",
            start_s=self.start_s,
            stroke_s=self.stroke_s,
            relax_s=self.relax_s,
            end_s=self.end_s,
            amplitude=amplitude,
            targets=targets,
            pitch_related=True,
            overshoot=overshoot,
        )


class AccentTiming(Protocol):
    """The timing and selection keys that the ``head`` and ``brows`` sections share."""

    min_prominence_st: float
    select_mid_st: float
    select_width_st: float
    min_rise_s: float
    max_rise_s: float
    max_hold_s: float
    return_s: float


def moves_on(prominence_st: float, timing: AccentTiming) -> bool:
    """Whether an accent this prominent moves this part of the face (a reserved character
    moves on fewer accents), offline and live."""
    return prominence_st >= timing.min_prominence_st


def prominence_needed(timing: AccentTiming, rng: np.random.Generator) -> float:
    """How prominent an accent must be to move this part. Only the most prominent do (paper
    3.1): a draw whose chance of lying under a prominence p is 1 / (1 + exp(-(p -
    select_mid_st) / select_width_st)), with a width of 0 no draw (every one moves); never
    under ``min_prominence_st``. Offline the prominence is known (:func:`selected`); live it
    grows as the accent's fall is heard, and the part moves when it gets there."""
    needed = timing.min_prominence_st
    if timing.select_width_st > 0:
        u = rng.random()
        if u > 0.0:
            drawn = timing.select_mid_st + timing.select_width_st * math.log(u / (1.0 - u))
            needed = max(needed, drawn)
    return needed


def selected(prominence_st: float, timing: AccentTiming, rng: np.random.Generator) -> bool:
    """Whether an accent this prominent moves this part (:func:`prominence_needed`)."""
    return prominence_st >= prominence_needed(timing, rng)


T = TypeVar("T")


class AwaitedProminence(Generic[T]):
    """Live, what waits for the newest accent to prove prominent enough, each with the
    prominence it needs (:func:`prominence_needed`). The prominence grows as the accent's
    fall is heard; once it has settled, or a new accent is heard, what still waits is
    dropped. Nods, brow raises and effort wait this way."""

    def __init__(self) -> None:
        self._waiting: list[tuple[T, float]] = []

    def restart(self, waiting: Iterable[tuple[T, float]]) -> None:
        """A new accent: these wait for it, and nothing else does."""
        self._waiting = list(waiting)

    def reached(self, prominence_st: float | None, settled: bool) -> list[T]:
        """What the prominence heard so far (None while the accent is not prominent) has
        reached; it waits no longer."""
        reached, still = [], []
        for waiting, needed in self._waiting:
            if prominence_st is not None and prominence_st >= needed:
                reached.append(waiting)
            elif not settled:
                still.append((waiting, needed))
        self._waiting = still
        return reached


def live_span(now: float, height_st: float, timing: AccentTiming) -> AccentSpan:
    """Live, an accent is known only after its peak: the movement rises from now over
    ``min_rise_s`` and holds until the pitch falls (at most ``max_hold_s``), when
    :func:`relaxed` brings it back."""
    stroke = now + timing.min_rise_s
    relax = stroke + timing.max_hold_s
    return AccentSpan(height_st, now, stroke, relax, relax + timing.return_s)


def relaxed(behavior: Behavior, now: float, timing: AccentTiming) -> Behavior:
    """A live accent movement brought back from ``now`` (not before its stroke)."""
    relax = max(now, behavior.stroke_s)
    return dataclasses.replace(behavior, relax_s=relax, end_s=relax + timing.return_s)


def accent_spans(
    analysis: Analysis, timing: AccentTiming, *, snap_window_s: float
) -> list[AccentSpan]:
    """One span per prominent maximum (at least ``min_prominence_st`` prominent: a reserved
    character moves on fewer accents); the stroke stays on the maximum itself."""
    min_rise_s, max_rise_s = timing.min_rise_s, timing.max_rise_s
    max_hold_s, return_s = timing.max_hold_s, timing.return_s
    bounds = analysis.phone_boundaries_s
    maxima = prominent(analysis, "max")
    minima = prominent(analysis, "min")
    all_minima = [e for e in analysis.extrema if e.kind == "min"]
    stretches = _Stretches(analysis)
    spans = []
    for peak in maxima:
        if not moves_on(peak.prominence_st, timing):
            continue
        # the rise begins at the preceding minimum of the same voiced stretch, or where
        # the stretch begins: never across a pause
        floor, stretch_end = stretches.around(peak.time_s)
        low = preceding(all_minima, peak.time_s)
        begin = low.time_s if low is not None and low.time_s >= floor else floor
        rise = peak.time_s - begin
        rise = min(max(rise, min_rise_s), max_rise_s)
        start = snap(peak.time_s - rise, bounds, snap_window_s)
        if not 0.5 * min_rise_s <= peak.time_s - start <= 1.25 * max_rise_s:
            start = peak.time_s - rise  # a boundary that would distort the movement
        # back at the next prominent minimum of the same voiced stretch; without one the
        # head starts back when the stretch ends, or after max_hold_s
        relax = peak.time_s
        back = following(minima, peak.time_s)
        if (
            back is not None
            and back.time_s <= stretch_end
            and back.time_s - peak.time_s <= max_hold_s + return_s
        ):
            end = back.time_s
        else:
            relax = min(peak.time_s + max_hold_s, max(stretch_end, peak.time_s))
            end = relax + return_s
        end = snap(end, bounds, snap_window_s)
        end = max(end, relax + min_rise_s)
        spans.append(
            AccentSpan(
                height_st=accent_height(analysis, peak),
                start_s=max(start, 0.0),
                stroke_s=peak.time_s,
                relax_s=relax,
                end_s=end,
                prominence_st=peak.prominence_st,
            )
        )
    return spans


class _Stretches:
    """The voiced stretches of the contour, for repeated look-ups by time."""

    def __init__(self, analysis: Analysis) -> None:
        self.starts = [seg.start_s for seg in analysis.contour.segments]
        self.ends = [seg.end_s for seg in analysis.contour.segments]

    def around(self, time_s: float) -> tuple[float, float]:
        i = bisect.bisect_right(self.starts, time_s) - 1
        if i >= 0 and time_s <= self.ends[i]:
            return self.starts[i], self.ends[i]
        return time_s, time_s
