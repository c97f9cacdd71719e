"""Running medians and centred convolutions of frame sequences, for the same reason as
``paraface.analysis.peaks``: ``scipy.ndimage`` and ``scipy.signal`` cost more to import
than the few lines they would save."""

from __future__ import annotations

import numpy as np
import scipy.fft
from numpy.lib.stride_tricks import sliding_window_view

_MEDIAN_BLOCK = 1 << 16  # windows per pass: an hour of frames stays a few MB at a time


def running_median(x: np.ndarray, size: int) -> np.ndarray:
    """The median of the ``size`` samples centred on each sample (``size`` odd), the ends
    extended by repeating the first and last samples."""
    if size % 2 == 0:
        raise ValueError("an odd window")
    x = np.asarray(x, dtype=np.float64)
    if len(x) == 0:
        return x.copy()
    half = size // 2
    windows = sliding_window_view(np.pad(x, half, mode="edge"), size)
    out = np.empty(len(x))
    for start in range(0, len(x), _MEDIAN_BLOCK):
        out[start : start + _MEDIAN_BLOCK] = np.median(
            windows[start : start + _MEDIAN_BLOCK], axis=1
        )
    return out


def convolve_same(x: np.ndarray, kernel: np.ndarray) -> np.ndarray:
    """``x`` convolved with ``kernel``, the part of the full convolution centred on ``x``
    and as long, by FFT: a 3 s window over an hour of frames costs milliseconds."""
    x, kernel = np.asarray(x, dtype=np.float64), np.asarray(kernel, dtype=np.float64)
    full = len(x) + len(kernel) - 1
    size = scipy.fft.next_fast_len(full, real=True)
    spectrum = scipy.fft.rfft(x, size) * scipy.fft.rfft(kernel, size)
    start = (len(kernel) - 1) // 2
    return scipy.fft.irfft(spectrum, size)[start : start + len(x)]
