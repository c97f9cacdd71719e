"""Coarticulation after Cohen & Massaro (1993): every mouth channel is the dominance-weighted
mean of the visemes' targets, F(t) = sum D_i(t) T_i / sum D_i(t), with
D_i(t) = a_i exp(-rate_i * tau), tau the time outside the viseme's central plateau (rates
differ before and after it). Then the closures the blend alone cannot guarantee: P, B and M
always close the lips, F and V always bring the lower lip to the teeth."""

from __future__ import annotations

import numpy as np
from scipy.sparse import csr_matrix

from paraface.behavior.model import Behavior
from paraface.behavior.visemes import BILABIAL, LABIODENTAL, VISEMES
from paraface.channels import MOUTH_CHANNELS
from paraface.easing import smoothstep
from paraface.profile import LipSyncParams

_COLUMN = {c: k for k, c in enumerate(MOUTH_CHANNELS)}
NEIGHBOURS = 3  # visemes each side that can still matter: beyond, dominance is ~0


def coarticulate(
    visemes: list[Behavior], times: np.ndarray, p: LipSyncParams
) -> tuple[dict[str, np.ndarray], np.ndarray | None]:
    """The mouth channels, and how far P, B and M hold the lips closed at each frame (0..1;
    None without one), which an emotion's lip-parting shapes yield to."""
    if not visemes:
        return {}, None
    visemes = sorted(visemes, key=lambda b: b.start_s)
    timing = np.array([(b.start_s, b.stroke_s, b.relax_s, *b.dominance) for b in visemes])
    starts, strokes, relaxes = timing[:, 0], timing[:, 1], timing[:, 2]
    dominance = timing[:, 3:]  # (n, 3): magnitude, rate before, rate after
    n = len(visemes)
    counts = [len(b.targets) for b in visemes]
    targets = np.zeros((n, len(MOUTH_CHANNELS)))  # a viseme names only its non-zero shapes
    targets[np.repeat(np.arange(n), counts), [_COLUMN[c] for b in visemes for c in b.targets]] = [
        v for b in visemes for v in b.targets.values()
    ]
    own = np.searchsorted(starts, times, side="right") - 1
    j = own[:, None] + np.arange(-NEIGHBOURS, NEIGHBOURS + 1)[None, :]  # (frames, 7)
    valid = (j >= 0) & (j < n)
    j = np.clip(j, 0, n - 1)
    t = times[:, None]
    stroke = strokes[j]
    before = t < stroke
    tau = np.where(before, stroke - t, np.maximum(t - relaxes[j], 0.0))
    rate = np.where(before, dominance[j, 1], dominance[j, 2])
    weight = np.where(valid, dominance[j, 0] * np.exp(-rate * tau), 0.0)
    weight /= np.maximum(weight.sum(axis=1), 1e-12)[:, None]
    # each frame weighs its 7 nearest visemes: a sparse (frames x visemes) product
    rows = np.arange(0, weight.size + 1, weight.shape[1])
    blend = csr_matrix((weight.ravel(), j.ravel(), rows), shape=(len(times), n)) @ targets
    curves = {c: blend[:, k] for k, c in enumerate(MOUTH_CHANNELS)}
    return curves, _close_lips(curves, visemes, times, p)


def _closure_windows(
    closing: list[Behavior], times: np.ndarray, p: LipSyncParams
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(owner, frame, weight) for every frame near a closure: each closure's window is 1
    inside the phone less its margin (at least its middle) and eases to 0 outside."""
    spans = np.array([(b.start_s, b.end_s) for b in closing])
    lo, hi = np.searchsorted(
        times, [spans[:, 0] - p.closure_ramp_s, spans[:, 1] + p.closure_ramp_s], side="left"
    )
    counts = hi - lo
    owner = np.repeat(np.arange(len(closing)), counts)
    frame = np.arange(counts.sum()) - np.repeat(np.cumsum(counts) - counts, counts)
    frame += lo[owner]
    middle = spans.mean(axis=1)[owner]
    half = np.maximum(0.5 * (spans[:, 1] - spans[:, 0]) - p.closure_margin_s, 0.0)[owner]
    x = np.maximum(
        1.0 - np.maximum(np.abs(times[frame] - middle) - half, 0.0) / p.closure_ramp_s, 0.0
    )
    return owner, frame, smoothstep(x)


def _combined(frame: np.ndarray, w: np.ndarray, n: int) -> np.ndarray:
    """Where windows overlap, pulling toward closed by w1 and then by w2 equals one pull by
    1 - (1 - w1)(1 - w2): the closures combine by that product."""
    keep = np.ones(n)
    np.multiply.at(keep, frame, 1.0 - w)
    return 1.0 - keep


def _close_lips(
    curves: dict[str, np.ndarray], visemes: list[Behavior], times: np.ndarray, p: LipSyncParams
) -> np.ndarray | None:
    """All closures in one vectorised pass over the frames near them; returns the lips'
    hold of the bilabials alone (None without one)."""
    closing = [b for b in visemes if b.cause in BILABIAL or b.cause in LABIODENTAL]
    if not closing:
        return None
    owner, frame, w = _closure_windows(closing, times, p)
    closed = _combined(frame, w, len(times))
    jaw = curves["jaw_open"]
    jaw += (np.minimum(jaw, p.max_closed_jaw) - jaw) * closed
    bilabial = np.array([b.cause in BILABIAL for b in closing])[owner]
    # the lips meet: mouthClose follows the (closed) jaw, as ARKit defines it
    np.maximum.at(curves["mouthClose"], frame[bilabial], jaw[frame[bilabial]] * w[bilabial])
    # the labiodentals' lower lip rolls in under the upper teeth, not scaled by loudness
    tuck = np.array([_TUCKS.get(b.cause, 0.0) for b in closing])[owner] * p.lip_scale
    np.maximum.at(curves["mouthRollLower"], frame[~bilabial], (tuck * w)[~bilabial])
    return _combined(frame[bilabial], w[bilabial], len(times)) if bilabial.any() else None


_TUCKS = {label: VISEMES[label].targets()["mouthRollLower"] for label in LABIODENTAL}
