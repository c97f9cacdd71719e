"""The analysis of :mod:`paraface.analysis` over audio that arrives in blocks: frame power
and log-mel spectrum, RAPT pitch, the speech levels and the speaker's pitch range, each
kept for a bounded history.

Every 10 ms frame gets its power as soon as its window is complete (the offline frames'
Hann window and high-pass, with the filter state carried across blocks). Every
``pitch_every_s`` RAPT re-tracks the newest ``pitch_window_s`` within the speaker range
learned so far; frames older than ``settled_s`` keep their last estimate. A frame is
*decidable* once the look-ahead after it has been tracked: the online deciders (accents,
filled pauses) see each frame once, with that much of the future."""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np

from paraface.analysis.brightness import brightness_stats, mel_brightness
from paraface.analysis.contour import speaker_stats
from paraface.analysis.framelog import FrameLog
from paraface.analysis.frames import mel_matrix
from paraface.analysis.model import FRAME_PERIOD_S, PitchTrack, SpeakerStats, voiced_st
from paraface.analysis.pauses import SpeechLevels, breath_like, speech_levels
from paraface.analysis.pitch import level_gain, rapt, remove_octave_jumps, trim_voicing_edges
from paraface.audio import ANALYSIS_RATE_HZ, Signal
from paraface.filters import butter_highpass, rest_state, sosfilt
from paraface.profile import Profile

HOP = round(FRAME_PERIOD_S * ANALYSIS_RATE_HZ)
MIN_VOICED_FOR_RANGE = 100  # 1 s of voicing before the speaker's own pitch range is used
MEL_FRAMES = 64  # log-mel frames kept: more than the look-ahead plus the stability window
HIGH_PASS_HZ = 60.0  # as the offline frames: rumble below the voice is not speech


@dataclass(frozen=True)
class Step:
    """One new analysis frame, and the frames that became decidable with it."""

    frame: int
    decidable: range


