"""The incremental pipeline: audio blocks in, behaviours and animation frames out.

Every 10 ms frame gets its power as soon as its window is complete (the offline frames'
Hann window and high-pass, with the filter state carried across blocks). Every
``pitch_every_frames`` frames RAPT re-tracks the newest ``pitch_window_s`` within the
speaker range learned so far; frames older than ``settled_s`` keep their last estimate.
Decisions wait ``lookahead_s`` for what follows:

- an accent is a maximum of the smoothed semitone track that rose more than the speaker's
  prominence threshold from the lowest point since the last accent of its voiced stretch,
  and whose following drop (``drop_fraction`` of the threshold) or end of voicing is seen
  within the look-ahead. It starts a nod at once; the nod relaxes when the pitch has fallen
  by the threshold or the stretch ends (the offline rule's "next prominent minimum").
- quiet after speech that lasts the look-ahead starts a blink (the offline rule blinks at
  the start of each pause); a pause is reported when the quiet lasts ``min_silence_s``.
- involuntary blinks fill gaps longer than ``max_interval_s`` at irregular times.
- the jaw follows the energy, the spectral fallback's rule per frame.

Frames are sampled with the offline :func:`paraface.synthesis.layers.compose` from the
behaviours still active, so shapes, layers and overrides are those of the offline curves.
"""

from __future__ import annotations

import dataclasses
from collections import Counter, deque
from dataclasses import dataclass

import numpy as np
from scipy.signal import butter, sosfilt

from paraface.analysis.contour import speaker_stats
from paraface.analysis.frames import mel_matrix
from paraface.analysis.model import FRAME_PERIOD_S, PitchTrack, voiced_st
from paraface.analysis.pauses import speech_levels
from paraface.analysis.pitch import rapt, remove_octave_jumps, trim_voicing_edges
from paraface.audio import ANALYSIS_RATE_HZ, Signal
from paraface.behavior.accents import AccentTiming
from paraface.behavior.blinks import blink
from paraface.behavior.brows import brow_targets
from paraface.behavior.model import Behavior
from paraface.behavior.question import question_behaviors
from paraface.behavior.timing import size_fraction
from paraface.profile import Profile
from paraface.stream.rules import OnlineRules
from paraface.synthesis.intensity import scale_at_levels
from paraface.synthesis.layers import compose
from paraface.synthesis.shapes import still_needed

HOP = round(FRAME_PERIOD_S * ANALYSIS_RATE_HZ)
_MIN_VOICED_FOR_RANGE = 100  # 1 s of voicing before the speaker's own pitch range is used
_OPEN_RANGE_DB = 24.0  # as the spectral fallback: closure 24 dB below speech, loudest vowel
_CLOSURE_DB = 18.0
_MEL_FRAMES = 64  # more than the look-ahead plus the stability window, in frames
_KEEP_DECIDED = 2048  # behaviours (and pauses) kept for inspection: memory stays flat


@dataclass(frozen=True)
class Frame:
    """One output frame: its index at the output rate, its stream time, every channel."""

    index: int
    time_s: float
    channels: dict[str, float]


class _Log:
    """Per-frame values by absolute frame index, keeping only the newest ``keep`` frames."""

    def __init__(self, keep: int, fill: float = 0.0) -> None:
        self.keep, self.fill = keep, fill
        self.base = 0
        self.values = np.full(2 * keep, fill)

    def __getitem__(self, i: int) -> float:
        """Frame ``i``, which must still be kept."""
        return self.values[i - self.base]

    def __setitem__(self, i: int, value: float) -> None:
        if i - self.base >= len(self.values):
            shift = i - self.base - self.keep + 1
            self.values = np.concatenate((self.values[shift:], np.full(shift, self.fill)))
            self.base += shift
        self.values[i - self.base] = value

    def span(self, a: int, b: int) -> np.ndarray:
        """Frames ``a .. b-1`` (the fill value where forgotten or not yet set)."""
        lo, hi = a - self.base, b - self.base
        out = np.full(b - a, self.fill)
        src_lo, src_hi = max(lo, 0), min(hi, len(self.values))
        if src_hi > src_lo:
            out[src_lo - lo : src_hi - lo] = self.values[src_lo:src_hi]
        return out


