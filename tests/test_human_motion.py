"""The human-like default (the neutral preset): a living head, selective accents, varied
blinks, idle and listening behaviour, per-recording draws; offline and live. The paper's
rules (albrecht2002) are tested in the other files."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from conftest import (
    EXAMPLE,
    RATE,
    accented_contour,
    hold_vowels,
    insert_silences,
    long_voiced_centres,
    streamed,
    synthesize,
    world,
)

import paraface
from paraface.audio import from_array, load
from paraface.behavior.accents import selected
from paraface.behavior.activity import LISTENING, SPEAKING, THINKING
from paraface.behavior.blinks import BlinkClock, blink, draw_variation
from paraface.profile import load_profile
from paraface.stream import StreamEngine
from paraface.synthesis.layers import compose

LIBRIVOX = Path("/usr/share/pocketsphinx/test/data/librivox")  # Debian: pocketsphinx-testdata

AXES = ("head_pitch", "head_yaw", "head_roll")


@pytest.fixture(scope="module")
def human():
    return load_profile("neutral")


def _stream(samples: np.ndarray, profile: str = "neutral") -> tuple[StreamEngine, list]:
    return streamed(samples, load_profile(profile))


def test_a_steady_voiced_stretch_moves_the_head_on_every_axis():
    """A vowel held for 3 s has no accent at all, and the head still moves on every axis
    (at least 0.3° s.d., never still 0.4 s long), offline and live; the paper's head stays
    put (pitch at most the resting value, yaw and roll exactly 0 without a turn)."""
    w = world()
    at = long_voiced_centres(w.voiced, min_frames=16)[2]
    signal, [(start, end)] = hold_vowels([at], [3.0])
    inside = slice(round((start + 0.3) * 30), round((end - 0.1) * 30))
    human = paraface.animate(signal, phones="spectral", overrides={"turns.rate_per_min": 0})
    paper = paraface.animate(
        signal, phones="spectral", profile="albrecht2002", overrides={"turns.rate_per_min": 0}
    )
    _, frames = _stream(signal.samples)
    live = {a: np.array([f.channels[a] for f in frames]) for a in AXES}
    for axis in AXES:
        held = human.animation.channels[axis][inside]
        assert held.std() >= 0.3, axis
        speed = np.abs(np.diff(held)) * 30
        assert not np.convolve(speed < 0.5, np.ones(12), "valid").max() >= 12, axis
        assert live[axis][round((start + 0.3) * 60) : round((end - 0.1) * 60)].std() >= 0.3
    assert np.all(paper.animation.channels["head_yaw"] == 0.0)
    assert np.all(paper.animation.channels["head_roll"] == 0.0)


def test_a_nod_overshoots_and_settles_without_a_plateau(human):
    """The default nod rises to its stroke, swings past rest on its way back by the
    profile's share of it, and comes to rest with zero speed at its end."""
    f0, _ = accented_contour([6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0])
    w = world()
    perf = paraface.animate(synthesize(f0, w.sp, w.ap), phones="spectral")
    nod = next(b for b in perf.schedule if b.kind == "head_nod")
    times = np.arange(nod.start_s - 0.1, nod.end_s + 0.2, 0.001)
    pitch = compose((nod,), times, human)["head_pitch"]
    top = nod.targets["head_pitch"]
    assert pitch.max() == pytest.approx(top, rel=1e-6)
    assert pitch.min() == pytest.approx(-human.head.overshoot * top, rel=0.05)
    held = np.sum(pitch >= 0.98 * top) * 0.001
    assert held <= nod.relax_s - nod.stroke_s + 0.1 and nod.relax_s - nod.stroke_s <= 0.16
    after = pitch[times > nod.end_s]
    assert np.all(np.abs(after) < 1e-9)
    speed = np.abs(np.diff(pitch[times <= nod.end_s]))
    assert speed[-1] < 0.05 * speed.max()  # settles softly: the speed falls to nothing


def test_a_more_prominent_accent_is_more_likely_to_nod(human):
    """The chance of a nod rises with the prominence: an accent of 5 st nods more often than
    one of 2.5 st (the default's half-way point is 4 st), and brows are drawn apart from
    nods (some raises without a nod and some nods without a raise)."""
    rng = np.random.default_rng(0)
    small = np.mean([selected(2.5, human.head, rng) for _ in range(4000)])
    large = np.mean([selected(5.0, human.head, rng) for _ in range(4000)])
    assert large > 2 * small and 0.6 < large < 0.9 and small < 0.2
    f0, _ = accented_contour([5.5] * 7)
    w = world()
    signal = synthesize(f0, w.sp, w.ap)
    alone = {"nod": 0, "brow": 0}
    for seed in range(12):
        perf = paraface.animate(signal, phones="spectral", seed=seed)
        nods = {round(b.stroke_s, 2) for b in perf.schedule if b.kind == "head_nod"}
        brows = {
            round(b.stroke_s, 2)
            for b in perf.schedule
            if (b.kind, b.cause) == ("brow_raise", "accent")
        }
        alone["nod"] += len(nods - brows)
        alone["brow"] += len(brows - nods)
    assert alone["nod"] > 0 and alone["brow"] > 0


