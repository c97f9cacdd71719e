"""Silent and filled pauses found where we put them, and nowhere else."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import RATE, long_voiced_centres, synthesize, world

from paraface.analysis.frames import compute_frames
from paraface.analysis.pauses import filled_pauses, silent_mask, silent_pauses
from paraface.analysis.pitch import track_pitch
from paraface.audio import from_array


def _pauses(signal, profile):
    frames = compute_frames(signal, window_s=profile.loudness.window_s)
    silent = silent_mask(frames, profile.pauses)
    track = track_pitch(signal, profile.pitch)
    return (
        silent_pauses(signal, frames, silent, profile.pauses),
        filled_pauses(frames, track, silent, profile.pauses),
    )


def _insert_silences(samples, at_s, lengths_s, noise_dbfs):
    """Cut the recording at ``at_s`` (seconds) and put quiet of ``lengths_s`` there; return the
    new samples and the true (start, end) of each inserted pause."""
    rng = np.random.default_rng(1)
    pieces, truth, cursor, shift = [], [], 0, 0.0
    for at, length in zip(at_s, lengths_s, strict=True):
        cut = round(at * RATE)
        pieces.append(samples[cursor:cut])
        quiet = (
            rng.normal(0.0, 10 ** (noise_dbfs / 20), round(length * RATE))
            if noise_dbfs
            else (np.zeros(round(length * RATE)))
        )
        pieces.append(quiet)
        truth.append((at + shift, at + shift + length))
        shift += length
        cursor = cut
    pieces.append(samples[cursor:])
    return np.concatenate(pieces), truth


@pytest.mark.parametrize("noise_dbfs", [-60.0, None], ids=["noise-floor", "digital-zero"])
def test_inserted_silences_are_found_within_30_ms(example_signal, neutral, noise_dbfs):
    centres = [c * 0.01 for c in long_voiced_centres(world().voiced, min_frames=16)][:4]
    lengths = [0.2, 0.5, 1.0, 2.0]
    samples, truth = _insert_silences(example_signal.samples, centres, lengths, noise_dbfs)
    found, filled = _pauses(from_array(samples, sample_rate=RATE), neutral)
    assert len(found) == len(truth)
    for (start, end), pause in zip(truth, found, strict=True):
        assert pause.kind == "silent"
        assert abs(pause.start_s - start) <= 0.03
        assert abs(pause.end_s - end) <= 0.03
    assert filled == []


def test_read_sentence_has_no_pause_and_no_filled_pause(example_signal, neutral):
    silent, filled = _pauses(example_signal, neutral)
    assert silent == []  # a fluent sentence: its stop closures are shorter than 150 ms
    assert filled == []


def _hold_vowels(at_frames, lengths_s):
    """Repeat one WORLD frame (spectrum, aperiodicity, f0) to make a held vowel, an "errr"."""
    w = world()
    f0, sp, ap, truth, cursor, shift = [], [], [], [], 0, 0
    for at, length in zip(at_frames, lengths_s, strict=True):
        n = round(length / 0.01)
        f0 += [w.f0[cursor:at], np.full(n, w.f0[at])]
        sp += [w.sp[cursor:at], np.repeat(w.sp[at : at + 1], n, axis=0)]
        ap += [w.ap[cursor:at], np.repeat(w.ap[at : at + 1], n, axis=0)]
        truth.append(((at + shift) * 0.01, (at + shift + n) * 0.01))
        shift += n
        cursor = at
    f0.append(w.f0[cursor:])
    sp.append(w.sp[cursor:])
    ap.append(w.ap[cursor:])
    return synthesize(np.concatenate(f0), np.concatenate(sp), np.concatenate(ap)), truth


def test_held_vowels_are_filled_pauses(neutral):
    at = long_voiced_centres(world().voiced, min_frames=16)[:3]
    signal, truth = _hold_vowels(at, [0.4, 0.7, 1.0])
    _, filled = _pauses(signal, neutral)
    assert len(filled) == len(truth)
    for (start, end), pause in zip(truth, filled, strict=True):
        overlap = min(end, pause.end_s) - max(start, pause.start_s)
        assert overlap >= 0.8 * (end - start)
        assert pause.start_s >= start - 0.15 and pause.end_s <= end + 0.15


def test_resynthesis_alone_makes_no_filled_pause(neutral):
    signal, _ = _hold_vowels([], [])
    assert _pauses(signal, neutral)[1] == []
