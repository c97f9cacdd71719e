"""The live dispatcher: audio blocks in, the online deciders called, frames out.

The analysis is :class:`paraface.analysis.online.OnlineAnalysis` with its accent and pause
deciders; every behaviour is decided by the online twin of its offline rule in
:mod:`paraface.behavior` and made by the same shape function. Frames are sampled with the
offline :func:`paraface.synthesis.layers.compose` from the behaviours still active, so
shapes, layers and overrides are those of the offline curves; the mouth is the spectral
fallback's rule per frame (:mod:`paraface.behavior.acoustic_visemes`: the jaw by the level,
the lips rounded or spread by the brightness), or the offline visemes of the phones
recognised live (:mod:`paraface.analysis.phones_online`). An emotion the user set is known from the
start: its expressions are scheduled at once, and its factors scale each behaviour when it
is decided, as offline at the stroke; the voice's arousal is the offline estimate over the
history (its baseline the history's, not the whole recording's), renewed every
``stream.adapt_every_s``. A frame leaves once nothing decided later can start before it.
"""

from __future__ import annotations

from collections import Counter, deque
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal, get_args

import numpy as np

from paraface.analysis.accents_online import LiveAccent, OnlineAccents
from paraface.analysis.arousal import speech_frames, voice_arousal
from paraface.analysis.framelog import FrameLog
from paraface.analysis.model import FRAME_PERIOD_S, Interval, Pause, hz_to_st
from paraface.analysis.online import OnlineAnalysis, Step, nan_moving_mean
from paraface.analysis.pauses_online import Filled, OnlineFilledPauses, OnlinePauses, QuietState
from paraface.analysis.phones_online import OnlinePhones
from paraface.analysis.runs import equal_runs
from paraface.audio import ANALYSIS_RATE_HZ
from paraface.behavior.accents_online import OnlineAccentMoves
from paraface.behavior.acoustic_visemes import (
    CLOSURE_DB,
    CLOSURE_LIPS,
    LIP_CHANNELS,
    energy_jaw,
    lip_shape,
)
from paraface.behavior.activity import LISTENING, SPEAKING, THINKING
from paraface.behavior.aversion import OnlineAversion
from paraface.behavior.blinks import OnlineBlinks
from paraface.behavior.effort import OnlineEffort
from paraface.behavior.expressions import emotion_curve, held_expressions
from paraface.behavior.expressiveness import expressiveness, scaled
from paraface.behavior.gaze import OnlineSaccades
from paraface.behavior.lipsync import phone_shapes, viseme
from paraface.behavior.model import Behavior
from paraface.behavior.moistening import OnlineMoistening
from paraface.behavior.motion import AXES, HeadMotion, moves
from paraface.behavior.question import OnlineQuestions
from paraface.behavior.thinking import OnlineThinking
from paraface.behavior.turns import OnlineTurns
from paraface.emotion_track import EmotionTrack, parse_emotion
from paraface.profile import Profile
from paraface.synthesis.intensity import scale_at_levels
from paraface.synthesis.layers import compose
from paraface.synthesis.shapes import still_needed

LivePhones = Literal["spectral", "recognize"]
LIVE_PHONES: tuple[str, ...] = get_args(LivePhones)
KEEP_DECIDED = 2048  # behaviours kept for inspection: memory stays flat
RECENT_VOICING_FRAMES = 8  # the jaw opens as for a vowel if any of these was voiced
MOUTH_CHANNELS = ("jaw_open", *LIP_CHANNELS)


@dataclass(frozen=True)
class Frame:
    """One output frame: its index at the output rate, its stream time, every channel."""

    index: int
    time_s: float
    channels: dict[str, float]