def test_blinks_vary_in_length_and_closure(human):
    """Of 2000 blinks drawn: durations spread (CV 0.2-0.35 for exp(N(0, 0.25))), the
    typical one the paper's 0.25 s, about a quarter partial (closing 0.45-1)."""
    rng = np.random.default_rng(1)
    shapes = [draw_variation(rng, human.blinks) for _ in range(2000)]
    made = [blink(0.0, "pause", [], human.blinks, scale=s, closure=c) for s, c in shapes]
    lengths = np.array([b.end_s - b.start_s for b in made])
    closures = np.array([b.targets["lid_close_left"] for b in made])
    assert np.median(lengths) == pytest.approx(0.25, rel=0.05)
    assert 0.2 <= lengths.std() / lengths.mean() <= 0.35
    assert np.mean(closures < 1.0) == pytest.approx(human.blinks.partial_probability, abs=0.03)
    assert closures.min() >= human.blinks.partial_min_closure


@pytest.mark.parametrize(
    ("state", "key"),
    [
        (SPEAKING, "speaking_interval_s"),
        (LISTENING, "listening_interval_s"),
        (THINKING, "thinking_interval_s"),
    ],
)
def test_the_blink_rate_depends_on_what_the_face_does(human, state, key):
    """Ten minutes in one state: the involuntary blinks come at the state's mean interval
    (within 10 %), irregularly (the gamma's CV, 1/sqrt(3))."""
    clock = BlinkClock(human.blinks, np.random.default_rng(2))
    states = np.full(60_000, state)
    times, frame = [], 0
    while (hit := clock.advance(states[frame:])) is not None:
        frame += hit
        times.append(frame * 0.01)
        clock.blinked()
        frame += 1
    intervals = np.diff(times)
    assert intervals.mean() == pytest.approx(getattr(human.blinks, key), rel=0.1)
    assert intervals.std() / intervals.mean() == pytest.approx(1 / np.sqrt(3), abs=0.08)


def test_the_idle_face_breathes_sways_blinks_and_looks_around():
    """One second of room noise before the sentence and eight after: the head moves there
    (s.d. at least 0.1°, never a 2 s hold), and in the eight seconds there are blinks at
    the listening rate and saccades; the paper's face holds its head still there."""
    speech = load(EXAMPLE).samples
    room = 1e-3 * np.random.default_rng(3).standard_normal(9 * RATE)
    samples = np.concatenate([room[:RATE], speech, room[RATE:]]).astype(np.float32)
    signal = from_array(samples, sample_rate=RATE)
    perf = paraface.animate(signal, phones="spectral", overrides={"turns.rate_per_min": 0})
    ch = perf.animation.channels
    before, after = slice(0, 30), slice(round(5.5 * 30), None)
    for part in (before, after):
        assert np.std(ch["head_pitch"][part]) + np.std(ch["head_yaw"][part]) >= 0.1
    pitch_speed = np.abs(np.diff(ch["head_pitch"][after])) * 30
    assert np.convolve(pitch_speed < 0.05, np.ones(60), "valid").max() < 60
    last_word = 1.0 + 3.4
    late = [b for b in perf.schedule if b.start_s > last_word]
    assert sum(b.kind == "blink" for b in late) >= 2  # 8.6 s at 3.5 s on average
    assert sum(b.kind == "saccade" for b in late) >= 2
    paper = paraface.animate(
        signal, phones="spectral", profile="albrecht2002", overrides={"turns.rate_per_min": 0}
    )
    assert np.ptp(paper.animation.channels["head_pitch"][before]) == 0.0


