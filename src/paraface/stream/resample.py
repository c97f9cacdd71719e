"""Sample-rate conversion of a live stream, block by block, with no buffering beyond the
filter's reach.

soxr's stream resampler gives its output out in bursts of about 30 ms at its good settings
(its quick one filters too little for 48 to 16 kHz), which a live face shows as late mouth
and pauses. This is a windowed-sinc interpolator (Smith's bandlimited interpolation, the
kernel evaluated once per output phase): each output sample is the input weighted by a
Kaiser-windowed sinc centred on its instant, low-passed at 0.45 of the lower rate. Every
input block gives the output its samples reach, a constant ``delay_s`` (about 1 ms) behind
the input.
"""

from __future__ import annotations

from math import gcd

import numpy as np

ZERO_CROSSINGS = 16  # of the sinc each side: about 80 dB of stop band with KAISER_BETA
KAISER_BETA = 8.0
CUTOFF = 0.45  # of the lower rate: the pass band ends just under the lower Nyquist


class StreamResampler:
    def __init__(self, rate_in: int, rate_out: int) -> None:
        common = gcd(rate_in, rate_out)
        self._up, self._down = rate_out // common, rate_in // common  # out = in * up / down
        cutoff_hz = CUTOFF * min(rate_in, rate_out)
        self._reach = int(np.ceil(ZERO_CROSSINGS * rate_in / (2.0 * cutoff_hz)))  # samples
        self.delay_s = self._reach / rate_in
        # one row of taps per output phase: output n lies at input position n*down/up
        offsets = np.arange(-self._reach, self._reach + 1)
        phases = np.arange(self._up)[:, None] / self._up
        distance = offsets[None, :] - phases  # input samples from the output instant
        edge = np.clip(distance / (self._reach + 1), -1.0, 1.0)
        window = np.i0(KAISER_BETA * np.sqrt(1.0 - edge**2)) / np.i0(KAISER_BETA)
        kernel = 2.0 * cutoff_hz / rate_in * np.sinc(2.0 * cutoff_hz * distance / rate_in)
        self._taps = kernel * window
        self._history = np.zeros(self._reach)  # input still needed, silence before the start
        self._consumed = -self._reach  # input index of _history[0]
        self._next = 0  # the next output sample

    def push(self, block: np.ndarray, *, last: bool = False) -> np.ndarray:
        """The output that ``block`` completes (with ``last``, the rest, zeros after it)."""
        x = np.concatenate((self._history, np.asarray(block, np.float64)))
        if last:
            x = np.concatenate((x, np.zeros(self._reach)))
        heard = self._consumed + len(x)  # input index one past the newest sample
        # output n lies at input position n*down/up and needs the input up to reach past it
        count = max(0, ((heard - self._reach) * self._up - 1) // self._down + 1 - self._next)
        n = self._next + np.arange(count)
        base = (n * self._down) // self._up  # the input sample at or before each instant
        phase = (n * self._down) % self._up
        index = base[:, None] - self._consumed + np.arange(-self._reach, self._reach + 1)
        out = np.einsum("ij,ij->i", x[index], self._taps[phase])
        self._next += count
        keep_from = (self._next * self._down) // self._up - self._reach - self._consumed
        keep_from = min(max(keep_from, 0), len(x))
        self._history, self._consumed = x[keep_from:], self._consumed + keep_from
        return out.astype(np.float32)
