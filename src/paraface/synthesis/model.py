"""The Animation: every canonical channel sampled at a frame rate (docs/formats.md)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


def n_frames(duration_s: float, fps: float) -> int:
    """Frames at ``i / fps`` from 0 up to and including the last one within the duration."""
    return int(np.floor(duration_s * fps + 1e-9)) + 1


@dataclass(frozen=True, eq=False)
class Animation:
    fps: float
    duration_s: float
    channels: dict[str, np.ndarray] = field(repr=False)  # name -> (n_frames,) float array
    units: dict[str, str]

    @property
    def times_s(self) -> np.ndarray:
        return np.arange(n_frames(self.duration_s, self.fps)) / self.fps
