"""A question's final rise raises the head; a continuation rise before more speech does not
(offline and live, the default profile). The paper's preset, with its shorter pause, takes
continuations for questions."""

from __future__ import annotations

import shutil

import pytest
from conftest import streamed

import paraface
from paraface.audio import from_array
from paraface.behavior.question import question_ends
from paraface.evaluate.constructed import (
    EXAMPLE,
    RATE,
    _world,
    match_times,
    phrase_end_rises,
    spoken,
    spoken_words,
)

# (kind, rise in st, pause after in s): finals of 4-8 st before the listener's turn,
# continuations of 1-3 st (after a 1 st dip) before a short pause and more speech
RISES = (
    ("final", 6.7, 0.8),
    ("continuation", 1.0, 0.45),
    ("final", 4.0, 0.6),
    ("continuation", 3.0, 0.3),
    ("continuation", 2.3, 0.35),
    ("final", 8.0, 1.0),
    ("continuation", 1.7, 0.4),
    ("final", 5.3, 0.7),
)


@pytest.fixture(scope="module")
def phrases():
    pytest.importorskip("pyworld")
    signal, truth = phrase_end_rises(_world(EXAMPLE), RISES)
    return signal, [t for t, kind in truth if kind == "final"]


def test_final_rises_are_questions_and_continuations_are_not(phrases):
    signal, finals = phrases
    profile = paraface.load_profile("neutral")
    found = question_ends(paraface.analyze(signal, profile=profile, phones="spectral"), profile)
    assert match_times(finals, found, 0.15) == len(finals) == len(found)


def test_live_raises_the_head_after_the_same_phrases(phrases):
    """Live the rise is judged once the quiet after it has lasted the rule's pause."""
    signal, finals = phrases
    profile = paraface.load_profile("neutral")
    pause = profile.question.min_pause_s
    engine, _ = streamed(signal.samples, profile)
    raises = [b.start_s for b in engine.behaviors if b.kind == "head_raise"]
    assert len(raises) == len(finals)
    for end, start in zip(finals, raises, strict=True):
        assert end + pause < start <= end + pause + 0.15


def test_the_paper_preset_takes_a_continuation_for_a_question(phrases):
    signal, finals = phrases
    profile = paraface.load_profile("albrecht2002")
    found = question_ends(paraface.analyze(signal, profile=profile, phones="spectral"), profile)
    assert match_times(finals, found, 0.15) == len(finals)
    assert len(found) > len(finals)


@pytest.mark.skipif(shutil.which("espeak-ng") is None, reason="needs espeak-ng")
def test_the_tts_paragraphs_two_questions_and_nothing_else():
    """ "Have you ever been to the coast in winter? ... Uh, ... Would you like to come with
    us next time? ...": the questions, not the rising "Uh," before a 0.4 s pause."""
    samples = spoken("tts_questions")
    signal = from_array(samples, sample_rate=RATE, name="tts_questions")
    profile = paraface.load_profile("neutral")
    analysis = paraface.analyze(signal, profile=profile, transcript=spoken_words("tts_questions"))
    ends = {w.label: w.end_s for w in analysis.words}
    asked = [ends["winter"], ends["time"]]
    assert match_times(asked, question_ends(analysis, profile), 0.15) == 2
    assert len(question_ends(analysis, profile)) == 2
    engine, _ = streamed(samples, profile)
    live = [b.start_s for b in engine.behaviors if b.kind == "head_raise"]
    assert len(live) == 2
    for end, start in zip(asked, live, strict=True):
        assert end < start <= end + 0.5 + 0.3
