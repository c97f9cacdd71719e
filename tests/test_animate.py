"""paraface animate as a user meets it: the schema, any fps, determinism, seeds, smooth
curves, presets and overrides, bad input; and the rules that need a long recording."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest
from conftest import EXAMPLE, PAPER, behaviors_of, perform, semitone_contour, synthesize, world
from test_audio import BAD, _write_bad
from test_cli import paraface

from paraface.analysis.model import Extremum, Pause
from paraface.behavior import generate_behaviors
from paraface.channels import CHANNELS
from paraface.errors import InputError
from paraface.profile import load_profile

RANDOM_KINDS = {"saccade", "head_turn", "head_tilt"}


def _animate(tmp_path, *args):
    run = paraface("animate", str(EXAMPLE), "-o", str(tmp_path), "-q", *args)
    assert run.returncode == 0, run.stderr
    return (tmp_path / "arctic_a0007.animation.json").read_bytes()


def test_animate_writes_the_schema_and_the_figure(tmp_path):
    data = json.loads(_animate(tmp_path, "--plot"))
    png = (tmp_path / "arctic_a0007.animation.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 50_000
    assert list(data) == [
        "format",
        "fps",
        "duration_s",
        "seed",
        "profile",
        "units",
        "channels",
        "behaviors",
    ]
    assert data["format"] == "paraface.animation/1"
    assert (data["fps"], data["duration_s"], data["seed"], data["profile"]) == (
        30,
        4.0,
        0,
        "neutral",
    )
    assert list(data["channels"]) == list(CHANNELS) == list(data["units"])
    assert data["units"]["head_pitch"] == "deg" and data["units"]["lid_close_left"] == "0..1"
    assert all(len(v) == 121 for v in data["channels"].values())
    kinds = {b["kind"] for b in data["behaviors"]}
    assert {"head_motion", "blink", "saccade"} <= kinds  # the default moves the head all along
    for b in data["behaviors"]:
        assert b["start_s"] <= b["stroke_s"] <= b["relax_s"] <= b["end_s"]
        assert {"kind", "start_s", "stroke_s", "end_s", "amplitude", "cause"} <= set(b)


def test_two_runs_are_byte_identical_and_a_seed_changes_only_the_random_parts(tmp_path):
    assert _animate(tmp_path / "d") == _animate(tmp_path / "e")  # the default too
    first = _animate(tmp_path / "a", "--profile", PAPER)
    assert first == _animate(tmp_path / "b", "--profile", PAPER)
    other = json.loads(_animate(tmp_path / "c", "--seed", "1", "--profile", PAPER))
    base = json.loads(first)
    assert other["seed"] == 1

    def rule_bound(data):
        return [
            b
            for b in data["behaviors"]
            if b["kind"] not in RANDOM_KINDS and b["cause"] not in ("involuntary",)
        ]

    assert rule_bound(base) == rule_bound(other)  # accents and pause blinks do not move
    assert [b for b in base["behaviors"] if b["kind"] == "saccade"] != [
        b for b in other["behaviors"] if b["kind"] == "saccade"
    ]
    assert base["channels"]["head_pitch"] == other["channels"]["head_pitch"]
    assert base["channels"]["eye_yaw"] != other["channels"]["eye_yaw"]


@pytest.mark.parametrize("fps", [24.0, 29.97, 60.0, 1000.0])
def test_any_frame_rate_samples_the_same_curves(example_signal, fps):
    """Frame i is at i / fps: every frame of every rate lies on the same curves, read here at
    10 kHz (between two of its samples a curve moves at most what 0.1 ms of a saccade or a
    blink does)."""
    from paraface.synthesis import sample

    base = perform(example_signal, fps=30.0)
    reference = sample(base.schedule, base.profile, duration_s=4.0, fps=10_000.0)
    other = perform(base.analysis, fps=fps)
    frames = other.animation.times_s
    assert frames.size == int(np.floor(4.0 * fps + 1e-9)) + 1
    np.testing.assert_allclose(frames, np.arange(frames.size) / fps)
    for channel in ("head_pitch", "brow_raise_left", "eye_pitch", "lid_close_left"):
        fine = reference.channels[channel]
        a = np.interp(frames, reference.times_s, fine)
        step = np.abs(np.diff(fine)).max()
        np.testing.assert_allclose(other.animation.channels[channel], a, atol=step + 1e-9)


def test_angles_never_jump(example_signal):
    """At 1000 fps no angle moves more than a head or a saccade can in 1 ms."""
    performance = perform(example_signal, fps=1000.0)
    ch = performance.animation.channels
    for channel in ("head_pitch", "head_yaw", "head_roll"):
        assert np.abs(np.diff(ch[channel])).max() <= 0.1  # 100 deg/s
    for channel in ("eye_yaw", "eye_pitch"):
        assert np.abs(np.diff(ch[channel])).max() <= 0.7  # 700 deg/s, a fast saccade
    for channel in ("lid_close_left", "brow_raise_left"):
        assert np.abs(np.diff(ch[channel])).max() <= 0.05


def test_presets_differ_in_temperament(tmp_path):
    """The same accents, seed and draws: the reserved character moves its head less and nods
    smaller and on fewer accents than the default, the expressive one more."""
    from conftest import accented_contour

    w = world()
    f0, _ = accented_contour([5.0, 6.0, 4.0, 5.5, 4.5, 6.0, 5.0])
    signal = synthesize(f0, w.sp, w.ap)
    measures = {}
    for name in ("reserved", "neutral", "expressive"):
        performance = perform(signal, profile=name)
        ch = performance.animation.channels
        nods = behaviors_of(performance, "head_nod")
        measures[name] = (
            float(np.std(ch["head_yaw"]) + np.std(ch["head_roll"])),
            max((b.targets["head_pitch"] / b.gain for b in nods), default=0.0),
            len(nods),
        )
    reserved, neutral, expressive = (measures[n] for n in ("reserved", "neutral", "expressive"))
    assert reserved[0] < neutral[0] < expressive[0]
    assert reserved[1] < neutral[1] <= 3.0 < expressive[1]
    assert reserved[2] <= neutral[2] <= expressive[2] and expressive[2] > 0
    listed = paraface("profiles").stdout.split()
    assert listed == ["albrecht2002", "expressive", "neutral", "reserved"]
    assert 'extends = "neutral"' in paraface("profiles", "show", "reserved").stdout


def test_set_overrides_a_behaviour_value(tmp_path):
    data = json.loads(
        _animate(
            tmp_path,
            "--profile",
            PAPER,
            "--set",
            "head.max_nod_deg=1",
            "--set",
            "question.head_raise_deg=0.5",
        )
    )
    assert 0.3 <= max(data["channels"]["head_pitch"]) <= 1.0


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--set", "head.max_nod_deg=40"], "head.max_nod_deg = 40: allowed is a number in 0..20"),
        (["--set", "blinks.nope=1"], "unknown key blinks.nope"),
        (["--fps", "0"], "--fps: 0 is not a frame rate"),
        (["--profile", "nobody"], "no such profile"),
    ],
)
def test_bad_options_are_named(tmp_path, args, message):
    run = paraface("animate", str(EXAMPLE), "-o", str(tmp_path), "-q", *args)
    assert run.returncode == 2
    assert message in run.stderr and len(run.stderr.strip().splitlines()) == 1
    assert not list(tmp_path.iterdir())


@pytest.mark.parametrize("kind", ["not-audio", "short", "nan"])
def test_bad_input_is_one_line_exit_2_and_no_file(tmp_path, kind):
    path = _write_bad(tmp_path, kind)
    out = tmp_path / "out"
    run = paraface("animate", str(path), str(EXAMPLE), "-o", str(out), "-q")
    assert run.returncode == 2
    (line,) = run.stderr.strip().splitlines()
    assert line.startswith(f"error: {path}: ") and BAD[kind] in line
    assert sorted(p.name for p in out.iterdir()) == ["arctic_a0007.animation.json"]


def test_a_terminal_rise_raises_the_head_and_brings_the_gaze_to_the_listener():
    """Extension (Cosnier): the last voiced stretch climbs 6 st, a question's end."""
    w = world()
    n = len(w.f0)
    base = np.linspace(7.0, 5.0, n)
    last = np.flatnonzero(w.voiced)[-1]
    ramp = np.clip((np.arange(n) - (last - 40)) / 40.0, 0.0, 1.0)
    rising = synthesize(semitone_contour(base + 6.0 * ramp, w.voiced), w.sp, w.ap)
    flat = synthesize(semitone_contour(base, w.voiced), w.sp, w.ap)
    asked = perform(rising)
    (raise_,) = behaviors_of(asked, "head_raise", "terminal_rise")
    (gaze,) = behaviors_of(asked, "mutual_gaze", "terminal_rise")
    assert abs(raise_.stroke_s - last * 0.01) <= 0.15
    held = (asked.animation.times_s >= gaze.stroke_s) & (asked.animation.times_s <= gaze.relax_s)
    assert np.abs(asked.animation.channels["eye_yaw"][held]).max() <= 0.5
    assert asked.animation.channels["head_pitch"][held].min() >= 1.0
    stated = perform(flat)
    assert behaviors_of(stated, "head_raise") == [] and behaviors_of(stated, "mutual_gaze") == []


