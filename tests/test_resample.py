"""The live stream's resampler (stdin PCM at another rate than 16 kHz): exact against soxr's
offline best, bandlimited, and a steady flow: every 10 ms block gives its 10 ms at once."""

from __future__ import annotations

import numpy as np
import pytest

from paraface.stream.resample import StreamResampler

RATE = 16_000


def _tones(rate: int, seconds: float = 2.0) -> np.ndarray:
    t = np.arange(round(rate * seconds)) / rate
    return (0.5 * np.sin(2 * np.pi * 440 * t) + 0.3 * np.sin(2 * np.pi * 2500 * t)).astype(
        np.float32
    )


def _streamed(x: np.ndarray, rate: int) -> list[np.ndarray]:
    resampler = StreamResampler(rate, RATE)
    block = round(rate * 0.01)
    out = [resampler.push(x[s : s + block]) for s in range(0, len(x), block)]
    return [*out, resampler.push(np.zeros(0, np.float32), last=True)]


@pytest.mark.parametrize("rate", [8_000, 22_050, 32_000, 44_100, 48_000, 96_000])
def test_it_matches_soxr_and_keeps_the_length(rate):
    """Two tones in the pass band: within 80 dB of soxr's very-high-quality offline result
    (measured 88-96 dB) and exactly the offline length."""
    soxr = pytest.importorskip("soxr")
    x = _tones(rate)
    y = np.concatenate(_streamed(x, rate))
    reference = soxr.resample(x, rate, RATE, quality="VHQ")
    assert len(y) == len(reference) == round(len(x) * RATE / rate)
    inner = slice(200, len(y) - 200)  # soxr's edges are its own
    error = y[inner] - reference[inner]
    assert 10 * np.log10(np.mean(reference[inner] ** 2) / np.mean(error**2)) >= 80.0


@pytest.mark.parametrize("rate", [44_100, 48_000])
def test_a_tone_above_the_new_nyquist_is_gone(rate):
    """10 kHz cannot exist at 16 kHz: it is at least 80 dB down, not folded to 6 kHz."""
    t = np.arange(rate) / rate
    y = np.concatenate(_streamed(np.sin(2 * np.pi * 10_000 * t).astype(np.float32), rate))
    level = np.sqrt(np.mean(y[400:-400] ** 2)) / np.sqrt(0.5)
    assert 20 * np.log10(level) <= -80.0


@pytest.mark.parametrize("rate", [44_100, 48_000])
def test_every_block_gives_its_samples_at_once(rate):
    """After the first block (which waits about 1 ms for the filter), every 10 ms block
    gives 160 samples, or 159-160 where 10 ms is no whole number of input samples: the flow
    has no bursts (soxr's stream resampler gave about 30 ms at a time)."""
    sizes = [len(b) for b in _streamed(_tones(rate, 1.0), rate)[1:-1]]
    assert set(sizes) <= {159, 160, 161}
    assert StreamResampler(rate, RATE).delay_s < 0.002
