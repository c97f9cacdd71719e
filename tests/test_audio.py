"""Every common file type and rate loads to the same 16 kHz mono signal; bad files get one line."""

from __future__ import annotations

import numpy as np
import pytest
import soundfile
from conftest import EXAMPLE

from paraface.audio import ANALYSIS_RATE_HZ, load
from paraface.errors import InputError


def _tone(rate: int, seconds: float = 1.0, channels: int = 1) -> np.ndarray:
    t = np.arange(round(rate * seconds)) / rate
    mono = 0.5 * np.sin(2 * np.pi * 220.0 * t)
    return np.stack([mono] * channels, axis=1) if channels > 1 else mono


def _dominant_hz(samples: np.ndarray) -> float:
    spectrum = np.abs(np.fft.rfft(samples * np.hanning(len(samples))))
    return float(np.argmax(spectrum) * ANALYSIS_RATE_HZ / len(samples))


@pytest.mark.parametrize(
    ("suffix", "fmt", "subtype"),
    [
        (".wav", "WAV", "PCM_U8"),
        (".wav", "WAV", "PCM_16"),
        (".wav", "WAV", "PCM_24"),
        (".wav", "WAV", "PCM_32"),
        (".wav", "WAV", "FLOAT"),
        (".flac", "FLAC", "PCM_16"),
        (".ogg", "OGG", "VORBIS"),
        (".mp3", "MP3", "MPEG_LAYER_III"),
    ],
)
def test_formats_load_as_16k_mono(tmp_path, suffix, fmt, subtype):
    path = tmp_path / f"tone{suffix}"
    soundfile.write(path, _tone(44100), 44100, format=fmt, subtype=subtype)
    sig = load(path)
    assert sig.sample_rate == ANALYSIS_RATE_HZ
    assert sig.samples.dtype == np.float32 and sig.samples.ndim == 1
    assert sig.duration_s == pytest.approx(1.0, abs=0.06)  # MP3 pads a frame
    assert _dominant_hz(sig.samples) == pytest.approx(220.0, abs=2.0)
    assert np.max(np.abs(sig.samples)) == pytest.approx(0.5, abs=0.05)


@pytest.mark.parametrize("rate", [8000, 11025, 22050, 48000, 96000, 192000])
def test_rates_are_resampled(tmp_path, rate):
    path = tmp_path / "tone.wav"
    soundfile.write(path, _tone(rate), rate, subtype="FLOAT")
    sig = load(path)
    assert len(sig.samples) == pytest.approx(ANALYSIS_RATE_HZ, abs=2)
    assert sig.source_sample_rate == rate
    assert _dominant_hz(sig.samples) == pytest.approx(220.0, abs=2.0)


def test_channels_are_mixed_to_mono(tmp_path):
    t = np.arange(16000) / 16000
    left = 0.4 * np.sin(2 * np.pi * 300 * t)
    stereo = np.stack([left, -left, left, np.zeros_like(left)], axis=1)  # 4 channels
    path = tmp_path / "four.wav"
    soundfile.write(path, stereo, 16000, subtype="FLOAT")
    sig = load(path)
    assert sig.source_channels == 4
    assert np.allclose(sig.samples, left / 4, atol=1e-6)


def _write_bad(tmp_path, kind: str):
    path = tmp_path / f"{kind}.wav"
    if kind == "missing":
        return path
    if kind == "not-audio":
        path.write_text("this is not a recording\n")
    elif kind == "empty":
        soundfile.write(path, np.zeros(0), 16000)
    elif kind == "short":
        soundfile.write(path, _tone(16000, 0.2), 16000)
    elif kind == "nan":
        x = _tone(16000)
        x[100] = np.nan
        x[200] = np.inf
        soundfile.write(path, x, 16000, subtype="FLOAT")
    return path


BAD = {
    "missing": "no such file",
    "not-audio": "not a readable audio file",
    "empty": "contains no audio samples",
    "short": "at least 0.3 s",
    "nan": "NaN or infinite",
}


@pytest.mark.parametrize("kind", sorted(BAD))
def test_bad_files_are_refused_with_their_reason(tmp_path, kind):
    path = _write_bad(tmp_path, kind)
    with pytest.raises(InputError) as info:
        load(path)
    assert info.value.source == str(path)
    assert BAD[kind] in info.value.problem


def test_example_is_the_cmu_arctic_clip():
    sig = load(EXAMPLE)
    assert sig.duration_s == pytest.approx(4.0)
    assert sig.source_sample_rate == 16000