def test_speakers_look_away_as_a_phrase_starts():
    """With every onset averting (probability 1), each speech start after a pause gets a
    look away that starts there and is back before the next pause; live the same at each
    onset heard."""
    speech = load(EXAMPLE).samples
    samples, _ = insert_silences(speech, [1.3, 2.6], [0.8, 0.8], -60.0)
    signal = from_array(samples, sample_rate=RATE)
    overrides = {"gaze.avert_probability": 1.0}
    perf = paraface.animate(signal, phones="spectral", overrides=overrides)
    looks = [b for b in perf.schedule if b.kind == "gaze_avert"]
    pauses = perf.analysis.pauses
    assert len(looks) == 1 + len([p for p in pauses if p.duration_s >= 0.3])
    for look in looks[1:]:
        assert any(abs(look.start_s - p.end_s) < 0.02 for p in pauses)
        later = [p.start_s for p in pauses if p.start_s > look.start_s]
        assert not later or look.relax_s <= later[0]
    engine, _ = streamed(samples, load_profile("neutral", overrides))
    live = [b for b in engine.behaviors if b.kind == "gaze_avert"]
    assert len(live) == len(looks)


def test_two_recordings_share_no_draws_and_one_recording_always_the_same():
    """With the same seed, five different lines have five different saccade and blink times
    (both drawn); the same line twice gives the same bytes. The paper's preset draws by the
    seed alone."""
    w = world()
    darts, paper_darts = [], []
    for k in range(5):
        f0, _ = accented_contour([4.0 + 0.3 * k] * 7)
        signal = synthesize(f0, w.sp, w.ap, name=f"line{k}")
        for profile, found in (("neutral", darts), ("albrecht2002", paper_darts)):
            perf = paraface.animate(signal, phones="spectral", profile=profile)
            drawn = ("saccade", "blink")
            found.append(tuple((b.kind, b.start_s) for b in perf.schedule if b.kind in drawn))
    assert len(set(darts)) == 5 and len(set(paper_darts)) == 1
    again = paraface.animate(signal, phones="spectral")
    assert again.to_json() == paraface.animate(signal, phones="spectral").to_json()


# Real speakers' bands (captures on the same audio; docs/behaviour.md): head s.d. per axis
# and the median angular speed while speaking.
HUMAN_BANDS = {
    "head_sd_pitch": (2.4, 5.3),
    "head_sd_yaw": (3.4, 7.1),
    "head_sd_roll": (2.5, 8.2),
    "speaking_speed_median": (13.0, 25.0),
}


def test_on_real_read_speech_the_head_moves_as_much_as_real_speakers():
    """The five LibriVox lines and the example, pooled (34 s of read speech), seed 0: each
    axis's s.d. and the median speed lie inside the bands of real speakers, with a margin of
    a tenth of the band's width (3.2 / 4.4 / 3.8° and 19.8 °/s; the sway that came before
    gave 2.4 / 2.7 / 2.3°, yaw and roll under the band)."""
    from paraface.evaluate.behaviour import from_performance, realism_statistics

    recordings = sorted(LIBRIVOX.glob("*.wav"))
    if len(recordings) < 5:
        pytest.skip("needs Debian's pocketsphinx-testdata (the LibriVox clips)")
    materials = [
        from_performance(paraface.animate(path, phones="spectral"), path.stem)
        for path in [*recordings, EXAMPLE]
    ]
    figures = {s.key: s.value for s in realism_statistics(materials)}
    for key, (low, high) in HUMAN_BANDS.items():
        margin = 0.1 * (high - low)
        assert low + margin <= figures[key] <= high - margin, (key, figures[key])


def test_the_report_gives_the_human_figures(tmp_path):
    from paraface.evaluate import evaluate

    report = evaluate([EXAMPLE], output_dir=tmp_path).report.read_text()
    for label in (
        "head yaw s.d. speaking",
        "head speed speaking, median",
        "speaking time with the head still",
        "brow raises per minute of speech",
        "head-motion peaks within 0.2 s of an accent",
        "blinks per minute while speaking",
        "blink closures, s.d.",
        "speaking time with the gaze on the listener",
    ):
        assert label in report


def test_the_live_face_is_alive_in_silence():
    """One sentence, then 6 s of room noise streamed: the head keeps moving in the silence
    (no axis still for a second), and it blinks and looks around there, at the listening
    rates."""
    speech = load(EXAMPLE).samples
    room = 1e-3 * np.random.default_rng(4).standard_normal(6 * RATE)
    engine, frames = _stream(np.concatenate([speech, room]).astype(np.float32))
    quiet = [f for f in frames if f.time_s > 4.5]
    for axis in AXES:
        values = np.array([f.channels[axis] for f in quiet])
        steps = np.abs(np.diff(values)) * 60
        assert np.convolve(steps < 0.05, np.ones(60), "valid").max() < 60, axis
    late = [b for b in engine.behaviors if b.start_s > 4.5]
    assert sum(b.kind == "blink" for b in late) >= 1
    assert sum(b.kind == "saccade" for b in late) >= 2
