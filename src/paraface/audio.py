"""Load any common audio file as the one signal every stage works on: mono float32 at 16 kHz."""

from __future__ import annotations

import dataclasses
import re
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
    warnings: tuple[str, ...] = ()  # what the file says of itself that is not so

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
    """Read a WAV, FLAC, OGG or MP3 file, mix it to mono and resample it to 16 kHz.

    The file is read in blocks, each mixed down and resampled as it comes, so an hour of
    44.1 kHz stereo needs the memory of the 16 kHz mono result (230 MB), not of the file
    as float64 (2.5 GB)."""
    path = Path(path)
    if not path.exists():
        raise InputError(path, "no such file")
    if path.is_dir():
        raise InputError(path, "is a folder, not an audio file")
    try:
        with soundfile.SoundFile(path) as handle:
            rate, channels, frames = int(handle.samplerate), int(handle.channels), handle.frames
            _check_header(str(path), rate, channels, frames)
            mono = _read_mono(handle, rate)
            warnings = _truncation(handle, frames / rate)
    except (soundfile.LibsndfileError, RuntimeError, TypeError) as exc:
        detail = str(exc).split(":")[-1].strip() or "unknown format"
        raise InputError(path, f"not a readable audio file ({detail})") from None
    if not np.isfinite(mono).all():
        raise InputError(path, "contains NaN or infinite samples")
    return dataclasses.replace(_finish(mono, rate, channels, str(path)), warnings=warnings)


def _truncation(handle: soundfile.SoundFile, present_s: float) -> tuple[str, ...]:
    """A file cut short (a copy that stopped, a download that broke): its header promises
    more audio than there is. libsndfile reads what is there and says so in its log."""
    found = re.search(r"^data\s*:\s*(\d+)\s*\(should be (\d+)\)", handle.extra_info, re.M)
    if found is None:
        return ()
    declared, present = (int(x) for x in found.groups())
    if declared <= present:
        return ()
    promised_s = present_s * declared / max(present, 1)
    return (f"truncated: the header says {promised_s:.2f} s, {present_s:.2f} s are there",)


_BLOCK_S = 10.0


def _read_mono(handle: soundfile.SoundFile, rate: int) -> np.ndarray:
    """Blocks of float32, mixed to mono and resampled by one streaming resampler, into one
    array allocated once (joining pieces at the end would need twice the memory)."""
    resampler = None
    if rate != ANALYSIS_RATE_HZ:
        resampler = soxr.ResampleStream(rate, ANALYSIS_RATE_HZ, 1, dtype="float32", quality="HQ")
    out = np.empty(int(np.ceil(handle.frames * ANALYSIS_RATE_HZ / rate)) + 64, dtype=np.float32)
    filled = 0
    block = max(1, int(_BLOCK_S * rate))
    while True:
        data = handle.read(block, dtype="float32", always_2d=True)
        last = len(data) < block
        mono = data.mean(axis=1, dtype=np.float32) if data.shape[1] > 1 else data[:, 0]
        if resampler is not None:
            mono = resampler.resample_chunk(mono, last=last)
        if filled + len(mono) > len(out):
            out = np.concatenate([out, np.empty(len(mono), dtype=np.float32)])
        out[filled : filled + len(mono)] = mono
        filled += len(mono)
        if last:
            return out[:filled]


def _check_header(name: str, rate: int, channels: int, frames: int) -> None:
    if not MIN_INPUT_RATE_HZ <= rate <= MAX_INPUT_RATE_HZ:
        raise InputError(
            name,
            f"sample rate {rate} Hz is outside {MIN_INPUT_RATE_HZ}-{MAX_INPUT_RATE_HZ} Hz",
        )
    if frames == 0 or channels == 0:
        raise InputError(name, "contains no audio samples")
    duration = frames / rate
    if duration < MIN_DURATION_S:
        raise InputError(
            name, f"is {duration:.3f} s long; at least {MIN_DURATION_S} s of audio is needed"
        )


def _finish(mono: np.ndarray, rate: int, channels: int, name: str) -> Signal:
    return Signal(
        samples=np.ascontiguousarray(mono, dtype=np.float32),
        sample_rate=ANALYSIS_RATE_HZ,
        path=name,
        source_sample_rate=rate,
        source_channels=channels,
    )


def _prepare(data: np.ndarray, rate: int, name: str) -> Signal:
    _check_header(name, rate, int(data.shape[1]), int(data.shape[0]))
    if not np.isfinite(data).all():
        raise InputError(name, "contains NaN or infinite samples")
    mono = data.mean(axis=1)
    if rate != ANALYSIS_RATE_HZ:
        mono = soxr.resample(mono, rate, ANALYSIS_RATE_HZ, quality="HQ")
    return _finish(mono, rate, int(data.shape[1]), name)
