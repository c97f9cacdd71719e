"""The smoothed pitch contour, its extrema and their prominence (paper 3.1)."""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.lib.stride_tricks import sliding_window_view

if TYPE_CHECKING:
    from scipy.interpolate import BSpline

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
from paraface.analysis.runs import true_runs
from paraface.profile import AUTO, ContourParams

_Z90 = 2.5631  # width of the central 80 % of a normal distribution, in standard deviations


def contour_semitones(f0_hz: np.ndarray, params: ContourParams) -> np.ndarray:
    """The pitch the contour and its extrema are measured on, in semitones (NaN unvoiced):
    the raw track (the paper), or with ``blip_half_window_s`` the track without its blips."""
    st = voiced_st(f0_hz)
    half = blip_half_frames(params)
    return without_blips(st, half, params.blip_min_st) if half else st


def without_blips(st: np.ndarray, half: int, min_st: float) -> np.ndarray:
    """``st`` (semitones, NaN unvoiced) without its blips. A blip is a run of at most
    ``half`` frames, each more than ``min_st`` off the median of the voiced frames within
    ``2 * half`` of it; its frames take the median of the other frames within ``half``.
    Two blips close together are found as well (the wide median is not pulled off by a
    pair); the top of an accent a syllable nucleus wide stands out for longer and stays, as
    do ramps and the frames within ``half`` of a voiced stretch's ends (where a median would
    pull an edge towards the middle; a blip there stays). Live over the stretch heard, once
    ``2 * half`` frames after a frame have been: :func:`blip_reach`."""
    voiced = np.flatnonzero(~np.isnan(st))
    out = st.copy()
    if voiced.size == 0:
        return out
    # only where the wide window holds ``half`` voiced frames on each side at least: near a
    # stretch's ends a one-sided median would take a ramp for a blip
    count = np.concatenate(([0], np.cumsum(~np.isnan(st))))
    n = len(st)
    before = count[voiced] - count[np.maximum(voiced - 2 * half, 0)]
    after = count[np.minimum(voiced + 2 * half + 1, n)] - count[voiced + 1]
    inside = voiced[(before >= half) & (after >= half)]
    off = np.zeros(st.shape, dtype=bool)
    off[inside] = np.abs(st[inside] - _window_medians(st, 2 * half, inside)) > min_st
    for a, b in true_runs(off):
        if b - a > half:
            off[a:b] = False  # too long for a blip: an accent
    blips = np.flatnonzero(off)
    if blips.size:
        kept = np.where(off, np.nan, st)
        median = _window_medians(kept, half, blips)
        out[blips] = np.where(np.isnan(median), st[blips], median)
    return out


def blip_half_frames(params: ContourParams) -> int:
    """The blip filter's half window in frames (0: no filter, the raw pitch)."""
    return round(params.blip_half_window_s / FRAME_PERIOD_S)


def blip_reach(params: ContourParams) -> int:
    """How many frames after a frame :func:`without_blips` reads (0 without it)."""
    return 2 * blip_half_frames(params)


