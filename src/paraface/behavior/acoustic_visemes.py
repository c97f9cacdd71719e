"""Mouth targets from the sound alone, for ``--phones spectral`` (no phone labels): the
lower-quality fallback of lip sync.

Per spectral segment: the jaw opens with the segment's level relative to the speaker's
speech level (open vowels are the loudest sounds, Lehiste & Peterson 1959) and more when it
is voiced; the lips round when a voiced segment is darker than the speaker's usual
(brightness below the median: rounding lowers the formants) and spread when it is brighter;
a quiet stretch inside speech is a closure with the jaw nearly shut. Which consonant it is
cannot be known, so there is no bilabial closure rule here.

:func:`energy_jaw` and :func:`lip_shape` are the rule for one level and one brightness: per
segment here, per 10 ms frame in the live mode."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from paraface.analysis.brightness import brightness_stats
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


FULL_TONE = 1.5  # brightness spreads from the speaker's median for full rounding or spreading
CLOSURE_LIPS = {"mouthPressLeft": 0.1, "mouthPressRight": 0.1}


def lip_shape(tone: float) -> dict[str, float]:
    """The lips of a voiced sound whose brightness lies ``tone`` spreads from the speaker's
    median: rounded when darker (rounding lowers the formants), spread when brighter."""
    rounding = float(np.clip(-tone, 0.0, FULL_TONE)) / FULL_TONE
    spreading = float(np.clip(tone, 0.0, FULL_TONE)) / FULL_TONE
    targets = {}
    if rounding > 0:
        targets |= {"mouthPucker": 0.6 * rounding, "mouthFunnel": 0.4 * rounding}
    if spreading > 0:
        targets |= {"mouthStretchLeft": 0.35 * spreading, "mouthStretchRight": 0.35 * spreading}
    return targets


LIP_CHANNELS = (*lip_shape(-FULL_TONE), *lip_shape(FULL_TONE), *CLOSURE_LIPS)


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
    return SpeakerAcoustics(level, *brightness_stats(bright))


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
        return "closure", {"jaw_open": energy_jaw(below, voiced=False), **CLOSURE_LIPS}
    if voiced.mean() < 0.5 or analysis.brightness is None:
        return "consonant", {"jaw_open": energy_jaw(below, voiced=False)}
    tone = float(np.mean(analysis.brightness[lo:hi][voiced])) - speaker.brightness_median
    tone /= speaker.brightness_spread
    return "vowel", {"jaw_open": energy_jaw(below, voiced=True), **lip_shape(tone)}
