"""Beyond the paper: the head's continuous motion. People move the head almost all the time
while they speak, more at the start of speech after a pause (Hadar et al. 1983), with f0
and loudness (Yehia, Kuratate & Vatikiotis-Bateson 2002), by an amount that differs from
speaker to speaker (Busso et al. 2007); listening they sway less and breathe. The paper's
nods and turns are events on top of this motion.

Each axis (pitch, yaw, roll) is a second-order low-pass (``motion.natural_hz``,
``motion.damping`` < 1, so it overshoots and settles, with no flat holds) driven by noise of
the axis's size (``sway_*_deg`` is the s.d. it gives), scaled by loudness while speaking
and by ``idle_fraction`` otherwise, plus, on the pitch axis, f0 above the speaker's median
and breathing, and at each speech onset a push of ``onset_deg`` in a drawn direction.

The system is causal and keeps its state between calls of :meth:`HeadMotion.run`, so the
offline rule (:func:`head_motion`, one call over the recording) and the live one (one call
per 10 ms frame) compute the same thing from the same inputs."""

from __future__ import annotations

import numpy as np

from paraface.analysis.model import FRAME_PERIOD_S, Analysis, hz_to_st, voiced_st
from paraface.behavior.activity import SPEAKING
from paraface.behavior.model import Behavior, Curve
from paraface.behavior.plan import Plan
from paraface.filters import resonant_lowpass, rest_state, sosfilt
from paraface.profile import MotionParams, Profile

AXES = ("head_pitch", "head_yaw", "head_roll")
UP_SHARE = 0.7  # an onset's push lifts the chin this often (speech starts "looking up")
F0_HOLD_S = 0.2  # through unvoiced frames the f0 drive fades with this time constant
MAX_F0_ST = 8.0  # f0 beyond this many semitones from the median drives no further
SPEAKING_BREATH = 0.3  # breathing shows this much while speaking
IMPULSE_FRAMES = 4000  # 40 s of the filter's impulse response: enough to sum its energy
WARM_UP_FRAMES = 500  # the character was alive before the recording: 5 s of listening first


def moves(p: MotionParams) -> bool:
    return max(p.sway_pitch_deg, p.sway_yaw_deg, p.sway_roll_deg, p.onset_deg) > 0 or (
        p.f0_pitch_deg_per_st > 0 or p.breathing_deg > 0
    )