class StreamEngine:
    """Feed blocks of mono float32 audio at 16 kHz with :meth:`push`; get frames back."""

    def __init__(
        self,
        profile: Profile,
        *,
        seed: int | Sequence[int] = 0,
        emotion: str | EmotionTrack | None = None,
        phones: LivePhones = "spectral",
    ) -> None:
        """``seed``: the seed, or the seed with a recording's digest
        (:func:`paraface.behavior.stream_seed`). ``phones``: the mouth from the sound frame
        by frame (``spectral``, at once), or lip sync from phones recognised as the audio
        comes (``recognize``: closures on P, B and M, the mouth ``stream.phones_settle_s +
        stream.lips_ahead_s`` behind and more)."""
        self.profile, self.params = profile, profile.stream
        blink_rng, rules_rng, human_rng = np.random.default_rng(seed).spawn(3)
        gaze_rng, think_rng, moist_rng, turn_rng = rules_rng.spawn(4)
        accent_rng, avert_rng, motion_rng = human_rng.spawn(3)
        self.analysis = OnlineAnalysis(profile)
        if phones not in LIVE_PHONES:
            raise ValueError(f"phones {phones!r} is not one of {', '.join(LIVE_PHONES)}")
        self._phones = OnlinePhones(self.analysis, profile) if phones == "recognize" else None
        self._shapes = phone_shapes(profile.lipsync) if self._phones is not None else {}
        self._accents = OnlineAccents(self.analysis)
        self._pauses = OnlinePauses(self.analysis)
        self._filled = OnlineFilledPauses(self.analysis)
        self._moves = OnlineAccentMoves(profile, accent_rng)
        self._effort = OnlineEffort(profile)
        self._aversion = OnlineAversion(profile, avert_rng)
        self._motion = HeadMotion(profile.motion, motion_rng) if moves(profile.motion) else None
        self._f0_st = np.nan  # the newest decided frame's pitch above the speaker's median
        self._asked_after = -1.0  # the quiet whose question has been decided
        self._blinks = OnlineBlinks(profile, blink_rng)
        self._thinking = OnlineThinking(profile, think_rng)
        self._saccades = OnlineSaccades(profile, gaze_rng)
        self._moistening = OnlineMoistening(profile, moist_rng)
        self._turns = OnlineTurns(profile, turn_rng)
        self._questions = OnlineQuestions(profile, 2 * self.analysis.lookahead)
        self._smooth = round(self.params.smooth_half_s / FRAME_PERIOD_S)
        self._now = 0.0  # stream time of the newest analysis frame: decisions start here
        keep = round(self.params.history_s / FRAME_PERIOD_S)
        self._mouth_now = dict.fromkeys(MOUTH_CHANNELS, 0.0)  # smoothed, the newest frame's
        # the spectral mouth of each frame (recognised phones make visemes instead)
        self._mouth_logs = (
            {c: FrameLog(keep) for c in MOUTH_CHANNELS} if phones == "spectral" else {}
        )
        self._head_logs = [FrameLog(keep) for _ in AXES]
        self._active: list[Behavior] = []
        self._out_index = 0
        self._end_s: float | None = None  # the audio's end, once finish() has padded it
        self.nonfinite_blocks = 0  # blocks with NaN or inf samples, taken as silence
        # the newest behaviours decided, in order, and the stream time of the audio behind
        # each. Bounded, so an hour of streaming keeps its memory; the summary counts all.
        self.behaviors: deque[Behavior] = deque(maxlen=KEEP_DECIDED)
        self.causes: deque[float] = deque(maxlen=KEEP_DECIDED)
        self._counts: Counter[tuple[str, str]] = Counter()
        self._emotion(emotion)

    def _emotion(self, emotion: str | EmotionTrack | None) -> None:
        """The track's expressions (``happy:0.6``, a track file or an EmotionTrack),
        scheduled now and held after its last change, and the factors they set."""
        track = None if emotion is None else parse_emotion(emotion)
        felt = emotion_curve(track, self.profile)
        self._felt = felt
        self._factors = expressiveness(felt, None, self.profile.emotion)
        self._arousal, self._next_arousal = 0.0, 0
        if felt is not None:
            for behavior in held_expressions(felt, self.profile):
                self.schedule(behavior, 0.0)

    @property
    def arousal(self) -> float:
        """The voice's arousal as last estimated over the history (0 until speech is heard)."""
        return self._arousal

    def factor(self, name: str) -> float:
        """The emotion's and the arousal's factor now: ``head``, ``brows`` or ``blinks``."""
        return float(self._factors.at(name, self._now))

    @property
    def pauses(self) -> deque[tuple[float, float | None]]:
        """The newest pauses heard: (start, end, or None while it lasts)."""
        return self._pauses.pauses

    def push(self, block: np.ndarray) -> list[Frame]:
        """Take the next samples; return the output frames that became complete."""
        block = np.asarray(block, dtype=np.float64).ravel()
        if block.size == 0:
            return []
        if not np.all(np.isfinite(block)):  # a broken block is not audio: never let it out
            self.nonfinite_blocks += 1
            block = np.zeros_like(block)
        if self._phones is not None:
            self._phones.hear(block)
        for step in self.analysis.push(block):
            self._frame(step)
        return self._render()

    def finish(self) -> list[Frame]:
        """The frames up to the end of the audio (the one at its end too, as offline): they
        wait for analysis frames whose window runs past the end, which get the silence the
        offline frames are padded with. The stream's length stays the audio's."""
        self._end_s = self.analysis.samples / ANALYSIS_RATE_HZ
        last = int(np.floor(self._end_s * self.params.fps + 1e-9))
        hop = np.zeros(round(FRAME_PERIOD_S * ANALYSIS_RATE_HZ))
        frames: list[Frame] = []
        while self._out_index <= last:
            frames += self.push(hop)
        return [f for f in frames if f.index <= last]

    # ---- the timeline the deciders write to ------------------------------------------

    def schedule(
        self, behavior: Behavior, cause_s: float, loudness: float | None = None
    ) -> Behavior:
        """Scale by the loudness now (the offline rule of paper 3.5, evaluated when the
        behaviour is decided), or by ``loudness``, and start it; returns the behaviour as
        scheduled."""
        if loudness is None:
            loudness = self.analysis.loudness(self.params.loudness_hold_s)
        behavior = scaled(behavior, self._factors, self._now)
        (behavior,) = scale_at_levels((behavior,), np.array([loudness]), self.profile)
        self._active.append(behavior)
        self.behaviors.append(behavior)
        self.causes.append(cause_s)
        self._counts[behavior.kind, behavior.cause] += 1
        return behavior

    def replace(self, old: Behavior, new: Behavior) -> None:
        self._active = [new if b is old else b for b in self._active]
        for k in range(len(self.behaviors) - 1, -1, -1):  # it was decided recently
            if self.behaviors[k] is old:
                self.behaviors[k] = new
                break

    # ---- one analysis frame ----------------------------------------------------------

    def _frame(self, step: Step) -> None:
        now = self._now = step.frame * FRAME_PERIOD_S
        self._express(step.frame, now)
        events = self._accents.step(step.decidable)
        if events.relax:
            self._moves.relax(now, self)
        if events.accent is not None:
            self._moves.accent(now, events.accent, self.analysis.speaker.f0_median_hz, self)
            self._effort.accent(events.accent)
        self._moves.prominence(now, events.prominence_st, events.settled, self)
        loud = self._effort.due(events.prominence_st, events.settled)
        if loud is not None:
            self._loud_accent(now, loud)
        for d in step.decidable:
            filled = self._filled.step(d)
            if filled is Filled.BEGINS:
                self._thinking.filled_pause(now, d * FRAME_PERIOD_S, self)
            elif filled is Filled.ENDS:
                self._speech_resumed(now)
        state = self._pauses.step(step.frame)
        onset = state.resumed_after_s >= self.profile.motion.onset_min_pause_s
        if state.resumed:
            self._speech_resumed(now)
        if onset:
            self._aversion.onset(now, self)
        if state.pause_from_s is not None:
            self._aversion.pause_heard(now, self)
            self._blinks.pause_heard(now, state.pause_from_s, self)
        self._turns.frame(now, self._moves.nod_rising_until(now), self)
        if state.heard_speech and self._question_pause(state):
            self._asked_after = state.quiet_from_s
            before = self._before(state.quiet_from_s)
            if self._questions.quiet_heard(now, state.quiet_from_s, before, self):
                self._thinking.question_asked()
        if state.heard_speech and state.quiet_s > 0.0:
            if self._thinking.quiet(now, state.quiet_s, self):
                self._saccades.look_ended(now, self)
            self._moistening.quiet(now, state.quiet_s, self._thinking.active, self)
        doing = _activity(state, self._thinking.active)
        self._saccades.frame(now, self._thinking.active, doing != SPEAKING, self)
        self._blinks.frame(now, doing, self, float(self._factors.at("blinks", now)))
        if self._phones is None:
            self._mouth(step.frame)
        else:
            for phone in self._phones.step(step.frame):
                self._viseme(phone)
        self._head(step, doing == SPEAKING, onset)

    def _viseme(self, phone: Interval) -> None:
        """A final phone's viseme, as offline, scaled by the loudness at its stroke."""
        targets, dominance = self._shapes[phone.label]
        b = viseme(phone, targets, dominance, self.profile.lipsync)
        stroke = round(b.stroke_s / FRAME_PERIOD_S) + 1
        self.schedule(b, phone.start_s, self.analysis.loudness(self.params.loudness_hold_s, stroke))

    def _head(self, step: Step, speaking: bool, onset: bool) -> None:
        """The head's continuous motion (:mod:`paraface.behavior.motion`) one frame on, from
        the newest decided pitch and the loudness now."""
        if self._motion is None:
            return
        if step.decidable:
            median = self.analysis.speaker.f0_median_hz
            last = step.decidable.stop - 1
            here = float(self.analysis.semitones(last, last + 1)[0])
            self._f0_st = here - float(hz_to_st(median)) if median > 0 else np.nan
        loudness = self.analysis.loudness(self.params.loudness_hold_s)
        angles = self._motion.run(
            np.array([speaking]), np.array([loudness]), np.array([self._f0_st]), np.array([onset])
        )[0] * float(self._factors.at("head", self._now))
        for log, value in zip(self._head_logs, angles, strict=True):
            log[step.frame] = value

    def _express(self, frame: int, now: float) -> None:
        """The emotion's and the arousal's factors now; the arousal renewed when due."""
        p = self.profile.emotion
        if max(p.arousal_head, p.arousal_brows, p.arousal_blinks) <= 0 and self._felt is None:
            return
        renewed = frame >= self._next_arousal
        if renewed:
            self._arousal = self._voice_arousal()
            self._next_arousal = frame + max(1, round(self.params.adapt_every_s / FRAME_PERIOD_S))
        elif self._felt is None:  # without an emotion the factors change with the arousal alone
            return
        here = np.array([now])
        self._factors = expressiveness(self._felt, np.array([self._arousal]), p, times_s=here)

    def _voice_arousal(self) -> float:
        """The offline estimate over the history, at its newest frame (the window's last
        full value, 1.5 s back, held): the history's median is the baseline."""
        a = self.analysis
        first = max(0, a.frames - a.power_db.keep)
        if a.threshold_db is None or a.frames - first < 2:
            return 0.0
        power = a.power_db.span(first, a.frames)
        pauses = [
            Pause(start - first * FRAME_PERIOD_S, (end if end is not None else a.frames *
                  FRAME_PERIOD_S) - first * FRAME_PERIOD_S, "silent")
            for start, end in self._pauses.pauses
        ]  # fmt: skip
        speech = speech_frames(power < a.threshold_db, pauses, power.size)
        return float(voice_arousal(a.f0_hz.span(first, a.frames), power, speech)[-1])

    def _loud_accent(self, now: float, heard: LiveAccent) -> None:
        log = self.analysis.power_db
        first = max(0, self.analysis.frames - log.keep)
        power = log.span(first, self.analysis.frames)
        self._effort.loud(now, heard, power, first, self)

    def _speech_resumed(self, now: float) -> None:
        if self._thinking.speech_resumed(now, self):
            self._saccades.look_ended(now, self)

    def _question_pause(self, state: QuietState) -> bool:
        """The quiet has reached the question rule's pause, and was not asked about yet."""
        long_enough = state.quiet_s >= self.profile.question.min_pause_s - 1e-9
        return long_enough and state.quiet_from_s != self._asked_after

    def _before(self, quiet_from_s: float) -> np.ndarray:
        """The smoothed pitch of the question window before the quiet from ``quiet_from_s``."""
        end = round(quiet_from_s / FRAME_PERIOD_S)
        window = round(self.profile.question.window_s / FRAME_PERIOD_S)
        return nan_moving_mean(self.analysis.semitones(max(0, end - window), end), self._smooth)

    def _mouth(self, i: int) -> None:
        """The mouth toward the spectral fallback's shape for this frame (the jaw by the
        level, the lips by the brightness against the speaker's usual, pressed in a closure),
        each channel with a one-pole attack and release."""
        a, lips = self.analysis, self.profile.lipsync
        targets: dict[str, float] = {}
        if a.is_speech(i):
            below = a.speech_db - a.power_db[i]
            voiced = a.voiced_recently(RECENT_VOICING_FRAMES)
            targets["jaw_open"] = energy_jaw(below, voiced) * lips.jaw_scale
            if below >= CLOSURE_DB:
                shape = CLOSURE_LIPS
            elif voiced:
                shape = lip_shape((a.brightness[i] - a.brightness_median) / a.brightness_spread)
            else:
                shape = {}
            targets |= {c: v * lips.lip_scale for c, v in shape.items()}
        p = self.params
        for channel, value in self._mouth_now.items():
            target = targets.get(channel, 0.0)
            tau = p.mouth_attack_s if target > value else p.mouth_release_s
            value += (target - value) * (1.0 - np.exp(-FRAME_PERIOD_S / tau))
            self._mouth_now[channel] = value
            self._mouth_logs[channel][i] = value

    # ---- output ----------------------------------------------------------------------

    def _render(self) -> list[Frame]:
        """Every output frame before the next analysis frame: whatever is decided from now on
        starts at that frame or later, so these are final (with recognised phones, also
        every frame whose mouth the phones after it decide). The spectral mouth is the newest
        analysis frame's at or before each; the head's motion goes on from it by its last
        step."""
        fps, frames = self.params.fps, self.analysis.frames
        ready_s = frames * FRAME_PERIOD_S
        if self._phones is not None:  # a frame's mouth waits for the phones after it
            ready_s = min(ready_s, self._phones.final_s - self.params.lips_ahead_s)
        end = int(np.ceil(ready_s * fps - 1e-9))  # first not yet final
        if end <= self._out_index:
            return []
        indices = np.arange(self._out_index, end)
        times = indices / fps
        self._active = still_needed(self._active, float(times[0]))
        frame_of = np.minimum(np.floor(times / FRAME_PERIOD_S + 1e-9).astype(int), frames - 1)
        first, last = int(frame_of[0]), int(frame_of[-1]) + 1
        if self._phones is not None:
            curves = self._composed_by_phones(times)
        else:
            curves = compose(tuple(self._active), times, self.profile)
            for channel, log in self._mouth_logs.items():
                mouth = log.span(first, last)[frame_of - first]
                curves[channel] = np.clip(curves[channel] + mouth, 0.0, 1.0)
        if self._motion is not None:
            # the head's motion is a spring's smooth output: carried on from the newest
            # analysis frame by its last step, so frames at 60 fps move evenly instead of
            # holding one 100 Hz value and jumping two (no wait for the next frame)
            into = times / FRAME_PERIOD_S - frame_of
            for axis, log in zip(AXES, self._head_logs, strict=True):
                span = log.span(first - 1, last)
                now, before = span[frame_of - first + 1], span[frame_of - first]
                curves[axis] = curves[axis] + now + (now - before) * into
        self._out_index = end
        return [
            Frame(
                index=int(k),
                time_s=float(t),
                channels={c: float(v[j]) for c, v in curves.items()},
            )
            for j, (k, t) in enumerate(zip(indices, times, strict=True))
        ]

    def _composed_by_phones(self, times: np.ndarray) -> dict[str, np.ndarray]:
        """Each frame from the visemes that start by ``lips_ahead_s`` after it, the ones it
        waited for: with larger blocks more are known when it leaves, and a frame must not
        depend on how the audio came in."""
        visemes = sorted(
            (b for b in self._active if b.layer == "coarticulate"), key=lambda b: b.start_s
        )
        others = tuple(b for b in self._active if b.layer != "coarticulate")
        starts = np.array([b.start_s for b in visemes])
        known = np.searchsorted(starts, times + self.params.lips_ahead_s, side="right")
        parts = []
        for first, last in equal_runs(known):
            chosen = others + tuple(visemes[: known[first]])
            parts.append(compose(chosen, times[first:last], self.profile))
        return {c: np.concatenate([part[c] for part in parts]) for c in parts[0]}

    def summary(self) -> dict[str, float | int]:
        kinds = self._counts
        return {
            "audio_s": round(
                self.analysis.samples / ANALYSIS_RATE_HZ if self._end_s is None else self._end_s,
                3,
            ),
            "frames": self._out_index,
            "nods": kinds["head_nod", "accent"],
            "pause_blinks": kinds["blink", "pause"],
            "involuntary_blinks": kinds["blink", "involuntary"],
            "brow_raises": kinds["brow_raise", "accent"],
            "turns": kinds["head_turn", "random"] + kinds["head_tilt", "random"],
            "pauses": self._pauses.count,
            "saccades": kinds["saccade", "random"],
            "thinking": kinds["thinking", "pause"],
            "filled_pauses": kinds["thinking", "filled_pause"],
            "questions": kinds["head_raise", "terminal_rise"],
            "gaze_aversions": kinds["gaze_avert", "phrase_start"],
            "moistenings": sum(n for (k, _), n in kinds.items() if k == "lip_moisten"),
            "nonfinite_blocks": self.nonfinite_blocks,
        }


def _activity(state: QuietState, thinking: bool) -> int:
    """What the face is doing now (:mod:`paraface.behavior.activity`)."""
    if thinking:
        return THINKING
    return SPEAKING if state.heard_speech and state.quiet_s == 0.0 else LISTENING
