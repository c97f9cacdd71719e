"""Pitch blips (10-30 ms, 2-3 st, at voiced consonants) make no accent in the default
profile, offline or live; imposed accents all do. The paper's preset keeps the raw pitch."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest
from conftest import streamed

import paraface
from paraface.analysis.accents_online import OnlineAccents
from paraface.analysis.contour import without_blips
from paraface.evaluate.constructed import blipped_accents, match_times

EVERY_ACCENT = {"head.select_mid_st": 0.0, "head.select_width_st": 0.0}
TIMES = 3


def test_a_blip_goes_and_an_accent_stays():
    frames = np.arange(60)
    accent = 5.0 * np.exp(-0.5 * ((frames - 30) / (0.1 / 2.355 / 0.01)) ** 2)  # 100 ms wide
    blip = np.zeros(60)
    blip[10:13] = 2.5  # 30 ms
    st = 6.0 + accent + blip
    st[:3] = np.nan  # unvoiced at the start
    clean = without_blips(st, half=4, min_st=1.0)
    assert np.nanmax(clean[5:18]) - 6.0 < 0.1  # the blip is gone
    assert np.nanmax(clean) - 6.0 > 4.5  # the accent keeps at least 90 % of its height
    assert np.isnan(clean[:3]).all()
    assert clean[-1] == st[-1]  # a stretch's end is left as it is
    ramp = np.linspace(5.0, 10.0, 20)
    np.testing.assert_array_equal(without_blips(ramp, half=4, min_st=1.0), ramp)


@pytest.fixture(scope="module")
def blipped():
    """The example's WORLD resynthesis three times over, +5 st accents 70-150 ms wide, and
    a 10-30 ms blip of 2-3 st at every voiced consonant at least 0.2 s from an accent."""
    pytest.importorskip("pyworld")
    signal, peaks, blips = blipped_accents(TIMES, (0.07, 0.1, 0.15), (1.0, 1.5, 2.0))
    assert blips >= 8 and len(peaks) >= 10
    return signal, peaks


def _maxima(signal, profile: str) -> list[float]:
    analysis = paraface.analyze(
        signal, profile=paraface.load_profile(profile, EVERY_ACCENT), phones="spectral"
    )
    return [e.time_s for e in analysis.extrema if e.kind == "max" and e.prominent]


def test_offline_accents_are_the_imposed_ones_and_not_the_blips(blipped):
    signal, peaks = blipped
    found = _maxima(signal, "neutral")
    assert match_times(peaks, found, 0.05) == len(peaks) == len(found)


def test_the_paper_preset_takes_blips_for_accents(blipped):
    """Its extremum is the raw frame: many blips become prominent maxima (measured 12 of 31
    on five repetitions)."""
    signal, peaks = blipped
    found = _maxima(signal, "albrecht2002")
    assert len(found) - match_times(peaks, found, 0.05) >= 3


def test_live_nods_on_the_accents_and_not_on_the_blips(blipped):
    """Every accent nods; of 13 nods one is on a blip (measured): the blip ends a short
    voiced stretch two frames before the voicing stops, where the filter cannot tell it
    from a ramp, and live the stop is taken for the accent's unheard fall."""
    signal, peaks = blipped
    engine, _ = streamed(signal.samples, paraface.load_profile("neutral", EVERY_ACCENT))
    nods = [b.start_s for b in engine.behaviors if b.kind == "head_nod"]
    matched = match_times(peaks, nods, 0.25)
    assert matched == len(peaks)
    assert matched / len(nods) >= 0.9


class _HeardPitch:
    """What :class:`OnlineAccents` reads of the live analysis, over a given pitch track: the
    frames up to ``pitched`` heard, the speaker's threshold fixed."""

    def __init__(self, st: np.ndarray, profile) -> None:
        self.st, self.profile, self.pitched, self.frames = st, profile, 0, 0
        self.speaker = SimpleNamespace(prominence_threshold_st=1.5)

    def semitones(self, a: int, b: int) -> np.ndarray:
        return self.st[a:b].copy()


def test_a_short_unvoiced_gap_after_the_peak_does_not_hold_the_accent_up():
    """An accent on a vowel before a consonant: two unvoiced frames 40 ms after the peak.
    The blip filter's window is then not all voiced; the live decision must not wait for
    it until the accent is too old to nod."""
    frames = np.arange(200)
    st = 6.0 + 5.0 * np.exp(-0.5 * ((frames - 100) / 4.0) ** 2)
    st[104:106] = np.nan
    st[150:] = np.nan
    heard = _HeardPitch(st, paraface.load_profile("neutral"))
    accents = OnlineAccents(heard)  # type: ignore[arg-type]
    lookahead = round(heard.profile.stream.lookahead_s / 0.01)
    found, decided = [], 0
    for newest in range(1, 200):
        heard.pitched, heard.frames = newest, newest
        events = accents.step(range(decided, max(decided, newest - lookahead)))
        decided = max(decided, newest - lookahead)
        if events.accent is not None:
            found.append((events.accent.frame, newest))
    assert len(found) == 1
    frame, at = found[0]
    assert abs(frame - 100) <= 2
    assert at - frame <= 15  # within stream.accent_max_wait_s
