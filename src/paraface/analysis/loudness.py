"""Relative loudness 0..1 from the windowed power (paper 3.5, Fig. 4)."""

from __future__ import annotations

import numpy as np

from paraface.analysis.frames import Frames
from paraface.analysis.model import Loudness, frame_times
from paraface.profile import LoudnessParams

NOISE_FLOOR_PERCENTILE = 5.0


def noise_floor_db(power_db: np.ndarray, digital_silence_dbfs: float) -> float:
    """The recording's background level: a low percentile of the frames that are not digital
    silence (so zero-padded stretches do not drag the estimate down)."""
    live = power_db[power_db > digital_silence_dbfs]
    if len(live) == 0:
        return digital_silence_dbfs
    return float(np.percentile(live, NOISE_FLOOR_PERCENTILE))


def relative_loudness(
    frames: Frames, params: LoudnessParams, *, digital_silence_dbfs: float
) -> Loudness:
    """Power above the noise floor, its B-spline, and a monotone cubic through its maxima.

    The paper fits one interpolating polynomial through the maxima; a global polynomial
    through dozens of points oscillates wildly (Runge), so a monotone piecewise-cubic (PCHIP)
    curve takes its place: it passes through every maximum and never overshoots. The curve
    is mapped to 0..1 over ``dynamic_range_db`` below its highest point.
    """
    floor_db = noise_floor_db(frames.power_db, digital_silence_dbfs)
    floor_power = 10 ** (floor_db / 10)
    power = 10 ** (frames.power_db / 10)
    clean_db = 10 * np.log10(np.maximum(power - floor_power, floor_power * 1e-3))
    above = clean_db - floor_db
    t = frame_times(len(above))
    spline_db = _smooth(t, above, params.knot_spacing_s)
    slope = np.diff(spline_db)
    peaks = np.flatnonzero((slope[:-1] > 0) & (slope[1:] <= 0)) + 1
    peaks = peaks[spline_db[peaks] >= params.peak_min_above_floor_db]
    if len(peaks) == 0:  # nothing rises above the noise floor: no speech, no loudness
        value = np.zeros_like(above)
    else:
        if len(peaks) == 1:
            envelope = np.full_like(above, spline_db[peaks[0]])
        else:
            from scipy.interpolate import PchipInterpolator  # see contour.lsq_cubic

            curve = PchipInterpolator(t[peaks], spline_db[peaks])
            envelope = curve(np.clip(t, t[peaks[0]], t[peaks[-1]]))
        top = float(np.max(envelope))
        bottom = top - params.dynamic_range_db
        value = np.clip((envelope - bottom) / params.dynamic_range_db, 0.0, 1.0)
    return Loudness(
        value=value,
        power_db=above,
        spline_db=spline_db,
        peak_times_s=t[peaks],
    )


def _smooth(t: np.ndarray, y: np.ndarray, spacing_s: float) -> np.ndarray:
    """Least-squares cubic B-spline with uniform knots, evaluated on the frames.

    Every knot span holds several frames, so the normal equations are well conditioned and
    give the QR solution (to 1e-15) ten times faster.
    """
    n_interior = max(0, int((t[-1] - t[0]) / spacing_s) - 1)
    interior = np.linspace(t[0], t[-1], n_interior + 2)[1:-1]
    knots = np.concatenate(([t[0]] * 4, interior, [t[-1]] * 4))
    from scipy.interpolate import make_lsq_spline  # see contour.lsq_cubic

    return make_lsq_spline(t, y, knots, k=3, method="norm-eq")(t)
