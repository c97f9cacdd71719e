"""paraface evaluate: statistics on motion whose answers are known, the capture readers on
files written here, the constructed-truth matching, and the command end to end."""

from __future__ import annotations

import dataclasses
import json
import sys

import numpy as np
import pytest
from conftest import EXAMPLE, LIVELINK_HEADER, PAPER, perform
from scipy.interpolate import make_interp_spline
from typer.testing import CliRunner

import paraface
from paraface.analysis.model import Contour, ContourSegment, Pause
from paraface.cli import app, main
from paraface.errors import InputError
from paraface.evaluate import Motion, evaluate, from_animation, read_capture
from paraface.evaluate.behaviour import (
    blink_onsets,
    detect_saccades,
    eyes_alive_cdf,
    eyes_alive_ks,
    gather,
    on_f0_rise,
    schedule_brow_strokes,
    statistics,
)
from paraface.evaluate.constructed import events_overlap, match_events, match_times
from paraface.export import FORMATS, ExportOptions
from paraface.export.arkit import BLENDSHAPES, ROTATIONS, arkit_curves

FPS = 30.0


@pytest.fixture(scope="module")
def example_performance():
    return perform(EXAMPLE)


@pytest.fixture(scope="module")
def analysis(example_performance):
    """The example's analysis without pauses: the F0 the brow statistics read."""
    return dataclasses.replace(example_performance.analysis, pauses=())


def _motion(seconds: float, **curves: np.ndarray) -> Motion:
    n = round(seconds * FPS)
    zeros = np.zeros(n)
    return Motion(
        source="made",
        fps=FPS,
        head_deg=curves.get("head", np.zeros((n, 3))),
        gaze_deg=curves.get("gaze", np.zeros((n, 2))),
        blink=curves.get("blink", zeros),
        brow=curves.get("brow", zeros),
    )


def _stats(motion, analysis, **material) -> dict[str, float]:
    found = gather(
        motion,
        analysis,
        brow_strokes_s=material.get("strokes", []),
        saccades_deg=material.get("saccades", np.array([])),
        saccade_floor_deg=0.0,
    )
    return {s.key: s.value for s in statistics([found])}


def _blinks_at(seconds: float, onsets_s: np.ndarray) -> np.ndarray:
    blink = np.zeros(round(seconds * FPS))
    for t in onsets_s:
        start = round(t * FPS)
        blink[start : start + 6] = 1.0  # 0.2 s closed
    return blink


def test_blinks_every_2_s_are_30_per_minute_with_no_spread(analysis):
    onsets = np.arange(1.0, 60.0, 2.0)
    motion = _motion(60.0, blink=_blinks_at(60.0, onsets))
    np.testing.assert_allclose(blink_onsets(motion.blink, FPS), onsets, atol=1e-9)
    stats = _stats(motion, analysis)
    assert stats["blink_rate"] == pytest.approx(30.0)
    assert stats["blink_cv"] == pytest.approx(0.0, abs=1e-12)


def test_irregular_blinks_have_the_spread_of_their_intervals(analysis):
    intervals = np.array([1.0, 3.0, 2.0, 6.0, 1.0, 5.0, 2.0])
    onsets = 0.5 + np.concatenate([[0.0], np.cumsum(intervals)])
    stats = _stats(_motion(25.0, blink=_blinks_at(25.0, onsets)), analysis)
    assert stats["blink_rate"] == pytest.approx(len(onsets) / 25.0 * 60.0)
    assert stats["blink_cv"] == pytest.approx(np.std(intervals) / np.mean(intervals), abs=1e-9)


def test_pooled_blinks_weight_each_input_by_its_length(analysis):
    often = _motion(60.0, blink=_blinks_at(60.0, np.arange(1.0, 60.0, 2.0)))  # 30 a minute
    rarely = _motion(60.0, blink=_blinks_at(60.0, np.arange(1.0, 60.0, 6.0)))  # 10 a minute
    pooled = [
        gather(m, analysis, brow_strokes_s=[], saccades_deg=np.array([]), saccade_floor_deg=0.0)
        for m in (often, rarely)
    ]
    stats = {s.key: s for s in statistics(pooled)}
    assert stats["blink_rate"].value == pytest.approx(20.0) and stats["blink_rate"].count == 40
    # intervals are taken within each input: 29 of 2 s and 9 of 6 s, never across inputs
    intervals = np.array([2.0] * 29 + [6.0] * 9)
    assert stats["blink_cv"].count == intervals.size
    assert stats["blink_cv"].value == pytest.approx(np.std(intervals) / np.mean(intervals))


