"""livelink and arkit-json: read back with readers written to the importers' rules, compared
with the animation's ARKit curves within the rounding written; an emotion's shapes arrive."""

from __future__ import annotations

import json

import numpy as np
import pytest
from conftest import EXAMPLE, LIVELINK_HEADER

from paraface.api import analyze, animate_files
from paraface.behavior.expressions import prototype
from paraface.channels import FACE_CHANNELS
from paraface.emotion_track import parse_emotion
from paraface.export import FORMATS, ExportOptions
from paraface.export.arkit import BLENDSHAPES, ROTATIONS, arkit_curves
from paraface.export.livelink import app_rotation, csv_rate
from paraface.performance import perform
from paraface.profile import load_profile
from paraface.synthesis import sample
from paraface.synthesis.model import n_frames

# Quick, frequent turns and tilts, and a seed that gives both on the 4 s example
TURNING = {
    "turns.rate_per_min": 60.0,
    "turns.tilt_fraction": 0.5,
    "turns.rise_s": 0.3,
    "turns.min_hold_s": 0.2,
    "turns.max_hold_s": 0.3,
    "turns.fall_s": 0.3,
}
SEED = 28
SHAPE_TOL = 0.5e-4 + 1e-9  # 4 decimals
ROTATION_TOL_DEG = np.degrees(0.5e-5 + 1e-9)  # 5 decimals of radians


def read_livelink(text: str) -> tuple[int, np.ndarray, dict[str, np.ndarray]]:
    """(inferred fps, time of each row in s, values by column) as LiveLinkFaceImporter reads
    a file: Timecode and BlendShapeCount first, other columns by name, every row as many
    fields as the header, 60 fps if any frame number exceeds 30, else 30."""
    header, *lines = text.splitlines()
    keys = header.split(",")
    assert keys[:2] == ["Timecode", "BlendShapeCount"]
    rows = [line.split(",") for line in lines]
    assert rows and all(len(row) == len(keys) for row in rows)
    assert all(field for row in rows for field in row), "an empty field would shift columns"
    assert {row[1] for row in rows} == {"61"}
    stamps = []
    for row in rows:
        h, m, s, frame = row[0].split(":")
        assert len(frame.split(".")[1]) == 3
        stamps.append((int(h) * 3600 + int(m) * 60 + int(s), float(frame)))
    rate = 60 if any(frame > 30 for _, frame in stamps) else 30
    times = np.array([whole + frame / rate for whole, frame in stamps])
    values = {key: np.array([float(row[i]) for row in rows]) for i, key in enumerate(keys[2:], 2)}
    return rate, times, values


def capitalised(name: str) -> str:
    return name[0].upper() + name[1:]


@pytest.fixture(scope="module")
def analysis():
    return analyze(EXAMPLE, phones="spectral")


@pytest.fixture(scope="module")
def performances(analysis):
    profile = load_profile("albrecht2002", TURNING)
    return {fps: perform(analysis, profile, fps=fps, seed=SEED) for fps in (25.0, 30.0, 50.0, 60.0)}


def export(performance, name: str, mirror: bool = False) -> str:
    (content,) = FORMATS[name](performance, ExportOptions(mirror=mirror)).values()
    return content


def assert_matches(values: dict[str, np.ndarray], curves: dict[str, np.ndarray]) -> None:
    for name in BLENDSHAPES:
        np.testing.assert_allclose(values[capitalised(name)], curves[name], rtol=0, atol=SHAPE_TOL)
    for name in ROTATIONS:
        np.testing.assert_allclose(
            values[name] / app_rotation(name), curves[name], rtol=0, atol=ROTATION_TOL_DEG
        )


def test_header_is_the_apps_and_values_are_the_arkit_curves(performances):
    performance = performances[30.0]
    text = export(performance, "livelink")
    assert text.splitlines()[0] == LIVELINK_HEADER
    rate, times, values = read_livelink(text)
    curves = arkit_curves(performance.animation)
    assert rate == 30
    assert len(times) == len(performance.animation.times_s)
    assert_matches(values, curves)
    # the animation moves: the comparison is not of zeros with zeros
    assert values["EyeBlinkLeft"].max() > 0.5
    for name in ("HeadPitch", "HeadYaw", "HeadRoll", "LeftEyeYaw", "LeftEyePitch"):
        assert np.degrees(np.ptp(values[name])) > 1.0
    assert values["JawOpen"].max() > 0.2