def _window_medians(st: np.ndarray, half: int, at: np.ndarray) -> np.ndarray:
    """The median of the non-NaN values within ``half`` frames of each frame in ``at``
    (NaN where there are none)."""
    padded = np.concatenate((np.full(half, np.nan), st, np.full(half, np.nan)))
    windows = sliding_window_view(padded, 2 * half + 1)[at]
    with np.errstate(all="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # all-NaN windows give NaN
        return np.nanmedian(windows, axis=1)


def fit_contour(st: np.ndarray, params: ContourParams) -> Contour:
    """Least-squares cubic B-splines over the voiced frames of ``st`` (the measured pitch,
    :func:`contour_semitones`), one per voiced segment.

    Unvoiced gaps longer than ``max_gap_s`` split the contour: bridging them would invent
    pitch movement where the speaker made none.
    """
    times = frame_times(len(st))
    voiced = np.flatnonzero(~np.isnan(st))
    segments: list[ContourSegment] = []
    if len(voiced) == 0:
        return Contour(())
    max_gap = round(params.max_gap_s / FRAME_PERIOD_S)
    breaks = np.flatnonzero(np.diff(voiced) > max_gap) + 1
    for frames in np.split(voiced, breaks):
        t = times[frames]
        if t[-1] - t[0] < params.min_segment_s or len(frames) < 4:
            continue
        spline = lsq_cubic(t, st[frames], params.knot_spacing_s)
        segments.append(ContourSegment(start_s=float(t[0]), end_s=float(t[-1]), spline=spline))
    return Contour(tuple(segments))


def lsq_cubic(t: np.ndarray, y: np.ndarray, spacing_s: float) -> BSpline:
    """The least-squares cubic B-spline of one voiced stretch (offline and live), interior
    knots at quantiles of the data times, so every knot span holds data.

    ``scipy.interpolate`` is imported here, not at the top: it costs 0.2-0.45 s, and the
    recognition and pitch workers are forked before the first fit, so they decode while
    this process imports it (and the live mode, which fits no spline, never does)."""
    from scipy.interpolate import make_lsq_spline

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


def find_extrema(
    st: np.ndarray, contour: Contour, threshold_st: float, params: ContourParams
) -> tuple[Extremum, ...]:
    """The paper's "reconstructed" extrema, with their prominence in semitones.

    For each local extremum of the spline, the extremum of the measured pitch ``st``
    (:func:`contour_semitones`: raw in the paper) between the spline's neighbouring
    inflection points (where its curvature changes sign) gives position and value. A
    maximum's prominence is the smaller of its rises above the preceding and the following
    minimum of the same segment (the segment's lowest value where there is none); it is
    prominent when that exceeds ``threshold_st``. Minima likewise.
    """
    times = frame_times(len(st))
    found: list[Extremum] = []
    for seg in contour.segments:
        lo = round(seg.start_s / FRAME_PERIOD_S)
        hi = round(seg.end_s / FRAME_PERIOD_S) + 1
        raw = st[lo:hi]
        found.extend(_segment_extrema(seg, times[lo:hi], raw, threshold_st, params.edge_unheard_s))
    return tuple(found)


@dataclass(frozen=True)
class Turn:
    """A spline extremum's raw counterpart, and how far the raw pitch moves to it from the
    neighbouring opposite extrema (the stretch's lowest or highest value at an edge)."""

    frame: int  # index into the stretch's frames
    kind: str  # "max" or "min"
    left_st: float  # rise to a maximum (fall to a minimum) from the one before
    right_st: float  # and from it to the one after
    first: bool  # no opposite turn before it: left_st is measured to the stretch's start
    last: bool  # none after it: right_st is measured to the stretch's end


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
        left, right = float(sign * (raw[k] - left_ref)), float(sign * (raw[k] - right_ref))
        turns.append(Turn(k, kind, left, right, not before, not after))
    return turns


def prominence_st(turn: Turn, seg: ContourSegment, time_s: float, unheard_s: float) -> float:
    """The smaller of a turn's two movements; with ``unheard_s``, a side the voicing cuts
    within that of the turn does not count (the fall of an accent before a voiceless
    consonant goes on unheard), unless both are cut."""
    cut_after = turn.last and seg.end_s - time_s <= unheard_s
    cut_before = turn.first and time_s - seg.start_s <= unheard_s
    if unheard_s and cut_after and not cut_before:
        return turn.left_st
    if unheard_s and cut_before and not cut_after:
        return turn.right_st
    return float(min(turn.left_st, turn.right_st))


def _segment_extrema(
    seg: ContourSegment, t: np.ndarray, raw: np.ndarray, threshold_st: float, unheard_s: float
) -> list[Extremum]:
    result = []
    for turn in segment_turns(seg, t, raw):
        prominence = prominence_st(turn, seg, float(t[turn.frame]), unheard_s)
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
