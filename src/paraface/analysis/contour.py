"""The smoothed pitch contour, its extrema and their prominence (paper 3.1)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.interpolate import BSpline, make_lsq_spline

from paraface.analysis.model import (
    FRAME_PERIOD_S,
    Contour,
    ContourSegment,
    Extremum,
    PitchTrack,
    SpeakerStats,
    frame_times,
    hz_to_st,
    st_to_hz,
    voiced_st,
)
from paraface.profile import AUTO, ContourParams

_Z90 = 2.5631  # width of the central 80 % of a normal distribution, in standard deviations


def fit_contour(pitch: PitchTrack, params: ContourParams) -> Contour:
    """Least-squares cubic B-splines over the voiced frames, one per voiced segment.

    Unvoiced gaps longer than ``max_gap_s`` split the contour: bridging them would invent
    pitch movement where the speaker made none.
    """
    times = frame_times(len(pitch.f0_hz))
    voiced = np.flatnonzero(pitch.voiced)
    segments: list[ContourSegment] = []
    if len(voiced) == 0:
        return Contour(())
    max_gap = round(params.max_gap_s / FRAME_PERIOD_S)
    breaks = np.flatnonzero(np.diff(voiced) > max_gap) + 1
    for frames in np.split(voiced, breaks):
        t = times[frames]
        if t[-1] - t[0] < params.min_segment_s or len(frames) < 4:
            continue
        spline = lsq_cubic(t, hz_to_st(pitch.f0_hz[frames]), params.knot_spacing_s)
        segments.append(ContourSegment(start_s=float(t[0]), end_s=float(t[-1]), spline=spline))
    return Contour(tuple(segments))


def lsq_cubic(t: np.ndarray, y: np.ndarray, spacing_s: float) -> BSpline:
    """The least-squares cubic B-spline of one voiced stretch (offline and live), interior
    knots at quantiles of the data times, so every knot span holds data."""
    n_interior = min(int((t[-1] - t[0]) / spacing_s), (len(t) - 4) // 2)
    while True:
        interior = np.quantile(t, np.linspace(0, 1, n_interior + 2)[1:-1]) if n_interior else []
        knots = np.concatenate(([t[0]] * 4, interior, [t[-1]] * 4))
        try:
            return make_lsq_spline(t, y, knots, k=3)
        except (ValueError, np.linalg.LinAlgError):
            if n_interior == 0:
                raise
            n_interior -= 1


def speaker_stats(pitch: PitchTrack, params: ContourParams) -> SpeakerStats:
    """The speaker's pitch level and spread, and the prominence threshold that follows."""
    voiced = pitch.f0_hz[pitch.voiced]
    if len(voiced) == 0:
        median = low = high = spread = 0.0
    else:
        low, median, high = (float(v) for v in np.quantile(voiced, [0.05, 0.5, 0.95]))
        p10, p90 = np.quantile(hz_to_st(voiced), [0.1, 0.9])
        spread = float(p90 - p10) / _Z90
    if params.prominence_threshold_st == AUTO:
        threshold = float(
            np.clip(
                params.prominence_spread_factor * spread,
                params.prominence_min_st,
                params.prominence_max_st,
            )
        )
    else:
        threshold = float(params.prominence_threshold_st)
    return SpeakerStats(
        f0_median_hz=median,
        f0_low_hz=low,
        f0_high_hz=high,
        spread_st=spread,
        prominence_threshold_st=threshold,
    )


def find_extrema(pitch: PitchTrack, contour: Contour, threshold_st: float) -> tuple[Extremum, ...]:
    """The paper's "reconstructed" extrema, with their prominence in semitones.

    For each local extremum of the spline, the extremum of the raw f0 between the spline's
    neighbouring inflection points (where its curvature changes sign) gives position and
    value. A maximum's prominence is the smaller of its rises above the preceding and the
    following minimum of the same segment (the segment's lowest raw value where there is
    none); it is prominent when that exceeds ``threshold_st``. Minima likewise.
    """
    times = frame_times(len(pitch.f0_hz))
    st = voiced_st(pitch.f0_hz)
    found: list[Extremum] = []
    for seg in contour.segments:
        lo = round(seg.start_s / FRAME_PERIOD_S)
        hi = round(seg.end_s / FRAME_PERIOD_S) + 1
        raw = st[lo:hi]
        found.extend(_segment_extrema(seg, times[lo:hi], raw, threshold_st))
    return tuple(found)


