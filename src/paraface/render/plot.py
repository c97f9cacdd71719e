"""The analysis on one time axis, in the spirit of the paper's Fig. 3 and 4."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from paraface.analysis.model import SILENCE, Analysis, frame_times
from paraface.audio import Signal

_PAUSE_COLOURS = {"silent": "#9ecae1", "filled": "#fdae6b"}


def plot_analysis(analysis: Analysis, signal: Signal, path: Path) -> None:
    """Waveform; f0 with spline and extrema; power, its spline and maxima, and the 0..1
    loudness; the voice's arousal; pauses shaded by kind on every panel; the phone tier.
    Written as PNG."""
    fig, axes = panels(analysis, [1.0, 2.0, 1.6, 0.7, 0.6], height_in=9.3)
    wave_ax, f0_ax, power_ax, arousal_ax, phone_ax = axes
    t = frame_times(analysis.n_frames)

    step = max(1, len(signal.samples) // 20000)
    wave_t = np.arange(0, len(signal.samples), step) / signal.sample_rate
    wave_ax.plot(wave_t, signal.samples[::step], color="0.3", linewidth=0.5)
    wave_ax.set_ylabel("waveform")

    f0 = analysis.pitch.f0_hz
    voiced = f0 > 0
    f0_ax.plot(t[voiced], f0[voiced], ".", color="0.55", markersize=3, label="f0 (raw)")
    dense = np.linspace(0, analysis.duration_s, max(2, int(analysis.duration_s * 200)))
    f0_ax.plot(dense, analysis.contour.hz_at(dense), color="black", linewidth=1.4, label="B-spline")
    for kind, marker, colour in (("max", "^", "#d62728"), ("min", "v", "#1f77b4")):
        for prominent, size, face in ((True, 9, colour), (False, 5, "none")):
            pts = [e for e in analysis.extrema if e.kind == kind and e.prominent == prominent]
            if pts:
                f0_ax.plot(
                    [e.time_s for e in pts],
                    [e.f0_hz for e in pts],
                    marker,
                    markersize=size,
                    markerfacecolor=face,
                    markeredgecolor=colour,
                    linestyle="none",
                    label=f"{'prominent ' if prominent else ''}{kind}",
                )
    f0_ax.set_ylabel("f0 (Hz)")
    f0_ax.set_title(
        f"pitch: {analysis.pitch.tracker}, range {analysis.pitch.floor_hz:.0f}-"
        f"{analysis.pitch.ceiling_hz:.0f} Hz, prominence threshold "
        f"{analysis.speaker.prominence_threshold_st:.2f} st",
        fontsize=9,
        loc="left",
    )
    outside_legend(f0_ax)

    loud = analysis.loudness
    power_ax.plot(t, loud.power_db, color="0.7", linewidth=0.6, label="power above floor (dB)")
    power_ax.plot(t, loud.spline_db, color="black", linewidth=1.2, label="B-spline")
    peak_idx = np.rint(loud.peak_times_s / (t[1] - t[0])).astype(int) if len(t) > 1 else []
    power_ax.plot(
        loud.peak_times_s,
        loud.spline_db[peak_idx],
        "s",
        color="black",
        markersize=4,
        label="maxima",
    )
    power_ax.set_ylabel("power (dB)")
    loud_ax = power_ax.twinx()
    loud_ax.plot(t, loud.value, color="#2ca02c", linewidth=1.6, label="relative loudness")
    loud_ax.set_ylim(-0.05, 1.05)
    loud_ax.set_ylabel("loudness 0..1", color="#2ca02c")
    lines = power_ax.get_legend_handles_labels()
    more = loud_ax.get_legend_handles_labels()
    # beyond the loudness axis' ticks and label, which stand where the legend would start
    outside_legend(power_ax, lines[0] + more[0], lines[1] + more[1], left=1.075)

    arousal = analysis.arousal if analysis.arousal is not None else np.zeros(len(t))
    arousal_ax.axhline(0.0, color="0.6", linewidth=0.6)
    arousal_ax.fill_between(t, 0.0, arousal, color="#9467bd", alpha=0.25, linewidth=0)
    arousal_ax.plot(t, arousal, color="#9467bd", linewidth=1.4, label="arousal (0 = baseline)")
    reach = max(1.2, 1.05 * float(np.max(np.abs(arousal), initial=0.0)))  # unclipped
    arousal_ax.set_ylim(-reach, reach)
    arousal_ax.set_yticks([-1.0, 0.0, 1.0])
    arousal_ax.set_ylabel("arousal", fontsize=8)
    outside_legend(arousal_ax)

    for p in analysis.phones:
        if p.label != SILENCE:
            phone_ax.axvline(p.start_s, color="0.6", linewidth=0.5)
            phone_ax.text(
                (p.start_s + p.end_s) / 2,
                0.5,
                p.label,
                ha="center",
                va="center",
                fontsize=6,
                rotation=90 if p.end_s - p.start_s < 0.05 else 0,
            )
    for w in analysis.words:
        phone_ax.text(
            (w.start_s + w.end_s) / 2,
            0.9,
            w.label,
            ha="center",
            va="center",
            fontsize=7,
            style="italic",
        )
    phone_ax.set_yticks([])
    phone_ax.set_ylabel(f"phones\n({analysis.phone_source})", fontsize=8)
    phone_ax.set_xlabel("time (s)")

    shade_pauses(axes, analysis)
    finish(fig, wave_ax, analysis, path)


def shade_pauses(axes: np.ndarray, analysis: Analysis) -> None:
    """Pauses shaded by kind on every panel."""
    for ax in axes:
        for pause in analysis.pauses:
            ax.axvspan(
                pause.start_s,
                pause.end_s,
                color=_PAUSE_COLOURS[pause.kind],
                alpha=0.35,
                linewidth=0,
            )


VIEW_S = 30.0  # the panels show at most this much, readable at the page's width
WIDTH_IN = 14.0  # the widest figure (1540 px): a screen's width


def panels(
    analysis: Analysis, ratios: list[float], *, height_in: float
) -> tuple[plt.Figure, list[plt.Axes]]:
    """Panels on one time axis at a readable width; for a recording longer than
    :data:`VIEW_S`, an overview of its whole f0 on top, the panels showing the first
    :data:`VIEW_S` seconds (shaded in the overview)."""
    long = analysis.duration_s > VIEW_S
    width = WIDTH_IN if long else max(8.0, min(WIDTH_IN, analysis.duration_s * 2.5))
    fig = plt.figure(figsize=(width, height_in + (1.2 if long else 0.0)))
    grid = fig.add_gridspec(len(ratios) + long, 1, height_ratios=[0.8] * long + ratios)
    axes: list[plt.Axes] = []
    for row in range(long, len(ratios) + long):
        axes.append(fig.add_subplot(grid[row], sharex=axes[0] if axes else None))
    for ax in axes[:-1]:
        ax.tick_params(labelbottom=False)
    if long:
        overview = fig.add_subplot(grid[0])
        dense = np.linspace(0, analysis.duration_s, 4000)
        overview.plot(dense, analysis.contour.hz_at(dense), color="black", linewidth=0.6)
        overview.axvspan(0, VIEW_S, color="#fdd0a2", alpha=0.6, lw=0)
        overview.set_xlim(0, analysis.duration_s)
        overview.set_ylabel("f0, all", fontsize=8)
        overview.set_title(
            f"{Path(analysis.path).name}: {analysis.duration_s:.0f} s; below, the first "
            f"{VIEW_S:.0f} s (shaded)",
            fontsize=10,
            loc="left",
        )
    return fig, axes


def outside_legend(ax: plt.Axes, *args: object, left: float = 1.005, **kwargs: object) -> None:
    """A legend beside its panel, where it covers no data; ``left`` is its left edge in
    units of the panel's width."""
    ax.legend(*args, fontsize=7, loc="upper left", bbox_to_anchor=(left, 1.0), **kwargs)


def finish(fig: plt.Figure, top: plt.Axes, analysis: Analysis, path: Path) -> None:
    """Pause legend and title on the top panel; write the PNG."""
    handles = [plt.Rectangle((0, 0), 1, 1, color=c, alpha=0.35) for c in _PAUSE_COLOURS.values()]
    labels = [f"{k} pause" for k in _PAUSE_COLOURS]
    if top.get_legend() is not None:  # the panel's own entries first
        own = top.get_legend_handles_labels()
        handles, labels = own[0] + handles, own[1] + labels
    outside_legend(top, handles, labels)
    if analysis.duration_s <= VIEW_S:
        top.set_title(Path(analysis.path).name, fontsize=10, loc="left")
    top.set_xlim(0, min(analysis.duration_s, VIEW_S))
    fig.tight_layout()
    fig.savefig(path, dpi=110, format="png")
    plt.close(fig)
