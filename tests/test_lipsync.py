"""Lip sync: bilabial closures, F/V, vowel opening and rounding, loudness, rest in silence."""

from __future__ import annotations

import dataclasses
import itertools
import json

import numpy as np
import pytest
from conftest import (
    EXAMPLE_TEXT,
    PAPER,
    RATE,
    behaviors_of,
    curve_at,
    insert_silences,
    perform,
    phone_tier,
)

from paraface.analysis.model import Loudness
from paraface.audio import from_array
from paraface.channels import MOUTH_CHANNELS
from paraface.export import ExportOptions

MOUTH = {"intensity.jaw_open": 0.0, "intensity.mouth": 0.0}  # no loudness scaling


@pytest.fixture(scope="module")
def example(example_signal):
    return perform(example_signal)


def _with_phones(performance, labels_and_durations, overrides=MOUTH, loudness=None):
    phones, duration = phone_tier(labels_and_durations)
    analysis = dataclasses.replace(
        performance.analysis,
        phones=phones,
        duration_s=min(duration, performance.analysis.duration_s),
    )
    if loudness is not None:
        analysis = dataclasses.replace(analysis, loudness=loudness)
    return perform(analysis, overrides, fps=200.0)


def _core(phone, margin=0.008):
    half = max(0.5 * (phone.end_s - phone.start_s) - margin, 0.0)
    middle = 0.5 * (phone.start_s + phone.end_s)
    return middle - half, middle + half


def _assert_lips_closed(performance, phone):
    lo, hi = _core(phone)
    jaw = curve_at(performance, "jaw_open", lo - 0.0025, hi + 0.0025)
    close = curve_at(performance, "mouthClose", lo - 0.0025, hi + 0.0025)
    assert jaw.size >= 1
    assert np.all(close >= jaw - 0.01), phone  # the lips meet (ARKit: mouthClose = jawOpen)
    assert jaw.max() <= 0.09, phone  # with the jaw nearly shut


def test_every_bilabial_of_a_forced_alignment_closes_the_lips(example_signal):
    from paraface.api import animate

    aligned = animate(example_signal, transcript=EXAMPLE_TEXT, fps=200.0, profile=PAPER)
    bilabials = [p for p in aligned.analysis.phones if p.label in ("P", "B", "M")]
    assert bilabials  # "superlative": P
    for phone in bilabials:
        _assert_lips_closed(aligned, phone)


def test_bilabials_close_between_open_vowels_however_short(example):
    sequence = [
        ("AA", 0.15),
        ("M", 0.03),
        ("AE", 0.12),
        ("B", 0.05),
        ("AA", 0.08),
        ("P", 0.09),
        ("AO", 0.2),
        ("M", 0.12),
        ("AA", 0.1),
        ("B", 0.04),
        ("AE", 0.1),
    ]
    performance = _with_phones(example, sequence)
    bilabials = [p for p in performance.analysis.phones if p.label in ("P", "B", "M")]
    assert len(bilabials) == 5
    for phone in bilabials:
        _assert_lips_closed(performance, phone)
    vowels = [p for p in performance.analysis.phones if p.label in ("AA", "AE", "AO")]
    assert all(curve_at(performance, "jaw_open", *_core(v)).max() >= 0.4 for v in vowels)


def test_f_and_v_bring_the_lower_lip_to_the_teeth(example):
    performance = _with_phones(
        example, [("AA", 0.15), ("F", 0.08), ("AE", 0.12), ("V", 0.05), ("AA", 0.15)]
    )
    for phone in (p for p in performance.analysis.phones if p.label in ("F", "V")):
        lo, hi = _core(phone)
        assert curve_at(performance, "mouthRollLower", lo, hi).min() >= 0.4
        assert curve_at(performance, "jaw_open", lo, hi).max() <= 0.09


def test_open_vowels_open_the_jaw_more_and_rounded_vowels_pucker(example):
    vowels = ["AA", "IY", "AE", "UW", "AO", "IY", "OW", "AE"]
    sequence = [item for v in vowels for item in (("T", 0.06), (v, 0.16))]
    performance = _with_phones(example, sequence)
    jaw, round_ = {}, {}
    for phone in performance.analysis.phones:
        if phone.label in vowels:
            lo, hi = _core(phone)
            jaw.setdefault(phone.label, []).append(curve_at(performance, "jaw_open", lo, hi).max())
            rounding = curve_at(performance, "mouthPucker", lo, hi) + curve_at(
                performance, "mouthFunnel", lo, hi
            )
            round_.setdefault(phone.label, []).append(rounding.max())
    assert min(jaw["AA"] + jaw["AE"] + jaw["AO"]) > max(jaw["IY"] + jaw["UW"]) + 0.2
    assert min(round_["UW"] + round_["OW"] + round_["AO"]) > max(round_["IY"] + round_["AE"]) + 0.4