@dataclass(frozen=True)
class Turn:
    """A spline extremum's raw counterpart, and how far the raw pitch moves to it from the
    neighbouring opposite extrema (the stretch's lowest or highest value at an edge)."""

    frame: int  # index into the stretch's frames
    kind: str  # "max" or "min"
    left_st: float  # rise to a maximum (fall to a minimum) from the one before
    right_st: float  # and from it to the one after


def segment_turns(seg: ContourSegment, t: np.ndarray, raw: np.ndarray) -> list[Turn]:
    """The turns of one stretch: ``t`` its frame times, ``raw`` its semitones (NaN where
    unvoiced). Live, the stretch so far: the last turn's right side is the fall heard."""
    picked = _picked(seg.spline(t, 1), seg.spline(t, 2), raw)
    turns = []
    for i, (k, kind) in enumerate(picked):
        sign = 1.0 if kind == "max" else -1.0
        before = [raw[m] for m, other in picked[:i] if other != kind]
        after = [raw[m] for m, other in picked[i + 1 :] if other != kind]
        left_ref = before[-1] if before else _edge_reference(raw[: k + 1], kind)
        right_ref = after[0] if after else _edge_reference(raw[k:], kind)
        turns.append(
            Turn(k, kind, float(sign * (raw[k] - left_ref)), float(sign * (raw[k] - right_ref)))
        )
    return turns


def _segment_extrema(
    seg: ContourSegment, t: np.ndarray, raw: np.ndarray, threshold_st: float
) -> list[Extremum]:
    result = []
    for turn in segment_turns(seg, t, raw):
        prominence = float(min(turn.left_st, turn.right_st))
        result.append(
            Extremum(
                time_s=float(t[turn.frame]),
                f0_hz=float(st_to_hz(raw[turn.frame])),
                kind=turn.kind,  # type: ignore[arg-type]
                prominence_st=prominence,
                prominent=prominence > threshold_st,
            )
        )
    return result


def _picked(slope: np.ndarray, curvature: np.ndarray, raw: np.ndarray) -> list[tuple[int, str]]:
    """``(frame, kind)`` of each spline extremum's raw counterpart: the raw extremum between
    the inflection points around it (NaN frames are unvoiced and never picked)."""
    turning = np.flatnonzero(np.sign(slope[1:]) * np.sign(slope[:-1]) < 0) + 1
    inflections = np.flatnonzero(np.sign(curvature[1:]) * np.sign(curvature[:-1]) < 0) + 1
    before = np.searchsorted(inflections, turning)  # how many inflections precede each
    starts = np.concatenate(([0], inflections))[before]
    stops = np.concatenate((inflections + 1, [len(raw)]))[before]
    voiced = np.concatenate(([0], np.cumsum(~np.isnan(raw))))
    highest = np.where(np.isnan(raw), -np.inf, raw)  # so argmax/argmin need no NaN handling
    lowest = np.where(np.isnan(raw), np.inf, raw)
    picked: list[tuple[int, str]] = []
    for j, a, b in zip(turning.tolist(), starts.tolist(), stops.tolist(), strict=True):
        if voiced[b] == voiced[a]:
            continue
        kind = "max" if slope[j - 1] > 0 else "min"
        k = a + int(np.argmax(highest[a:b]) if kind == "max" else np.argmin(lowest[a:b]))
        if not picked or picked[-1][0] != k:
            picked.append((k, kind))
    return picked


def _edge_reference(raw: np.ndarray, kind: str) -> float:
    """Where a segment edge replaces the missing neighbour: its lowest (or highest) raw value."""
    return float(np.nanmin(raw) if kind == "max" else np.nanmax(raw))
