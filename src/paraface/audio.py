"""Load any common audio file as the one signal every stage works on: mono float32 at 16 kHz."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import soundfile
import soxr

from paraface.errors import InputError

ANALYSIS_RATE_HZ = 16_000
MIN_DURATION_S = 0.3
MIN_INPUT_RATE_HZ = 8_000
MAX_INPUT_RATE_HZ = 192_000


@dataclass(frozen=True, eq=False)
class Signal:
    """Mono speech at :data:`ANALYSIS_RATE_HZ`; ``samples`` is float32 of shape ``(n,)``."""

    samples: np.ndarray = field(repr=False)
    sample_rate: int
    path: str
    source_sample_rate: int
    source_channels: int

    @property
    def duration_s(self) -> float:
        return len(self.samples) / self.sample_rate


def from_array(samples: np.ndarray, *, sample_rate: int, name: str = "<array>") -> Signal:
    """Make a :class:`Signal` from samples of shape ``(n,)`` or ``(n, channels)``.

    >>> sig = from_array(np.zeros(8000), sample_rate=8000)
    >>> sig.sample_rate, len(sig.samples)
    (16000, 16000)
    """
    data = np.asarray(samples, dtype=np.float64)
    if data.ndim == 1:
        data = data[:, None]
    if data.ndim != 2:
        raise InputError(name, f"expected samples of shape (n,) or (n, channels), got {data.shape}")
    return _prepare(data, sample_rate, name)


def load(path: str | Path) -> Signal:
    """Read a WAV, FLAC, OGG or MP3 file, mix it to mono and resample it to 16 kHz."""
    path = Path(path)
    if not path.exists():
        raise InputError(path, "no such file")
    if path.is_dir():
        raise InputError(path, "is a folder, not an audio file")
    try:
        data, rate = soundfile.read(path, dtype="float64", always_2d=True)
    except (soundfile.LibsndfileError, RuntimeError, TypeError) as exc:
        detail = str(exc).split(":")[-1].strip() or "unknown format"
        raise InputError(path, f"not a readable audio file ({detail})") from None
    return _prepare(data, int(rate), str(path))


def _prepare(data: np.ndarray, rate: int, name: str) -> Signal:
    if not MIN_INPUT_RATE_HZ <= rate <= MAX_INPUT_RATE_HZ:
        raise InputError(
            name,
            f"sample rate {rate} Hz is outside {MIN_INPUT_RATE_HZ}-{MAX_INPUT_RATE_HZ} Hz",
        )
    if data.shape[0] == 0 or data.shape[1] == 0:
        raise InputError(name, "contains no audio samples")
    duration = data.shape[0] / rate
    if duration < MIN_DURATION_S:
        raise InputError(
            name, f"is {duration:.3f} s long; at least {MIN_DURATION_S} s of audio is needed"
        )
    if not np.isfinite(data).all():
        raise InputError(name, "contains NaN or infinite samples")
    mono = data.mean(axis=1)
    if rate != ANALYSIS_RATE_HZ:
        mono = soxr.resample(mono, rate, ANALYSIS_RATE_HZ, quality="HQ")
    return Signal(
        samples=np.ascontiguousarray(mono, dtype=np.float32),
        sample_rate=ANALYSIS_RATE_HZ,
        path=name,
        source_sample_rate=rate,
        source_channels=int(data.shape[1]),
    )