class HeadMotion:
    """Feed per-frame inputs to :meth:`run`; get (frames, 3) degrees: pitch, yaw, roll."""

    def __init__(self, p: MotionParams, rng: np.random.Generator) -> None:
        self.p = p
        self._noise_rng, self._onset_rng = rng.spawn(2)
        self._spring = resonant_lowpass(p.natural_hz, p.damping, 1 / FRAME_PERIOD_S)
        unit = np.r_[1.0, np.zeros(IMPULSE_FRAMES - 1)]
        impulse, _ = sosfilt(self._spring, unit, rest_state(self._spring))
        self._noise_gain = 1.0 / float(np.sqrt(np.sum(impulse**2)))  # unit s.d. out
        self._zi = rest_state(self._spring, 3)
        self._sway = np.array([p.sway_pitch_deg, p.sway_yaw_deg, p.sway_roll_deg])
        self._breath_phase = float(self._onset_rng.uniform(0.0, 2 * np.pi))
        self._push = np.zeros(3)
        self._push_left = 0  # frames of the onset push still to come
        self._f0 = 0.0  # the f0 drive where the last voiced frame left it
        self._since_voiced = 0
        self._frame = -WARM_UP_FRAMES
        quiet = np.zeros(WARM_UP_FRAMES, dtype=bool)
        self.run(quiet, np.zeros(WARM_UP_FRAMES), np.full(WARM_UP_FRAMES, np.nan), quiet)

    def run(
        self,
        speaking: np.ndarray,
        loudness: np.ndarray,
        f0_st: np.ndarray,
        onsets: np.ndarray,
    ) -> np.ndarray:
        """``speaking`` and ``onsets`` (bool), ``loudness`` (0..1) and ``f0_st`` (semitones
        above the speaker's median, NaN where unvoiced), one of each per 10 ms frame."""
        p, n = self.p, len(speaking)
        gain = np.where(speaking, 1.0 - p.loudness_weight * (1.0 - loudness), p.idle_fraction)
        drive = self._noise_rng.standard_normal((n, 3)) * (self._noise_gain * self._sway)
        drive *= gain[:, None]
        drive[:, 0] += p.f0_pitch_deg_per_st * self._f0_drive(f0_st) * speaking
        t = (self._frame + np.arange(n)) * FRAME_PERIOD_S
        breath = np.where(speaking, SPEAKING_BREATH, 1.0) * p.breathing_deg
        drive[:, 0] += breath * np.sin(2 * np.pi * p.breathing_hz * t + self._breath_phase)
        drive += self._pushes(onsets)
        out, self._zi = sosfilt(self._spring, drive, self._zi)
        self._frame += n
        return out

    def _f0_drive(self, f0_st: np.ndarray) -> np.ndarray:
        """f0 above the median, held (and fading) through unvoiced frames; the held value
        and the frames since it carry over to the next call."""
        n = len(f0_st)
        frames = np.arange(n)
        voiced = ~np.isnan(f0_st)
        values = np.clip(np.where(voiced, f0_st, 0.0), -MAX_F0_ST, MAX_F0_ST)
        last = np.maximum.accumulate(np.where(voiced, frames, -1))  # the last voiced frame
        held = np.where(last >= 0, values[np.maximum(last, 0)], self._f0)
        since = np.where(last >= 0, frames - last, self._since_voiced + frames + 1)
        if voiced.any():
            self._f0, self._since_voiced = float(values[last[-1]]), int(n - 1 - last[-1])
        else:
            self._since_voiced += n
        return held * np.exp(-since * FRAME_PERIOD_S / F0_HOLD_S)

    def _pushes(self, onsets: np.ndarray) -> np.ndarray:
        """The onset pushes over these frames: each lasts ``onset_s`` or until the next
        onset; one still going at the end of the last call goes on here."""
        p, n = self.p, len(onsets)
        pushes = np.zeros((n, 3))
        length = max(1, round(p.onset_s / FRAME_PERIOD_S))
        starts = np.flatnonzero(onsets) if p.onset_deg > 0 else np.zeros(0, dtype=int)
        carry = min(self._push_left, int(starts[0]) if starts.size else n)
        pushes[:carry] = self._push
        self._push_left -= carry
        for k, start in enumerate(starts.tolist()):
            self._push = self._draw_push()
            following = int(starts[k + 1]) if k + 1 < starts.size else n
            stop = min(start + length, following)
            pushes[start:stop] = self._push
            self._push_left = length - (stop - start)
        return pushes

    def _draw_push(self) -> np.ndarray:
        rng, size = self._onset_rng, self.p.onset_deg
        up = 1.0 if rng.random() < UP_SHARE else -1.0
        scale = rng.uniform(0.5, 1.0, 3) * size
        return np.array([up, rng.choice([-1.0, 1.0]), rng.choice([-1.0, 1.0]) * 0.5]) * scale


def head_motion(
    analysis: Analysis, plan: Plan, profile: Profile, rng: np.random.Generator
) -> list[Behavior]:
    p = profile.motion
    if not moves(p):
        return []
    n = plan.activity.size
    speaking = plan.activity == SPEAKING
    loudness = _frames(analysis.loudness.value, n, fill=0.0)
    median = analysis.speaker.f0_median_hz
    st = voiced_st(_frames(analysis.pitch.f0_hz, n, fill=0.0))
    f0_st = st - float(hz_to_st(median)) if median > 0 else np.full(n, np.nan)
    onsets = np.zeros(n, dtype=bool)
    for t in plan.onsets_s:
        onsets[min(n - 1, round(t / FRAME_PERIOD_S))] = True
    angles = HeadMotion(p, rng).run(speaking, loudness, f0_st, onsets)
    return [
        Behavior(
            kind="head_motion",
            cause="prosody",
            start_s=0.0,
            stroke_s=0.0,
            relax_s=analysis.duration_s,
            end_s=analysis.duration_s,
            amplitude=float(np.sqrt(np.mean(np.sum(angles**2, axis=1)))),
            targets=dict.fromkeys(AXES, 1.0),
            layer="curve",
            curve=Curve(FRAME_PERIOD_S, {a: angles[:, i] for i, a in enumerate(AXES)}),
        )
    ]


def _frames(values: np.ndarray, n: int, fill: float) -> np.ndarray:
    out = np.full(n, fill)
    out[: min(n, len(values))] = values[:n]
    return out