class StreamEngine:
    """Feed blocks of mono float32 audio at 16 kHz with :meth:`push`; get frames back."""

    def __init__(self, profile: Profile, *, seed: int = 0) -> None:
        self.profile, self.params = profile, profile.stream
        p = self.params
        self._pitch_every = max(1, round(p.pitch_every_s / FRAME_PERIOD_S))
        self._adapt_every = max(1, round(p.adapt_every_s / FRAME_PERIOD_S))
        self._smooth = round(p.smooth_half_s / FRAME_PERIOD_S)
        self._end_quiet = max(1, round(p.end_quiet_s / FRAME_PERIOD_S))
        self._next_adapt = 0
        self._rng, rules_rng = np.random.default_rng(seed).spawn(2)
        self._sos = butter(4, 60.0, btype="highpass", fs=ANALYSIS_RATE_HZ, output="sos")
        self._zi = np.zeros((self._sos.shape[0], 2))
        self._win = round(profile.loudness.window_s * ANALYSIS_RATE_HZ)
        self._window = np.hanning(self._win)
        self._norm = 1.0 / float(np.sum(self._window**2))
        keep_audio = round(p.pitch_window_s * ANALYSIS_RATE_HZ) + self._win + 4 * HOP
        self._keep_audio = keep_audio
        self._raw = np.zeros(0)
        self._filtered = np.zeros(self._win // 2)  # the offline frames' leading zero padding
        self._raw_start = 0  # absolute sample index of _raw[0]
        self._filtered_start = -(self._win // 2)
        self._samples = 0  # samples received
        self._frames = 0  # analysis frames with power
        self._now = 0.0  # stream time of the frame being analysed: what is decided starts here
        keep = round(p.history_s / FRAME_PERIOD_S)
        self._power = _Log(keep, fill=-200.0)
        self._f0 = _Log(keep)
        self._pitched = 0  # frames whose pitch has been estimated at least once
        self._decided = 0  # frames the accent rule has looked at
        self._la = round(p.lookahead_s / FRAME_PERIOD_S)
        self._threshold_db: float | None = None
        self._floor_db = 0.0
        self._speech_db = 0.0
        self._range = (profile.pitch.search_floor_hz, profile.pitch.search_ceiling_hz)
        self._speaker = speaker_stats(PitchTrack(np.zeros(1), "rapt", 0.0, 0.0), profile.contour)
        # accent state, over the decided frames
        self._run_min: float | None = None
        self._last_peak = np.nan
        self._gap = 0
        self._open_accent: list[tuple[Behavior, float]] = []  # (behaviour, its return_s)
        # pause state, over the newest frames
        self._speech_run = self._quiet_run = 0
        self._heard_speech = False
        self._last_blink = -float(
            self._rng.uniform(
                0.0, profile.blinks.max_interval_s - profile.blinks.involuntary_min_interval_s
            )
        )
        self._next_involuntary = self._draw_interval()
        self._jaw = 0.0
        self._jaw_log = _Log(keep)
        # filled pauses: the offline frames' log-mel spectrum, kept for the newest frames
        n_fft = 1 << int(np.ceil(np.log2(self._win)))
        self._n_fft, self._mel_bank = n_fft, mel_matrix(n_fft, ANALYSIS_RATE_HZ)
        self._mel_db = np.zeros((_MEL_FRAMES, self._mel_bank.shape[0]))
        self._steady_half = max(
            1, round(profile.pauses.filled_stability_window_s / 2 / FRAME_PERIOD_S)
        )
        self._steady = (0, np.inf, -np.inf)  # the steady run: frames, lowest, highest st
        self._filled_open = False
        self._active: list[Behavior] = []
        self._out_index = 0
        self.nonfinite_blocks = 0  # blocks with NaN or inf samples, taken as silence
        # the newest behaviours decided, in order, and the stream time of the audio behind
        # each; the newest pauses (start, end or None while open). Bounded, so an hour of
        # streaming keeps its memory; the summary counts everything.
        self.behaviors: deque[Behavior] = deque(maxlen=_KEEP_DECIDED)
        self.causes: deque[float] = deque(maxlen=_KEEP_DECIDED)
        self.pauses: deque[tuple[float, float | None]] = deque(maxlen=_KEEP_DECIDED)
        self._counts: Counter[tuple[str, str]] = Counter()
        self._pause_count = 0
        self._rules = OnlineRules(
            profile, rules_rng, lambda b, cause_s: self._schedule(b, cause_s=cause_s), self._replace
        )

    # ---- input -----------------------------------------------------------------------

    def push(self, block: np.ndarray) -> list[Frame]:
        """Take the next samples; return the output frames that became complete."""
        block = np.asarray(block, dtype=np.float64).ravel()
        if block.size == 0:
            return []
        if not np.all(np.isfinite(block)):  # a broken block is not audio: never let it out
            self.nonfinite_blocks += 1
            block = np.zeros_like(block)
        filtered, self._zi = sosfilt(self._sos, block, zi=self._zi)
        self._raw = np.concatenate((self._raw, block))
        self._filtered = np.concatenate((self._filtered, filtered))
        self._samples += block.size
        while self._frame_ready(self._frames):
            self._new_frame(self._frames)
            self._frames += 1
        self._forget_audio()
        return self._render()

    def _frame_ready(self, i: int) -> bool:
        return i * HOP - self._win // 2 + self._win <= self._samples

    def _forget_audio(self) -> None:
        extra = len(self._raw) - self._keep_audio
        if extra > 0:
            self._raw, self._raw_start = self._raw[extra:], self._raw_start + extra
        extra = len(self._filtered) - self._keep_audio
        if extra > 0:
            self._filtered = self._filtered[extra:]
            self._filtered_start += extra

    # ---- per frame -------------------------------------------------------------------

    def _new_frame(self, i: int) -> None:
        self._now = i * FRAME_PERIOD_S
        lo = i * HOP - self._win // 2 - self._filtered_start
        seg = self._filtered[lo : lo + self._win] * self._window
        power = float(np.dot(seg, seg)) * self._norm
        self._power[i] = max(10.0 * np.log10(power + 1e-20), -200.0)
        spectrum = np.abs(np.fft.rfft(seg, self._n_fft)) ** 2
        self._mel_db[i % _MEL_FRAMES] = 10.0 * np.log10(self._mel_bank @ spectrum + 1e-12)
        pitch_now = i % self._pitch_every == 0
        if pitch_now:
            self._track(i)
            self._decide_accents()
        # adapt in a frame without RAPT where there is one, so the heaviest steps never add up
        if i >= self._next_adapt and (not pitch_now or self._pitch_every == 1):
            self._levels()
            self._learn_range(i)
            self._next_adapt = i + self._adapt_every
        self._pauses_and_blinks(i)
        self._mouth(i)

    def _levels(self) -> None:
        """Noise floor, speech level and the pause threshold over the history, by the offline
        rule (:func:`paraface.analysis.pauses.speech_levels`)."""
        if self._frames * FRAME_PERIOD_S < self.params.min_history_s:
            return
        power = self._power.span(max(0, self._frames - self._power.keep), self._frames)
        levels = speech_levels(power, self.profile.pauses)
        if levels is None:
            self._threshold_db = None
            return
        self._floor_db, self._speech_db = levels.floor_db, levels.speech_db
        self._threshold_db = levels.threshold_db

    def _learn_range(self, newest: int) -> None:
        """The speaker's f0 range for RAPT (Hirst's quantiles, as in the offline second
        pass) and the speaker statistics (median, prominence threshold) over the history."""
        pp = self.profile.pitch
        history = self._f0.span(max(0, newest - self._f0.keep), newest)
        voiced = history[history > 0]
        if voiced.size < _MIN_VOICED_FOR_RANGE:
            return
        low, high = np.quantile(voiced, [pp.floor_quantile, pp.ceiling_quantile])
        floor = max(pp.search_floor_hz, pp.floor_factor * float(low))
        ceiling = min(pp.search_ceiling_hz, pp.ceiling_factor * float(high))
        self._range = (floor, ceiling)
        self._speaker = speaker_stats(
            PitchTrack(voiced, "rapt", floor, ceiling), self.profile.contour
        )

    def _track(self, newest: int) -> None:
        """RAPT over the newest audio within the speaker's range so far, octave jumps and
        voicing edges cleaned the offline way."""
        p, pp = self.params, self.profile.pitch
        span = round(p.pitch_window_s / FRAME_PERIOD_S)
        first = max(0, newest + 1 - span, -(-self._raw_start // HOP))
        samples = self._raw[first * HOP - self._raw_start : (newest + 1) * HOP - self._raw_start]
        if samples.size < 4 * HOP:
            return
        settled = newest + 1 - round(p.settled_s / FRAME_PERIOD_S)
        keep_from = max(first, min(self._pitched, settled))  # never-tracked frames, or unsettled
        if self._silent(keep_from, newest + 1):
            f0 = np.zeros(newest + 1 - first)
        else:
            floor, ceiling = self._range
            signal = Signal(samples.astype(np.float32), ANALYSIS_RATE_HZ, "<stream>", 0, 1)
            f0 = rapt(signal, floor, ceiling)[: newest + 1 - first]
            f0 = trim_voicing_edges(remove_octave_jumps(f0, pp), pp.edge_max_step_st)
        for j in range(keep_from, first + len(f0)):
            self._f0[j] = f0[j - first]
        self._pitched = max(self._pitched, first + len(f0))

    def _silent(self, a: int, b: int) -> bool:
        """Frames ``a .. b-1`` are at the noise floor (within the pause rule's least margin
        above it, below the pause threshold) and those tracked before were unvoiced: the
        room, not a voice, so RAPT is not run and a silent microphone costs little (a live
        source is silent most of the time). Quiet voiced speech stands further out of the
        floor and is tracked; offline, no accent is taken within 10 dB of the floor."""
        if self._threshold_db is None:
            return False
        margin = self.profile.pauses.threshold_min_above_floor_db
        limit = min(self._threshold_db, self._floor_db + margin)
        quiet = self._power.span(a, b) < limit
        return bool(np.all(quiet) and not np.any(self._f0.span(a, min(b, self._pitched)) > 0))

    # ---- accents -> nods -------------------------------------------------------------

    def _decide_accents(self) -> None:
        s = self._smooth
        last = self._pitched - self._la  # frames whose look-ahead has been heard
        if last <= self._decided:
            return
        a = max(0, self._decided - 4 - s)
        raw = self._f0.span(a, self._pitched)
        st = voiced_st(raw)
        smooth = _nan_moving_mean(st, s)
        for d in range(self._decided, last):
            self._accent_step(d, smooth, st, d - a, raw[d - a])
            self._filled_step(d, st, d - a)
        self._decided = last

    def _filled_step(self, d: int, st: np.ndarray, k: int) -> None:
        """The offline rule (:func:`paraface.analysis.pauses.filled_pauses`) on frame ``d``,
        whose neighbours within the stability window have been heard: voiced, not quiet,
        f0 and spectrum steady. A steady run that reaches ``pauses.filled_min_s`` within
        ``filled_max_f0_range_st`` starts word search; the run's end ends it."""
        pp, h = self.profile.pauses, self._steady_half
        threshold = self._threshold_db
        audible = threshold is not None and self._power[d] >= threshold
        slope = abs(st[k + h] - st[k - h]) / (2 * h * FRAME_PERIOD_S)  # NaN where unvoiced
        change = float(
            np.mean(
                np.abs(self._mel_db[(d + h) % _MEL_FRAMES] - self._mel_db[(d - h) % _MEL_FRAMES])
            )
        )
        steady = (
            audible
            and not np.isnan(st[k])
            and slope <= pp.filled_max_f0_slope_st_per_s
            and change <= pp.filled_max_spectral_change_db
        )
        if not steady:
            if self._filled_open:
                self._rules.speech_resumed(self._now)
                self._filled_open = False
            self._steady = (0, np.inf, -np.inf)
            return
        frames, low, high = self._steady
        self._steady = frames + 1, min(low, float(st[k])), max(high, float(st[k]))
        held = self._steady[0] == round(pp.filled_min_s / FRAME_PERIOD_S)
        if held and self._steady[2] - self._steady[1] <= pp.filled_max_f0_range_st:
            self._filled_open = True
            self._rules.filled_pause(self._now, cause_s=d * FRAME_PERIOD_S)

    def _accent_step(
        self, d: int, smooth: np.ndarray, st: np.ndarray, k: int, f0_hz: float
    ) -> None:
        """Peaks are found on the smoothed track; rises and drops are measured on the raw
        one, as the offline prominence is."""
        p = self.params
        threshold = self._speaker.prominence_threshold_st
        value = smooth[k]
        if np.isnan(value):
            self._gap += 1
            if self._gap * FRAME_PERIOD_S > self.profile.contour.max_gap_s:
                self._relax_accent()
                self._run_min, self._last_peak = None, np.nan
            return
        self._gap = 0
        if self._run_min is None:
            self._run_min = value if np.isnan(st[k]) else st[k]
        if value <= self._last_peak - threshold:
            self._relax_accent()
        ahead = smooth[k + 1 : k + 1 + self._la - self._smooth]  # these have heard all
        before = smooth[max(0, k - 3) : k]
        is_peak = (
            np.all(~(before > value))
            and np.all(~(ahead > value))
            and not (ahead.size and ahead[0] == value)
        )
        here = st[k]
        if not is_peak:
            self._run_min = min(self._run_min, here) if not np.isnan(here) else self._run_min
            return
        s = self._smooth
        top = float(np.nanmax(st[max(0, k - s) : k + s + 1]))
        rise = top - self._run_min
        drop = value - np.nanmin(ahead) if np.any(~np.isnan(ahead)) else 0.0
        q = self._end_quiet
        ends = ahead.size >= q and np.all(np.isnan(ahead[-q:]))
        if rise > threshold and (drop >= p.drop_fraction * threshold or ends):
            self._accent(d, f0_hz, rise)
            self._last_peak = top
            self._run_min = top

    def _accent(self, frame: int, f0_hz: float, rise_st: float) -> None:
        """A nod and a brow raise for the accent (each only if it rose at least its section's
        ``min_prominence_st``), sized by the offline rules from its height above the median."""
        median = self._speaker.f0_median_hz
        height = 12.0 * np.log2(f0_hz / median) if median > 0 and f0_hz > 0 else 0.0
        self._relax_accent()
        head, brows = self.profile.head, self.profile.brows
        if rise_st >= head.min_prominence_st:
            degrees = head.max_nod_deg * size_fraction(
                height, head.full_scale_st, head.min_fraction
            )
            self._rise(frame, "head_nod", degrees, {"head_pitch": degrees}, head)
        if rise_st >= brows.min_prominence_st:
            targets = brow_targets(height, brows)
            self._rise(frame, "brow_raise", targets["brow_raise_left"], targets, brows)

    def _rise(
        self,
        frame: int,
        kind: str,
        amplitude: float,
        targets: dict[str, float],
        timing: AccentTiming,
    ) -> None:
        """Up from now over ``min_rise_s``, held until the pitch falls (at most ``max_hold_s``)."""
        start = self._now
        stroke = start + timing.min_rise_s
        relax = stroke + timing.max_hold_s
        behavior = Behavior(
            kind=kind,
            cause="accent",
            start_s=start,
            stroke_s=stroke,
            relax_s=relax,
            end_s=relax + timing.return_s,
            amplitude=amplitude,
            targets=targets,
            pitch_related=True,
        )
        scheduled = self._schedule(behavior, cause_s=frame * FRAME_PERIOD_S)
        self._open_accent.append((scheduled, timing.return_s))

    def _relax_accent(self) -> None:
        """Bring the open nod and brows back from now on (their future sync points only)."""
        open_now, self._open_accent = self._open_accent, []
        for b, return_s in open_now:
            if b.relax_s > self._now:
                relax = max(self._now, b.stroke_s)
                self._replace(b, dataclasses.replace(b, relax_s=relax, end_s=relax + return_s))

    def nod_rising_until(self) -> float | None:
        """The stroke of a nod still rising now (a head turn waits for it), else None."""
        for b, _ in self._open_accent:
            if b.kind == "head_nod" and b.start_s <= self._now < b.stroke_s:
                return b.stroke_s
        return None

    def _replace(self, old: Behavior, new: Behavior) -> None:
        """A decided behaviour's future sync points move (a nod relaxing, thinking ending)."""
        self._active = [new if b is old else b for b in self._active]
        for k in range(len(self.behaviors) - 1, -1, -1):  # it was decided recently
            if self.behaviors[k] is old:
                self.behaviors[k] = new
                break

    # ---- pauses -> blinks ------------------------------------------------------------

    def _pauses_and_blinks(self, i: int) -> None:
        now = i * FRAME_PERIOD_S
        pp, bp = self.profile.pauses, self.profile.blinks
        threshold = self._threshold_db
        speech = threshold is not None and self._power[i] >= threshold
        min_speech = max(1, round(pp.min_speech_s / FRAME_PERIOD_S))
        if speech:
            self._speech_run += 1
            if self._speech_run >= min_speech:
                if self.pauses and self.pauses[-1][1] is None:
                    start = self.pauses[-1][0]
                    self.pauses[-1] = (start, now - (self._speech_run - 1) * FRAME_PERIOD_S)
                if self._quiet_run:
                    self._rules.speech_resumed(now)
                self._quiet_run = 0
                self._heard_speech = True
        else:
            if self._speech_run < min_speech and self._quiet_run:
                self._quiet_run += self._speech_run  # a click inside quiet is quiet
            self._speech_run = 0
            self._quiet_run += 1
            onset = self._heard_speech and self._quiet_run == self._la
            quiet_from = now - (self._la - 1) * FRAME_PERIOD_S
            if onset and now - self._last_blink >= bp.min_gap_s:
                self._blink(now, "pause", cause_s=quiet_from)
            if onset:
                self._question(now, quiet_from)
            if self._heard_speech and self._quiet_run == round(pp.min_silence_s / FRAME_PERIOD_S):
                self.pauses.append((now - (self._quiet_run - 1) * FRAME_PERIOD_S, None))
                self._pause_count += 1
        self._rules.frame(
            now, self._quiet_run * FRAME_PERIOD_S, self._heard_speech, self.nod_rising_until()
        )
        if now - self._last_blink >= self._next_involuntary:
            self._blink(now, "involuntary", cause_s=now)

    def _question(self, now: float, quiet_from: float) -> None:
        """Extension (offline :mod:`paraface.behavior.question`): speech that stopped on a
        terminal rise of ``question.min_rise_st`` within ``window_s`` raises the head and
        brings the gaze to the listener, and this pause gets no thinking (it is theirs).
        Live, the raise starts when the quiet is heard, and the pause cannot yet be known
        to last ``question.min_pause_s``."""
        q = self.profile.question
        end = round(quiet_from / FRAME_PERIOD_S)
        raw = self._f0.span(max(0, end - round(q.window_s / FRAME_PERIOD_S)), end)
        st = _nan_moving_mean(voiced_st(raw), self._smooth)
        voiced = st[~np.isnan(st)]
        if voiced.size < 2 * self._la or voiced[-1] - voiced.min() < q.min_rise_st:
            return
        for b in question_behaviors(now, now + self.profile.head.min_rise_s, q):
            self._schedule(b, cause_s=quiet_from)
        self._rules.question_asked()

    def _draw_interval(self) -> float:
        bp = self.profile.blinks
        return float(self._rng.uniform(bp.involuntary_min_interval_s, bp.max_interval_s))

    def _blink(self, now: float, cause: str, *, cause_s: float) -> None:
        self._last_blink = now
        self._next_involuntary = self._draw_interval()
        self._schedule(blink(now, cause, [], self.profile.blinks), cause_s=cause_s)

    # ---- energy lip sync -------------------------------------------------------------

    def _mouth(self, i: int) -> None:
        """The jaw opens with the level below the speaker's speech level, more when voiced
        (the rule of :mod:`paraface.behavior.acoustic_visemes`, per frame)."""
        target = 0.0
        power = self._power[i]
        if self._threshold_db is not None and power >= self._threshold_db:
            below = self._speech_db - power
            openness = float(np.clip(1.0 - below / _OPEN_RANGE_DB, 0.0, 1.0))
            recent = self._f0.span(max(0, self._pitched - 8), self._pitched)
            voiced = bool(np.any(recent > 0))  # the newest frames of RAPT lag and fade
            if below >= _CLOSURE_DB:
                target = 0.03
            elif voiced:
                target = 0.1 + 0.55 * openness**1.5
            else:
                target = 0.05 + 0.15 * openness
        p = self.params
        tau = p.mouth_attack_s if target > self._jaw else p.mouth_release_s
        self._jaw += (target - self._jaw) * (1.0 - np.exp(-FRAME_PERIOD_S / tau))
        self._jaw_log[i] = self._jaw

    # ---- output ----------------------------------------------------------------------

    def _schedule(self, behavior: Behavior, *, cause_s: float) -> Behavior:
        """Scale by the loudness now (the offline rule of paper 3.5, evaluated when the
        behaviour is decided) and start it; returns the behaviour as scheduled."""
        (behavior,) = scale_at_levels((behavior,), np.array([self._loudness()]), self.profile)
        self._active.append(behavior)
        self.behaviors.append(behavior)
        self.causes.append(cause_s)
        self._counts[behavior.kind, behavior.cause] += 1
        return behavior

    def _loudness(self) -> float:
        """Relative loudness 0..1: the peak level of the last ``loudness_hold_s`` below the
        speaker's speech level, over the profile's dynamic range. Offline the loudness is a
        curve through the level's maxima, so it stays up through short pauses; a peak hold
        does the same live."""
        if self._threshold_db is None:
            return 1.0
        hold = round(self.params.loudness_hold_s / FRAME_PERIOD_S)
        peak = float(np.max(self._power.span(max(0, self._frames - hold), self._frames)))
        span = self.profile.loudness.dynamic_range_db
        return float(np.clip(1.0 - (self._speech_db - peak) / span, 0.0, 1.0))

    def _render(self) -> list[Frame]:
        """Every output frame before the next analysis frame: whatever is decided from now on
        starts at that frame or later, so these are final. The jaw is the newest analysis
        frame's at or before each."""
        fps = self.params.fps
        end = int(np.ceil(self._frames * FRAME_PERIOD_S * fps - 1e-9))  # first not yet final
        if end <= self._out_index:
            return []
        indices = np.arange(self._out_index, end)
        times = indices / fps
        self._active = still_needed(self._active, float(times[0]))
        curves = compose(tuple(self._active), times, self.profile)
        frame_of = np.minimum(np.floor(times / FRAME_PERIOD_S + 1e-9).astype(int), self._frames - 1)
        jaw = self._jaw_log.span(int(frame_of[0]), int(frame_of[-1]) + 1)[frame_of - frame_of[0]]
        curves["jaw_open"] = np.clip(curves["jaw_open"] + jaw, 0.0, 1.0)
        self._out_index = end
        return [
            Frame(
                index=int(k),
                time_s=float(t),
                channels={c: float(v[j]) for c, v in curves.items()},
            )
            for j, (k, t) in enumerate(zip(indices, times, strict=True))
        ]

    def summary(self) -> dict[str, float | int]:
        kinds = self._counts
        return {
            "audio_s": round(self._samples / ANALYSIS_RATE_HZ, 3),
            "frames": self._out_index,
            "nods": kinds["head_nod", "accent"],
            "pause_blinks": kinds["blink", "pause"],
            "involuntary_blinks": kinds["blink", "involuntary"],
            "brow_raises": kinds["brow_raise", "accent"],
            "turns": kinds["head_turn", "random"] + kinds["head_tilt", "random"],
            "pauses": self._pause_count,
            "saccades": kinds["saccade", "random"],
            "thinking": kinds["thinking", "pause"],
            "filled_pauses": kinds["thinking", "filled_pause"],
            "questions": kinds["head_raise", "terminal_rise"],
            "moistenings": sum(n for (k, _), n in kinds.items() if k == "lip_moisten"),
            "nonfinite_blocks": self.nonfinite_blocks,
        }


def _nan_moving_mean(x: np.ndarray, half: int) -> np.ndarray:
    """Mean of the voiced values within ``half`` frames; NaN where the frame is unvoiced."""
    valid = ~np.isnan(x)
    filled = np.where(valid, x, 0.0)
    kernel = np.ones(2 * half + 1)
    total = np.convolve(filled, kernel, mode="same")
    count = np.convolve(valid.astype(float), kernel, mode="same")
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(valid, total / np.maximum(count, 1.0), np.nan)
