"""Silent pauses from energy (paper 3.2, 3.3), audible breaths among them; filled pauses after
Goto, Itou & Hayamizu (1999)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from paraface.analysis.frames import MEL_CENTRES_HZ, Frames
from paraface.analysis.loudness import noise_floor_db
from paraface.analysis.model import FRAME_PERIOD_S, Interval, Pause, PitchTrack, hz_to_st
from paraface.analysis.runs import true_runs
from paraface.audio import Signal
from paraface.profile import PauseParams

FILLER_WORDS = frozenset({"uh", "um", "er", "erm", "err", "hmm", "uhm", "ah", "eh", "mm"})
_REFINE_WINDOW_S = 0.005
_REFINE_SEARCH_S = 0.02
_LOW_BANDS = MEL_CENTRES_HZ < 1000.0  # where a voice's harmonics put most of its energy
_HIGH_BANDS = MEL_CENTRES_HZ >= 2500.0  # where a sibilant puts most of its energy


@dataclass(frozen=True)
class SpeechLevels:
    floor_db: float  # the noise floor: a low percentile of the frames (not digital silence)
    speech_db: float  # the speech level: their 95th percentile
    threshold_db: float | None  # between pause and speech; None where no speech stands out


def speech_levels(power_db: np.ndarray, params: PauseParams) -> SpeechLevels | None:
    """The levels of frames of power (None when all are digital silence). The threshold sits
    ``threshold_fraction`` of the way from the noise floor to the speech level, and at least
    ``threshold_min_above_floor_db`` above the floor. The live mode asks this of its history."""
    live = power_db[power_db > params.digital_silence_dbfs]
    if len(live) == 0:
        return None
    floor = noise_floor_db(power_db, params.digital_silence_dbfs)
    speech = float(np.percentile(live, 95))
    if speech - floor < params.min_speech_range_db:
        return SpeechLevels(floor, speech, None)
    rise = max(params.threshold_min_above_floor_db, params.threshold_fraction * (speech - floor))
    return SpeechLevels(floor, speech, floor + rise)


def speech_threshold_db(frames: Frames, params: PauseParams) -> float | None:
    """Energy threshold between pause and speech, or None where no speech level stands out."""
    levels = speech_levels(frames.power_db, params)
    return None if levels is None else levels.threshold_db


def breath_like(
    power_db: np.ndarray, mel_db: np.ndarray, levels: SpeechLevels, params: PauseParams
) -> np.ndarray:
    """Frames (rows of ``mel_db``) that sound like breath, not speech: noise that stands out
    of the noise floor (by ``threshold_min_above_floor_db``: the room's own noise and digital
    zeros are silence) but lies at least ``breath_min_below_speech_db`` below the speech
    level, with neither a voice's
    low-frequency energy nor a sibilant's high one. An in-breath is 12-30 dB below the
    speech and broadband; the voiceless consonants that share that shape (/f/, /h/, a
    stop's burst) are too short to make a pause on their own. Offline over all frames, live
    one frame at a time."""
    if not params.breaths or levels.threshold_db is None:
        return np.zeros(len(power_db), dtype=bool)
    band = 10.0 ** (np.atleast_2d(mel_db).astype(np.float64) / 10.0)
    total = band.sum(axis=1)
    low = 10.0 * np.log10(band[:, _LOW_BANDS].sum(axis=1) / total)
    high = 10.0 * np.log10(band[:, _HIGH_BANDS].sum(axis=1) / total)
    return (
        (power_db >= levels.floor_db + params.threshold_min_above_floor_db)
        & (power_db <= levels.speech_db - params.breath_min_below_speech_db)
        & (low < params.breath_max_low_share_db)
        & (high < params.breath_max_high_share_db)
    )


def breath_mask(frames: Frames, params: PauseParams) -> np.ndarray:
    """:func:`breath_like` over a recording's frames."""
    levels = speech_levels(frames.power_db, params)
    if levels is None:
        return np.zeros(len(frames.power_db), dtype=bool)
    return breath_like(frames.power_db, frames.mel_db, levels, params)


def silent_mask(frames: Frames, params: PauseParams) -> np.ndarray:
    """True for frames without speech: below the speech threshold, or breath (all frames
    where no speech stands out)."""
    threshold = speech_threshold_db(frames, params)
    if threshold is None:
        return np.ones(len(frames.power_db), dtype=bool)
    breath = breath_mask(frames, params)
    quiet = (frames.power_db < threshold) | breath
    min_speech = round(params.min_speech_s / FRAME_PERIOD_S)
    for a, b in true_runs(~quiet):
        # blips (clicks, lip smacks) inside silence or inside a breath are not speech; a
        # stop's release between its closure and its aspiration is
        if b - a < min_speech and a > 0 and b < len(quiet) and breath[a - 1] == breath[b]:
            quiet[a:b] = True
    return quiet


def silent_pauses(
    signal: Signal, frames: Frames, quiet: np.ndarray, params: PauseParams
) -> list[Pause]:
    """Stretches without speech between speech that hold ``min_silence_s`` of quiet on end,
    or ``breath_min_s`` of breath; leading and trailing quiet is not a pause. Boundaries on
    quiet are refined on a 5 ms energy to well inside 30 ms."""
    if quiet.all():
        return []
    threshold = speech_threshold_db(frames, params)
    breath = breath_mask(frames, params)
    n = len(quiet)
    pauses = []
    for a, b in true_runs(quiet):
        if a == 0 or b == n or not is_pause(quiet[a:b] & ~breath[a:b], breath[a:b], params):
            continue
        start, end = a * FRAME_PERIOD_S, (b - 1) * FRAME_PERIOD_S
        if not breath[a]:
            start = _refine(signal, start, threshold, entering=True)
        if not breath[b - 1]:
            end = _refine(signal, end, threshold, entering=False)
        breathing = bool(breath[a:b].sum() * FRAME_PERIOD_S >= params.breath_min_s - 1e-9)
        if breathing or end - start >= params.min_silence_s:  # a breath's edges stay framed
            pauses.append(Pause(start_s=start, end_s=end, kind="silent", breath=breathing))
    return pauses


def is_pause(silence: np.ndarray, breath: np.ndarray, params: PauseParams) -> bool:
    """Whether a stretch without speech (its frames: ``silence`` below the threshold,
    ``breath`` heard as breath) is a pause, by :func:`pause_rule`."""
    longest = max((b - a for a, b in true_runs(silence)), default=0)
    return pause_rule(longest, int(breath.sum()), params)


def pause_rule(longest_silence: int, breath_frames: int, params: PauseParams) -> bool:
    """A stretch without speech is a pause when it holds ``min_silence_s`` of silence on end
    (the paper's rule) or ``breath_min_s`` of breath in all (a stop's release or an /f/ is
    shorter). In frames; the live mode asks it of the stretch heard so far."""
    return (
        longest_silence * FRAME_PERIOD_S >= params.min_silence_s - 1e-9
        or breath_frames * FRAME_PERIOD_S >= params.breath_min_s - 1e-9
    )


def edge_quiet(quiet: np.ndarray, duration_s: float, margin_s: float) -> list[Pause]:
    """The quiet before the first speech and after the last, at frame resolution, less
    ``margin_s`` next to the speech. They are not pauses, but the recogniser need not hear
    them either."""
    runs = true_runs(quiet)
    edges = []
    if runs and runs[0][0] == 0:
        edges.append(Pause(0.0, max(runs[0][1] * FRAME_PERIOD_S - margin_s, 0.0), "silent"))
    if runs and runs[-1][1] == len(quiet) and runs[-1][0] > 0:
        edges.append(
            Pause(min(runs[-1][0] * FRAME_PERIOD_S + margin_s, duration_s), duration_s, "silent")
        )
    return edges


def _refine(signal: Signal, t: float, threshold_db: float | None, *, entering: bool) -> float:
    """Move a frame-level boundary to where a 5 ms energy crosses the threshold."""
    if threshold_db is None:
        return t
    rate = signal.sample_rate
    win = round(_REFINE_WINDOW_S * rate)
    lo = max(0, round((t - _REFINE_SEARCH_S) * rate))
    hi = min(len(signal.samples), round((t + _REFINE_SEARCH_S) * rate))
    x = signal.samples[lo:hi].astype(np.float64)
    x = x - x.mean()
    if len(x) < 2 * win:
        return t
    n_blocks = len(x) // win
    energy = 10 * np.log10(np.mean(x[: n_blocks * win].reshape(n_blocks, win) ** 2, axis=1) + 1e-20)
    quiet = energy < threshold_db
    centres = lo / rate + (np.arange(n_blocks) + 0.5) * _REFINE_WINDOW_S
    if entering:  # the first quiet block after the last loud one before t
        loud_before = np.flatnonzero(~quiet & (centres <= t))
        return float(centres[loud_before[-1]] + _REFINE_WINDOW_S / 2) if len(loud_before) else t
    loud_after = np.flatnonzero(~quiet & (centres >= t))
    return float(centres[loud_after[0]] - _REFINE_WINDOW_S / 2) if len(loud_after) else t


def filled_pauses(
    frames: Frames,
    pitch: PitchTrack,
    silent: np.ndarray,
    params: PauseParams,
    words: tuple[Interval, ...] = (),
) -> list[Pause]:
    """Voiced stretches of at least ``filled_min_s`` with level f0 and a stable spectrum.

    After Goto et al. (1999): a filled pause ("errr", "umm") is a vowel held with little
    F0 movement and little change of the spectral envelope, which lexical vowels of normal
    length are not. Filler words of a known transcript count too.
    """
    n = min(len(pitch.f0_hz), len(frames.power_db))
    voiced = pitch.voiced[:n] & ~silent[:n]
    st = np.where(voiced, hz_to_st(np.maximum(pitch.f0_hz[:n], 1e-9)), np.nan)
    half = max(1, round(params.filled_stability_window_s / 2 / FRAME_PERIOD_S))
    slope = np.abs(_centred_difference(st, half)) / (2 * half * FRAME_PERIOD_S)
    spectral = _centred_difference(frames.mel_db[:n].astype(np.float64), half)
    spectral_change = np.mean(np.abs(spectral), axis=1)
    steady = (
        voiced
        & (slope <= params.filled_max_f0_slope_st_per_s)
        & (spectral_change <= params.filled_max_spectral_change_db)
    )
    min_frames = round(params.filled_min_s / FRAME_PERIOD_S)
    found = []
    for a, b in true_runs(steady):
        if b - a < min_frames:
            continue
        span = st[a:b]
        if np.nanmax(span) - np.nanmin(span) > params.filled_max_f0_range_st:
            continue
        # the stability window reaches half a window beyond the run's frames on each side
        found.append(((a - half) * FRAME_PERIOD_S, (b - 1 + half) * FRAME_PERIOD_S))
    found += [(w.start_s, w.end_s) for w in words if w.label.lower().strip(".,!?") in FILLER_WORDS]
    return [Pause(start_s=max(0.0, s), end_s=e, kind="filled") for s, e in _merge(found)]


def _centred_difference(x: np.ndarray, half: int) -> np.ndarray:
    """``x[i + half] - x[i - half]``, NaN where that reaches past either end."""
    out = np.full(x.shape, np.nan)
    out[half:-half] = x[2 * half :] - x[: -2 * half]
    return out


def _merge(spans: list[tuple[float, float]]) -> list[tuple[float, float]]:
    merged: list[tuple[float, float]] = []
    for s, e in sorted(spans):
        if merged and s <= merged[-1][1]:
            merged[-1] = (merged[-1][0], max(merged[-1][1], e))
        else:
            merged.append((s, e))
    return merged