@pytest.fixture(scope="module")
def ten_minutes(example_signal):
    """Ten minutes of the example's analysis with accents every 1.7 s and a pause every
    4 s (every fourth one long): the rules that need time to show their rates."""
    analysis = perform(example_signal).analysis
    maxima = [Extremum(t, 180.0, "max", 4.0, True) for t in np.arange(1.0, 600.0, 1.7)]
    pauses = [
        Pause(float(t), float(t) + (1.2 if i % 4 == 3 else 0.5), "silent")
        for i, t in enumerate(np.arange(3.0, 598.0, 4.0))
    ]
    return dataclasses.replace(
        analysis, duration_s=600.0, extrema=tuple(maxima), pauses=tuple(pauses)
    )


def test_turns_and_tilts_come_now_and_then_and_wait_for_nods(ten_minutes, paper):
    schedule = generate_behaviors(ten_minutes, paper, seed=3)
    turns = [b for b in schedule if b.kind in ("head_turn", "head_tilt")]
    assert 2.5 <= len(turns) / 10.0 <= 6.0  # per minute; the profile asks for about 5
    assert {b.kind for b in turns} == {"head_turn", "head_tilt"}
    for b in turns:
        limit = paper.turns.max_roll_deg if b.kind == "head_tilt" else paper.turns.max_yaw_deg
        assert 0.0 < abs(b.amplitude) <= limit
        for nod in (n for n in schedule if n.kind == "head_nod"):
            assert not (
                b.start_s < nod.stroke_s and b.stroke_s > nod.stroke_s - paper.head.max_rise_s
            )


