"""Peaks of a frame sequence: local maxima kept apart, and their prominences.

The same definitions as ``scipy.signal.find_peaks`` (a plateau's peak is its middle; a
peak's prominence is its height above the higher of the lowest points between it and the
nearest higher sample on either side), written here because importing ``scipy.signal``
costs more than the whole analysis of a minute of speech (see ``paraface.filters``).
"""

from __future__ import annotations

import numpy as np

_FIRST_LOOK = 64  # frames searched for a higher sample before the search widens


def local_maxima(x: np.ndarray) -> np.ndarray:
    """Indices of the samples (the middle of flat runs) higher than both neighbours; the
    first and last samples are never peaks."""
    x = np.asarray(x, dtype=np.float64)
    if len(x) < 3:
        return np.zeros(0, dtype=np.intp)
    change = np.flatnonzero(np.diff(x) != 0.0)
    starts = np.concatenate(([0], change + 1))  # runs of equal values
    stops = np.concatenate((change, [len(x) - 1]))
    inner = (starts > 0) & (stops < len(x) - 1)
    starts, stops = starts[inner], stops[inner]
    peak = (x[starts - 1] < x[starts]) & (x[stops + 1] < x[stops])
    return (starts[peak] + stops[peak]) // 2


def peaks_apart(x: np.ndarray, min_height: float, distance: int) -> np.ndarray:
    """Local maxima of at least ``min_height``, of which a higher one removes every lower one
    closer than ``distance`` samples."""
    x = np.asarray(x, dtype=np.float64)
    peaks = local_maxima(x)
    peaks = peaks[x[peaks] >= min_height]
    if distance <= 1 or len(peaks) < 2:
        return peaks
    keep = np.ones(len(peaks), dtype=bool)
    # the peaks are in order: those closer than ``distance`` to one are a slice around it
    lows = np.searchsorted(peaks, peaks - distance, side="right")
    highs = np.searchsorted(peaks, peaks + distance, side="left")
    for j in np.argsort(x[peaks])[::-1].tolist():
        if keep[j]:
            keep[lows[j] : highs[j]] = False
            keep[j] = True
    return peaks[keep]


def _nearest_higher(x: np.ndarray, peak: int, step: int) -> int:
    """The nearest index from ``peak`` in direction ``step`` holding a sample higher than
    the peak's, or -1 or len(x) where there is none."""
    height, look = x[peak], _FIRST_LOOK
    while True:
        if step < 0:
            lo = max(0, peak - look)
            higher = np.flatnonzero(x[lo:peak] > height)
            if higher.size:
                return lo + int(higher[-1])
            if lo == 0:
                return -1
        else:
            hi = min(len(x), peak + 1 + look)
            higher = np.flatnonzero(x[peak + 1 : hi] > height)
            if higher.size:
                return peak + 1 + int(higher[0])
            if hi == len(x):
                return len(x)
        look *= 4


def prominent_peaks(x: np.ndarray, min_prominence: float) -> tuple[np.ndarray, np.ndarray]:
    """``(peaks, prominences)`` of the local maxima whose prominence is at least
    ``min_prominence``."""
    x = np.asarray(x, dtype=np.float64)
    peaks = local_maxima(x)
    prominence = np.empty(len(peaks))
    for k, peak in enumerate(peaks.tolist()):
        left = x[_nearest_higher(x, peak, -1) + 1 : peak + 1].min()
        right = x[peak : _nearest_higher(x, peak, 1)].min()
        prominence[k] = x[peak] - max(left, right)
    keep = prominence >= min_prominence
    return peaks[keep], prominence[keep]
