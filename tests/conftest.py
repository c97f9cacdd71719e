"""Test inputs with known truth: the bundled recording, and pyworld resyntheses of it with a
pitch contour, silences and held vowels chosen by the test."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache
from pathlib import Path

import numpy as np
import pytest

from paraface.audio import Signal, from_array, load
from paraface.profile import Profile, load_profile

EXAMPLE = Path(__file__).resolve().parent.parent / "examples" / "arctic_a0007.wav"
EXAMPLE_TEXT = "and you always want to see it in the superlative degree"
RATE = 16_000
FRAME_S = 0.01


@dataclass(frozen=True)
class World:
    """WORLD analysis of the example: f0 (DIO + StoneMask), spectral envelope, aperiodicity."""

    f0: np.ndarray
    sp: np.ndarray
    ap: np.ndarray

    @property
    def voiced(self) -> np.ndarray:
        return self.f0 > 0


@cache
def world() -> World:
    import pyworld

    x = load(EXAMPLE).samples.astype(np.float64)
    f0, t = pyworld.dio(x, RATE, frame_period=FRAME_S * 1000, f0_floor=60.0, f0_ceil=400.0)
    f0 = pyworld.stonemask(x, f0, t, RATE)
    return World(f0, pyworld.cheaptrick(x, f0, t, RATE), pyworld.d4c(x, f0, t, RATE))


def synthesize(f0: np.ndarray, sp: np.ndarray, ap: np.ndarray, name: str = "synth") -> Signal:
    import pyworld

    y = pyworld.synthesize(
        np.ascontiguousarray(f0),
        np.ascontiguousarray(sp),
        np.ascontiguousarray(ap),
        RATE,
        FRAME_S * 1000,
    )
    return from_array(y, sample_rate=RATE, name=name)


def semitone_contour(base_st: np.ndarray, voiced: np.ndarray) -> np.ndarray:
    """f0 in Hz from semitones re 100 Hz, 0 where unvoiced."""
    return np.where(voiced, 100.0 * 2.0 ** (base_st / 12.0), 0.0)


def flat_contour(n: int) -> np.ndarray:
    """A gentle declination from 7 to 5 semitones re 100 Hz (150 to 133 Hz): no accents."""
    return np.linspace(7.0, 5.0, n)


def long_voiced_centres(voiced: np.ndarray, min_frames: int) -> list[int]:
    """Centre frames of voiced runs at least ``min_frames`` long."""
    from paraface.analysis.runs import true_runs

    return [(a + b) // 2 for a, b in true_runs(voiced) if b - a >= min_frames]


@pytest.fixture(scope="session")
def neutral() -> Profile:
    return load_profile("neutral")


@pytest.fixture(scope="session")
def example_signal() -> Signal:
    return load(EXAMPLE)
