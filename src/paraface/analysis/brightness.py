"""Spectral brightness per frame: where the energy of the log-mel spectrum sits, 0..1.

Rounded lips lower the formants and spread lips raise them (Stevens 1998), so over voiced
frames brightness is the acoustic trace of lip shape that the fallback lip sync reads when
there are no phone labels (``--phones spectral``)."""

from __future__ import annotations

import numpy as np

_LOW_BAND, _HIGH_BAND = 2, 24  # about 150 Hz to 3.5 kHz: the formant region
_RANGE_DB = 30.0


def mel_brightness(mel_db: np.ndarray) -> np.ndarray:
    """Per row of log-mel spectra: the mean mel band of the formant region, each band
    weighted by its level within 30 dB of the frame's strongest (a dB weighting: linear
    power would let F1 outweigh the higher formants that rounding and spreading move),
    scaled to 0..1."""
    bands = np.atleast_2d(mel_db)[:, _LOW_BAND:_HIGH_BAND].astype(np.float64)
    power = np.maximum(bands - (bands.max(axis=1, keepdims=True) - _RANGE_DB), 0.0)
    index = np.arange(bands.shape[1]) / (bands.shape[1] - 1)
    centroid = power @ index / np.maximum(power.sum(axis=1), 1e-12)
    return centroid


def brightness_stats(voiced_brightness: np.ndarray) -> tuple[float, float]:
    """A speaker's usual brightness and its spread (median and interquartile range, at
    least 0.05) over voiced frames; 0.5 and 0.1 with fewer than 10."""
    if voiced_brightness.size < 10:
        return 0.5, 0.1
    q1, median, q3 = np.percentile(voiced_brightness, [25, 50, 75])
    return float(median), max(float(q3 - q1), 0.05)