def _contour(start_s: float, end_s: float, semitones: tuple[float, float]) -> Contour:
    """A straight line in semitones from ``start_s`` to ``end_s``; nothing elsewhere."""
    spline = make_interp_spline([start_s, end_s], list(semitones), k=1)
    return Contour((ContourSegment(start_s, end_s, spline),))


def test_a_raise_on_a_rising_contour_is_on_a_rise_and_on_a_falling_one_is_not(analysis):
    rising = _contour(1.0, 1.4, (0.0, 2.0))  # 5 st/s: 1 st over the 200 ms window
    falling = _contour(1.0, 1.4, (2.0, 0.0))
    assert on_f0_rise(rising, 1.3)
    assert not on_f0_rise(falling, 1.3)
    assert not on_f0_rise(rising, 3.0)  # in a silence: no contour
    assert not on_f0_rise(_contour(1.0, 1.4, (0.0, 0.4)), 1.4)  # 0.2 st: too small
    # and through the statistics: a raise on each kind of contour is half on a rise
    both = Contour(rising.segments + _contour(2.0, 2.4, (2.0, 0.0)).segments)
    stats = _stats(_motion(4.0), dataclasses.replace(analysis, contour=both), strokes=[1.3, 2.3])
    assert stats["brow_on_rise"] == pytest.approx(0.5)


def test_schedule_brow_strokes_are_the_accent_and_thinking_raises(example_performance):
    strokes = schedule_brow_strokes(example_performance.schedule)
    raises = [b for b in example_performance.schedule if b.kind == "brow_raise"]
    assert strokes == [b.stroke_s for b in raises if b.cause in {"accent", "thinking"}]
    assert len(strokes) >= 1


def test_detected_saccades_have_their_imposed_magnitudes():
    gaze = np.zeros((90, 2))
    gaze[30:] += [3.0, 4.0]  # a 5 deg jump between frames 29 and 30
    gaze[60:] += [-2.0, 0.0]  # a 2 deg jump
    gaze[:, 0] += np.arange(90) * 0.1  # a slow drift of 3 deg/s: no saccade
    found = detect_saccades(gaze, FPS)
    np.testing.assert_allclose(found, [np.hypot(3.1, 4.0), np.hypot(1.9, 0.0)], atol=1e-9)
    assert detect_saccades(gaze * 0.1, FPS).size == 0  # under the 1 deg floor


def test_the_ks_accepts_draws_from_the_model_and_rejects_a_smaller_scale():
    u = np.random.default_rng(3).uniform(size=2000)
    cut = 1.0 - np.exp(-15.0 / 6.9)
    model = -6.9 * np.log1p(-u * cut)
    d, p, n = eyes_alive_ks(model)
    assert n == 2000 and p > 0.01 and d < 0.04
    assert eyes_alive_ks(model / 2.0)[1] < 1e-6
    # above a floor the model is the same exponential, shifted, on [floor, 15 deg]
    expected = (1.0 - np.exp(-1.0)) / (1.0 - np.exp(-14.0 / 6.9))
    assert eyes_alive_cdf(np.array([1.0 + 6.9]), 1.0)[0] == pytest.approx(expected)


def test_head_range_speed_and_movement_in_pauses(analysis):
    t = np.arange(round(4.0 * FPS)) / FPS
    head = np.zeros((t.size, 3))
    head[:, 1] = 10.0 * t  # yaw at 10 deg/s throughout
    brow = np.where(t >= 2.0, 0.5 * (t - 2.0), 0.0)  # the brows move only after 2 s
    paused = dataclasses.replace(analysis, pauses=(Pause(2.0, 4.0, "silent"),))
    stats = _stats(_motion(4.0, head=head, brow=brow), paused)
    assert stats["head_range_yaw"] == pytest.approx(10.0 * t[-1])
    assert stats["head_range_pitch"] == 0.0
    assert stats["head_speed_median"] == pytest.approx(10.0)
    assert stats["head_speed_p95"] == pytest.approx(10.0)
    assert stats["head_in_pauses"] == pytest.approx(0.5, abs=1.0 / t.size)
    assert stats["brow_in_pauses"] == pytest.approx(1.0)
    assert stats["time_in_pauses"] == pytest.approx(0.5)


