"""The ``gltf`` export read back with pygltflib: targets, key times, weights and rotations;
each emotion shape and the tongue's sideways targets move the head where their names say."""

from __future__ import annotations

from dataclasses import replace
from functools import cache

import numpy as np
import pygltflib as gl
import pytest
from conftest import EXAMPLE

import paraface
from paraface.errors import InputError
from paraface.export import FORMATS
from paraface.export.arkit import arkit_curves
from paraface.export.gltf import target_curves
from paraface.export.head_mesh import TARGETS, build_head
from paraface.export.model import ExportOptions

DRIVEN = {
    "eyeBlinkLeft",
    "eyeBlinkRight",
    "eyeWideLeft",
    "eyeWideRight",
    "eyeLookUpLeft",
    "eyeLookUpRight",
    "eyeLookDownLeft",
    "eyeLookDownRight",
    "eyeLookInLeft",
    "eyeLookInRight",
    "eyeLookOutLeft",
    "eyeLookOutRight",
    "browInnerUp",
    "browOuterUpLeft",
    "browOuterUpRight",
    "browDownLeft",
    "browDownRight",
    "jawOpen",
    "tongueOut",
    "mouthClose",
    "mouthFunnel",
    "mouthPucker",
    "mouthStretchLeft",
    "mouthStretchRight",
    "mouthSmileLeft",
    "mouthSmileRight",
    "mouthRollLower",
    "mouthRollUpper",
    "mouthPressLeft",
    "mouthPressRight",
    "mouthLowerDownLeft",
    "mouthLowerDownRight",
    "mouthUpperUpLeft",
    "mouthUpperUpRight",
    "eyeSquintLeft",
    "eyeSquintRight",
    "cheekSquintLeft",
    "cheekSquintRight",
    "noseSneerLeft",
    "noseSneerRight",
    "mouthFrownLeft",
    "mouthFrownRight",
    "mouthDimpleLeft",
    "mouthDimpleRight",
    "mouthShrugLower",
    "mouthShrugUpper",
    "tongueLeft",
    "tongueRight",
}  # fmt: skip  (every shape paraface drives, docs/formats.md's names)


@cache
def performance():
    """The example, with turns and tilts of the head and eyes, emotion shapes and the tongue
    moving sideways added so every sign and side is seen."""
    real = paraface.animate(EXAMPLE, phones="spectral", profile="albrecht2002")
    t = real.animation.times_s
    channels = {
        **real.animation.channels,
        "head_yaw": 25.0 * np.sin(2.1 * t),
        "head_roll": 12.0 * np.sin(3.3 * t + 1.0),
        "eye_yaw": 15.0 * np.sin(5.0 * t),
        "cheekSquintLeft": 0.5 + 0.5 * np.sin(1.3 * t),
        "mouthFrownRight": 0.5 + 0.5 * np.cos(1.1 * t),
        "tongue_left": np.clip(np.sin(1.7 * t), 0.0, 1.0),
        "tongue_right": np.clip(-np.sin(1.7 * t), 0.0, 1.0),
    }
    return replace(real, animation=replace(real.animation, channels=channels))


def export(**options) -> gl.GLTF2:
    glb = FORMATS["gltf"](performance(), ExportOptions(**options))["glb"]
    return gl.GLTF2.load_from_bytes(glb)


def read(document: gl.GLTF2, index: int) -> np.ndarray:
    accessor = document.accessors[index]
    view = document.bufferViews[accessor.bufferView]
    width = {"SCALAR": 1, "VEC3": 3, "VEC4": 4}[accessor.type]
    start = view.byteOffset + (accessor.byteOffset or 0)
    data = document.binary_blob()[start : start + accessor.count * width * 4]
    return np.frombuffer(data, dtype=np.float32).reshape(accessor.count, width)


def channels(document: gl.GLTF2) -> dict[tuple[str, str], tuple[np.ndarray, np.ndarray]]:
    """(node name, path) -> (key times, values per key)."""
    (animation,) = document.animations
    out = {}
    for channel in animation.channels:
        sampler = animation.samplers[channel.sampler]
        assert sampler.interpolation == "LINEAR"
        times = read(document, sampler.input).ravel()
        values = read(document, sampler.output)
        node = document.nodes[channel.target.node]
        out[node.name, channel.target.path] = (times, values.reshape(times.size, -1))
    return out


def forward_angles(q: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Canonical pitch, yaw and roll (deg) of glTF rotations (x, y, z, w): where the face's
    +Z and side +X axes point in a +Y-up scene whose character's own left is +X."""
    x, y, z, w = q.T
    forward = np.stack([2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)], 1)
    side_y = 2 * (x * y + w * z)
    pitch = np.degrees(np.arcsin(forward[:, 1]))
    yaw = np.degrees(np.arctan2(forward[:, 0], forward[:, 2]))
    roll = -np.degrees(np.arcsin(side_y / np.cos(np.radians(pitch))))
    return pitch, yaw, roll


