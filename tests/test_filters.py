"""The filters, peaks and smoothing written to keep ``scipy.signal`` and ``scipy.ndimage``
out of start-up, checked against those very libraries (imported here, in the tests only)."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
from scipy import ndimage, signal

from paraface.analysis.peaks import local_maxima, peaks_apart, prominent_peaks
from paraface.analysis.smoothing import convolve_same, running_median
from paraface.filters import butter_highpass, resonant_lowpass, rest_state, sosfilt

RATE = 16_000


def random_sequences(count: int):
    """Noise, and staircases full of plateaus (the case local maxima get wrong most easily)."""
    rng = np.random.default_rng(3)
    for k in range(count):
        n = int(rng.integers(3, 2000))
        if k % 2:
            yield np.round(rng.standard_normal(n).cumsum() * 2) / 2, rng
        else:
            yield rng.standard_normal(n), rng


@pytest.mark.parametrize("cutoff_hz", [30.0, 60.0, 250.0])
def test_butter_highpass_has_scipys_response(cutoff_hz: float) -> None:
    ours = butter_highpass(4, cutoff_hz, RATE)
    theirs = signal.butter(4, cutoff_hz, btype="highpass", fs=RATE, output="sos")
    freqs = np.array([5.0, cutoff_hz / 2, cutoff_hz, 2 * cutoff_hz, 1000.0, 7999.0])
    _, h_ours = signal.sosfreqz(ours, worN=freqs, fs=RATE)
    _, h_theirs = signal.sosfreqz(theirs, worN=freqs, fs=RATE)
    np.testing.assert_allclose(np.abs(h_ours), np.abs(h_theirs), rtol=1e-9, atol=1e-12)
    assert abs(np.abs(h_ours[2]) - 2**-0.5) < 1e-9  # -3 dB at the cutoff


def test_sosfilt_matches_scipy_in_one_pass_and_block_by_block() -> None:
    sections = butter_highpass(4, 60.0, RATE)
    x = np.random.default_rng(0).standard_normal(40_000)
    expected = signal.sosfilt(sections, x)
    whole, _ = sosfilt(sections, x, rest_state(sections))
    np.testing.assert_allclose(whole, expected, rtol=0, atol=1e-11)
    state, pieces = rest_state(sections), []
    for size in (1, 2, 3, 160, 7, 0, 39_827):  # adds up to 40 000
        start = sum(len(p) for p in pieces)
        piece, state = sosfilt(sections, x[start : start + size], state)
        pieces.append(piece)
    np.testing.assert_allclose(np.concatenate(pieces), expected, rtol=0, atol=1e-11)


def test_resonant_lowpass_is_the_bilinear_spring_on_each_channel() -> None:
    w = 2 * np.pi * 1.3
    b, a = signal.bilinear([w * w], [1.0, 2 * 0.4 * w, w * w], fs=100)
    spring = resonant_lowpass(1.3, 0.4, 100)
    x = np.random.default_rng(1).standard_normal((3000, 3))
    ours, _ = sosfilt(spring, x, rest_state(spring, 3))
    np.testing.assert_allclose(ours, signal.lfilter(b, a, x, axis=0), rtol=0, atol=1e-10)


def test_peaks_match_scipy_find_peaks() -> None:
    for x, rng in random_sequences(120):
        height, distance = float(rng.normal()), int(rng.integers(1, 25))
        theirs, _ = signal.find_peaks(x, height=height, distance=distance)
        np.testing.assert_array_equal(peaks_apart(x, height, distance), theirs)
        least = float(abs(rng.normal()))
        theirs, found = signal.find_peaks(x, prominence=least)
        peaks, prominences = prominent_peaks(x, least)
        np.testing.assert_array_equal(peaks, theirs)
        np.testing.assert_allclose(prominences, found["prominences"], rtol=1e-12)


def test_a_plateau_peaks_at_its_middle_and_the_ends_never_do() -> None:
    x = np.array([5.0, 1.0, 3.0, 3.0, 3.0, 3.0, 0.0, 2.0, 2.0, 9.0])
    assert local_maxima(x).tolist() == [3]


def test_smoothing_matches_ndimage_and_oaconvolve() -> None:
    for x, rng in random_sequences(60):
        size = 2 * int(rng.integers(0, 12)) + 1
        np.testing.assert_allclose(
            running_median(x, size), ndimage.median_filter(x, size=size, mode="nearest")
        )
        kernel = np.hanning(int(rng.integers(1, 500)) + 2)[1:-1]
        np.testing.assert_allclose(
            convolve_same(x, kernel), signal.oaconvolve(x, kernel, mode="same"), atol=1e-9
        )


def test_start_up_imports_no_heavy_scipy_module_and_the_live_engine_imports_its_own():
    """``scipy.signal`` and ``scipy.ndimage`` cost 0.6 s of every command's start-up on a
    2-core machine and are not used; ``scipy.interpolate`` is imported at the first spline
    fit, after the workers are forked. The live engine imports it when it is built, so that
    no block of a stream waits for it."""
    heavy = ("scipy.signal", "scipy.ndimage", "scipy.stats", "scipy.interpolate")
    code = (
        "import sys, paraface.api, paraface.cli\n"
        f"print([m for m in {heavy} if m in sys.modules])\n"
        "from paraface.profile import load_profile\n"
        "from paraface.stream.engine import StreamEngine\n"
        "StreamEngine(load_profile('neutral'))\n"
        "print('scipy.interpolate' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split("\n")[:2] == ["[]", "True"]