def test_brows_that_follow_log_f0_correlate_fully(analysis):
    f0 = analysis.pitch.f0_hz
    log_f0 = np.log(np.where(f0 > 0, f0, 100.0))
    n = len(f0)  # at 100 fps the motion's frames are the analysis' frames
    motion = Motion("made", 100.0, np.zeros((n, 3)), np.zeros((n, 2)), np.zeros(n), log_f0)
    assert _stats(motion, analysis)["brow_log_f0_r"] == pytest.approx(1.0)
    flipped = dataclasses.replace(motion, brow=-log_f0)
    assert _stats(flipped, analysis)["brow_log_f0_r"] == pytest.approx(-1.0)


# --- capture readers --------------------------------------------------------------------

LIVE_LINK_HEADER = LIVELINK_HEADER.split(",")
N = 90  # frames in every capture written here
BLINK_FRAMES = (slice(10, 14), slice(50, 55))


def _truth() -> dict[str, np.ndarray]:
    t = np.arange(N)
    blink = np.zeros(N)
    for s in BLINK_FRAMES:
        blink[s] = 1.0
    return {
        "blink": blink,
        "brow": np.clip(np.sin(t / 10.0), 0.0, None) * 0.6,
        "pitch": 2.0 * np.sin(t / 7.0),
        "yaw": np.linspace(-5.0, 5.0, N),
        "roll": np.full(N, 1.5),
        "eye_yaw": np.where(t >= 45, 4.0, 0.0),
        "eye_pitch": np.where(t >= 45, -3.0, 0.0),
    }


def _write_openface(path, truth, fps=30.0, with_c=True):
    header = ["frame", "face_id", "timestamp", "confidence", "success"]
    header += ["gaze_angle_x", "gaze_angle_y", "pose_Rx", "pose_Ry", "pose_Rz"]
    header += ["AU01_r", "AU02_r", "AU04_r", "AU45_r", *(["AU45_c"] if with_c else [])]
    lines = [", ".join(header)]
    for i in range(N):
        row = [i + 1, 0, i / fps, 0.98, 1]
        # OpenFace's camera axes (Rx + chin down, Ry + to the own right, Rz + to the own
        # left), its gaze seen from the camera with the head's turn in it
        pose = [-truth["pitch"][i], -truth["yaw"][i], truth["roll"][i]]
        seen = [truth["eye_yaw"][i] - pose[1], pose[0] - truth["eye_pitch"][i]]
        row += list(np.radians(seen))
        row += list(np.radians(pose))
        au = 5.0 * truth["brow"][i]
        row += [au, au, 0.0, 5.0 * truth["blink"][i], *([truth["blink"][i]] if with_c else [])]
        lines.append(", ".join(f"{v:.6f}" if isinstance(v, float) else str(v) for v in row))
    path.write_text("\n".join(lines) + "\n")


def _write_live_link(path, truth, fps=60):
    index = {name: i for i, name in enumerate(LIVE_LINK_HEADER)}
    lines = [",".join(LIVE_LINK_HEADER)]
    for i in range(N):
        row = ["0"] * len(LIVE_LINK_HEADER)
        second, frame = divmod(i, fps)
        row[0] = f"10:20:{30 + second:02d}:{frame:02d}.000"
        row[1] = "61"
        values = {
            "EyeBlinkLeft": truth["blink"][i],
            "EyeBlinkRight": truth["blink"][i],
            "BrowInnerUp": truth["brow"][i],
            "BrowOuterUpLeft": truth["brow"][i],
            "BrowOuterUpRight": truth["brow"][i],
            # the app's radians and signs: yaw + to the own right, pitch + down
            "HeadPitch": -np.radians(truth["pitch"][i]),
            "HeadYaw": -np.radians(truth["yaw"][i]),
            "HeadRoll": np.radians(truth["roll"][i]),
            "LeftEyeYaw": -np.radians(truth["eye_yaw"][i]),
            "RightEyeYaw": -np.radians(truth["eye_yaw"][i]),
            "LeftEyePitch": -np.radians(truth["eye_pitch"][i]),
            "RightEyePitch": -np.radians(truth["eye_pitch"][i]),
        }
        for name, value in values.items():
            row[index[name]] = f"{value:.8f}"
        lines.append(",".join(row))
    path.write_text("\n".join(lines) + "\n")


