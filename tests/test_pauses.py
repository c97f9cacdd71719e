"""Silent and filled pauses found where we put them, and nowhere else."""

from __future__ import annotations

import pytest
from conftest import RATE, hold_vowels, insert_silences, long_voiced_centres, world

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


@pytest.mark.parametrize("noise_dbfs", [-60.0, None], ids=["noise-floor", "digital-zero"])
def test_inserted_silences_are_found_within_30_ms(example_signal, paper, noise_dbfs):
    centres = [c * 0.01 for c in long_voiced_centres(world().voiced, min_frames=16)][:4]
    lengths = [0.2, 0.5, 1.0, 2.0]
    samples, truth = insert_silences(example_signal.samples, centres, lengths, noise_dbfs)
    found, filled = _pauses(from_array(samples, sample_rate=RATE), paper)
    assert len(found) == len(truth)
    for (start, end), pause in zip(truth, found, strict=True):
        assert pause.kind == "silent"
        assert abs(pause.start_s - start) <= 0.03
        assert abs(pause.end_s - end) <= 0.03
    assert filled == []


def test_read_sentence_has_no_pause_and_no_filled_pause(example_signal, paper):
    silent, filled = _pauses(example_signal, paper)
    assert silent == []  # a fluent sentence: its stop closures are shorter than 150 ms
    assert filled == []


def test_held_vowels_are_filled_pauses(paper):
    at = long_voiced_centres(world().voiced, min_frames=16)[:3]
    signal, truth = hold_vowels(at, [0.4, 0.7, 1.0])
    _, filled = _pauses(signal, paper)
    assert len(filled) == len(truth)
    for (start, end), pause in zip(truth, filled, strict=True):
        overlap = min(end, pause.end_s) - max(start, pause.start_s)
        assert overlap >= 0.8 * (end - start)
        assert pause.start_s >= start - 0.15 and pause.end_s <= end + 0.15


def test_resynthesis_alone_makes_no_filled_pause(paper):
    signal, _ = hold_vowels([], [])
    assert _pauses(signal, paper)[1] == []