def multiply(a, b) -> np.ndarray:
    """Hamilton product of quaternions (x, y, z, w)."""
    a, b = np.broadcast_arrays(np.asarray(a, float), np.asarray(b, float))
    (ax, ay, az, aw), (bx, by, bz, bw) = a.T, b.T
    return np.stack(
        [
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
            aw * bw - ax * bx - ay * by - az * bz,
        ],
        axis=1,
    )


def test_own_head_targets_and_weights():
    document = export()
    (face,) = [m for m in document.meshes if m.extras.get("targetNames")]
    names = face.extras["targetNames"]
    assert set(names) == DRIVEN and list(names) == list(TARGETS)
    assert len(face.primitives[0].targets) == len(names)
    anim = performance().animation
    found = channels(document)
    times, weights = found["Head", "weights"]
    assert np.array_equal(times, anim.times_s.astype(np.float32))
    assert np.all(np.diff(times) > 0)
    curves = target_curves(anim)
    expected = np.stack([curves[n] for n in names], 1).astype(np.float32)
    assert np.array_equal(weights, expected)
    assert weights[:, names.index("eyeBlinkLeft")].max() > 0.9  # the example has blinks
    tongue = weights[:, names.index("tongueLeft")]
    assert np.array_equal(tongue, anim.channels["tongue_left"].astype(np.float32))
    assert tongue.max() > 0.9
    accessor = document.accessors[document.animations[0].samplers[0].input]
    assert accessor.min == [0.0] and accessor.max == [pytest.approx(times[-1])]


def test_head_and_eye_rotations_recover_the_angles():
    ch = performance().animation.channels
    found = channels(export())
    for node, prefix in (("Head", "head"), ("LeftEye", "eye"), ("RightEye", "eye")):
        q = found[node, "rotation"][1].astype(np.float64)
        assert np.abs(np.linalg.norm(q, axis=1) - 1.0).max() < 1e-6
        pitch, yaw, roll = forward_angles(q)
        assert np.abs(pitch - ch[f"{prefix}_pitch"]).max() < 0.01
        assert np.abs(yaw - ch[f"{prefix}_yaw"]).max() < 0.01
        assert np.abs(roll - (ch["head_roll"] if prefix == "head" else 0.0)).max() < 0.01
    assert np.abs(ch["head_pitch"]).max() > 1.0 and np.abs(ch["eye_pitch"]).max() > 1.0


def test_mirror_swaps_sides_and_negates_turns():
    anim = performance().animation
    found = channels(export(mirror=True))
    weights = found["Head", "weights"][1]
    blink = weights[:, list(TARGETS).index("eyeBlinkLeft")]
    assert np.array_equal(blink, anim.channels["lid_close_right"].astype(np.float32))
    tongue = weights[:, list(TARGETS).index("tongueLeft")]
    assert np.array_equal(tongue, anim.channels["tongue_right"].astype(np.float32))
    _, yaw, _ = forward_angles(found["Head", "rotation"][1].astype(np.float64))
    assert np.abs(yaw + anim.channels["head_yaw"]).max() < 0.01


def test_glb_is_deterministic_and_the_eyes_are_nodes_of_the_head():
    one = FORMATS["gltf"](performance(), ExportOptions())["glb"]
    assert one == FORMATS["gltf"](performance(), ExportOptions())["glb"]
    document = gl.GLTF2.load_from_bytes(one)
    head = next(n for n in document.nodes if n.name == "Head")
    assert sorted(document.nodes[i].name for i in head.children) == ["LeftEye", "RightEye"]
    left = next(n for n in document.nodes if n.name == "LeftEye")
    assert left.translation[0] > 0.02  # own left is +X


def user_glb(tmp_path, rename=None, head_rotation=None):
    """A user's rig: paraface's head with its targets in reverse order (or some renamed), a
    rest rotation on the Head node and no animation."""
    document = export()
    document.animations = []
    face = next(m for m in document.meshes if m.extras.get("targetNames"))
    names = list(reversed(face.extras["targetNames"]))
    for old, new in (rename or {}).items():
        names[names.index(old)] = new
    face.extras = {"targetNames": names}
    if head_rotation is not None:
        next(n for n in document.nodes if n.name == "Head").rotation = head_rotation
    path = tmp_path / "user.glb"
    path.write_bytes(b"".join(document.save_to_bytes()))
    return path, names


def test_user_mesh_missing_targets_is_refused_with_the_list(tmp_path):
    path, _ = user_glb(tmp_path, rename={"jawOpen": "JawOpen", "tongueOut": "tongue"})
    with pytest.raises(InputError) as caught:
        export(mesh=path)
    assert caught.value.source == str(path)
    assert caught.value.problem == "missing ARKit morph targets: jawOpen, tongueOut"


def test_not_a_glb_is_an_input_error(tmp_path):
    path = tmp_path / "user.glb"
    path.write_bytes(b"glTF but not really")
    with pytest.raises(InputError, match=r"not a valid \.glb"):
        export(mesh=path)