def _arkit_document(fps: float, shapes: dict, rotations: dict, frames: int) -> dict:
    """paraface's ARKit JSON layout (the exporter is being written elsewhere)."""
    return {
        "format": "paraface.arkit/1",
        "fps": fps,
        "frames": frames,
        "blendShapes": {k: np.round(v, 6).tolist() for k, v in shapes.items()},
        "rotations_deg": {k: np.round(v, 6).tolist() for k, v in rotations.items()},
    }


def _write_arkit(path, truth):
    shapes = {name: np.zeros(N) for name in BLENDSHAPES}
    for name in ("eyeBlinkLeft", "eyeBlinkRight"):
        shapes[name] = truth["blink"]
    for name in ("browInnerUp", "browOuterUpLeft", "browOuterUpRight"):
        shapes[name] = truth["brow"]
    rotations = {name: np.zeros(N) for name in ROTATIONS}
    rotations |= {"HeadPitch": truth["pitch"], "HeadYaw": truth["yaw"], "HeadRoll": truth["roll"]}
    for eye in ("LeftEye", "RightEye"):
        rotations[f"{eye}Yaw"], rotations[f"{eye}Pitch"] = truth["eye_yaw"], truth["eye_pitch"]
    path.write_text(json.dumps(_arkit_document(30.0, shapes, rotations, N)))


@pytest.mark.parametrize(
    ("writer", "name", "fps", "tolerance"),
    [
        (_write_openface, "take.csv", 30.0, 1e-5),
        (_write_live_link, "Slate_1_Me.csv", 60.0, 1e-5),
        (_write_arkit, "take.arkit.json", 30.0, 1e-6),
    ],
    ids=["openface", "live-link", "arkit-json"],
)
def test_each_capture_reads_into_the_canonical_quantities(tmp_path, writer, name, fps, tolerance):
    truth = _truth()
    path = tmp_path / name
    writer(path, truth)
    motion = read_capture(path)
    assert motion.fps == pytest.approx(fps, rel=1e-4) and motion.n_frames == N
    np.testing.assert_allclose(motion.blink, truth["blink"], atol=tolerance)
    np.testing.assert_allclose(motion.brow, truth["brow"], atol=tolerance)
    head = np.column_stack([truth["pitch"], truth["yaw"], truth["roll"]])
    np.testing.assert_allclose(motion.head_deg, head, atol=np.degrees(tolerance))
    gaze = np.column_stack([truth["eye_yaw"], truth["eye_pitch"]])
    np.testing.assert_allclose(motion.gaze_deg, gaze, atol=np.degrees(tolerance))
    onsets = blink_onsets(motion.blink, motion.fps)
    np.testing.assert_allclose(onsets, [10 / fps, 50 / fps], rtol=1e-4)
    np.testing.assert_allclose(detect_saccades(motion.gaze_deg, motion.fps), [5.0], atol=1e-3)


def test_openface_without_presence_uses_the_blink_intensity(tmp_path):
    truth = _truth()
    _write_openface(tmp_path / "of.csv", truth, with_c=False)
    np.testing.assert_allclose(read_capture(tmp_path / "of.csv").blink, truth["blink"], atol=1e-5)


def test_paraface_arkit_curves_read_back_as_the_same_motion(tmp_path, example_performance):
    animation = example_performance.animation
    curves = arkit_curves(animation)
    shapes = {k: curves[k] for k in BLENDSHAPES}
    rotations = {k: curves[k] for k in ROTATIONS}
    frames = len(animation.times_s)
    doc = _arkit_document(animation.fps, shapes, rotations, frames)
    (tmp_path / "ex.arkit.json").write_text(json.dumps(doc))
    theirs = read_capture(tmp_path / "ex.arkit.json")
    ours = from_animation(animation, "ex")
    for field in ("head_deg", "gaze_deg", "blink", "brow"):
        np.testing.assert_allclose(getattr(theirs, field), getattr(ours, field), atol=1e-6)