def test_lip_moistening_matches_its_average_frequency_in_pauses(ten_minutes, paper):
    schedule = generate_behaviors(ten_minutes, paper, seed=3)
    licks = [b for b in schedule if b.kind == "lip_moisten"]
    assert len(licks) == pytest.approx(600.0 / paper.moistening.mean_interval_s, rel=0.2)
    intervals = np.diff([b.start_s for b in licks])
    assert np.mean(intervals) == pytest.approx(paper.moistening.mean_interval_s, rel=0.2)
    for b in licks:
        (pause,) = [p for p in ten_minutes.pauses if p.start_s <= b.start_s and b.end_s <= p.end_s]
        slow = b.cause == "thinking"
        assert slow == (pause.duration_s >= paper.thinking.min_pause_s)
        expected = paper.moistening.duration_s * (paper.moistening.thinking_slowdown if slow else 1)
        assert b.end_s - b.start_s == pytest.approx(min(expected, pause.end_s - b.start_s))
    assert {b.cause for b in licks} == {"thinking", "pause"}


def test_figures_keep_a_readable_width_at_any_length(example_signal, tmp_path):
    """A minute of speech: the animation figure stays 14 inches wide (1540 px at 110 dpi),
    its panels showing the first 30 s under an overview of the whole pitch."""
    import matplotlib.image

    from paraface.audio import from_array
    from paraface.render.curves import plot_animation

    minute = from_array(np.tile(example_signal.samples, 16), sample_rate=16_000, name="minute")
    performance = perform(minute, fps=30.0)
    plot_animation(performance, tmp_path / "minute.png")
    short = tmp_path / "short.png"
    plot_animation(perform(example_signal), short)
    height, width = matplotlib.image.imread(tmp_path / "minute.png").shape[:2]
    assert width == 1540 and height > matplotlib.image.imread(short).shape[0]


@pytest.mark.parametrize(
    ("options", "source", "problem"),
    [
        ({"fps": "abc"}, "--fps", "'abc' is not a frame rate"),
        ({"overrides": ["head.max_nod_deg=2"]}, "overrides", "give a mapping"),
        ({"jobs": 0}, "--jobs", "0 is not a number of processes"),
        (
            {"profile": load_profile("neutral"), "overrides": {"head.max_nod_deg": 0.5}},
            "overrides",
            "for a loaded Profile use load_profile(name, overrides)",
        ),
    ],
)
def test_bad_api_options_are_input_errors_as_on_the_command_line(options, source, problem):
    """Not a ValueError from deep inside, and not an override silently dropped."""
    import paraface as api

    with pytest.raises(InputError) as caught:
        api.animate(EXAMPLE, phones="spectral", **options)
    assert caught.value.source == source and problem in caught.value.problem


def test_one_path_given_alone_is_one_input(tmp_path):
    import paraface as api

    report = api.animate_files(str(EXAMPLE), output_dir=tmp_path, phones="spectral")
    assert [p.name for p in report.written] == ["arctic_a0007.animation.json"]