def test_user_mesh_is_animated_by_its_target_names(tmp_path):
    half_turn = [0.0, 1.0, 0.0, 0.0]  # a rig built facing -Z, turned to face +Z
    path, names = user_glb(tmp_path, head_rotation=half_turn)
    found = channels(export(mesh=path))
    curves = target_curves(performance().animation)
    weights = found["Head", "weights"][1]
    assert np.array_equal(weights, np.stack([curves[n] for n in names], 1).astype(np.float32))
    q = found["Head", "rotation"][1].astype(np.float64)
    pitch, _, _ = forward_angles(multiply(q, [0.0, -1.0, 0.0, 0.0]))  # q · rest⁻¹
    assert np.abs(pitch - performance().animation.channels["head_pitch"]).max() < 0.01


def test_a_rigs_own_clips_are_kept_after_the_new_one_and_an_old_one_is_replaced(tmp_path):
    """Viewers play a file's first clip: paraface's goes first; a paraface output given as
    the rig keeps one paraface clip, the new one."""
    rig = export()
    (old,) = rig.animations
    idle = gl.Animation(name="idle", channels=old.channels[:1], samplers=old.samplers[:1])
    rig.animations = [idle, old]
    path = tmp_path / "rig.glb"
    path.write_bytes(b"".join(rig.save_to_bytes()))
    document = export(mesh=path)
    assert [a.name for a in document.animations] == ["paraface", "idle"]
    new = document.animations[0]
    assert len(new.channels) == len(old.channels)
    fresh = channels(export())
    for channel in new.channels:
        times = read(document, new.samplers[channel.sampler].input).ravel()
        node = document.nodes[channel.target.node].name
        assert np.array_equal(times, fresh[node, channel.target.path][0])


def test_a_user_mesh_needs_no_tongue_sideways_targets(tmp_path):
    """tongueLeft/Right are paraface's names, not ARKit's: a rig without them is animated."""
    path, names = user_glb(tmp_path, rename={"tongueLeft": "mine", "tongueRight": "other"})
    weights = channels(export(mesh=path))["Head", "weights"][1]
    curves = arkit_curves(performance().animation)
    for i, name in enumerate(names):
        if name in curves:
            assert np.array_equal(weights[:, i], curves[name].astype(np.float32)), name
        else:
            assert not weights[:, i].any(), name  # the rest weight, 0


OWN_LEFT, UP, FORWARD = 0, 1, 2  # glTF axes: +X the own left, +Y up, +Z where the face looks
SHAPES = {  # target: (axis and sign of its main movement, a check of where it moves)
    "eyeSquintLeft": ((UP, +1), lambda p, eye, mouth: p[1] < eye[1]),  # the lower lid, up
    "cheekSquintLeft": ((UP, +1), lambda p, eye, mouth: mouth[1] < p[1] < eye[1]),
    "noseSneerLeft": ((UP, +1), lambda p, eye, mouth: mouth[1] < p[1] < eye[1] and p[0] < 0.02),
    "mouthFrownLeft": ((UP, -1), lambda p, eye, mouth: abs(p[1] - mouth[1]) < 0.01),
    "mouthDimpleLeft": ((FORWARD, -1), lambda p, eye, mouth: abs(p[1] - mouth[1]) < 0.01),
    "mouthShrugLower": ((UP, +1), lambda p, eye, mouth: p[1] < mouth[1]),
    "mouthShrugUpper": ((UP, +1), lambda p, eye, mouth: p[1] > mouth[1]),
    "tongueLeft": ((OWN_LEFT, +1), lambda p, eye, mouth: abs(p[1] - mouth[1]) < 0.02),
}


def _moved_centre(points: np.ndarray, move: np.ndarray) -> np.ndarray:
    """Where the moved vertices end up, weighted by how far each moves."""
    size = np.linalg.norm(move, axis=1)
    return ((points + move) * size[:, None]).sum(axis=0) / size.sum()


@pytest.mark.parametrize("name", SHAPES)
def test_each_emotion_shape_moves_what_its_name_says(name):
    """On paraface's head: the moved vertices end up on the side and in the part of the face
    the name says, and move the way it says, by at least 2 mm; the Right twin mirrors the
    Left one."""
    head = build_head()
    points = head.face.positions.astype(float)
    eye = head.eye_centres["LeftEye"]
    mouth = points[np.argmin(np.abs(points[:, OWN_LEFT]) + np.abs(points[:, UP] - 0.04))]
    (axis, sign), where = SHAPES[name]
    move = head.face.targets[name].astype(float)
    size = np.linalg.norm(move, axis=1)
    centre = _moved_centre(points, move)
    assert where(centre, eye, mouth), centre
    assert size.max() > 0.002
    assert sign * (move[:, axis] * size).sum() > 0.5 * (size * size).sum()  # mostly that way
    if name.endswith("Left"):
        twin = _moved_centre(points, head.face.targets[name.replace("Left", "Right")])
        assert centre[OWN_LEFT] > 0.002
        assert twin == pytest.approx(centre * [-1.0, 1.0, 1.0], abs=1e-4)