def test_rotations_have_the_apps_signs(performances):
    """Real takes of the app store eye pitch as 0.611 x (EyeLookDown - EyeLookUp) and a
    left-eye yaw that grows as the eyes turn toward the own right (EyeLookInLeft,
    EyeLookOutRight); the head shares that frame: + chin down, + turned to the own right,
    + tilted to the own left. paraface's channels are + up and + to the own left."""
    performance = performances[30.0]
    _, _, values = read_livelink(export(performance, "livelink"))
    channels = performance.animation.channels
    for side in ("Left", "Right"):
        down = values[f"EyeLookDown{side}"] - values[f"EyeLookUp{side}"]
        assert np.corrcoef(values[f"{side}EyePitch"], down)[0, 1] > 0.99
    inward_left = values["EyeLookInLeft"] - values["EyeLookOutLeft"]
    outward_right = values["EyeLookOutRight"] - values["EyeLookInRight"]
    for name in ("LeftEyeYaw", "RightEyeYaw"):
        assert np.corrcoef(values[name], inward_left)[0, 1] > 0.99
        assert np.corrcoef(values[name], outward_right)[0, 1] > 0.99
    for name, channel, sign in (
        ("HeadPitch", "head_pitch", -1),
        ("HeadYaw", "head_yaw", -1),
        ("HeadRoll", "head_roll", 1),
    ):
        assert np.ptp(channels[channel]) > 1.0
        np.testing.assert_allclose(
            values[name], sign * np.radians(channels[channel]), rtol=0, atol=1e-5
        )


@pytest.mark.parametrize(("fps", "rate"), [(30.0, 30), (60.0, 60), (25.0, 30), (50.0, 60)])
def test_timecodes_advance_one_frame_per_row(performances, fps, rate):
    performance = performances[fps]
    inferred, times, values = read_livelink(export(performance, "livelink"))
    assert inferred == rate
    duration = performance.analysis.duration_s
    assert len(times) == n_frames(duration, rate)
    np.testing.assert_allclose(times, np.arange(len(times)) / rate, rtol=0, atol=1e-9)
    resampled = sample(performance.schedule, performance.profile, duration_s=duration, fps=rate)
    assert_matches(values, arkit_curves(resampled))


def test_short_takes_above_30_fps_fall_back_to_what_the_importer_infers():
    assert csv_rate(60.0, 30 / 60) == 30  # frames 0..30: no frame number above 30
    assert csv_rate(60.0, 31 / 60) == 60
    assert csv_rate(30.0, 100.0) == 30 and csv_rate(30.5, 100.0) == 60


def test_mirror_swaps_left_and_right(performances):
    performance = performances[30.0]
    _, _, plain = read_livelink(export(performance, "livelink"))
    _, _, mirrored = read_livelink(export(performance, "livelink", mirror=True))
    for name in ("HeadYaw", "HeadRoll", "LeftEyeYaw"):
        assert np.degrees(np.abs(plain[name]).max()) > 1.0
    assert not np.array_equal(plain["EyeLookOutLeft"], plain["EyeLookOutRight"])
    for name, values in plain.items():
        if "Left" in name and not name.endswith(("Yaw", "Roll")):
            np.testing.assert_array_equal(mirrored[name.replace("Left", "Right")], values)
    for name in ("HeadYaw", "HeadRoll"):
        np.testing.assert_array_equal(mirrored[name], -plain[name])
    for name in ("Yaw", "Roll"):
        np.testing.assert_array_equal(mirrored[f"RightEye{name}"], -plain[f"LeftEye{name}"])
    np.testing.assert_array_equal(mirrored["HeadPitch"], plain["HeadPitch"])
    np.testing.assert_array_equal(mirrored["JawOpen"], plain["JawOpen"])


