"""The Blender import script, run by the real Blender on a CSV paraface wrote: shape-key
keys read back equal the CSV, and the Head object and eye bones face where the angles say."""

from __future__ import annotations

import json
import math
import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
from conftest import EXAMPLE
from test_export_livelink import SEED, SHAPE_TOL, TURNING, read_livelink

from paraface.api import analyze
from paraface.export import FORMATS, ExportOptions
from paraface.export.arkit import BLENDSHAPES
from paraface.export.livelink import app_rotation
from paraface.performance import perform
from paraface.profile import load_profile

BLENDER = shutil.which("blender")
SCRIPT = Path(__file__).resolve().parent.parent / "src/paraface/blender/import_livelink.py"
pytestmark = pytest.mark.skipif(BLENDER is None, reason="blender is not on PATH")
MISSING = ("cheekPuff", "noseSneerLeft")  # the rig lacks these: they are skipped

# A mesh "Face" with a Basis, the ARKit shape keys but MISSING, and one unrelated key; an
# empty "Head"; an armature whose bone "LeftEye" points forward (-Y).
SETUP = f"""
import bpy
bpy.ops.mesh.primitive_cube_add()
face = bpy.context.active_object
face.name = "Face"
face.shape_key_add(name="Basis")
for name in {[n for n in BLENDSHAPES if n not in MISSING] + ["Smile"]!r}:
    face.shape_key_add(name=name)
head = bpy.data.objects.new("Head", None)
bpy.context.scene.collection.objects.link(head)
rig = bpy.data.armatures.new("Rig")
eyes = bpy.data.objects.new("Eyes", rig)
bpy.context.scene.collection.objects.link(eyes)
bpy.context.view_layer.objects.active = eyes
bpy.ops.object.mode_set(mode="EDIT")
bone = rig.edit_bones.new("LeftEye")
bone.head, bone.tail = (0.03, 0.0, 0.0), (0.03, -0.1, 0.0)
bpy.ops.object.mode_set(mode="OBJECT")
bpy.context.view_layer.objects.active = face
"""

# Every shape key's keys (frame, value), and at each key frame the Head's forward (-Y) and
# own-left (+X) axes and the LeftEye bone's direction, as Blender evaluates them.
DUMP = """
import bpy, json, os
scene = bpy.context.scene
key = bpy.data.objects["Face"].data.shape_keys
def fcurves(id_data):
    animation = id_data.animation_data
    if hasattr(animation, "action_slot"):
        from bpy_extras.anim_utils import action_get_channelbag_for_slot
        return action_get_channelbag_for_slot(animation.action, animation.action_slot).fcurves
    return animation.action.fcurves
shapes = {}
for curve in fcurves(key):
    name = curve.data_path.split('"')[1]
    shapes[name] = [list(p.co) for p in curve.keyframe_points]
frames = [f for f, _ in shapes["eyeBlinkLeft"]]
head, eye = bpy.data.objects["Head"], bpy.data.objects["Eyes"].pose.bones["LeftEye"]
poses = []
for f in frames:
    scene.frame_set(int(f), subframe=f - int(f))
    m = head.matrix_world
    poses.append([list(-m.col[1].xyz), list(m.col[0].xyz), list(eye.matrix.col[1].xyz)])
out = {"fps": scene.render.fps, "shapes": shapes, "poses": poses}
open(os.environ["PARAFACE_DUMP"], "w").write(json.dumps(out))
"""


def blender(*args: str, env: dict | None = None) -> subprocess.CompletedProcess:
    command = [BLENDER, "-b", "--factory-startup", "--python-exit-code", "1", *args]
    return subprocess.run(command, capture_output=True, text=True, env=env, timeout=120)


@pytest.fixture(scope="module")
def take(tmp_path_factory) -> Path:
    profile = load_profile("albrecht2002", TURNING)
    performance = perform(analyze(EXAMPLE, phones="spectral"), profile, seed=SEED)
    path = tmp_path_factory.mktemp("take") / "take.livelink.csv"
    path.write_text(FORMATS["livelink"](performance, ExportOptions())["livelink.csv"])
    return path


