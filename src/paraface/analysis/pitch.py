"""f0 every 10 ms in two passes, the second within the speaker's own range (paper 3.1)."""

from __future__ import annotations

import inspect
from collections.abc import Callable
from dataclasses import replace
from functools import partial
from typing import Literal

import numpy as np
import pysptk

from paraface.analysis.model import FRAME_PERIOD_S, PitchTrack, hz_to_st, n_frames_for
from paraface.analysis.runs import true_runs
from paraface.analysis.smoothing import running_median
from paraface.analysis.workers import process_count, start_child
from paraface.audio import Signal
from paraface.profile import PitchParams

# pysptk's own RAPT without its type-converting wrapper, which inspects the signature on every
# call (a tenth of a live pitch step); the samples are given as float32, as RAPT takes them.
_RAPT = inspect.unwrap(pysptk.rapt)

Tracker = Literal["rapt", "praat"]
TRACKERS: tuple[Tracker, ...] = ("rapt", "praat")
_MIN_VOICED_FRAMES_FOR_RANGE = 20
_MIN_VOICED_FRAMES_FROM_EXCERPTS = 100
_BACKGROUND_MIN_S = 8.0


def start_pitch_tracking(
    signal: Signal, params: PitchParams, *, tracker: Tracker = "rapt", jobs: int | None = None
) -> Callable[[], PitchTrack]:
    """:func:`track_pitch`, in a forked worker process where ``jobs`` allows one, so the caller
    can compute frames and loudness meanwhile; returns a function that waits for the track.

    Short recordings are tracked when the function is called: a worker would cost more.
    """
    track = partial(track_pitch, signal, params, tracker=tracker)
    if process_count(jobs) < 2 or signal.duration_s < _BACKGROUND_MIN_S:
        return track
    return start_child(track)


QUIET_DBFS = -35.0  # speech whose loud frames are below this is raised for the tracker
TRACKING_DBFS = -20.0  # ... to this level of its loud frames
MAX_GAIN_DB = 60.0
_LEVEL_FRAME_S = 0.05
_LEVEL_CHUNK_SAMPLES = 1 << 20  # 8 MB of float64 at a time


def level_gain(speech_level_dbfs: float) -> float:
    """The gain that brings quiet speech (a distant microphone, an unnormalised take) to a
    level the trackers hear: RAPT's voicing decision and Praat's silence threshold are
    absolute, so speech 40 dB down loses its pitch. Speech at usual levels is left as it is
    (gain 1)."""
    if not np.isfinite(speech_level_dbfs) or speech_level_dbfs >= QUIET_DBFS:
        return 1.0
    return float(10 ** (min(TRACKING_DBFS - speech_level_dbfs, MAX_GAIN_DB) / 20))


