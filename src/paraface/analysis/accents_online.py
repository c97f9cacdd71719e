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

Offline an accent's prominence is the smaller of its rise and its fall; live the fall is
heard as it goes on, so after the decision each step reports the prominence heard so far
(the offline rule on the stretch so far; None until it exceeds the threshold) until the
stretch ends or ``select_max_wait_s`` has passed. A part of the face that only the most
prominent accents move waits for it (:mod:`paraface.behavior.accents_online`).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from paraface.analysis.contour import (
    Turn,
    blip_half_frames,
    blip_reach,
    lsq_cubic,
    prominence_st,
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
    rise_st: float  # from the turn before it (the fall is heard later: AccentEvents)


@dataclass(frozen=True)
class _Stretch:
    """The voiced stretch heard so far: its first frame, spline, frame times, semitones
    (NaN where unvoiced) and the spline's turns (frames counted from ``start``)."""

    start: int
    seg: ContourSegment
    t: np.ndarray
    raw: np.ndarray
    turns: list[Turn]


@dataclass
class _Falling:
    """The newest accent while its fall is heard: the spline's turn at its peak as last
    seen, and the prominence it gave."""

    heard: LiveAccent
    prominence_st: float | None = None
    turn: Turn | None = None
    seg: ContourSegment | None = None
    time_s: float = 0.0


@dataclass(frozen=True)
class AccentEvents:
    """What one pitch step brought: an accent, and whether the last one relaxes."""

    accent: LiveAccent | None = None
    relax: bool = False
    prominence_st: float | None = None  # the newest accent's, once prominent, as far as heard
    settled: bool = False  # the newest accent's prominence grows no more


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
        self._select_wait = round(p.select_max_wait_s / FRAME_PERIOD_S)
        self._decided = -1  # frames up to here have been decided on
        self._accented: tuple[int, float] | None = None  # the open accent: frame, semitones
        self._falling: _Falling | None = None  # the newest accent, whose fall is being heard

    def step(self, frames: range) -> AccentEvents:
        """Decide what the pitch tracked up to now says about the peaks before ``frames``'s
        end (a new accent) and after the open one (a relaxation), and how prominent the
        newest accent has proved."""
        if not frames:
            return AccentEvents()
        newest = self.analysis.pitched
        first = max(0, newest - self._window - self._max_gap - 1)
        st = self.analysis.semitones(first, newest)
        if self._blip_half:  # the offline filter; it reads no further back than the gap
            st = without_blips(st, self._blip_half, self._contour.blip_min_st)
        voiced = np.flatnonzero(~np.isnan(st))
        if voiced.size == 0 or len(st) - 1 - voiced[-1] > self._max_gap:
            return self._settled(self._stretch_ended())
        # the voiced stretch that reaches the newest frames: back to a gap longer than max_gap
        breaks = np.flatnonzero(np.diff(voiced) > self._max_gap)
        start = int(voiced[breaks[-1] + 1] if breaks.size else voiced[0])
        old = None  # the newest accent's prominence, where its stretch has ended
        if self._falling is not None and self._falling.heard.frame < first + start:
            old = self._settled(AccentEvents())
        if self._accented is not None and self._accented[0] < first + start:
            self._accented = None  # that stretch has ended
            return dataclasses.replace(old or AccentEvents(), relax=True)
        stopped = len(st) - 1 - voiced[-1] >= self._end_quiet
        relax = self._relaxes(st, first)
        stretch = self._stretch(st, first, start)
        if stretch is None:
            return dataclasses.replace(old or AccentEvents(), relax=relax)
        # a turn is decided once what the blip filter reads after it has been heard
        decidable = min(frames.stop, newest - self._blip_reach)
        accent = self._new_accent(stretch, stopped, decidable)
        if accent is not None:
            self._falling = _Falling(accent)
            return self._with_prominence(AccentEvents(accent, relax=True), stretch)
        if old is not None:
            return dataclasses.replace(old, relax=relax)
        return self._with_prominence(AccentEvents(relax=relax), stretch)

    def _stretch(self, st: np.ndarray, first: int, start: int) -> _Stretch | None:
        """The stretch heard so far with its spline's turns, where it is long enough for one."""
        t = (first + np.arange(start, len(st))) * FRAME_PERIOD_S
        raw = st[start:]
        voiced = ~np.isnan(raw)
        if voiced.sum() < 4 or t[voiced][-1] - t[voiced][0] < self._contour.min_segment_s:
            return None
        spline = lsq_cubic(t[voiced], raw[voiced], self._contour.knot_spacing_s)
        seg = ContourSegment(start_s=float(t[voiced][0]), end_s=float(t[voiced][-1]), spline=spline)
        return _Stretch(first + start, seg, t, raw, segment_turns(seg, t, raw))

    def _with_prominence(self, events: AccentEvents, stretch: _Stretch) -> AccentEvents:
        """``events`` with the newest accent's prominence heard so far, by the offline rule
        on the turn of the stretch's spline at its peak: the smaller of its rise and its
        fall to the next minimum (to the lowest pitch since, while the pitch goes on
        falling)."""
        falling = self._falling
        if falling is None:
            return events
        near = [
            turn
            for turn in stretch.turns
            if turn.kind == "max"
            and abs(stretch.start + turn.frame - falling.heard.frame) <= self._half_span
        ]
        if near:
            turn = min(near, key=lambda turn: abs(stretch.start + turn.frame - falling.heard.frame))
            falling.turn, falling.seg = turn, stretch.seg
            falling.time_s = float(stretch.t[turn.frame])
            falling.prominence_st = min(turn.left_st, turn.right_st)
        if self.analysis.frames - 1 - falling.heard.frame >= self._select_wait:
            return self._settled(events, ended=False)
        return self._shown(events, falling.prominence_st, settled=False)

    def _settled(self, events: AccentEvents, *, ended: bool = True) -> AccentEvents:
        """``events`` with the newest accent's prominence as it stays; where its stretch has
        ended, the rise alone if that came within ``edge_unheard_s`` of the peak, as
        offline (the fall goes on unheard)."""
        falling, self._falling = self._falling, None
        if falling is None:
            return events
        prominence = falling.prominence_st
        if ended and falling.turn is not None and falling.seg is not None:
            unheard = self._contour.edge_unheard_s
            prominence = prominence_st(falling.turn, falling.seg, falling.time_s, unheard)
        return self._shown(events, prominence, settled=True)

    def _shown(
        self, events: AccentEvents, prominence: float | None, *, settled: bool
    ) -> AccentEvents:
        if prominence is not None and prominence <= self._threshold():
            prominence = None
        return dataclasses.replace(events, prominence_st=prominence, settled=settled)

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
        self, stretch: _Stretch, stopped: bool, decidable_end: int
    ) -> LiveAccent | None:
        threshold = self._threshold()
        raw = stretch.raw
        for turn in stretch.turns:
            frame = stretch.start + turn.frame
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