def facing(yaw: np.ndarray, pitch: np.ndarray) -> np.ndarray:
    """Unit vector looking toward the own left (+X) by yaw and up (+Z) by pitch (radians),
    for a character facing -Y."""
    return np.column_stack(
        [np.cos(pitch) * np.sin(yaw), -np.cos(pitch) * np.cos(yaw), np.sin(pitch)]
    )


def test_import_keys_shapes_and_rotations(take, tmp_path):
    dump = tmp_path / "dump.json"
    result = blender(
        "--python-expr",
        SETUP,
        "--python",
        str(SCRIPT),
        "--python",
        str(SCRIPT),  # twice: a second import replaces the keys of the first
        "--python-expr",
        DUMP,
        "--",
        str(take),
        "--object",
        "Face",
        env={**os.environ, "PARAFACE_DUMP": str(dump)},
    )
    assert result.returncode == 0, result.stdout + result.stderr
    summary = "keyed 121 rows at 30 fps onto 50 shape keys of Face and the rotations of "
    assert summary + "Head (object), LeftEye (bone)" in result.stdout
    scene = json.loads(dump.read_text())
    rate, times, csv = read_livelink(take.read_text())
    assert rate == 30
    # the scene's default rate (24 fps) is kept: keys at 1 + t * 24, not one per frame
    expected_frames = 1 + times * scene["fps"]
    shapes = scene["shapes"]
    assert set(shapes) == set(BLENDSHAPES) - set(MISSING)  # "Smile" untouched
    for name, keys in shapes.items():
        frames, values = np.array(keys).T
        assert len(frames) == len(times)
        np.testing.assert_allclose(frames, expected_frames, rtol=0, atol=1e-4)
        column = csv[name[0].upper() + name[1:]]
        np.testing.assert_allclose(values, column, rtol=0, atol=1e-6)  # float32 of 4 decimals
    assert np.array(shapes["eyeBlinkLeft"])[:, 1].max() > 0.5 > SHAPE_TOL

    forward, own_left, eye = np.array(scene["poses"]).transpose(1, 0, 2)
    # paraface's angles (+ up, + to the own left) in radians, from the app's signs
    radians = {
        name: np.radians(csv[name] / app_rotation(name))
        for name in csv
        if name.endswith(("Yaw", "Pitch", "Roll"))
    }
    for name in ("HeadPitch", "HeadYaw", "HeadRoll", "LeftEyeYaw", "LeftEyePitch"):
        assert np.ptp(radians[name]) > math.radians(1)
    tol = 1e-5  # 5 decimals of radians, plus float32
    np.testing.assert_allclose(
        forward, facing(radians["HeadYaw"], radians["HeadPitch"]), rtol=0, atol=tol
    )
    # tilting to the own left lowers the left ear
    ear_height = -np.sin(radians["HeadRoll"]) * np.cos(radians["HeadPitch"])
    np.testing.assert_allclose(own_left[:, 2], ear_height, rtol=0, atol=tol)
    np.testing.assert_allclose(
        eye, facing(radians["LeftEyeYaw"], radians["LeftEyePitch"]), rtol=0, atol=tol
    )


@pytest.mark.parametrize("count_column", ["BlendShapeCount", "BlendshapeCount"])
def test_a_mesh_without_shape_keys_is_one_error_line(take, count_column, tmp_path):
    """Also past the header of a take as the app writes it ("BlendshapeCount")."""
    text = take.read_text().replace("BlendShapeCount", count_column, 1)
    (tmp_path / "take.csv").write_text(text)
    result = blender("--python", str(SCRIPT), "--", str(tmp_path / "take.csv"))  # the cube
    assert result.returncode == 2
    errors = [line for line in result.stderr.splitlines() if line.startswith("error:")]
    assert errors == ["error: the active object: not a mesh with shape keys"]
