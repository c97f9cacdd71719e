"""Thinking and word search (paper 3.2): a fixed gaze, up with raised brows or down with a
frown, over every filled pause and every long silent pause; saccades stop meanwhile."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import (
    RATE,
    behaviors_of,
    curve_at,
    hold_vowels,
    insert_silences,
    long_voiced_centres,
    perform,
    world,
)

from paraface.audio import from_array


@pytest.fixture(scope="module")
def errr():
    """Two held vowels ("errr") of 0.7 and 1.0 s in the example."""
    at = long_voiced_centres(world().voiced, min_frames=16)
    return hold_vowels([at[1], at[4]], [0.7, 1.0])


def _covering(performance, pause):
    spans = [
        b
        for b in behaviors_of(performance, "thinking")
        if b.start_s <= pause.start_s and b.end_s >= pause.end_s
    ]
    assert len(spans) == 1
    return spans[0]


@pytest.mark.parametrize("up", [1.0, 0.0], ids=["up", "down"])
def test_a_filled_pause_gets_a_fixed_gaze_that_covers_it(errr, up):
    signal, truth = errr
    performance = perform(signal, {"thinking.up_probability": up})
    filled = [p for p in performance.analysis.pauses if p.kind == "filled"]
    assert len(filled) == len(truth)
    for pause, (start, end) in zip(filled, truth, strict=True):
        thinking = _covering(performance, pause)
        assert thinking.cause == "filled_pause"
        assert thinking.start_s <= start + 0.15 and thinking.end_s >= end - 0.15
        for channel in ("eye_pitch", "eye_yaw"):
            gaze = curve_at(performance, channel, pause.start_s, pause.end_s)
            assert gaze.size >= 0.2 * performance.animation.fps
            assert np.abs(gaze - gaze.mean()).max() <= 0.5
        pitch = curve_at(performance, "eye_pitch", pause.start_s, pause.end_s).mean()
        held = (pause.start_s + 0.3, pause.end_s)
        if up:
            assert pitch >= 8.0
            assert curve_at(performance, "brow_raise_left", *held).min() >= 0.2
            assert curve_at(performance, "lid_wide_left", *held).min() >= 0.15  # lids follow up
        else:
            assert pitch <= -10.0
            assert curve_at(performance, "brow_lower_right", *held).min() >= 0.1
            assert curve_at(performance, "lid_close_left", *held).min() >= 0.2  # and down
        random = [
            s
            for s in behaviors_of(performance, "saccade", "random")
            if thinking.start_s <= s.start_s <= thinking.end_s
        ]
        assert random == []  # saccades stop while thinking


def test_gaze_comes_back_to_the_listener_when_speech_resumes(errr):
    signal, _ = errr
    performance = perform(signal)
    for thinking in behaviors_of(performance, "thinking"):
        after = curve_at(performance, "eye_pitch", thinking.end_s + 0.01, thinking.end_s + 0.15)
        assert np.abs(after).max() <= 1.0


def test_long_silent_pauses_get_thinking_and_short_ones_do_not(example_signal, paper):
    centres = [c * 0.01 for c in long_voiced_centres(world().voiced, min_frames=16)]
    samples, _ = insert_silences(
        example_signal.samples, [centres[1], centres[4]], [0.3, 1.2], -60.0
    )
    performance = perform(from_array(samples, sample_rate=RATE, name="pauses"))
    pauses = performance.analysis.pauses
    assert [round(p.duration_s, 1) for p in pauses] == [0.3, 1.2]
    long = [p for p in pauses if p.duration_s >= paper.thinking.min_pause_s]
    assert _covering(performance, long[0]).cause == "pause"
    assert len(behaviors_of(performance, "thinking")) == 1
    no_questions = {"thinking.min_pause_s": 0.25, "question.min_rise_st": 24.0}
    shorter = perform(from_array(samples, sample_rate=RATE), no_questions)
    assert len(behaviors_of(shorter, "thinking")) == 2  # the threshold is the speaker's


def test_the_choice_of_up_or_down_is_seeded(errr):
    signal, _ = errr
    choices = set()
    for seed in range(8):
        performance = perform(signal, seed=seed)
        choices |= {np.sign(b.targets["eye_pitch"]) for b in behaviors_of(performance, "thinking")}
    assert choices == {-1.0, 1.0}
