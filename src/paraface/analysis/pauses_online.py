"""Silent and filled pauses as the audio arrives: the live twins of
:func:`paraface.analysis.pauses.silent_pauses` and :func:`~paraface.analysis.pauses.filled_pauses`.

Offline a pause is known whole. Live its start is told once the quiet has lasted the
look-ahead, or ``stream.pause_told_s`` where that is longer (what blinks there; where
breath is heard, once the stretch is a pause), its
being a pause once it holds ``pauses.min_silence_s`` of silence or ``pauses.breath_min_s``
of breath (the offline rule, :func:`~paraface.analysis.pauses.pause_rule`), and its end
when ``pauses.min_speech_s`` of speech has been heard (a click inside quiet is quiet, a
stop's release between silence and breath is speech, as offline). A filled pause is the
offline rule frame by frame: voiced, audible, f0 and spectrum steady; it begins once the
steady run reaches ``pauses.filled_min_s`` within ``filled_max_f0_range_st``, and ends with
the run."""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass
from enum import Enum

import numpy as np

from paraface.analysis.model import FRAME_PERIOD_S
from paraface.analysis.online import OnlineAnalysis
from paraface.analysis.pauses import pause_rule
from paraface.profile import PauseParams

KEEP_PAUSES = 2048  # the newest pauses kept for inspection: memory stays flat


@dataclass(frozen=True)
class QuietState:
    """Where the voice stands at one frame."""

    quiet_s: float  # how long the current quiet has lasted (0 in speech)
    heard_speech: bool  # any speech yet (quiet before the first word is no pause)
    resumed: bool = False  # speech has just come back after quiet
    pause_from_s: float | None = None  # a pause has just been heard to begin, there
    resumed_after_s: float = 0.0  # when it has come back: how long the quiet lasted
    quiet_from_s: float = 0.0  # where the current quiet began (clicks inside it included)


class OnlinePauses:
    def __init__(self, analysis: OnlineAnalysis) -> None:
        self.analysis = analysis
        pp = analysis.profile.pauses
        self._min_speech = max(1, round(pp.min_speech_s / FRAME_PERIOD_S))
        told = round(analysis.profile.stream.pause_told_s / FRAME_PERIOD_S)
        self._told = max(analysis.lookahead, told)  # quiet frames before a pause is told
        self._speech_run = self._quiet_run = 0
        self._run = _Stretch(pp)  # the stretch without speech now heard
        self._speech_after_breath = False  # the frame before the current speech was breath
        self._announced = False  # its start has been told (pause_from_s)
        self._heard_speech = False
        self.pauses: deque[tuple[float, float | None]] = deque(maxlen=KEEP_PAUSES)
        self.count = 0  # all pauses, also those no longer kept
        self._quiet_from = 0.0

    def step(self, i: int) -> QuietState:
        now = i * FRAME_PERIOD_S
        resumed, pause_from, after = False, None, 0.0
        breath = self.analysis.is_breath(i)
        if self.analysis.is_speech(i) and not breath:
            if self._speech_run == 0:
                self._speech_after_breath = self._run.last_breath
            self._speech_run += 1
            if self._speech_run >= self._min_speech:
                resumed = self._quiet_run > 0
                after = self._quiet_run * FRAME_PERIOD_S
                self._end_stretch(now - (self._speech_run - 1) * FRAME_PERIOD_S)
                self._heard_speech = True
        else:
            if 0 < self._speech_run < self._min_speech and self._quiet_run:
                if breath == self._speech_after_breath:  # a click inside quiet or breath
                    self._quiet_run += self._speech_run
                    self._run.add_silence(self._speech_run)
                else:  # a stop's release: speech, which splits the quiet
                    self._end_stretch(now - self._speech_run * FRAME_PERIOD_S)
            self._speech_run = 0
            self._quiet_run += 1
            if breath:
                self._run.add_breath()
            else:
                self._run.add_silence(1)
            start = now - (self._quiet_run - 1) * FRAME_PERIOD_S
            if self._quiet_run == 1:  # the stretch begins (a click folded in later moves it not)
                self._quiet_from = now
            if self._heard_speech and not self._announced:
                breathing = self._run.breath_frames > 0
                ahead = self._quiet_run >= self._told and not breathing
                if ahead or (breathing and self._run.is_pause()):
                    pause_from, self._announced = start, True
            if self._heard_speech and not self._run.counted and self._run.is_pause():
                self._run.counted = True
                self.pauses.append((start, None))
                self.count += 1
        quiet_s = self._quiet_run * FRAME_PERIOD_S
        return QuietState(quiet_s, self._heard_speech, resumed, pause_from, after, self._quiet_from)

    def _end_stretch(self, speech_from_s: float) -> None:
        """Speech is back from ``speech_from_s``: the open pause ends there."""
        if self.pauses and self.pauses[-1][1] is None:
            self.pauses[-1] = (self.pauses[-1][0], speech_from_s)
        self._quiet_run = 0
        self._run = _Stretch(self.analysis.profile.pauses)
        self._announced = False


class _Stretch:
    """What :func:`paraface.analysis.pauses.is_pause` reads of a stretch, kept as it grows."""

    def __init__(self, params: PauseParams) -> None:
        self._params = params
        self._silence_run = self._longest_silence = 0
        self.breath_frames = 0  # so far
        self.last_breath = False  # the newest frame was breath
        self.counted = False  # it is a pause and has been counted

    def add_silence(self, frames: int) -> None:
        self._silence_run += frames
        self._longest_silence = max(self._longest_silence, self._silence_run)
        self.last_breath = False

    def add_breath(self) -> None:
        self._silence_run = 0
        self.breath_frames += 1
        self.last_breath = True

    def is_pause(self) -> bool:
        return pause_rule(self._longest_silence, self.breath_frames, self._params)


class Filled(Enum):
    BEGINS = "begins"
    ENDS = "ends"


class OnlineFilledPauses:
    def __init__(self, analysis: OnlineAnalysis) -> None:
        self.analysis = analysis
        pp = analysis.profile.pauses
        self._half = max(1, round(pp.filled_stability_window_s / 2 / FRAME_PERIOD_S))
        self._min_frames = round(pp.filled_min_s / FRAME_PERIOD_S)
        self._run = (0, np.inf, -np.inf)  # the steady run: frames, lowest, highest st
        self._open = False

    def step(self, d: int) -> Filled | None:
        """Frame ``d``, whose neighbours within the stability window have been heard."""
        pp, h, a = self.analysis.profile.pauses, self._half, self.analysis
        st = a.semitones(d - h, d + h + 1) if d >= h else np.full(2 * h + 1, np.nan)
        slope = abs(st[2 * h] - st[0]) / (2 * h * FRAME_PERIOD_S)  # NaN where unvoiced
        change = float(np.mean(np.abs(a.mel_db(d + h) - a.mel_db(d - h))))
        steady = (
            a.is_speech(d)
            and not np.isnan(st[h])
            and slope <= pp.filled_max_f0_slope_st_per_s
            and change <= pp.filled_max_spectral_change_db
        )
        if not steady:
            self._run = (0, np.inf, -np.inf)
            ended, self._open = self._open, False
            return Filled.ENDS if ended else None
        frames, low, high = self._run
        self._run = frames + 1, min(low, float(st[h])), max(high, float(st[h]))
        held = self._run[0] == self._min_frames
        if held and self._run[2] - self._run[1] <= pp.filled_max_f0_range_st:
            self._open = True
            return Filled.BEGINS
        return None
