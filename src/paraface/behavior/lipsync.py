"""Lip sync: one viseme per phone, its mouth targets scaled by the profile; the synthesis
blends neighbours by their dominance (Cohen & Massaro 1993) and enforces lip closures.
Without phone labels (``--phones spectral``) each spectral segment gets targets read from
its sound (:mod:`paraface.behavior.acoustic_visemes`), a lower-quality fallback."""

from __future__ import annotations

import numpy as np

from paraface.analysis.model import Analysis, Interval
from paraface.analysis.phones import silence_pauses
from paraface.behavior.acoustic_visemes import acoustic_viseme, speaker_acoustics
from paraface.behavior.model import Behavior
from paraface.behavior.plan import Plan
from paraface.behavior.visemes import VISEMES
from paraface.profile import LipSyncParams, Profile


def _dominance(articulation: str, p: LipSyncParams) -> tuple[float, float]:
    """(magnitude, rate after the phone) for an articulation class."""
    if articulation == "vowel":
        return p.dominance_vowel, p.rate_vowel_per_s
    if articulation == "rest":
        return p.dominance_rest, p.rate_rest_per_s
    magnitude = {
        "bilabial": p.dominance_bilabial,
        "labiodental": p.dominance_labiodental,
        "glottal": p.dominance_glottal,
    }.get(articulation, p.dominance_consonant)
    return magnitude, p.rate_consonant_per_s


def _scaled(shape: dict[str, float], p: LipSyncParams) -> dict[str, float]:
    """A mouth shape as the profile sizes it: the jaw by ``jaw_scale``, the lips by
    ``lip_scale``."""
    return {c: v * (p.jaw_scale if c == "jaw_open" else p.lip_scale) for c, v in shape.items()}


def phone_shapes(p: LipSyncParams) -> dict[str, tuple[dict[str, float], tuple[float, float]]]:
    """Each phone label's mouth targets, scaled by the profile, and its dominance."""
    return {
        label: (_scaled(viseme.targets(), p), _dominance(viseme.articulation, p))
        for label, viseme in VISEMES.items()
    }


def viseme(
    phone: Interval,
    targets: dict[str, float],
    dominance: tuple[float, float],
    p: LipSyncParams,
) -> Behavior:
    """The mouth's movement for one phone: its targets held over the phone's middle, and
    the dominance with which it blends with its neighbours. Offline and live alike."""
    magnitude, rate = dominance
    edge = 0.5 * (1.0 - p.plateau_fraction) * (phone.end_s - phone.start_s)
    return Behavior.ordered(
        kind="viseme",
        cause=phone.label,
        start_s=phone.start_s,
        stroke_s=phone.start_s + edge,
        relax_s=phone.end_s - edge,
        end_s=phone.end_s,
        amplitude=targets["jaw_open"],
        targets=targets,
        layer="coarticulate",
        dominance=(magnitude, rate / p.anticipation, rate),
    )


def lip_sync(
    analysis: Analysis, plan: Plan, profile: Profile, rng: np.random.Generator
) -> list[Behavior]:
    p = profile.lipsync
    shapes = phone_shapes(p)
    acoustic = analysis.phone_source == "spectral"  # no labels: the fallback
    speaker = speaker_acoustics(analysis) if acoustic else None
    visemes = []
    for phone in silence_pauses(analysis.phones, analysis.pauses):
        if speaker is not None:
            articulation, shape = acoustic_viseme(phone, analysis, speaker)
            targets, dominance = _scaled(shape, p), _dominance(articulation, p)
        else:
            targets, dominance = shapes[phone.label]
        visemes.append(viseme(phone, targets, dominance, p))
    return visemes