def test_arkit_json_reads_back_as_the_curves(performances):
    performance = performances[25.0]
    document = json.loads(export(performance, "arkit-json"))
    curves = arkit_curves(performance.animation)
    n = len(performance.animation.times_s)
    assert (document["format"], document["fps"], document["frames"]) == ("paraface.arkit/1", 25, n)
    assert list(document["blendShapes"]) == list(BLENDSHAPES)
    assert list(document["rotations_deg"]) == list(ROTATIONS)
    for group in ("blendShapes", "rotations_deg"):
        for name, values in document[group].items():
            assert len(values) == n
            np.testing.assert_allclose(values, curves[name], rtol=0, atol=0.5e-4 + 1e-9)


def test_arkit_json_mirror(performances):
    performance = performances[30.0]
    plain = json.loads(export(performance, "arkit-json"))
    mirrored = json.loads(export(performance, "arkit-json", mirror=True))
    assert mirrored["mirror"] is True and plain["mirror"] is False
    shapes = plain["blendShapes"]
    assert mirrored["blendShapes"]["eyeLookInLeft"] == shapes["eyeLookInRight"]
    assert mirrored["blendShapes"]["browInnerUp"] == shapes["browInnerUp"]
    yaw = np.array(plain["rotations_deg"]["HeadYaw"])
    np.testing.assert_array_equal(mirrored["rotations_deg"]["HeadYaw"], -yaw + 0.0)


def test_files_are_named_and_byte_identical(tmp_path):
    for run in ("a", "b"):
        report = animate_files(
            [EXAMPLE], output_dir=tmp_path / run, formats="livelink,arkit-json", phones="spectral"
        )
        assert report.ok
        names = sorted(p.name for p in report.written)
        assert names == [f"{EXAMPLE.stem}.arkit.json", f"{EXAMPLE.stem}.livelink.csv"]
    for name in names:
        assert (tmp_path / "a" / name).read_bytes() == (tmp_path / "b" / name).read_bytes()


EMOTION_SHAPES = {  # each emotion's ARKit shapes (Ekman & Friesen's units, docs/formats.md)
    "happy:0.8": ("mouthSmileLeft", "mouthSmileRight", "cheekSquintLeft", "eyeSquintLeft"),
    "sad:0.7": ("browInnerUp", "mouthFrownLeft", "mouthFrownRight", "mouthShrugLower"),
    "disgusted:0.8": ("noseSneerLeft", "noseSneerRight", "mouthUpperUpLeft"),
}


@pytest.fixture(scope="module")
def emotional(analysis):
    profile = load_profile("albrecht2002")
    return {e: perform(analysis, profile, emotion=parse_emotion(e)) for e in EMOTION_SHAPES}


@pytest.mark.parametrize("emotion", EMOTION_SHAPES)
def test_an_emotions_shapes_arrive_in_the_csv_and_the_json(emotional, emotion):
    """Its prototype's shapes are there at the curves' values (and over 0.2 at the peak);
    the expression shapes that its prototype leaves out stay 0."""
    performance = emotional[emotion]
    curves = arkit_curves(performance.animation)
    _, _, csv_values = read_livelink(export(performance, "livelink"))
    document = json.loads(export(performance, "arkit-json"))["blendShapes"]
    assert_matches(csv_values, arkit_curves(performance.at_fps(30.0)))
    for name in EMOTION_SHAPES[emotion]:
        assert csv_values[capitalised(name)].max() > 0.2, name
        np.testing.assert_allclose(document[name], curves[name], rtol=0, atol=SHAPE_TOL)
    shown = prototype(emotion.split(":")[0])
    for name in set(FACE_CHANNELS) & set(BLENDSHAPES) - set(shown):
        assert not np.any(document[name]), name


def test_no_emotion_no_emotion_shapes(performances):
    document = json.loads(export(performances[30.0], "arkit-json"))["blendShapes"]
    for name in set(FACE_CHANNELS) & set(BLENDSHAPES):
        assert not np.any(document[name]), name