class OnlineAnalysis:
    """Feed blocks of mono audio at 16 kHz to :meth:`push`; read the frames it yields."""

    def __init__(self, profile: Profile) -> None:
        self.profile = profile
        p = profile.stream
        self._pitch_every = max(1, round(p.pitch_every_s / FRAME_PERIOD_S))
        self._adapt_every = max(1, round(p.adapt_every_s / FRAME_PERIOD_S))
        self.lookahead = round(p.lookahead_s / FRAME_PERIOD_S)
        self._next_adapt = 0
        self._sos = butter_highpass(4, HIGH_PASS_HZ, ANALYSIS_RATE_HZ)
        self._zi = rest_state(self._sos)
        self._win = round(profile.loudness.window_s * ANALYSIS_RATE_HZ)
        self._window = np.hanning(self._win)
        self._norm = 1.0 / float(np.sum(self._window**2))
        self._keep_audio = round(p.pitch_window_s * ANALYSIS_RATE_HZ) + self._win + 4 * HOP
        self._raw = np.zeros(0)
        self._filtered = np.zeros(self._win // 2)  # the offline frames' leading zero padding
        self._raw_start = 0  # absolute sample index of _raw[0]
        self._filtered_start = -(self._win // 2)
        self.samples = 0  # samples received
        self.frames = 0  # analysis frames with power
        keep = round(p.history_s / FRAME_PERIOD_S)
        self.power_db = FrameLog(keep, fill=-200.0)
        self.f0_hz = FrameLog(keep)
        self.brightness = FrameLog(keep)  # of the formant region (analysis.brightness)
        self.brightness_median, self.brightness_spread = brightness_stats(np.zeros(0))
        self.pitched = 0  # frames whose pitch has been estimated at least once
        self._decided = 0  # frames handed out as decidable
        self.threshold_db: float | None = None  # between pause and speech, once known
        self.floor_db = 0.0
        self.speech_db = 0.0
        self._range = (profile.pitch.search_floor_hz, profile.pitch.search_ceiling_hz)
        self.speaker: SpeakerStats = speaker_stats(
            PitchTrack(np.zeros(1), "rapt", 0.0, 0.0), profile.contour
        )
        n_fft = 1 << int(np.ceil(np.log2(self._win)))
        self._n_fft, self._mel_bank = n_fft, mel_matrix(n_fft, ANALYSIS_RATE_HZ)
        self._mel_db = np.zeros((MEL_FRAMES, self._mel_bank.shape[0]))

    def push(self, block: np.ndarray) -> Iterator[Step]:
        """Take the next samples (finite float); yield each analysis frame they complete."""
        filtered, self._zi = sosfilt(self._sos, block, self._zi)
        self._raw = np.concatenate((self._raw, block))
        self._filtered = np.concatenate((self._filtered, filtered))
        self.samples += block.size
        while self.frames * HOP - self._win // 2 + self._win <= self.samples:
            yield self._new_frame(self.frames)
        self._forget_audio()

    # ---- what the deciders read ------------------------------------------------------

    def is_speech(self, i: int) -> bool:
        """Frame ``i`` is above the pause threshold (never before the levels are known)."""
        return self.threshold_db is not None and self.power_db[i] >= self.threshold_db

    def is_breath(self, i: int) -> bool:
        """A recent frame ``i`` sounds like breath (the offline rule,
        :func:`paraface.analysis.pauses.breath_like`; never before the levels are known)."""
        if self.threshold_db is None:
            return False
        levels = SpeechLevels(self.floor_db, self.speech_db, self.threshold_db)
        return bool(
            breath_like(np.array([self.power_db[i]]), self.mel_db(i), levels, self.profile.pauses)[
                0
            ]
        )

    def mel_db(self, i: int) -> np.ndarray:
        """The log-mel spectrum of a recent frame (the newest ``MEL_FRAMES``)."""
        return self._mel_db[i % MEL_FRAMES]

    def semitones(self, a: int, b: int) -> np.ndarray:
        """Pitch of frames ``a .. b-1`` in semitones, NaN where unvoiced."""
        return voiced_st(self.f0_hz.span(a, b))

    def voiced_recently(self, frames: int) -> bool:
        """Any of the newest tracked frames voiced (RAPT's newest frames lag and fade)."""
        return bool(np.any(self.f0_hz.span(max(0, self.pitched - frames), self.pitched) > 0))

    def loudness(self, hold_s: float, until: int | None = None) -> float:
        """Relative loudness 0..1: the peak level of the ``hold_s`` before frame ``until``
        (the newest by default) below the speaker's speech level, over the profile's
        dynamic range. Offline the loudness is a curve through the level's maxima, so it
        stays up through short pauses; a peak hold does the same live."""
        if self.threshold_db is None:
            return 1.0
        hold = round(hold_s / FRAME_PERIOD_S)
        end = self.frames if until is None else max(1, min(until, self.frames))
        peak = float(np.max(self.power_db.span(max(0, end - hold), end)))
        span = self.profile.loudness.dynamic_range_db
        return float(np.clip(1.0 - (self.speech_db - peak) / span, 0.0, 1.0))

    # ---- per frame -------------------------------------------------------------------

    def _new_frame(self, i: int) -> Step:
        lo = i * HOP - self._win // 2 - self._filtered_start
        seg = self._filtered[lo : lo + self._win] * self._window
        power = float(np.dot(seg, seg)) * self._norm
        self.power_db[i] = max(10.0 * np.log10(power + 1e-20), -200.0)
        spectrum = np.abs(np.fft.rfft(seg, self._n_fft)) ** 2
        self._mel_db[i % MEL_FRAMES] = 10.0 * np.log10(self._mel_bank @ spectrum + 1e-12)
        self.brightness[i] = float(mel_brightness(self._mel_db[i % MEL_FRAMES])[0])
        self.frames = i + 1
        decidable = range(0)
        pitch_now = i % self._pitch_every == 0
        if pitch_now:
            self._track(i)
            last = self.pitched - self.lookahead  # frames whose look-ahead has been heard
            if last > self._decided:
                decidable, self._decided = range(self._decided, last), last
        # adapt in a frame without RAPT where there is one, so the heaviest steps never add up
        if i >= self._next_adapt and (not pitch_now or self._pitch_every == 1):
            self._levels()
            self._learn_range(i)
            self._next_adapt = i + self._adapt_every
        return Step(i, decidable)

    def _forget_audio(self) -> None:
        extra = len(self._raw) - self._keep_audio
        if extra > 0:
            self._raw, self._raw_start = self._raw[extra:], self._raw_start + extra
        extra = len(self._filtered) - self._keep_audio
        if extra > 0:
            self._filtered = self._filtered[extra:]
            self._filtered_start += extra

    def _levels(self) -> None:
        """Noise floor, speech level and the pause threshold over the history, by the offline
        rule (:func:`paraface.analysis.pauses.speech_levels`)."""
        if self.frames * FRAME_PERIOD_S < self.profile.stream.min_history_s:
            return
        power = self.power_db.span(max(0, self.frames - self.power_db.keep), self.frames)
        levels = speech_levels(power, self.profile.pauses)
        if levels is None:
            self.threshold_db = None
            return
        self.floor_db, self.speech_db = levels.floor_db, levels.speech_db
        self.threshold_db = levels.threshold_db

    def _learn_range(self, newest: int) -> None:
        """The speaker's f0 range for RAPT (Hirst's quantiles, as in the offline second
        pass) and the speaker statistics (median, prominence threshold) over the history."""
        pp = self.profile.pitch
        first = max(0, newest - self.f0_hz.keep)
        history = self.f0_hz.span(first, newest)
        bright = self.brightness.span(first, newest)[history > 0]
        self.brightness_median, self.brightness_spread = brightness_stats(bright)
        voiced = history[history > 0]
        if voiced.size < MIN_VOICED_FOR_RANGE:
            return
        low, high = np.quantile(voiced, [pp.floor_quantile, pp.ceiling_quantile])
        floor = max(pp.search_floor_hz, pp.floor_factor * float(low))
        ceiling = min(pp.search_ceiling_hz, pp.ceiling_factor * float(high))
        self._range = (floor, ceiling)
        self.speaker = speaker_stats(
            PitchTrack(voiced, "rapt", floor, ceiling), self.profile.contour
        )

    def _track(self, newest: int) -> None:
        """RAPT over the newest audio within the speaker's range so far, octave jumps and
        voicing edges cleaned the offline way."""
        p, pp = self.profile.stream, self.profile.pitch
        span = round(p.pitch_window_s / FRAME_PERIOD_S)
        first = max(0, newest + 1 - span, -(-self._raw_start // HOP))
        samples = self._raw[first * HOP - self._raw_start : (newest + 1) * HOP - self._raw_start]
        if samples.size < 4 * HOP:
            return
        settled = newest + 1 - round(p.settled_s / FRAME_PERIOD_S)
        keep_from = max(first, min(self.pitched, settled))  # never-tracked frames, or unsettled
        if self.at_floor(keep_from, newest + 1):
            f0 = np.zeros(newest + 1 - first)
        else:
            floor, ceiling = self._range
            gain = level_gain(self.speech_db) if self.threshold_db is not None else 1.0
            signal = Signal((samples * gain).astype(np.float32), ANALYSIS_RATE_HZ, "<stream>", 0, 1)
            f0 = rapt(signal, floor, ceiling)[: newest + 1 - first]
            f0 = trim_voicing_edges(remove_octave_jumps(f0, pp), pp.edge_max_step_st)
        for j in range(keep_from, first + len(f0)):
            self.f0_hz[j] = f0[j - first]
        self.pitched = max(self.pitched, first + len(f0))

    def at_floor(self, a: int, b: int) -> bool:
        """Frames ``a .. b-1`` are at the noise floor (within the pause rule's least margin
        above it, below the pause threshold) and those tracked before were unvoiced: the
        room, not a voice, so RAPT is not run and a silent microphone costs little (a live
        source is silent most of the time). Quiet voiced speech stands further out of the
        floor and is tracked; offline, no accent is taken within 10 dB of the floor."""
        if self.threshold_db is None:
            return False
        margin = self.profile.pauses.threshold_min_above_floor_db
        limit = min(self.threshold_db, self.floor_db + margin)
        quiet = self.power_db.span(a, b) < limit
        return bool(np.all(quiet) and not np.any(self.f0_hz.span(a, min(b, self.pitched)) > 0))


def nan_moving_mean(x: np.ndarray, half: int) -> np.ndarray:
    """Mean of the voiced values within ``half`` frames; NaN where the frame is unvoiced."""
    valid = ~np.isnan(x)
    filled = np.where(valid, x, 0.0)
    kernel = np.ones(2 * half + 1)
    total = np.convolve(filled, kernel)[half : half + len(x)]  # centred, any length
    count = np.convolve(valid.astype(float), kernel)[half : half + len(x)]
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(valid, total / np.maximum(count, 1.0), np.nan)
