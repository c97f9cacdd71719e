"""Recursive filters as second-order sections, designed and run without ``scipy.signal``.

``scipy.signal`` costs 0.6 s to import on a 2-core machine (it pulls in ``scipy.stats``), a
quarter of what a user waits for on a minute of speech, and paraface needs only three small
filters from it: the 60 Hz high-pass in front of the analysis and two designs for the
head's motion. A section's recursion is a banded lower-triangular system, so LAPACK's
banded triangular solve (already loaded with ``scipy.linalg``) runs it at C speed.

A section is ``(b0, b1, b2, 1, a1, a2)``, as ``scipy.signal`` writes them. The state of a
cascade is each section's last two inputs and outputs, so a signal filtered block by block
gives the same values as in one pass.
"""

from __future__ import annotations

import numpy as np
from scipy.linalg.lapack import dtbtrs


def butter_highpass(order: int, cutoff_hz: float, rate_hz: float) -> np.ndarray:
    """Butterworth high-pass of even ``order`` as ``(order // 2, 6)`` sections: the analog
    prototype's poles mapped to a high-pass at the pre-warped cutoff, then through the
    bilinear transform; every zero lies at z = 1 and the gain is 1 at the Nyquist rate."""
    if order < 2 or order % 2:
        raise ValueError("an even order of at least 2")
    warped = 2.0 * rate_hz * np.tan(np.pi * cutoff_hz / rate_hz)
    k = np.arange(order // 2)
    prototype = np.exp(1j * np.pi * (2 * k + order + 1) / (2 * order))  # upper-half poles
    analog = warped / prototype
    poles = (2.0 * rate_hz + analog) / (2.0 * rate_hz - analog)
    sections = np.zeros((order // 2, 6))
    for row, pole in zip(sections, poles, strict=True):
        a1, a2 = -2.0 * pole.real, abs(pole) ** 2
        gain = (1.0 - a1 + a2) / 4.0  # the section's response at z = -1 made 1
        row[:] = (gain, -2.0 * gain, gain, 1.0, a1, a2)
    return sections


def resonant_lowpass(natural_hz: float, damping: float, rate_hz: float) -> np.ndarray:
    """The analog ``w² / (s² + 2ζws + w²)`` through the bilinear transform (without
    pre-warping), as one ``(1, 6)`` section: a mass on a damped spring."""
    w = 2.0 * np.pi * natural_hz
    c = 2.0 * rate_hz
    a0 = c * c + 2.0 * damping * w * c + w * w
    b = w * w / a0
    return np.array(
        [
            [
                b,
                2.0 * b,
                b,
                1.0,
                2.0 * (w * w - c * c) / a0,
                (c * c - 2.0 * damping * w * c + w * w) / a0,
            ]
        ]
    )


def rest_state(sections: np.ndarray, channels: int | None = None) -> np.ndarray:
    """The state of a cascade at rest: zero input and output history for each section."""
    shape = (len(sections), 4) if channels is None else (len(sections), 4, channels)
    return np.zeros(shape)


def sosfilt(
    sections: np.ndarray, x: np.ndarray, state: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Filter ``x`` (samples along the first axis; a second axis is channels) through the
    cascade from ``state``; returns the output (float64) and the state after it."""
    y = np.array(x, dtype=np.float64)
    n = len(y)
    if n == 0:
        return y, state.copy()
    flat = y.ndim == 1
    y = y.reshape(n, -1)
    after = np.empty_like(state).reshape(len(sections), 4, -1)
    for s, (b0, b1, b2, _, a1, a2) in enumerate(sections):
        x1, x2, y1, y2 = state[s].reshape(4, -1)
        inputs = np.concatenate((x2[None], x1[None], y))
        rhs = b0 * inputs[2:] + b1 * inputs[1:-1] + b2 * inputs[:-2]
        rhs[0] -= a1 * y1 + a2 * y2
        if n > 1:
            rhs[1] -= a2 * y1
        band = np.zeros((3, n), order="F")  # LAPACK's layout: no copy on the way in
        band[0] = 1.0
        band[1, :-1] = a1
        band[2, :-2] = a2
        out, info = dtbtrs(band, rhs, uplo="L")
        if info != 0:
            raise ArithmeticError(f"banded solve failed (LAPACK info {info})")
        last_in = inputs[-2:]
        last_out = np.concatenate((y2[None], y1[None], out))[-2:]
        after[s] = (last_in[1], last_in[0], last_out[1], last_out[0])
        y = out
    return (y[:, 0] if flat else y), after.reshape(state.shape)
