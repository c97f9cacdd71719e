"""How activated the voice sounds, against the speaker's own baseline (docs/arousal.md).

Four prosodic cues rise together with vocal arousal in the studies of vocal affect
(Scherer 1986; Banse & Scherer 1996; Juslin & Laukka 2003): a higher f0 level, a wider f0
range, a louder voice and a faster rate of syllables. Each is measured over a sliding
window of speech and compared with its median over the whole recording, the speaker's own
baseline, so that a deep, quiet or slow voice is not read as a calm one. Each deviation is
divided by a fixed scale and the four are averaged: one value per 10 ms frame, 0 at the
baseline, about +1 markedly more activated, about -1 markedly less. No emotion category
is inferred: arousal is the one dimension of affect that prosody carries reliably.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from paraface.analysis.model import FRAME_PERIOD_S, Pause, voiced_st
from paraface.analysis.peaks import prominent_peaks
from paraface.analysis.smoothing import convolve_same, running_median

# 3 s of speech: enough for a dozen syllables and a few pitch accents, so that a window's
# range and rate are not one accent or one long vowel, yet short enough to follow the
# activation from phrase to phrase (an intonation phrase lasts 1-3 s). Measured on the
# example read six times over (docs/arousal.md), the curve spreads by 0.50 with 2 s, 0.31
# with 2.5 s and 0.22 with 3 s. The window slides over the speech frames alone, end to
# end: a pause neither dilutes a rate nor lowers a level, and the values either side of a
# pause meet.
WINDOW_S = 3.0
# the f0 range is the spread of f0 about its level over this shorter window, so that a
# change of level inside the long window is not read as a wider range
LOCAL_S = 1.0
# a few frames of an octave error would widen a window's range by half: voiced frames more
# than OUTLIER_ST (between intonation and an octave) from the median of the
# OUTLIER_CONTEXT_S of voicing around them count as unvoiced here
OUTLIER_ST = 7.0
OUTLIER_CONTEXT_S = 0.5
MIN_VOICED_S = 0.3  # f0 and loudness need this much voicing (Hann-weighted) in a window
# The scales: how far each cue moves for "markedly more activated" (+1). Aroused speech is
# higher, wider in f0, louder and faster (Scherer 1986; Banse & Scherer 1996; Juslin &
# Laukka 2003); the sizes are a choice, not a fit: a moderate step of each makes one unit.
LEVEL_SCALE_ST = 3.0  # the window's mean f0, semitones
RANGE_SCALE = float(np.log(1.5))  # the log of the s.d. of f0: 1.5 times as wide
RANGE_FLOOR_ST = 0.5  # below this s.d. f0 hardly moves: a monotone voice's ratios start here
LOUDNESS_SCALE_DB = 6.0  # the window's mean power of voiced frames, dB
RATE_SCALE_SYL_S = 1.0  # syllable nuclei per second of speech: a fifth of a usual rate
SCALES = {
    "level": LEVEL_SCALE_ST,
    "range": RANGE_SCALE,
    "loudness": LOUDNESS_SCALE_DB,
    "rate": RATE_SCALE_SYL_S,
}
CUES = tuple(SCALES)
# syllable nuclei after de Jong & Wempe (2009): see syllable_nuclei
NUCLEUS_DIP_DB = 2.0  # the dip either side of a peak that makes it a syllable
NUCLEUS_SOFT_DB = 1.0  # a peak's weight goes from 0 to 1 over this either side of the dip
NUCLEUS_SMOOTH_S = 0.05
NUCLEUS_VOICING_S = 0.03  # voicing this near: the decision at one frame is too brittle


def speech_frames(silent: np.ndarray, pauses: Sequence[Pause], n_frames: int) -> np.ndarray:
    """Frames of speech: from the first frame that is not silent to the last, less the
    pauses (de Jong & Wempe's phonation time). The short quiet of a stop's closure is
    speech, and so a level does not move the count of speech frames; a filled pause's held
    vowel is hesitation, not the voice at its level and rate."""
    speech = np.zeros(n_frames, dtype=bool)
    sounding = np.flatnonzero(~np.asarray(silent[:n_frames], dtype=bool))
    if len(sounding) == 0:
        return speech
    speech[sounding[0] : sounding[-1] + 1] = True
    for p in pauses:
        a = max(0, int(np.ceil(p.start_s / FRAME_PERIOD_S - 1e-9)))
        b = min(n_frames, int(np.floor(p.end_s / FRAME_PERIOD_S + 1e-9)) + 1)
        speech[a:b] = False
    return speech


def syllable_nuclei(power_db: np.ndarray, voiced: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Frames of syllable nuclei and each one's weight, after de Jong & Wempe (2009): the
    maxima of the power (smoothed over NUCLEUS_SMOOTH_S) by how far they rise above the
    dips to either side, with voicing within NUCLEUS_VOICING_S. A syllable is a rise and
    fall of loudness around its vowel; voicing drops the peaks of bursts and fricatives.
    A peak that rises NUCLEUS_DIP_DB counts half, NUCLEUS_SOFT_DB more in full and as much
    less not at all, so that a peak near the threshold moves a count a little, not by a
    whole syllable. In dB: a gain moves no peak."""
    half = max(1, round(NUCLEUS_SMOOTH_S / FRAME_PERIOD_S / 2))
    kernel = np.hanning(2 * half + 3)[1:-1]
    smooth = np.convolve(np.asarray(power_db, dtype=float), kernel / kernel.sum(), mode="same")
    low = NUCLEUS_DIP_DB - NUCLEUS_SOFT_DB
    peaks, prominences = prominent_peaks(smooth, low)
    weight = np.clip((prominences - low) / (2 * NUCLEUS_SOFT_DB), 0.0, 1.0)
    reach = round(NUCLEUS_VOICING_S / FRAME_PERIOD_S)
    near_voicing = np.convolve(voiced.astype(float), np.ones(2 * reach + 1), mode="same") > 0.5
    keep = near_voicing[peaks]
    return peaks[keep], weight[keep]


def _hann(seconds: float) -> np.ndarray:
    return np.hanning(round(seconds / FRAME_PERIOD_S) + 2)[1:-1]


def _held(n: int, window: np.ndarray) -> np.ndarray:
    """For each of ``n`` frames, the frame whose window to use: near either end a centred
    window would hold half as much speech, so the first (last) full window's value is
    held; speech shorter than a window is one window, its own baseline."""
    half = len(window) // 2
    if n <= 2 * half:
        return np.full(n, n // 2)
    return np.clip(np.arange(n), half, n - 1 - half)


def _trusted(st: np.ndarray, voiced: np.ndarray) -> np.ndarray:
    """``voiced`` less the frames whose f0 is an outlier (an octave error, mostly)."""
    at = np.flatnonzero(voiced)
    if len(at) == 0:
        return voiced
    size = 2 * max(1, round(OUTLIER_CONTEXT_S / FRAME_PERIOD_S / 2)) + 1
    around = running_median(st[at], size)
    trusted = voiced.copy()
    trusted[at] = np.abs(st[at] - around) <= OUTLIER_ST
    return trusted


def _measured(
    st: np.ndarray, power_db: np.ndarray, voiced: np.ndarray, nuclei: np.ndarray
) -> tuple[dict[str, np.ndarray], np.ndarray]:
    """The four cues over Hann windows of the speech frames (end to end), in their units,
    and where the window held enough voicing for f0 and loudness."""
    window = _hann(WINDOW_S)
    voiced = _trusted(st, voiced)
    v = voiced.astype(float)
    st = np.where(voiced, st, 0.0)

    def windowed(x: np.ndarray, w: np.ndarray = window) -> np.ndarray:
        return convolve_same(x, w)

    weight = np.maximum(windowed(v), 0.0)
    # Hann-weighted seconds of voicing: a window voiced throughout holds WINDOW_S
    enough = weight / window.mean() * FRAME_PERIOD_S >= MIN_VOICED_S
    safe = np.where(enough, weight, 1.0)
    level = windowed(st * v) / safe
    short = _hann(LOCAL_S)
    local_weight = np.maximum(windowed(v, short), 0.0)
    local_ok = local_weight / short.mean() * FRAME_PERIOD_S >= 0.1 * LOCAL_S
    local = np.where(local_ok, windowed(st * v, short) / np.maximum(local_weight, 1e-9), level)
    excursion = np.where(voiced, st - local, 0.0)
    spread = np.sqrt(np.maximum(windowed(excursion**2) / safe, RANGE_FLOOR_ST**2))
    speech_weight = np.maximum(windowed(np.ones(len(v))), 1e-9)
    cues = {
        "level": level,
        "range": np.log(spread),
        "loudness": windowed(power_db * v) / safe,
        "rate": windowed(nuclei) / speech_weight / FRAME_PERIOD_S,
    }
    held = _held(len(v), window)
    return {cue: x[held] for cue, x in cues.items()}, enough[held]


def arousal_cues(
    f0_hz: np.ndarray, power_db: np.ndarray, speech: np.ndarray
) -> dict[str, np.ndarray]:
    """Each cue's deviation from the recording's baseline (its median over the speech)
    over its scale, per frame (``len(f0_hz)``): what :func:`voice_arousal` averages.
    ``power_db`` is each frame's power in dB (any reference: only differences count),
    ``speech`` the frames of :func:`speech_frames`. Finite everywhere: a pause takes the
    values either side of it (linearly), the quiet before and after the speech the nearest
    value; a recording without speech is 0 throughout, a cue without voicing too."""
    n = len(f0_hz)
    inside = np.zeros(n, dtype=bool)
    inside[: min(n, len(speech))] = np.asarray(speech[:n], dtype=bool)
    at = np.flatnonzero(inside)
    if len(at) == 0:
        return {cue: np.zeros(n) for cue in CUES}
    power = np.zeros(n)
    power[: min(n, len(power_db))] = np.asarray(power_db[:n], dtype=float)
    f0 = np.asarray(f0_hz, dtype=float)
    voiced = (f0 > 0) & inside
    nuclei = np.zeros(n)
    peaks, sureness = syllable_nuclei(power, voiced)
    nuclei[peaks] = sureness
    st = voiced_st(f0[at])
    if voiced.any():  # centred, so that the variance does not cancel
        st = st - np.nanmedian(st)
    measured, enough = _measured(st, power[at], voiced[at], nuclei[at])
    valid = np.flatnonzero(enough)
    frames = np.arange(len(at))
    out = {}
    for cue in CUES:
        x = measured[cue]
        if cue != "rate":  # f0 and loudness: windows without voicing take their neighbours'
            if len(valid) == 0:
                out[cue] = np.zeros(n)
                continue
            x = np.interp(frames, valid, x[valid])
        deviation = (x - np.median(x)) / SCALES[cue]
        out[cue] = np.interp(np.arange(n), at, deviation)
    return out


def voice_arousal(f0_hz: np.ndarray, power_db: np.ndarray, speech: np.ndarray) -> np.ndarray:
    """Arousal per 10 ms frame: the mean of the four cues of :func:`arousal_cues`."""
    return np.mean(list(arousal_cues(f0_hz, power_db, speech).values()), axis=0)
