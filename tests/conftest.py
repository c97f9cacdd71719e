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
PAPER = "albrecht2002"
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


def insert_silences(samples, at_s, lengths_s, noise_dbfs):
    """Cut the recording at ``at_s`` (seconds) and put quiet of ``lengths_s`` there; return the
    new samples and the true (start, end) of each inserted pause."""
    rng = np.random.default_rng(1)
    pieces, truth, cursor, shift = [], [], 0, 0.0
    for at, length in zip(at_s, lengths_s, strict=True):
        cut = round(at * RATE)
        pieces.append(samples[cursor:cut])
        quiet = (
            rng.normal(0.0, 10 ** (noise_dbfs / 20), round(length * RATE))
            if noise_dbfs
            else (np.zeros(round(length * RATE)))
        )
        pieces.append(quiet)
        truth.append((at + shift, at + shift + length))
        shift += length
        cursor = cut
    pieces.append(samples[cursor:])
    return np.concatenate(pieces), truth


def hold_vowels(at_frames, lengths_s):
    """Repeat one WORLD frame (spectrum, aperiodicity, f0) to make a held vowel, an "errr"."""
    w = world()
    f0, sp, ap, truth, cursor, shift = [], [], [], [], 0, 0
    for at, length in zip(at_frames, lengths_s, strict=True):
        n = round(length / 0.01)
        f0 += [w.f0[cursor:at], np.full(n, w.f0[at])]
        sp += [w.sp[cursor:at], np.repeat(w.sp[at : at + 1], n, axis=0)]
        ap += [w.ap[cursor:at], np.repeat(w.ap[at : at + 1], n, axis=0)]
        truth.append(((at + shift) * 0.01, (at + shift + n) * 0.01))
        shift += n
        cursor = at
    f0.append(w.f0[cursor:])
    sp.append(w.sp[cursor:])
    ap.append(w.ap[cursor:])
    return synthesize(np.concatenate(f0), np.concatenate(sp), np.concatenate(ap)), truth


def accented_contour(sizes_st: list[float] | np.ndarray) -> tuple[np.ndarray, list[int]]:
    """f0 (Hz) of the example's voicing on a flat declination, with a Gaussian bump (sd 40 ms)
    of each size at the centres of its long voiced runs; returns f0 and the accent frames."""
    w = world()
    n = len(w.f0)
    centres = long_voiced_centres(w.voiced, min_frames=16)[: len(sizes_st)]
    base = flat_contour(n)
    t = np.arange(n)
    for centre, size in zip(centres, sizes_st, strict=True):
        base = base + size * np.exp(-0.5 * ((t - centre) / 4.0) ** 2)
    return semitone_contour(base, w.voiced), centres


@pytest.fixture(scope="session")
def paper() -> Profile:
    return load_profile("albrecht2002")


@pytest.fixture(scope="session")
def example_signal() -> Signal:
    return load(EXAMPLE)


def perform(source, overrides=None, *, seed: int = 0, fps: float = 30.0, profile=PAPER):
    """The whole pipeline on a recording or Signal, with profile overrides."""
    from paraface.api import animate

    return animate(source, profile=profile, overrides=overrides, seed=seed, fps=fps)


def behaviors_of(performance, kind: str, cause: str | None = None) -> list:
    return [
        b for b in performance.schedule if b.kind == kind and (cause is None or b.cause == cause)
    ]


def curve_at(performance, channel: str, start_s: float, end_s: float) -> np.ndarray:
    """The frames of ``channel`` with times in ``[start_s, end_s]``."""
    t = performance.animation.times_s
    return performance.animation.channels[channel][(t >= start_s) & (t <= end_s)]


def phone_tier(labels_and_durations, lead: float = 0.3):
    """A phone tier of (label, seconds) with silence around it, and its total length."""
    from paraface.analysis.model import Interval

    phones, t = [Interval(0.0, lead, "SIL")], lead
    for label, duration in labels_and_durations:
        phones.append(Interval(t, t + duration, label))
        t += duration
    phones.append(Interval(t, t + lead, "SIL"))
    return tuple(phones), t + lead


def posed(performance, **values: float):
    """The performance with every channel at rest except ``values``, held for all frames."""
    import dataclasses

    from paraface.synthesis.model import Animation

    animation = performance.animation
    n = animation.times_s.size
    channels = {c: np.full(n, values.get(c, 0.0)) for c in animation.channels}
    return dataclasses.replace(
        performance,
        animation=Animation(animation.fps, animation.duration_s, channels, animation.units),
    )


@pytest.fixture(scope="module")
def tiled_performance(example_signal):
    """The example four times over: nods, a tilt, saccades, blinks and thinking gazes."""
    import paraface

    tiled = from_array(np.tile(example_signal.samples, 4), sample_rate=RATE, name="tiled")
    return paraface.animate(tiled, phones="spectral", fps=30.0, profile="albrecht2002")


# FORMATS.md: the header of the Live Link Face app's CSV export, verbatim
LIVELINK_HEADER = (
    "Timecode,BlendShapeCount,EyeBlinkLeft,EyeLookDownLeft,EyeLookInLeft,EyeLookOutLeft,"
    "EyeLookUpLeft,EyeSquintLeft,EyeWideLeft,EyeBlinkRight,EyeLookDownRight,EyeLookInRight,"
    "EyeLookOutRight,EyeLookUpRight,EyeSquintRight,EyeWideRight,JawForward,JawRight,JawLeft,"
    "JawOpen,MouthClose,MouthFunnel,MouthPucker,MouthRight,MouthLeft,MouthSmileLeft,"
    "MouthSmileRight,MouthFrownLeft,MouthFrownRight,MouthDimpleLeft,MouthDimpleRight,"
    "MouthStretchLeft,MouthStretchRight,MouthRollLower,MouthRollUpper,MouthShrugLower,"
    "MouthShrugUpper,MouthPressLeft,MouthPressRight,MouthLowerDownLeft,MouthLowerDownRight,"
    "MouthUpperUpLeft,MouthUpperUpRight,BrowDownLeft,BrowDownRight,BrowInnerUp,"
    "BrowOuterUpLeft,BrowOuterUpRight,CheekPuff,CheekSquintLeft,CheekSquintRight,"
    "NoseSneerLeft,NoseSneerRight,TongueOut,HeadYaw,HeadPitch,HeadRoll,LeftEyeYaw,"
    "LeftEyePitch,LeftEyeRoll,RightEyeYaw,RightEyePitch,RightEyeRoll"
)