def test_jaw_follows_the_loudness_envelope_on_the_example(example_signal, example):
    from paraface.api import animate

    for performance in (example, animate(example_signal, transcript=EXAMPLE_TEXT, profile=PAPER)):
        a = performance.analysis
        envelope = np.interp(
            performance.animation.times_s, np.arange(a.n_frames) * 0.01, a.loudness.spline_db
        )
        r = np.corrcoef(performance.animation.channels["jaw_open"], envelope)[0, 1]
        assert r >= 0.5


def test_louder_vowels_open_the_jaw_by_its_loudness_weight(example, paper):
    """Loudness 0.4 then 1.0: the same vowels open the jaw by 1 - 0.7 (1 - L) of their target."""
    sequence = [item for _ in range(6) for item in (("T", 0.06), ("AA", 0.16))]
    _, duration = phone_tier(sequence)
    n = int(duration / 0.01) + 1
    value = np.where(np.arange(n) * 0.01 < duration / 2, 0.4, 1.0)
    loudness = Loudness(value=value, power_db=value, spline_db=value, peak_times_s=np.array([]))
    performance = _with_phones(example, sequence, overrides={}, loudness=loudness)
    weight = paper.intensity.jaw_open
    peaks = [
        curve_at(performance, "jaw_open", *_core(p)).max()
        for p in performance.analysis.phones
        if p.label == "AA"
    ]
    quiet, loud = peaks[1], peaks[-2]  # away from the silences at the ends
    assert quiet / loud == pytest.approx(1.0 - weight * (1.0 - 0.4), abs=0.03)


def test_in_silence_the_mouth_rests(example_signal):
    samples, truth = insert_silences(example_signal.samples, [1.6], [1.2], -60.0)
    performance = perform(from_array(samples, sample_rate=RATE, name="quiet"))
    ((start, end),) = truth
    for channel in MOUTH_CHANNELS:
        assert np.abs(curve_at(performance, channel, start + 0.15, end - 0.15)).max() <= 0.02
        assert np.abs(curve_at(performance, channel, 0.0, 0.2)).max() <= 0.02  # leading quiet
    visemes = behaviors_of(performance, "viseme")
    assert [v.cause for v in visemes if v.start_s <= start + 0.1 <= v.end_s] == ["SIL"]


def test_rhubarb_cues_follow_the_mouth(example):
    from paraface.export.rhubarb import export_rhubarb

    sequence = [
        ("AA", 0.2),
        ("M", 0.08),
        ("AE", 0.15),
        ("F", 0.1),
        ("UW", 0.2),
        ("T", 0.06),
        ("AA", 0.2),
    ]
    performance = _with_phones(example, sequence)
    outputs = export_rhubarb(performance, ExportOptions())
    lines = [line.split("\t") for line in outputs["rhubarb.tsv"].splitlines()]
    times = [float(t) for t, _ in lines]
    assert times == sorted(times) and times[0] == 0.0
    assert lines[-1] == [f"{performance.analysis.duration_s:.2f}", "X"]
    cues = json.loads(outputs["rhubarb.json"])["mouthCues"]
    assert all(c["value"] in set("ABCDEFGHX") for c in cues)
    assert all(a["end"] == b["start"] for a, b in itertools.pairwise(cues))
    assert cues[0]["start"] == 0.0 and cues[-1]["end"] == round(performance.analysis.duration_s, 2)

    def shape_at(time_s):
        return next(c["value"] for c in cues if c["start"] <= time_s < c["end"])

    expected = {"AA": "D", "M": "A", "F": "G", "UW": "F", "SIL": "X"}
    for phone in performance.analysis.phones:
        if phone.label in expected:
            assert shape_at(0.5 * (phone.start_s + phone.end_s)) == expected[phone.label], phone


def test_without_phones_the_mouth_follows_the_sound(example_signal):
    """--phones spectral: the fallback opens the jaw with the level of each spectral segment
    and rests in silence; it knows no phone, so it promises no bilabial closure."""
    from paraface.api import animate

    performance = animate(example_signal, phones="spectral", profile=PAPER)
    a, ch = performance.analysis, performance.animation.channels
    assert a.phone_source == "spectral"
    envelope = np.interp(
        performance.animation.times_s, np.arange(a.n_frames) * 0.01, a.loudness.spline_db
    )
    assert np.corrcoef(ch["jaw_open"], envelope)[0, 1] >= 0.5
    assert ch["jaw_open"].max() >= 0.4
    assert np.abs(curve_at(performance, "jaw_open", 0.0, 0.2)).max() <= 0.02
    assert (ch["mouthPucker"] > 0.1).any() and (ch["mouthStretchLeft"] > 0.1).any()
