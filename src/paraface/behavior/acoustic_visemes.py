"""Mouth targets from the sound alone, for ``--phones spectral`` (no phone labels): the
lower-quality fallback of lip sync.

Per spectral segment: the jaw opens with the segment's level relative to the speaker's
speech level (open vowels are the loudest sounds, Lehiste & Peterson 1959) and more when it
is voiced; the lips round when a voiced segment is darker than the speaker's usual
(brightness below the median: rounding lowers the formants) and spread when it is brighter;
a quiet stretch inside speech is a closure with the jaw nearly shut. Which consonant it is
cannot be known, so there is no bilabial closure rule here.

:func:`energy_jaw` is the jaw's part of this rule for one level: per segment here, per
10 ms frame in the live mode."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from paraface.analysis.model import FRAME_PERIOD_S, SILENCE, Analysis, Interval

OPEN_RANGE_DB = 24.0  # from a closure (24 dB below the speech level) to the loudest vowel
CLOSURE_DB = 18.0  # this far below the speech level the sound is a closure
CLOSURE_JAW = 0.03  # the jaw nearly shut in a closure


def energy_jaw(below_db: float, voiced: bool) -> float:
    """The jaw opening for a sound ``below_db`` under the speaker's speech level: nearly shut
    in a closure, opening with the level, more when voiced (open vowels are the loudest)."""
    if below_db >= CLOSURE_DB:
        return CLOSURE_JAW
    openness = float(np.clip(1.0 - below_db / OPEN_RANGE_DB, 0.0, 1.0))
    return 0.1 + 0.55 * openness**1.5 if voiced else 0.05 + 0.15 * openness


@dataclass(frozen=True)
class SpeakerAcoustics:
    speech_level_db: float  # 95th percentile of speech frames' power above the floor
    brightness_median: float  # over voiced frames
    brightness_spread: float  # interquartile range, at least 0.05


def speaker_acoustics(analysis: Analysis) -> SpeakerAcoustics:
    power = analysis.loudness.power_db
    voiced = analysis.pitch.f0_hz > 0
    level = float(np.percentile(power, 95)) if power.size else 0.0
    bright = analysis.brightness[voiced] if analysis.brightness is not None else np.array([])
    if bright.size < 10:
        return SpeakerAcoustics(level, 0.5, 0.1)
    q1, median, q3 = np.percentile(bright, [25, 50, 75])
    return SpeakerAcoustics(level, float(median), max(float(q3 - q1), 0.05))


def acoustic_viseme(
    segment: Interval, analysis: Analysis, speaker: SpeakerAcoustics
) -> tuple[str, dict[str, float]]:
    """(articulation class, targets) of one segment."""
    if segment.label == SILENCE:
        return "rest", {"jaw_open": 0.0}
    lo = round(segment.start_s / FRAME_PERIOD_S)
    hi = max(round(segment.end_s / FRAME_PERIOD_S), lo + 1)
    power = analysis.loudness.power_db[lo:hi]
    voiced = analysis.pitch.f0_hz[lo:hi] > 0
    below = speaker.speech_level_db - float(np.mean(power)) if power.size else OPEN_RANGE_DB
    if below >= CLOSURE_DB:
        jaw = energy_jaw(below, voiced=False)
        return "closure", {"jaw_open": jaw, "mouthPressLeft": 0.1, "mouthPressRight": 0.1}
    if voiced.mean() < 0.5 or analysis.brightness is None:
        return "consonant", {"jaw_open": energy_jaw(below, voiced=False)}
    tone = float(np.mean(analysis.brightness[lo:hi][voiced])) - speaker.brightness_median
    tone /= speaker.brightness_spread
    rounding = float(np.clip(-tone, 0.0, 1.5)) / 1.5
    spreading = float(np.clip(tone, 0.0, 1.5)) / 1.5
    targets = {"jaw_open": energy_jaw(below, voiced=True)}
    if rounding > 0:
        targets |= {"mouthPucker": 0.6 * rounding, "mouthFunnel": 0.4 * rounding}
    if spreading > 0:
        targets |= {"mouthStretchLeft": 0.35 * spreading, "mouthStretchRight": 0.35 * spreading}
    return "vowel", targets
