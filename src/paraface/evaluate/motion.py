"""The quantities an animation and a captured performance share, so one set of statistics
measures both: head angles, gaze, lid closure and brow raise, sampled at a frame rate."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from paraface.synthesis.model import Animation


@dataclass(frozen=True, eq=False)
class Motion:
    """Frame ``i`` is at ``i / fps`` seconds from the start of the audio.

    ``head_deg`` is (n, 3): pitch, yaw, roll; ``gaze_deg`` is (n, 2): yaw, pitch (the eye
    in the head), in degrees with paraface's signs (+ up, + to the own left), to which the
    readers turn a capture's: a nod is a dip of the pitch; ``blink`` is lid closure 0..1
    (1 = closed); ``brow`` is brow raise 0..1.
    """

    source: str
    fps: float
    head_deg: np.ndarray = field(repr=False)
    gaze_deg: np.ndarray = field(repr=False)
    blink: np.ndarray = field(repr=False)
    brow: np.ndarray = field(repr=False)

    @property
    def n_frames(self) -> int:
        return len(self.blink)

    @property
    def duration_s(self) -> float:
        return self.n_frames / self.fps


def from_animation(animation: Animation, source: str) -> Motion:
    """Both lids and both brows averaged: a capture's two sides are averaged the same way."""
    ch = animation.channels
    return Motion(
        source=source,
        fps=animation.fps,
        head_deg=np.column_stack([ch["head_pitch"], ch["head_yaw"], ch["head_roll"]]),
        gaze_deg=np.column_stack([ch["eye_yaw"], ch["eye_pitch"]]),
        blink=0.5 * (ch["lid_close_left"] + ch["lid_close_right"]),
        brow=0.5 * (ch["brow_raise_left"] + ch["brow_raise_right"]),
    )
