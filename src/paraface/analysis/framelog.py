"""Per-frame values of a stream that never ends, kept for a bounded history."""

from __future__ import annotations

import numpy as np


class FrameLog:
    """Values by absolute frame index, keeping only the newest ``keep`` frames: an hour of
    streaming holds as much as a minute."""

    def __init__(self, keep: int, fill: float = 0.0) -> None:
        self.keep, self.fill = keep, fill
        self.base = 0
        self.values = np.full(2 * keep, fill)

    def __getitem__(self, i: int) -> float:
        """Frame ``i``, which must still be kept."""
        return self.values[i - self.base]

    def __setitem__(self, i: int, value: float) -> None:
        if i - self.base >= len(self.values):
            shift = i - self.base - self.keep + 1
            self.values = np.concatenate((self.values[shift:], np.full(shift, self.fill)))
            self.base += shift
        self.values[i - self.base] = value

    def span(self, a: int, b: int) -> np.ndarray:
        """Frames ``a .. b-1`` (the fill value where forgotten or not yet set)."""
        lo, hi = a - self.base, b - self.base
        out = np.full(b - a, self.fill)
        src_lo, src_hi = max(lo, 0), min(hi, len(self.values))
        if src_hi > src_lo:
            out[src_lo - lo : src_hi - lo] = self.values[src_lo:src_hi]
        return out
