"""Audio blocks for the live engine: a file (at real speed or as fast as possible), raw
16-bit PCM on standard input, or the microphone. Every source yields mono float32 at 16 kHz
in blocks of ``block_s``."""

from __future__ import annotations

import queue
import sys
import time
from collections.abc import Iterator
from typing import BinaryIO

import numpy as np

from paraface.audio import ANALYSIS_RATE_HZ
from paraface.errors import InputError
from paraface.stream.dropouts import Dropouts
from paraface.stream.resample import StreamResampler

BLOCK_S = 0.01


def sample_blocks(
    samples: np.ndarray, *, realtime: bool, block_s: float = BLOCK_S
) -> Iterator[np.ndarray]:
    """Samples at 16 kHz in blocks; with ``realtime`` each block is released when its audio
    would have been heard, against the wall clock (no drift from sleep granularity)."""
    step = round(block_s * ANALYSIS_RATE_HZ)
    begin = time.perf_counter()
    for start in range(0, len(samples), step):
        if realtime:
            due = begin + (start + step) / ANALYSIS_RATE_HZ
            delay = due - time.perf_counter()
            if delay > 0:
                time.sleep(delay)
        yield samples[start : start + step]


def pcm_blocks(
    stream: BinaryIO | None = None, *, rate: int, block_s: float = BLOCK_S
) -> Iterator[np.ndarray]:
    """Raw signed 16-bit little-endian mono PCM at ``rate`` (a TTS engine's pipe), resampled
    to 16 kHz as it arrives."""
    if not 8000 <= rate <= 192_000:
        raise InputError("--rate", f"{rate} Hz is outside 8000..192000")
    if stream is None:
        # unbuffered: the reading thread then holds no lock of sys.stdin's buffer, which the
        # interpreter would wait for at exit (a fatal error on Ctrl-C or `| head -1`)
        stream = open(sys.stdin.fileno(), "rb", buffering=0, closefd=False)  # noqa: SIM115
    resampler = None if rate == ANALYSIS_RATE_HZ else StreamResampler(rate, ANALYSIS_RATE_HZ)
    size = 2 * max(1, round(block_s * rate))
    pending = b""
    while True:
        chunk = stream.read(size - len(pending))
        if not chunk:
            break
        pending += chunk
        if len(pending) < size:
            continue
        yield _converted(pending, resampler, last=False)
        pending = b""
    usable = pending[: len(pending) // 2 * 2]
    if usable or resampler is not None:
        tail = _converted(usable, resampler, last=True)
        if tail.size:
            yield tail


def _converted(data: bytes, resampler: StreamResampler | None, *, last: bool) -> np.ndarray:
    x = np.frombuffer(data, dtype="<i2").astype(np.float32) / 32768.0
    return x if resampler is None else resampler.push(x, last=last)


def mic_blocks(dropouts: Dropouts, *, block_s: float = BLOCK_S) -> Iterator[np.ndarray]:
    """The default input device through sounddevice (PortAudio), until interrupted. An input
    overflow (samples lost before this block) is counted and a block of silence stands in
    for what was lost."""
    try:
        import sounddevice
    except (ImportError, OSError) as exc:  # OSError: the PortAudio library is missing
        raise InputError(
            "--input mic",
            f"needs sounddevice and PortAudio (pip install 'paraface[stream]'; "
            f"apt-get install libportaudio2): {exc}",
        ) from exc
    blocks: queue.Queue[np.ndarray] = queue.Queue()
    step = round(block_s * ANALYSIS_RATE_HZ)

    def callback(data, frames, when, status) -> None:
        if status.input_overflow:
            dropouts.overflows += 1
            blocks.put(np.zeros(step, dtype=np.float32))
        blocks.put(data[:, 0].copy())

    try:
        stream = sounddevice.InputStream(
            samplerate=ANALYSIS_RATE_HZ,
            channels=1,
            dtype="float32",
            blocksize=step,
            callback=callback,
        )
    except Exception as exc:  # PortAudioError: no device, unsupported rate
        raise InputError("--input mic", f"cannot open the microphone: {exc}") from exc
    with stream:
        while True:
            yield blocks.get()
