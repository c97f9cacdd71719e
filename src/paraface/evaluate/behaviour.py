"""Behaviour statistics that have a human counterpart (docs/evaluate.md):
blink rate and regularity, saccade magnitudes, brow raises on F0 rises, brows against
log F0, head range and speed, and how much movement falls in pauses.

Per input the raw material is gathered once (:class:`Material`); the statistics of several
inputs pool that material (all blinks over all minutes, all saccades, all frames), so the
pooled figure weights each input by its length.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from scipy import signal, stats

from paraface.analysis.model import Analysis, Contour, frame_times
from paraface.behavior.model import Schedule
from paraface.evaluate import realism
from paraface.evaluate.motion import Motion, from_animation
from paraface.performance import Performance

BLINK_THRESHOLD = 0.5  # a blink starts where lid closure rises through half closed
RISE_WINDOW_S = 0.2  # "on an F0 rise": in the 200 ms before the stroke the contour climbs
MIN_RISE_ST = 0.5  # ... at least half a semitone
RISE_STEP_S = 0.01
EYES_ALIVE_SCALE_DEG = 6.9  # Lee, Badler & Badler (2002): P(A) proportional to exp(-A/6.9)
SACCADE_CUT_DEG = 15.0  # the KS compares magnitudes up to here (Eyes Alive: ~90 % below)
SACCADE_SPEED_DEG_S = 30.0  # a detected saccade: gaze faster than this (velocity threshold)
SACCADE_FLOOR_DEG = 1.0  # ... moving at least this far (smaller ones are tracker noise)
BROW_PEAK_PROMINENCE = 0.1  # a brow raise found in a curve: a peak this far above its sides
BROW_RAISE_CAUSES = frozenset({"accent", "thinking"})


@dataclass(frozen=True, eq=False)
class Material:
    """What the statistics need from one input, whatever produced it."""

    name: str
    duration_s: float
    pause_s: float  # total length of the analysis' pauses
    n_pauses: int
    blink_onsets_s: np.ndarray = field(repr=False)
    saccades_deg: np.ndarray = field(repr=False)
    saccade_floor_deg: float
    brow_on_rise: np.ndarray = field(repr=False)  # one bool per brow raise
    brow_and_log_f0: np.ndarray = field(repr=False)  # (voiced frames, 2)
    head_deg: np.ndarray = field(repr=False)  # (frames, 3)
    head_speed_deg_s: np.ndarray = field(repr=False)  # (frames - 1,)
    movement: dict[str, tuple[float, float]]  # part -> (in pauses, in all), summed |velocity|
    paused_frames: int  # frame steps whose midpoint is in a pause
    speaking: np.ndarray = field(repr=False)  # (frames,) bool: see realism.speaking_frames
    fps: float = 30.0
    nod_strokes_s: np.ndarray = field(default_factory=lambda: np.zeros(0), repr=False)
    brow_strokes_s: np.ndarray = field(default_factory=lambda: np.zeros(0), repr=False)
    still: tuple[float, int] = (0.0, 0)  # still speaking frames, speaking frames
    locking: tuple[int, int, float] = (0, 0, float("nan"))  # near accent, peaks, chance
    blink_shapes: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)), repr=False)
    on_listener: tuple[float, int] = (0.0, 0)
    span_blinks: tuple[int, float] = (0, 0.0)  # blinks from the first word to the last, seconds


@dataclass(frozen=True)
class Statistic:
    key: str
    label: str
    value: float  # NaN when the material does not define it
    count: int
    counted: str  # what ``count`` counts


def blink_onsets(closure: np.ndarray, fps: float, threshold: float = BLINK_THRESHOLD) -> np.ndarray:
    """Times (s) where lid closure rises through ``threshold``: one per blink."""
    closed = np.asarray(closure) >= threshold
    starts = np.flatnonzero(closed[1:] & ~closed[:-1]) + 1
    if closed.size and closed[0]:
        starts = np.concatenate([[0], starts])
    return starts / fps


def on_f0_rise(
    contour: Contour,
    time_s: float,
    window_s: float = RISE_WINDOW_S,
    min_rise_st: float = MIN_RISE_ST,
) -> bool:
    """True when, within the ``window_s`` before ``time_s``, the contour climbs at least
    ``min_rise_st`` from some point to a later one (its largest rise, sampled every 10 ms):
    the pitch rises into the movement. A raise in a silence (no contour) is not on a rise."""
    n = round(window_s / RISE_STEP_S)
    st = contour.semitones_at(time_s - window_s + np.arange(n + 1) * RISE_STEP_S)
    st = st[~np.isnan(st)]
    if st.size < 2:
        return False
    return bool(np.max(st - np.minimum.accumulate(st)) >= min_rise_st)


def schedule_brow_strokes(schedule: Schedule) -> list[float]:
    """Strokes of the rapid raises (accents) and of the thinking raises."""
    return [b.stroke_s for b in schedule if b.kind == "brow_raise" and b.cause in BROW_RAISE_CAUSES]


def curve_brow_strokes(brow: np.ndarray, fps: float) -> list[float]:
    """Peaks of a brow curve at least :data:`BROW_PEAK_PROMINENCE` above their surroundings:
    the strokes of raises in a capture, or in an animation read like one."""
    peaks, _ = signal.find_peaks(np.asarray(brow, dtype=float), prominence=BROW_PEAK_PROMINENCE)
    return (peaks / fps).tolist()


def schedule_saccades(schedule: Schedule) -> np.ndarray:
    """Magnitudes (deg) of the random saccades the gaze rule drew."""
    return np.array([b.amplitude for b in schedule if b.kind == "saccade" and b.cause == "random"])


def detect_saccades(
    gaze_deg: np.ndarray,
    fps: float,
    min_speed_deg_s: float = SACCADE_SPEED_DEG_S,
    floor_deg: float = SACCADE_FLOOR_DEG,
) -> np.ndarray:
    """Magnitudes (deg) of runs of frames where the gaze moves faster than ``min_speed_deg_s``
    (the velocity-threshold method), from the position before the run to the one after."""
    step = np.hypot(*np.diff(np.asarray(gaze_deg, dtype=float), axis=0).T) * fps
    fast = np.concatenate([[False], step > min_speed_deg_s, [False]])
    starts = np.flatnonzero(fast[1:] & ~fast[:-1])
    ends = np.flatnonzero(~fast[1:] & fast[:-1])
    mags = np.array(
        [np.hypot(*(gaze_deg[e] - gaze_deg[s])) for s, e in zip(starts, ends, strict=True)]
    )
    return mags[mags >= floor_deg] if mags.size else mags


def eyes_alive_cdf(a: np.ndarray, floor_deg: float = 0.0, cut_deg: float = SACCADE_CUT_DEG):
    """The Eyes Alive exponential restricted to ``[floor_deg, cut_deg]`` (it is memoryless,
    so above a floor it is the same exponential shifted)."""
    scale = EYES_ALIVE_SCALE_DEG
    x = np.clip(np.asarray(a, dtype=float), floor_deg, cut_deg) - floor_deg
    return (1.0 - np.exp(-x / scale)) / (1.0 - np.exp(-(cut_deg - floor_deg) / scale))


def eyes_alive_ks(magnitudes: np.ndarray, floor_deg: float = 0.0) -> tuple[float, float, int]:
    """Kolmogorov-Smirnov statistic and p-value of the magnitudes in ``[floor, 15 deg]``
    against the model, and how many there were."""
    m = np.asarray(magnitudes, dtype=float)
    m = m[(m >= floor_deg) & (m <= SACCADE_CUT_DEG)]
    if m.size == 0:
        return float("nan"), float("nan"), 0
    fit = stats.kstest(m, lambda a: eyes_alive_cdf(a, floor_deg))
    return float(fit.statistic), float(fit.pvalue), int(m.size)


def _brow_and_log_f0(brow: np.ndarray, fps: float, analysis: Analysis) -> np.ndarray:
    f0 = analysis.pitch.f0_hz
    voiced = f0 > 0
    t = frame_times(len(f0))[voiced]
    curve = np.interp(t, np.arange(len(brow)) / fps, brow)
    return np.column_stack([curve, np.log(f0[voiced])])


def _in_pauses(times_s: np.ndarray, analysis: Analysis) -> np.ndarray:
    inside = np.zeros(times_s.shape, dtype=bool)
    for p in analysis.pauses:
        inside |= (times_s >= p.start_s) & (times_s < p.end_s)
    return inside


def gather(
    motion: Motion,
    analysis: Analysis,
    *,
    brow_strokes_s: Sequence[float],
    saccades_deg: np.ndarray,
    saccade_floor_deg: float,
    nod_strokes_s: Sequence[float] = (),
) -> Material:
    """The material of one input: its motion, its analysis, and its brow strokes, nods and
    saccades (from the schedule when there is one, else found in the curves)."""
    fps = motion.fps
    speaking = realism.speaking_frames(analysis, motion.n_frames, fps)
    speed = np.linalg.norm(np.diff(motion.head_deg, axis=0) * fps, axis=1)
    speed = np.concatenate([speed, speed[-1:]]) if speed.size else np.zeros(motion.n_frames)
    head_velocity = np.diff(motion.head_deg, axis=0) * fps
    brow_velocity = np.diff(motion.brow) * fps
    midpoints = (np.arange(motion.n_frames - 1) + 0.5) / fps
    paused = _in_pauses(midpoints, analysis)
    head_moves = np.abs(head_velocity).sum(axis=1)
    brow_moves = np.abs(brow_velocity)
    return Material(
        name=motion.source,
        duration_s=motion.duration_s,
        pause_s=float(sum(p.duration_s for p in analysis.pauses)),
        n_pauses=len(analysis.pauses),
        blink_onsets_s=blink_onsets(motion.blink, fps),
        saccades_deg=np.asarray(saccades_deg, dtype=float),
        saccade_floor_deg=saccade_floor_deg,
        brow_on_rise=np.array([on_f0_rise(analysis.contour, t) for t in brow_strokes_s], bool),
        brow_and_log_f0=_brow_and_log_f0(motion.brow, fps, analysis),
        head_deg=motion.head_deg,
        head_speed_deg_s=np.linalg.norm(head_velocity, axis=1),
        movement={
            "head": (float(head_moves[paused].sum()), float(head_moves.sum())),
            "brow": (float(brow_moves[paused].sum()), float(brow_moves.sum())),
        },
        paused_frames=int(paused.sum()),
        speaking=speaking,
        fps=fps,
        nod_strokes_s=np.asarray(nod_strokes_s, dtype=float),
        brow_strokes_s=np.asarray(brow_strokes_s, dtype=float),
        still=realism.still_share(motion.head_deg, speaking, fps),
        locking=realism.peak_locking(speed, speaking, fps, realism.accent_times(analysis)),
        blink_shapes=realism.blink_shapes(motion.blink, fps),
        on_listener=realism.on_listener(motion.gaze_deg, speaking),
        span_blinks=realism.span_blinks(motion.blink, fps, analysis),
    )


def from_performance(performance: Performance, name: str) -> Material:
    """Brow raises and saccades as the schedule has them: exact, no detection."""
    return gather(
        from_animation(performance.animation, name),
        performance.analysis,
        brow_strokes_s=schedule_brow_strokes(performance.schedule),
        nod_strokes_s=[b.stroke_s for b in performance.schedule if b.kind == "head_nod"],
        saccades_deg=schedule_saccades(performance.schedule),
        saccade_floor_deg=0.0,
    )


def from_motion(motion: Motion, analysis: Analysis) -> Material:
    """Brow raises and saccades found in the curves: the same for a capture and an animation."""
    return gather(
        motion,
        analysis,
        brow_strokes_s=curve_brow_strokes(motion.brow, motion.fps),
        nod_strokes_s=realism.curve_nod_strokes(motion.head_deg[:, 0], motion.fps),
        saccades_deg=detect_saccades(motion.gaze_deg, motion.fps),
        saccade_floor_deg=SACCADE_FLOOR_DEG,
    )


def _share(part: float, whole: float) -> float:
    return part / whole if whole > 0 else float("nan")


def _cv(intervals: np.ndarray) -> float:
    return float(np.std(intervals) / np.mean(intervals)) if intervals.size >= 2 else float("nan")


def _percentile(x: np.ndarray, q: float) -> float:
    return float(np.percentile(x, q)) if x.size else float("nan")


def _correlation(pairs: np.ndarray) -> float:
    if len(pairs) < 3 or np.ptp(pairs[:, 0]) == 0 or np.ptp(pairs[:, 1]) == 0:
        return float("nan")
    return float(np.corrcoef(pairs[:, 0], pairs[:, 1])[0, 1])


def statistics(materials: Sequence[Material]) -> list[Statistic]:
    """The statistics of the pooled material, in report order."""
    minutes = sum(m.duration_s for m in materials) / 60.0
    onsets = sum(len(m.blink_onsets_s) for m in materials)
    intervals = np.concatenate([np.diff(m.blink_onsets_s) for m in materials])
    floor = max(m.saccade_floor_deg for m in materials)
    saccades = np.concatenate([m.saccades_deg for m in materials])
    d, p, n_ks = eyes_alive_ks(saccades, floor)
    rises = np.concatenate([m.brow_on_rise for m in materials])
    pairs = np.concatenate([m.brow_and_log_f0 for m in materials])
    head = np.concatenate([m.head_deg for m in materials])
    speed = np.concatenate([m.head_speed_deg_s for m in materials])
    frames = len(head)
    out = [
        Statistic("blink_rate", "blinks per minute", onsets / minutes, onsets, "blinks"),
        Statistic(
            "blink_cv", "inter-blink interval CV", _cv(intervals), intervals.size, "intervals"
        ),
        Statistic("saccade_ks", "saccade magnitudes: KS D vs Eyes Alive", d, n_ks, "saccades"),
        Statistic("saccade_ks_p", "saccade magnitudes: KS p-value", p, n_ks, "saccades"),
        Statistic(
            "saccade_under_15",
            "saccades under 15°",
            _share(float(np.sum(saccades < 15.0)), saccades.size),
            saccades.size,
            "saccades",
        ),
        Statistic(
            "brow_on_rise",
            "brow raises on an F0 rise",
            _share(float(rises.sum()), rises.size),
            rises.size,
            "raises",
        ),
        Statistic(
            "brow_log_f0_r",
            "brows vs log F0 (Pearson r, voiced frames)",
            _correlation(pairs),
            len(pairs),
            "frames",
        ),
    ]
    for axis, name in enumerate(("pitch", "yaw", "roll")):
        value = float(np.ptp(head[:, axis])) if frames else float("nan")
        out.append(
            Statistic(f"head_range_{name}", f"head {name} range (°)", value, frames, "frames")
        )
    out += [
        Statistic(
            "head_speed_median",
            "head speed, median (°/s)",
            _percentile(speed, 50),
            speed.size,
            "frames",
        ),
        Statistic(
            "head_speed_p95",
            "head speed, 95th percentile (°/s)",
            _percentile(speed, 95),
            speed.size,
            "frames",
        ),
    ]
    for part in ("brow", "head"):
        moved = [m.movement[part] for m in materials]
        out.append(
            Statistic(
                f"{part}_in_pauses",
                f"{part} movement in pauses",
                _share(sum(a for a, _ in moved), sum(b for _, b in moved)),
                sum(m.paused_frames for m in materials),
                "frames in pauses",
            )
        )
    out += realism_statistics(materials)
    pause_s = sum(m.pause_s for m in materials)
    out.append(
        Statistic(
            "time_in_pauses",
            "time in pauses",
            _share(pause_s, minutes * 60.0),
            sum(m.n_pauses for m in materials),
            "pauses",
        )
    )
    return out


def realism_statistics(materials: Sequence[Material]) -> list[Statistic]:
    """The figures beside human captures (:mod:`paraface.evaluate.realism`), over the
    speaking frames of every input."""
    heads = [m.head_deg[m.speaking] for m in materials]
    head = np.concatenate(heads) if heads else np.zeros((0, 3))
    speeds = np.concatenate(
        [
            np.linalg.norm(np.diff(m.head_deg, axis=0), axis=1)[m.speaking[1:]] * m.fps
            for m in materials
        ]
    )
    speaking_min = sum(float(m.speaking.sum()) / m.fps for m in materials) / 60.0
    out = []
    for axis, name in enumerate(("pitch", "yaw", "roll")):
        sd = float(np.std(head[:, axis])) if len(head) > 1 else float("nan")
        out.append(
            Statistic(f"head_sd_{name}", f"head {name} s.d. speaking (°)", sd, len(head), "frames")
        )
    out += [
        Statistic(
            "speaking_speed_median",
            "head speed speaking, median (°/s)",
            _percentile(speeds, 50),
            speeds.size,
            "frames",
        ),
        Statistic(
            "speaking_speed_p95",
            "head speed speaking, 95th percentile (°/s)",
            _percentile(speeds, 95),
            speeds.size,
            "frames",
        ),
    ]
    still = sum(m.still[0] for m in materials), sum(m.still[1] for m in materials)
    out.append(
        Statistic(
            "head_still", "speaking time with the head still", _share(*still), still[1], "frames"
        )
    )
    for key, label, strokes in (
        ("nods_per_min", "nods per minute of speech", [m.nod_strokes_s for m in materials]),
        (
            "brows_per_min",
            "brow raises per minute of speech",
            [m.brow_strokes_s for m in materials],
        ),
    ):
        n = sum(len(s) for s in strokes)
        out.append(
            Statistic(
                key, label, n / speaking_min if speaking_min else float("nan"), n, "movements"
            )
        )
    hits = sum(m.locking[0] for m in materials)
    peaks = sum(m.locking[1] for m in materials)
    chances = [m.locking[2] * m.speaking.sum() for m in materials if m.locking[2] == m.locking[2]]
    chance = (
        float(sum(chances) / sum(m.speaking.sum() for m in materials)) if chances else float("nan")
    )
    out += [
        Statistic(
            "peaks_near_accent",
            "head-motion peaks within 0.2 s of an accent",
            _share(hits, peaks),
            peaks,
            "peaks",
        ),
        Statistic("peaks_chance", "... the share by chance", chance, peaks, "peaks"),
    ]
    blinks = sum(m.span_blinks[0] for m in materials)
    span_s = sum(m.span_blinks[1] for m in materials)
    rate = 60.0 * blinks / span_s if span_s else float("nan")
    out.append(
        Statistic("blink_rate_speaking", "blinks per minute while speaking", rate, blinks, "blinks")
    )
    shapes = np.concatenate([m.blink_shapes for m in materials])
    out += [
        Statistic(
            "blink_duration_cv",
            "blink durations, CV",
            _cv(shapes[:, 0]) if len(shapes) else float("nan"),
            len(shapes),
            "blinks",
        ),
        Statistic(
            "blink_closure_sd",
            "blink closures, s.d.",
            float(np.std(shapes[:, 1])) if len(shapes) > 1 else float("nan"),
            len(shapes),
            "blinks",
        ),
    ]
    near = sum(m.on_listener[0] for m in materials), sum(m.on_listener[1] for m in materials)
    out.append(
        Statistic(
            "gaze_on_listener",
            "speaking time with the gaze on the listener",
            _share(*near),
            near[1],
            "frames",
        )
    )
    return out
