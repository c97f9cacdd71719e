"""Pitch accents as the audio arrives: the live twin of the prominent maxima of
:func:`paraface.analysis.contour.find_extrema`.

Offline a maximum is prominent when the pitch both rose to it and fell from it by more than
the speaker's threshold, measured on the pitch (raw, or without its blips where the profile
asks so: :func:`~paraface.analysis.contour.contour_semitones`) at the turns of the
least-squares B-spline of its voiced stretch. Live the same spline is fitted every pitch
step to the stretch heard so far (its newest ``window_knots`` knot spans) and its turns found by the
same code (:func:`~paraface.analysis.contour.segment_turns`). Real accents often fall more
slowly than the look-ahead, so the live decision is made on the shape seen so far: a new
maximum whose rise exceeds the threshold is an accent as soon as the fall heard after it
reaches ``drop_fraction`` of the threshold, or the voicing stops, provided that happens
within ``accent_max_wait_s`` of the peak (a nod later than that no longer belongs to it).
The accent relaxes when the pitch has fallen by the whole threshold, or the stretch ends
(offline: at the next prominent minimum).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from paraface.analysis.contour import (
    blip_half_frames,
    blip_reach,
    lsq_cubic,
    segment_turns,
    without_blips,
)
from paraface.analysis.model import FRAME_PERIOD_S, ContourSegment, st_to_hz
from paraface.analysis.online import OnlineAnalysis

WINDOW_KNOTS = 5  # the spline is fitted to the newest 5 knot spans (1 s) of the stretch


@dataclass(frozen=True)
class LiveAccent:
    frame: int  # the peak's analysis frame
    f0_hz: float  # the pitch there (without its blips where the profile filters them)
    rise_st: float  # from the turn before it: its prominence as far as heard


@dataclass(frozen=True)
class AccentEvents:
    """What one pitch step brought: an accent, and whether the last one relaxes."""

    accent: LiveAccent | None = None
    relax: bool = False


class OnlineAccents:
    def __init__(self, analysis: OnlineAnalysis) -> None:
        # lsq_cubic imports scipy.interpolate at its first fit (0.2-0.45 s): done here, so
        # that the first fit in a stream does not stall a block on it
        import scipy.interpolate  # noqa: F401

        self.analysis = analysis
        profile = analysis.profile
        p, c = profile.stream, profile.contour
        self._contour = c
        self._end_quiet = max(1, round(p.end_quiet_s / FRAME_PERIOD_S))
        self._max_gap = round(c.max_gap_s / FRAME_PERIOD_S)
        self._max_wait = round(p.accent_max_wait_s / FRAME_PERIOD_S)
        self._window = round(WINDOW_KNOTS * c.knot_spacing_s / FRAME_PERIOD_S)
        self._drop_fraction = p.drop_fraction
        self._half_span = round(c.knot_spacing_s / 2 / FRAME_PERIOD_S)
        self._blip_half = blip_half_frames(c)
        self._blip_reach = blip_reach(c)
        self._decided = -1  # frames up to here have been decided on
        self._accented: tuple[int, float] | None = None  # the open accent: frame, semitones

    def step(self, frames: range) -> AccentEvents:
        """Decide what the pitch tracked up to now says about the peaks before ``frames``'s
        end (a new accent) and after the open one (a relaxation)."""
        if not frames:
            return AccentEvents()
        newest = self.analysis.pitched
        first = max(0, newest - self._window - self._max_gap - 1)
        st = self.analysis.semitones(first, newest)
        if self._blip_half:  # the offline filter; it reads no further back than the gap
            st = without_blips(st, self._blip_half, self._contour.blip_min_st)
        voiced = np.flatnonzero(~np.isnan(st))
        if voiced.size == 0 or len(st) - 1 - voiced[-1] > self._max_gap:
            return self._stretch_ended()
        # the voiced stretch that reaches the newest frames: back to a gap longer than max_gap
        breaks = np.flatnonzero(np.diff(voiced) > self._max_gap)
        start = voiced[breaks[-1] + 1] if breaks.size else voiced[0]
        if self._accented is not None and self._accented[0] < first + start:
            self._accented = None  # that stretch has ended
            return AccentEvents(relax=True)
        stopped = len(st) - 1 - voiced[-1] >= self._end_quiet
        relax = self._relaxes(st, first)
        # a turn is decided once what the blip filter reads after it has been heard
        decidable = min(frames.stop, newest - self._blip_reach)
        accent = self._new_accent(st, first, int(start), stopped, decidable)
        return AccentEvents(accent, relax or accent is not None)

    def _stretch_ended(self) -> AccentEvents:
        relax = self._accented is not None
        self._accented = None
        return AccentEvents(relax=relax)

    def _relaxes(self, st: np.ndarray, first: int) -> bool:
        if self._accented is None:
            return False
        frame, top = self._accented
        after = st[frame + 1 - first :]
        if after.size and np.nanmin(after, initial=np.inf) <= top - self._threshold():
            self._accented = None
            return True
        return False

    def _new_accent(
        self, st: np.ndarray, first: int, start: int, stopped: bool, decidable_end: int
    ) -> LiveAccent | None:
        t = (first + np.arange(start, len(st))) * FRAME_PERIOD_S
        raw = st[start:]
        voiced = ~np.isnan(raw)
        if voiced.sum() < 4 or t[voiced][-1] - t[voiced][0] < self._contour.min_segment_s:
            return None
        spline = lsq_cubic(t[voiced], raw[voiced], self._contour.knot_spacing_s)
        seg = ContourSegment(start_s=float(t[voiced][0]), end_s=float(t[voiced][-1]), spline=spline)
        threshold = self._threshold()
        for turn in segment_turns(seg, t, raw):
            frame = first + start + turn.frame
            if turn.kind != "max" or frame <= self._decided or frame >= decidable_end:
                continue
            if self.analysis.frames - 1 - frame > self._max_wait:  # too late to belong to it
                self._decided = frame
                continue
            fallen = turn.right_st >= self._drop_fraction * threshold
            if not (fallen or stopped) or self._blip_unknown(raw, turn.frame, stopped):
                return None  # wait for more of the fall, or of what tells a blip
            self._decided = frame
            if turn.left_st > threshold:
                # the refit spline may move the same peak a little later: one per half span
                self._decided = frame + self._half_span
                self._accented = (frame, float(raw[turn.frame]))
                return LiveAccent(frame, float(st_to_hz(raw[turn.frame])), turn.left_st)
        return None

    def _blip_unknown(self, raw: np.ndarray, k: int, stopped: bool) -> bool:
        """Whether the blip filter may still change frame ``k`` of the stretch: voicing has
        not yet been heard at or past the end of its window after ``k``, and has not
        stopped. The newest frames' pitch comes late, and a blip a few frames before them
        would otherwise stay (offline, with the whole stretch, it goes); a short unvoiced gap
        inside the window does not hold the decision up."""
        if not self._blip_half or stopped:
            return False
        voiced = np.flatnonzero(~np.isnan(raw[k + 1 :]))
        return voiced.size == 0 or voiced[-1] < self._blip_reach - 1

    def _threshold(self) -> float:
        return self.analysis.speaker.prominence_threshold_st
