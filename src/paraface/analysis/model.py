"""The Analysis data model: plain frozen dataclasses over NumPy arrays (see docs/formats.md)."""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from typing import TYPE_CHECKING, Literal

import numpy as np

FRAME_PERIOD_S = 0.01  # paper 3.1: pitch every 10 ms; loudness uses the same frames

SILENCE = "SIL"  # phone label for silence (pauses, leading and trailing quiet)
SPOKEN_NOISE = "SPN"  # speech whose phone is unknown (spectral boundaries, noise words)
_ARPABET_TEXT = """AA AE AH AO AW AY B CH D DH EH ER EY F G HH IH IY JH K L M N NG OW OY P R S
SH T TH UH UW V W Y Z ZH"""
ARPABET = frozenset(_ARPABET_TEXT.split())  # the 39 phones of CMUdict, without stress digits
PHONE_LABELS = ARPABET | {SILENCE, SPOKEN_NOISE}


def frame_times(n_frames: int) -> np.ndarray:
    """Frame ``i`` is centred at ``i * FRAME_PERIOD_S`` seconds."""
    return np.arange(n_frames) * FRAME_PERIOD_S


def n_frames_for(duration_s: float) -> int:
    return int(np.floor(duration_s / FRAME_PERIOD_S + 1e-9)) + 1


def hz_to_st(f0_hz: np.ndarray | float) -> np.ndarray:
    """Semitones re 100 Hz: the perceptual scale prominence is measured in."""
    return 12.0 * np.log2(np.asarray(f0_hz, dtype=float) / 100.0)


def voiced_st(f0_hz: np.ndarray) -> np.ndarray:
    """Semitones of an f0 track, NaN where it is unvoiced (0 Hz)."""
    return np.where(f0_hz > 0, hz_to_st(np.maximum(f0_hz, 1e-9)), np.nan)


def st_to_hz(st: np.ndarray | float) -> np.ndarray:
    return 100.0 * 2.0 ** (np.asarray(st, dtype=float) / 12.0)


if TYPE_CHECKING:  # scipy.interpolate is imported where a spline is fitted (contour.py)
    from scipy.interpolate import BSpline


@dataclass(frozen=True, eq=False)
class PitchTrack:
    f0_hz: np.ndarray = field(repr=False)  # (n_frames,), 0 where unvoiced
    tracker: Literal["rapt", "praat"]
    floor_hz: float  # the speaker-adapted range of the second pass
    ceiling_hz: float

    @property
    def voiced(self) -> np.ndarray:
        return self.f0_hz > 0


@dataclass(frozen=True, eq=False)
class ContourSegment:
    """One voiced stretch of the pitch contour, approximated by a cubic B-spline in semitones."""

    start_s: float
    end_s: float
    spline: BSpline = field(repr=False)


@dataclass(frozen=True, eq=False)
class Contour:
    segments: tuple[ContourSegment, ...]

    def semitones_at(self, times_s: np.ndarray) -> np.ndarray:
        """The spline's value at ``times_s``; NaN outside every segment."""
        times_s = np.asarray(times_s, dtype=float)
        out = np.full(times_s.shape, np.nan)
        for seg in self.segments:
            inside = (times_s >= seg.start_s) & (times_s <= seg.end_s)
            out[inside] = seg.spline(times_s[inside])
        return out

    def hz_at(self, times_s: np.ndarray) -> np.ndarray:
        return st_to_hz(self.semitones_at(times_s))


@dataclass(frozen=True)
class Extremum:
    time_s: float
    f0_hz: float
    kind: Literal["max", "min"]
    prominence_st: float  # the smaller of the differences to both neighbouring opposites
    prominent: bool


@dataclass(frozen=True, eq=False)
class Loudness:
    value: np.ndarray = field(repr=False)  # (n_frames,), relative loudness 0..1
    power_db: np.ndarray = field(repr=False)  # windowed power above the noise floor, dB
    spline_db: np.ndarray = field(repr=False)  # approximating B-spline of power_db
    peak_times_s: np.ndarray = field(repr=False)  # maxima of the spline the curve runs through


@dataclass(frozen=True)
class Pause:
    start_s: float
    end_s: float
    kind: Literal["silent", "filled"]
    breath: bool = False  # a silent pause with an audible breath in it

    @property
    def duration_s(self) -> float:
        return self.end_s - self.start_s


@dataclass(frozen=True)
class Interval:
    """A labelled stretch of time: a phone (ARPAbet, no stress digit) or a word."""

    start_s: float
    end_s: float
    label: str


@dataclass(frozen=True)
class SpeakerStats:
    f0_median_hz: float
    f0_low_hz: float  # 5th percentile of voiced f0
    f0_high_hz: float  # 95th percentile
    spread_st: float  # robust standard deviation of f0 in semitones
    prominence_threshold_st: float


@dataclass(frozen=True, eq=False)
class Analysis:
    path: str
    duration_s: float
    sample_rate_hz: int
    pitch: PitchTrack
    contour: Contour
    extrema: tuple[Extremum, ...]
    loudness: Loudness
    pauses: tuple[Pause, ...]
    phones: tuple[Interval, ...]
    words: tuple[Interval, ...]
    speaker: SpeakerStats
    phone_source: Literal["recognize", "words", "align", "textgrid", "spectral"]
    warnings: tuple[str, ...] = ()
    brightness: np.ndarray | None = field(default=None, repr=False)  # (n_frames,), 0..1
    # (n_frames,): how activated the voice sounds against the speaker's own baseline (0)
    arousal: np.ndarray | None = field(default=None, repr=False)

    @property
    def n_frames(self) -> int:
        return len(self.pitch.f0_hz)

    @cached_property
    def phone_boundaries_s(self) -> list[float]:
        """Sorted unique times where one phone (or silence) ends and the next begins."""
        edges = np.array([(p.start_s, p.end_s) for p in self.phones], dtype=float)
        return np.unique(np.round(edges, 6)).tolist()

    @cached_property
    def speech_span_s(self) -> tuple[float, float] | None:
        """From the first word's start to the last word's end, or None if nothing is said:
        several rules and measures treat what lies outside it as listening."""
        spoken = [p for p in self.phones if p.label != SILENCE]
        return (spoken[0].start_s, spoken[-1].end_s) if spoken else None