@pytest.mark.parametrize(
    ("text", "problem"),
    [
        ("hello\n", "not an OpenFace CSV"),
        ("Timecode,BlendShapeCount,EyeBlinkLeft\n00:00:00:00.000,61,0\n", "missing column"),
        ("frame, timestamp, pose_Rx\n1, 0.0\n", "line 2 has 2 fields"),
        ('{"format": "other/1"}', "not 'paraface.arkit/1'"),
        ('{"format": "paraface.arkit/1", "fps": 30, "frames": 2}', "missing 'blendShapes'"),
    ],
    ids=["unknown", "missing-column", "ragged", "other-json", "incomplete-json"],
)
def test_an_unreadable_capture_names_the_file_and_the_problem(tmp_path, text, problem):
    path = tmp_path / "bad.csv"
    path.write_text(text)
    with pytest.raises(InputError) as caught:
        read_capture(path)
    assert caught.value.source == str(path)
    assert problem in caught.value.problem


# --- constructed truth: the matching rules ---------------------------------------------


def test_events_match_when_each_covers_half_of_the_other():
    assert events_overlap((1.0, 2.0), (1.4, 2.2))  # 0.6 of 1.0 and 0.6 of 0.8
    assert not events_overlap((1.0, 2.0), (1.8, 2.0))  # covers only 20 % of the truth
    assert not events_overlap((1.0, 2.0), (0.0, 3.0))  # the truth is a third of it
    assert match_events([(1.0, 2.0), (3.0, 4.0)], [(1.1, 1.9), (1.0, 2.0), (5.0, 6.0)]) == 1
    assert match_times([1.0, 2.0], [1.04, 1.06, 2.2], 0.05) == 1  # each used once


# --- the command ------------------------------------------------------------------------


def test_evaluate_writes_the_report_with_every_section(tmp_path):
    out = tmp_path / "report"
    run = CliRunner().invoke(app, ["evaluate", str(EXAMPLE), "-o", str(out), "--constructed"])
    assert run.exit_code == 0, run.output
    text = (out / "report.md").read_text()
    for heading in ("# paraface evaluation", "## 1. Behaviour on real speech"):
        assert heading in text
    assert "## 2. Analysis on constructed truth" in text
    assert "## 3." not in text
    assert "| blinks per minute |" in text and "| phone boundaries within 20 ms |" in text
    for figure in ("saccades.png", "blinks.png", "brows.png"):
        assert (out / figure).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        assert f"]({figure})" in text
    assert "| accent recall | 100.0 % | 7 of 7 |" in text  # every imposed accent is found


def test_a_capture_of_paraface_itself_measures_the_same_as_paraface(tmp_path, example_performance):
    animation = example_performance.animation
    curves = arkit_curves(animation)
    doc = _arkit_document(
        animation.fps,
        {k: curves[k] for k in BLENDSHAPES},
        {k: curves[k] for k in ROTATIONS},
        len(animation.times_s),
    )
    capture = tmp_path / "arctic_a0007.arkit.json"
    capture.write_text(json.dumps(doc))
    first = evaluate([EXAMPLE], output_dir=tmp_path / "a", capture=capture, profile=PAPER)
    again = evaluate([EXAMPLE], output_dir=tmp_path / "b", capture=capture, profile=PAPER)
    assert first.report.read_bytes() == again.report.read_bytes()
    assert "## 3. Against a real performance" in first.report.read_text()
    assert first.capture is not None
    for theirs, ours in zip(first.capture.captured, first.capture.animated, strict=True):
        assert theirs.count == ours.count, theirs.key
        np.testing.assert_allclose(theirs.value, ours.value, atol=1e-4, err_msg=theirs.key)


# a head speed over a frame is under OpenFace's 3 decimals of radians (0.06 deg) where the
# paper's preset holds the head still, and its Euler angles mix the axes a little
_QUANTISED_IN_OPENFACE = {"head_speed_median", "head_speed_p95", "speaking_speed_median"}
_QUANTISED_IN_OPENFACE |= {"speaking_speed_p95", "head_range_pitch", "saccade_ks_p"}


