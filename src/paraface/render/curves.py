"""The animation on one time axis: what each rule did, and the curves it made."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from paraface.performance import Performance
from paraface.render.plot import VIEW_S, finish, outside_legend, panels, shade_pauses

_PANELS: tuple[tuple[str, tuple[str, ...]], ...] = (
    ("head (deg)", ("head_pitch", "head_yaw", "head_roll")),
    ("brows", ("brow_raise_left", "brow_raise_right", "brow_lower_left")),
    ("gaze (deg)", ("eye_pitch", "eye_yaw")),
    ("lids, tongue", ("lid_close_left", "lid_wide_left", "tongue_out")),
    ("mouth", ("jaw_open", "mouthClose", "mouthPucker", "mouthStretchLeft")),
)


def plot_animation(performance: Performance, path: Path) -> None:
    """f0 with its prominent extrema; head, brows, gaze, lids, tongue and mouth; the behaviour
    schedule as bars from start to end with the stroke marked. Written as PNG."""
    analysis, animation = performance.analysis, performance.animation
    kinds = sorted({b.kind for b in performance.schedule})
    ratios = [1.2, *([1.4] * len(_PANELS)), 0.25 * max(len(kinds), 2)]
    fig, axes = panels(analysis, ratios, height_in=12.5)
    f0_ax, *curve_axes, schedule_ax = axes
    shown = min(analysis.duration_s, VIEW_S)
    dense = np.linspace(0, shown, max(2, int(shown * 200)))
    f0_ax.plot(dense, analysis.contour.hz_at(dense), color="black", linewidth=1.2)
    for e in analysis.extrema:
        if e.prominent:
            marker, colour = ("^", "#d62728") if e.kind == "max" else ("v", "#1f77b4")
            f0_ax.plot(e.time_s, e.f0_hz, marker, color=colour, markersize=7)
    f0_ax.set_ylabel("f0 (Hz)")

    t = animation.times_s
    inside = t <= shown + 1.0 / animation.fps
    for ax, (label, channels) in zip(curve_axes, _PANELS, strict=True):
        for channel in channels:
            ax.plot(t[inside], animation.channels[channel][inside], linewidth=1.2, label=channel)
        ax.set_ylabel(label)
        outside_legend(ax)

    colours = plt.get_cmap("tab10")
    for row, kind in enumerate(kinds):
        for b in performance.schedule:
            if b.kind == kind and b.start_s <= shown:
                schedule_ax.plot([b.start_s, b.end_s], [row, row], color=colours(row % 10), lw=4)
                schedule_ax.plot(b.stroke_s, row, "|", color="black", markersize=8)
    schedule_ax.set_yticks(range(len(kinds)), kinds, fontsize=7)
    schedule_ax.set_ylim(-0.7, len(kinds) - 0.3)
    schedule_ax.set_xlabel("time (s)")
    shade_pauses(axes, analysis)
    finish(fig, f0_ax, analysis, path)
