"""Short-time spectra shared by loudness, pause and phone-boundary detection (computed once)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.fft
import scipy.sparse
from numpy.lib.stride_tricks import sliding_window_view

from paraface.analysis.model import FRAME_PERIOD_S, n_frames_for
from paraface.audio import Signal
from paraface.filters import butter_highpass, rest_state, sosfilt

N_MEL_BANDS = 32
_BLOCK_FRAMES = 256  # blocks of spectra small enough to stay in cache and reuse memory
_DB_FLOOR = -200.0


@dataclass(frozen=True, eq=False)
class Frames:
    """Per 10 ms frame (frame ``i`` centred at ``i * 0.01`` s)."""

    power_db: np.ndarray = field(repr=False)  # (n,), mean windowed power, dB re full scale
    mel_db: np.ndarray = field(repr=False)  # (n, N_MEL_BANDS), log mel spectrum, dB
    window_s: float


_FILTER_BLOCK = 1 << 20  # samples; the filter state carries across blocks


def highpassed_into(out: np.ndarray, offset: int, signal: Signal, cutoff_hz: float = 60.0) -> None:
    """Remove DC offset and rumble, which would otherwise count as energy in pauses, writing
    float32 into ``out[offset:]`` block by block (the same values as one pass; a float64
    copy of an hour would be 460 MB)."""
    sos = butter_highpass(4, cutoff_hz, signal.sample_rate)
    state = rest_state(sos)
    x = signal.samples
    for start in range(0, len(x), _FILTER_BLOCK):
        y, state = sosfilt(sos, x[start : start + _FILTER_BLOCK], state)
        out[offset + start : offset + start + len(y)] = y


def compute_frames(signal: Signal, *, window_s: float) -> Frames:
    """Hann-windowed power and log-mel spectrum every 10 ms."""
    rate = signal.sample_rate
    hop = round(FRAME_PERIOD_S * rate)
    win_len = round(window_s * rate)
    n_fft = 1 << int(np.ceil(np.log2(win_len)))
    n = n_frames_for(signal.duration_s)
    padded = np.zeros(len(signal.samples) + 2 * (win_len // 2) + hop, dtype=np.float32)
    highpassed_into(padded, win_len // 2, signal)
    windows = sliding_window_view(padded, win_len)[::hop][:n]  # a view: nothing is copied
    window = np.hanning(win_len).astype(np.float32)
    # each bin feeds at most two bands: a sparse product is cheap and, unlike a BLAS one,
    # starts no threads to compete with worker processes for the cores
    mel = scipy.sparse.csr_array(mel_matrix(n_fft, rate).astype(np.float32))
    power_db = np.empty(n)
    mel_db = np.empty((n, N_MEL_BANDS), dtype=np.float32)
    norm = 1.0 / float(np.sum(window.astype(np.float64) ** 2))
    for start in range(0, n, _BLOCK_FRAMES):
        segs = windows[start : start + _BLOCK_FRAMES] * window
        power = np.einsum("ij,ij->i", segs, segs, dtype=np.float64) * norm
        power_db[start : start + len(segs)] = 10 * np.log10(power + 1e-20)
        spec = np.abs(scipy.fft.rfft(segs, n_fft, axis=1)) ** 2  # float32 throughout
        mel_db[start : start + len(segs)] = 10 * np.log10((mel @ spec.T).T + 1e-12)
    return Frames(power_db=np.maximum(power_db, _DB_FLOOR), mel_db=mel_db, window_s=window_s)


def _mel_edges_hz() -> np.ndarray:
    """The N_MEL_BANDS + 2 edges of the triangular mel filters, 60 Hz to 7.6 kHz."""

    def to_mel(f: np.ndarray) -> np.ndarray:
        return 2595.0 * np.log10(1.0 + f / 700.0)

    def from_mel(m: np.ndarray) -> np.ndarray:
        return 700.0 * (10 ** (m / 2595.0) - 1.0)

    return from_mel(np.linspace(to_mel(np.array(60.0)), to_mel(np.array(7600.0)), N_MEL_BANDS + 2))


MEL_CENTRES_HZ = _mel_edges_hz()[1:-1]


def mel_matrix(n_fft: int, rate: int) -> np.ndarray:
    """Triangular mel filters from 60 Hz to 7.6 kHz, shape (N_MEL_BANDS, n_fft // 2 + 1)."""
    edges = _mel_edges_hz()
    freqs = np.fft.rfftfreq(n_fft, 1.0 / rate)
    lo, mid, hi = edges[:-2, None], edges[1:-1, None], edges[2:, None]
    rising = (freqs[None, :] - lo) / (mid - lo)
    falling = (hi - freqs[None, :]) / (hi - mid)
    return np.clip(np.minimum(rising, falling), 0.0, None)