@pytest.mark.parametrize(
    ("name", "suffix"), [("openface", "openface.csv"), ("livelink", "livelink.csv")]
)
def test_paraface_exported_as_a_capture_measures_as_paraface(name, suffix, tmp_path):
    """Its own OpenFace or Live Link file read as a capture: the blinks (OpenFace's AU45_r,
    not the 0/1 AU45_c, keeps their depth), the gaze (the eye in the head, the head's turn
    taken off OpenFace's camera-space gaze), the nods (in paraface's signs) as paraface's."""
    performance = paraface.animate(EXAMPLE, profile=PAPER)
    (content,) = FORMATS[name](performance, ExportOptions()).values()
    capture = tmp_path / f"arctic_a0007.{suffix}"
    capture.write_text(content)
    result = evaluate([EXAMPLE], output_dir=tmp_path / "report", capture=capture, profile=PAPER)
    assert result.capture is not None
    for theirs, ours in zip(result.capture.captured, result.capture.animated, strict=True):
        if name == "openface" and theirs.key in _QUANTISED_IN_OPENFACE:
            continue
        assert theirs.count == ours.count, theirs.key
        expected = pytest.approx(float(ours.value), rel=1e-2, abs=0.01, nan_ok=True)
        assert float(theirs.value) == expected, theirs.key


def test_a_capture_of_another_length_is_warned_of(tmp_path, example_performance):
    """A 28 s capture beside a 4 s recording is most likely of another take."""
    animation = example_performance.animation
    curves = arkit_curves(animation)
    frames = 7 * len(animation.times_s)
    doc = _arkit_document(
        animation.fps,
        {k: np.tile(curves[k], 7) for k in BLENDSHAPES},
        {k: np.tile(curves[k], 7) for k in ROTATIONS},
        frames,
    )
    capture = tmp_path / "long.arkit.json"
    capture.write_text(json.dumps(doc))
    result = evaluate([EXAMPLE], output_dir=tmp_path / "r", capture=capture, profile=PAPER)
    assert len(result.warnings) == 1 and "is it of the same take?" in result.warnings[0]
    same = tmp_path / "same.arkit.json"
    same.write_text(
        json.dumps(
            _arkit_document(
                animation.fps,
                {k: curves[k] for k in BLENDSHAPES},
                {k: curves[k] for k in ROTATIONS},
                len(animation.times_s),
            )
        )
    )
    assert (
        evaluate([EXAMPLE], output_dir=tmp_path / "s", capture=same, profile=PAPER).warnings == []
    )


def test_a_bad_capture_is_one_error_line_and_no_report(tmp_path, monkeypatch, capsys):
    bad = tmp_path / "capture.csv"
    bad.write_text("nothing here\n")
    out = tmp_path / "out"
    argv = ["paraface", "evaluate", str(EXAMPLE), "-o", str(out), "--capture", str(bad)]
    monkeypatch.setattr(sys, "argv", argv)
    with pytest.raises(SystemExit) as exited:
        main()
    assert exited.value.code == 2
    assert capsys.readouterr().err.strip().splitlines() == [
        f"error: {bad}: not an OpenFace CSV, a Live Link Face CSV or a paraface ARKit JSON"
    ]
    assert not out.exists()


def test_a_capture_needs_exactly_one_input(tmp_path):
    with pytest.raises(InputError, match="one recording"):
        evaluate([EXAMPLE, EXAMPLE], output_dir=tmp_path, capture=tmp_path / "x.csv")


@pytest.mark.parametrize("variant", ["BlendshapeCount", "extra columns", "whole-frame timecodes"])
def test_live_link_takes_in_the_forms_real_files_have(tmp_path, variant):
    """Real takes differ: the Live Link Face app writes ``BlendshapeCount``, other tools add
    columns (a Face Cap export's ``Tongue...``), and some timecodes carry no frame fraction
    (``00:00:00:01``): each reads as the plain take does."""
    truth = _truth()
    plain = tmp_path / "plain.csv"
    _write_live_link(plain, truth)
    lines = plain.read_text().splitlines()
    if variant == "BlendshapeCount":
        lines[0] = lines[0].replace("BlendShapeCount", "BlendshapeCount")
    elif variant == "extra columns":
        lines = [lines[0] + ",MouthRollExtra,Notes", *(line + ",0.5,x" for line in lines[1:])]
    else:
        lines = [
            lines[0],
            *(line.split(".", 1)[0] + line.split(".000", 1)[1] for line in lines[1:]),
        ]
    odd = tmp_path / "odd.csv"
    odd.write_text("\n".join(lines) + "\n")
    a, b = read_capture(plain), read_capture(odd)
    assert a.fps == b.fps
    for field in ("head_deg", "gaze_deg", "blink", "brow"):
        np.testing.assert_allclose(getattr(a, field), getattr(b, field))