def speech_level_dbfs(samples: np.ndarray, rate: int) -> float:
    """The level of the loud frames: the 95th percentile of 50 ms frames' power, in dBFS."""
    size = max(1, round(_LEVEL_FRAME_S * rate))
    usable = len(samples) // size * size
    if usable == 0:
        return float("-inf")
    frames = samples[:usable].reshape(-1, size)
    rows = max(1, _LEVEL_CHUNK_SAMPLES // size)  # in float64 a chunk at a time, not all of it
    power = np.concatenate(
        [
            np.mean(np.asarray(frames[i : i + rows], np.float64) ** 2, axis=1)
            for i in range(0, len(frames), rows)
        ]
    )
    return float(10 * np.log10(np.percentile(power, 95) + 1e-30))


def track_pitch(signal: Signal, params: PitchParams, *, tracker: Tracker = "rapt") -> PitchTrack:
    """Track f0 with ``tracker``; 0 marks unvoiced frames.

    A first pass over the wide search range finds the speaker's distribution; floor and
    ceiling for the second pass are quantiles of it times factors (after Hirst 2011:
    0.75 x first quartile, 1.5 x third quartile), which removes most octave errors. Quiet
    speech is raised first (:func:`level_gain`).
    """
    gain = level_gain(speech_level_dbfs(signal.samples, signal.sample_rate))
    if gain != 1.0:
        signal = replace(signal, samples=(signal.samples * np.float32(gain)).astype(np.float32))
    voiced = _voiced_in_excerpts(tracker, signal, params)
    if voiced is None:  # a short or mostly silent recording: the first pass hears all of it
        wide = _wide_pass(tracker, signal, params)
        voiced = wide[wide > 0]
        if len(voiced) < _MIN_VOICED_FRAMES_FOR_RANGE:  # no speaker to learn a range from
            return _cleaned(wide, params, tracker, params.search_floor_hz, params.search_ceiling_hz)
    floor = max(
        params.search_floor_hz,
        params.floor_factor * float(np.quantile(voiced, params.floor_quantile)),
    )
    ceiling = min(
        params.search_ceiling_hz,
        params.ceiling_factor * float(np.quantile(voiced, params.ceiling_quantile)),
    )
    f0 = _run(tracker, signal, floor, ceiling, chunk_s=params.chunk_s, pad_s=params.chunk_pad_s)
    return _cleaned(f0, params, tracker, floor, ceiling)


def _cleaned(
    f0: np.ndarray, params: PitchParams, tracker: Tracker, floor_hz: float, ceiling_hz: float
) -> PitchTrack:
    f0 = trim_voicing_edges(remove_octave_jumps(f0, params), params.edge_max_step_st)
    return PitchTrack(f0_hz=f0, tracker=tracker, floor_hz=floor_hz, ceiling_hz=ceiling_hz)


def _voiced_in_excerpts(tracker: Tracker, signal: Signal, params: PitchParams) -> np.ndarray | None:
    """Voiced f0 of the first, wide pass over excerpts of a long recording, or None.

    The first pass is only there for two quantiles of the speaker's f0. Evenly spaced
    excerpts totalling ``range_sample_s`` hold enough of the voice for them at a fraction
    of the cost of a full pass. None where the recording is too short for excerpts or they
    hold less than a second of voicing (they fell into silence).
    """
    excerpts = _excerpts(signal, params.range_sample_s, params.range_excerpt_s)
    if len(excerpts) < 2:
        return None
    f0 = np.concatenate([_wide_pass(tracker, e, params) for e in excerpts])
    voiced = f0[f0 > 0]
    return voiced if len(voiced) >= _MIN_VOICED_FRAMES_FROM_EXCERPTS else None


def _wide_pass(tracker: Tracker, signal: Signal, params: PitchParams) -> np.ndarray:
    return _run(
        tracker,
        signal,
        params.search_floor_hz,
        params.search_ceiling_hz,
        chunk_s=params.chunk_s,
        pad_s=params.chunk_pad_s,
    )


def _excerpts(signal: Signal, total_s: float, excerpt_s: float) -> list[Signal]:
    """Evenly spaced excerpts of ``excerpt_s`` totalling about ``total_s``, first and last at
    the ends; the whole signal where it is not at least twice ``total_s`` long."""
    count = round(total_s / excerpt_s)
    if count < 2 or signal.duration_s < 2 * total_s:
        return [signal]
    length = round(excerpt_s * signal.sample_rate)
    starts = np.linspace(0, len(signal.samples) - length, count).round().astype(int)
    return [replace(signal, samples=signal.samples[s : s + length]) for s in starts]


def _run(
    tracker: Tracker,
    signal: Signal,
    floor_hz: float,
    ceiling_hz: float,
    *,
    chunk_s: float = np.inf,
    pad_s: float = 0.0,
) -> np.ndarray:
    """f0 on the 10 ms grid; a long recording in chunks of ``chunk_s`` that each hear
    ``pad_s`` more on both sides (kept only where they are not the edge), so the tracker's
    memory stays that of one chunk however long the recording."""
    n = n_frames_for(signal.duration_s)
    hop = round(FRAME_PERIOD_S * signal.sample_rate)
    step, pad = (
        round(chunk_s / FRAME_PERIOD_S) if np.isfinite(chunk_s) else n,
        round(pad_s / FRAME_PERIOD_S),
    )
    out = np.zeros(n)
    for first in range(0, n, max(step, 1)):
        lo = max(first - pad, 0)
        hi = min(first + step + pad, n)
        piece = replace(signal, samples=signal.samples[lo * hop : hi * hop])
        f0 = _track_once(tracker, piece, floor_hz, ceiling_hz, hi - lo)
        keep = min(first + step, n) - first
        out[first : first + keep] = f0[first - lo : first - lo + keep]
    return out


def _track_once(
    tracker: Tracker, signal: Signal, floor_hz: float, ceiling_hz: float, n: int
) -> np.ndarray:
    if tracker == "rapt":
        f0 = rapt(signal, floor_hz, ceiling_hz)
    elif tracker == "praat":
        f0 = _praat(signal, floor_hz, ceiling_hz, n)
    else:
        raise ValueError(f"unknown pitch tracker {tracker!r}; choose from {TRACKERS}")
    out = np.zeros(n)
    m = min(n, len(f0))
    out[:m] = f0[:m]
    return out


def rapt(signal: Signal, floor_hz: float, ceiling_hz: float) -> np.ndarray:
    """RAPT (Talkin 1995), the ESPS get_f0 algorithm inside Snack, which the paper used."""
    hop = round(FRAME_PERIOD_S * signal.sample_rate)
    scaled = np.asarray(signal.samples, np.float32) * np.float32(32768.0)  # 16-bit values
    return _RAPT(
        scaled, fs=signal.sample_rate, hopsize=hop, min=floor_hz, max=ceiling_hz, otype="f0"
    ).astype(np.float64)


def _praat(signal: Signal, floor_hz: float, ceiling_hz: float, n: int) -> np.ndarray:
    """Praat's autocorrelation tracker (Boersma 1993), resampled onto the 10 ms frame grid."""
    import parselmouth

    sound = parselmouth.Sound(signal.samples.astype(np.float64), signal.sample_rate)
    pitch = sound.to_pitch_ac(
        time_step=FRAME_PERIOD_S, pitch_floor=floor_hz, pitch_ceiling=ceiling_hz
    )
    values = np.nan_to_num(pitch.selected_array["frequency"])
    index = np.rint(pitch.xs() / FRAME_PERIOD_S).astype(int)
    keep = (index >= 0) & (index < n)
    out = np.zeros(n)
    out[index[keep]] = values[keep]
    return out


def remove_octave_jumps(f0_hz: np.ndarray, params: PitchParams) -> np.ndarray:
    """Fold short runs that sit about an octave off their neighbourhood back; drop other spikes.

    A run of at most ``octave_jump_max_s`` whose distance to the median of the voiced frames
    around it is at least ``octave_jump_min_st`` is moved by whole octaves when that brings it
    within 3 semitones of the median, and unvoiced otherwise.
    """
    f0 = f0_hz.copy()
    voiced_idx = np.flatnonzero(f0 > 0)
    if len(voiced_idx) < 3:
        return f0
    st = hz_to_st(f0[voiced_idx])
    half = max(1, round(params.octave_context_s / FRAME_PERIOD_S))
    local_median = running_median(st, 2 * half + 1)
    deviation = st - local_median
    off = np.abs(deviation) >= params.octave_jump_min_st
    max_run = max(1, round(params.octave_jump_max_s / FRAME_PERIOD_S))
    for start, stop in true_runs(off):
        if stop - start > max_run:
            continue
        for j in range(start, stop):
            octaves = np.round(deviation[j] / 12.0)
            residual = deviation[j] - 12.0 * octaves
            frame = voiced_idx[j]
            if octaves != 0 and abs(residual) <= 3.0:
                f0[frame] = f0[frame] / 2.0**octaves
            else:
                f0[frame] = 0.0
    return f0


def trim_voicing_edges(f0_hz: np.ndarray, max_step_st: float, edge_frames: int = 4) -> np.ndarray:
    """Unvoice the frames at the start or end of a voiced run that lie beyond a jump.

    Trackers often misjudge the frames where voicing starts or stops, in creaky voice for
    several frames at once. A step of more than ``max_step_st`` in 10 ms is faster than the
    voice can move (Xu & Sun 2002 measured at most about 0.6-0.9 st per 10 ms), so within
    ``edge_frames`` of either end of a run, everything beyond such a step is an error, not
    pitch (the example's "you" climbs 5 st in its last 30 ms in both RAPT and Praat).
    """
    f0 = f0_hz.copy()
    jumps = np.abs(np.diff(hz_to_st(np.maximum(f0, 1e-9)))) > max_step_st
    for a, b in true_runs(f0 > 0):
        if b - a < 3:
            continue
        reach = min(edge_frames, (b - a - 1) // 2)  # at least half of the run survives
        head = np.flatnonzero(jumps[a : a + reach])  # jump k lies between frames k and k+1
        if head.size:
            f0[a : a + head[-1] + 1] = 0.0
        tail = np.flatnonzero(jumps[b - 1 - reach : b - 1])
        if tail.size:
            f0[b - reach + tail[0] : b] = 0.0
    return f0
