"""Long recordings in bounded memory: pitch is tracked in chunks that hear a little more on
each side; on five minutes the chunked result equals one pass over the whole recording
within stated tolerances."""

from __future__ import annotations

import numpy as np
import pytest
import soundfile
from conftest import PAPER, RATE

from paraface.analysis.pitch import track_pitch
from paraface.api import animate
from paraface.audio import from_array, load
from paraface.profile import load_profile

WHOLE = {"pitch.chunk_s": 3600.0}
CHUNKED = {"pitch.chunk_s": 60.0}


@pytest.fixture(scope="module")
def five_minutes(example_signal):
    """The example 75 times, each copy at its own level: 300 s of speech and pauses."""
    rng = np.random.default_rng(5)
    copies = [example_signal.samples * rng.uniform(0.4, 1.0) for _ in range(75)]
    return from_array(np.concatenate(copies), sample_rate=RATE, name="five-minutes")


def test_chunked_pitch_equals_one_pass_within_tolerances(five_minutes):
    """RAPT's values depend slightly on where a chunk starts, so not every frame is equal:
    voicing agrees on 99.5 % of frames, f0 within 0.5 st on 99.9 % of voiced ones."""
    whole = track_pitch(five_minutes, load_profile("albrecht2002", WHOLE).pitch)
    chunked = track_pitch(five_minutes, load_profile("albrecht2002", CHUNKED).pitch)
    assert five_minutes.duration_s == pytest.approx(300.0)
    assert (chunked.floor_hz, chunked.ceiling_hz) == (whole.floor_hz, whole.ceiling_hz)
    a, b = whole.f0_hz, chunked.f0_hz
    assert np.mean((a > 0) == (b > 0)) >= 0.995
    both = (a > 0) & (b > 0)
    semitones = 12 * np.abs(np.log2(b[both] / a[both]))
    assert np.mean(semitones <= 0.5) >= 0.999
    assert np.mean(semitones > 12 * np.log2(1.2)) <= 0.001  # gross errors


def test_chunked_animation_matches_the_whole_one(five_minutes):
    whole = animate(five_minutes, phones="spectral", overrides=WHOLE, profile=PAPER)
    chunked = animate(five_minutes, phones="spectral", overrides=CHUNKED, profile=PAPER)
    a, b = whole.analysis, chunked.analysis
    assert [p.kind for p in a.pauses] == [p.kind for p in b.pauses]
    assert (
        np.abs(np.array([p.start_s for p in a.pauses]) - [p.start_s for p in b.pauses]).max()
        <= 0.01
    )
    peaks_a = np.array([e.time_s for e in a.extrema if e.prominent and e.kind == "max"])
    peaks_b = np.array([e.time_s for e in b.extrema if e.prominent and e.kind == "max"])
    matched = np.min(np.abs(peaks_a[:, None] - peaks_b[None, :]), axis=1) <= 0.02
    assert matched.mean() >= 0.97 and abs(len(peaks_a) - len(peaks_b)) <= 0.03 * len(peaks_a)
    blinks = [
        [x.start_s for x in p.schedule if x.kind == "blink" and x.cause == "pause"]
        for p in (whole, chunked)
    ]
    assert blinks[0] == blinks[1]
    nods = [[x for x in p.schedule if x.kind == "head_nod"] for p in (whole, chunked)]
    strokes = np.array([n.stroke_s for n in nods[1]])
    for nod in nods[0]:
        closest = nods[1][int(np.argmin(np.abs(strokes - nod.stroke_s)))]
        if abs(closest.stroke_s - nod.stroke_s) <= 0.02:
            assert closest.amplitude == pytest.approx(nod.amplitude, abs=0.1)
    matched = [np.min(np.abs(strokes - n.stroke_s)) <= 0.02 for n in nods[0]]
    assert np.mean(matched) >= 0.95


def test_a_long_file_is_read_in_blocks_to_the_same_samples(tmp_path, example_signal):
    x = np.tile(example_signal.samples, 5)
    stereo = np.stack([x, 0.5 * x], axis=1)
    path = tmp_path / "long44.flac"
    import soxr

    soundfile.write(path, soxr.resample(stereo, RATE, 44_100), 44_100)
    data, rate = soundfile.read(path, always_2d=True)
    whole = from_array(data, sample_rate=rate).samples
    assert np.abs(load(path).samples - whole).max() <= 1e-6
