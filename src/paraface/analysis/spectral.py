"""Phone-like boundaries from spectral change alone: fast, no recogniser, no phone labels."""

from __future__ import annotations

import itertools

import numpy as np

from paraface.analysis.frames import Frames
from paraface.analysis.model import FRAME_PERIOD_S, SILENCE, SPOKEN_NOISE, Interval, Pause
from paraface.analysis.peaks import peaks_apart
from paraface.analysis.phones import tidy
from paraface.profile import PhoneParams


def spectral_segments(
    frames: Frames,
    silent: np.ndarray,
    pauses: list[Pause],
    params: PhoneParams,
    *,
    duration_s: float,
) -> tuple[Interval, ...]:
    """Boundaries at peaks of spectral novelty (the log-mel distance between the two frames
    before and the two after a point); speech segments are labelled ``SPN`` (speech, phone
    unknown) and quiet ones ``SIL``."""
    mel = frames.mel_db.astype(np.float64)
    n = len(mel)
    before = (np.roll(mel, 1, axis=0) + np.roll(mel, 2, axis=0)) / 2
    after = (mel + np.roll(mel, -1, axis=0)) / 2
    novelty = np.sqrt(np.mean((after - before) ** 2, axis=1))
    novelty[:2] = novelty[-1:] = 0.0
    speech = novelty[~silent[:n]]
    scale = float(np.median(speech)) if len(speech) else 1.0
    distance = max(1, round(params.spectral_min_segment_s / FRAME_PERIOD_S))
    peaks = peaks_apart(novelty, params.spectral_peak_threshold * scale, distance)
    cuts = {0.0, duration_s}
    cuts.update(float(p * FRAME_PERIOD_S - FRAME_PERIOD_S / 2) for p in peaks)
    for pause in pauses:
        cuts.update((pause.start_s, pause.end_s))
    edges = sorted(cuts)
    segments = []
    for a, b in itertools.pairwise(edges):
        mid = min(n - 1, round((a + b) / 2 / FRAME_PERIOD_S))
        in_pause = any(p.start_s <= (a + b) / 2 <= p.end_s for p in pauses)
        label = SILENCE if in_pause or silent[mid] else SPOKEN_NOISE
        segments.append(Interval(round(a, 4), round(b, 4), label))
    return tidy(segments, duration_s)
