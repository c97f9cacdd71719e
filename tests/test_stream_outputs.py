"""The live outputs read back by independent peers: VMC bundles (bones and blend shapes) by a
real python-osc server, checked against rotations built with SciPy; Live Link Face packets by
the pylivelinkface package (the test skips itself when that is not installed)."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import EXAMPLE, streamed
from scipy.spatial.transform import Rotation

from paraface.audio import load
from paraface.channels import CHANNELS
from paraface.export.arkit import BLENDSHAPES, ROTATIONS
from paraface.export.livelink import app_rotation
from paraface.export.rig import head_rotation
from paraface.profile import load_profile
from paraface.stream.engine import Frame
from paraface.stream.outputs import VMC_BONES, Vmc, arkit_values, livelink_packet, unity_rotation
from paraface.synthesis.model import Animation

F32_DEG = 1e-3  # the brief's tolerance; float32 quaternions come back within about 1e-5 deg
UNITY_FORWARD, UNITY_UP = np.array([0.0, 0.0, 1.0]), np.array([0.0, 1.0, 0.0])
OWN_LEFT = np.array([-1.0, 0.0, 0.0])  # a Unity humanoid faces +Z, so its own left is -X


def _frame(index: int = 0, **angles: float) -> Frame:
    channels = dict.fromkeys(CHANNELS, 0.0)
    channels.update(angles)
    return Frame(index, index / 60.0, channels)


@pytest.fixture(scope="module")
def engine_frames() -> list[Frame]:
    """Every frame the live engine makes from the example (nods, blinks, saccades, jaw)."""
    samples = load(EXAMPLE).samples
    return streamed(samples, load_profile("albrecht2002"))[1]


class _Receiver:
    """A python-osc server that keeps every message of every bundle, in arrival order."""

    def __init__(self) -> None:
        from pythonosc.dispatcher import Dispatcher
        from pythonosc.osc_server import BlockingOSCUDPServer

        self.messages: list[tuple[str, tuple]] = []
        dispatcher = Dispatcher()
        dispatcher.set_default_handler(lambda address, *args: self.messages.append((address, args)))
        self.server = BlockingOSCUDPServer(("127.0.0.1", 0), dispatcher)
        self.server.timeout = 5.0  # a lost datagram fails the count below instead of hanging

    def frames(self, frames: list[Frame], **options) -> list[list[tuple[str, tuple]]]:
        """Send each frame through :class:`Vmc`, receive its bundle, return one list each."""
        out = Vmc(self.server.server_address, **options)
        bundles = []
        for frame in frames:
            start = len(self.messages)
            out.send(frame)
            self.server.handle_request()
            bundles.append(self.messages[start:])
        out.close()
        self.server.server_close()
        assert out.sent == len(frames) and out.dropped == 0
        return bundles


def _bones(bundle: list[tuple[str, tuple]]) -> dict[str, tuple]:
    return {args[0]: args[1:] for address, args in bundle if address == "/VMC/Ext/Bone/Pos"}


def _canonical(q: tuple) -> tuple[float, float, float]:
    """Unity quaternion back to canonical (pitch, yaw, roll): SciPy's intrinsic YXZ angles are
    Unity's Y, X, Z Euler angles, which are -yaw, -pitch and +roll."""
    y, x, z = Rotation.from_quat(q).as_euler("YXZ", degrees=True)
    return -x, -y, z


def _angle_deg(q: tuple, r: Rotation) -> float:
    return float(np.degrees((Rotation.from_quat(q) * r.inv()).magnitude()))


def test_each_bundle_is_bones_then_blend_shapes_then_apply(engine_frames):
    bundles = _Receiver().frames(engine_frames)
    assert len(bundles) == len(engine_frames) > 200
    for bundle in bundles:
        addresses = [a for a, _ in bundle]
        # the 52 ARKit names, then the 16 presets of VRM 0.x and the 16 of VRM 1.0 (all)
        assert addresses == ["/VMC/Ext/Bone/Pos"] * 3 + ["/VMC/Ext/Blend/Val"] * 84 + [
            "/VMC/Ext/Blend/Apply"
        ]
        assert [args[0] for _, args in bundle[:3]] == list(VMC_BONES)
        assert [args[0] for _, args in bundle[3:55]] == list(BLENDSHAPES)
        assert [args[0] for _, args in bundle[55:60]] == ["A", "I", "U", "E", "O"]
        assert [args[0] for _, args in bundle[67:71]] == list(EMOTIONS_VRM0)
        assert [args[0] for _, args in bundle[83:87]] == list(EMOTIONS_VRM1)
        assert all(len(args) == 8 for _, args in bundle[:3])  # name, p.xyz, q.xyzw


def test_head_quaternions_are_unit_and_give_back_the_frames_angles(engine_frames):
    bundles = _Receiver().frames(engine_frames)
    heads = np.array([_bones(b)["Head"][3:] for b in bundles])
    np.testing.assert_allclose(np.linalg.norm(heads, axis=1), 1.0, atol=1e-6)
    back = np.array([_canonical(q) for q in heads])
    sent = np.array(
        [[f.channels[c] for c in ("head_pitch", "head_yaw", "head_roll")] for f in engine_frames]
    )
    np.testing.assert_allclose(back, sent, atol=F32_DEG)
    assert np.ptp(sent[:, 0]) > 0.5  # the example nods (0.9 deg), so not only zeros are checked


def test_all_three_angles_compose_as_unity_euler_z_then_x_then_y():
    pitch, yaw, roll = 14.0, -23.0, 9.0
    (bundle,) = _Receiver().frames([_frame(head_pitch=pitch, head_yaw=yaw, head_roll=roll)])
    q = _bones(bundle)["Head"][3:]
    # Unity's Quaternion.Euler(x, y, z): z about Z, then x about X, then y about Y (fixed axes)
    unity = Rotation.from_euler("zxy", [roll, -pitch, -yaw], degrees=True)
    assert _angle_deg(q, unity) < F32_DEG
    np.testing.assert_allclose(_canonical(q), (pitch, yaw, roll), atol=F32_DEG)
    per_axis = {"x": -pitch, "y": -yaw, "z": roll}
    for other in ("xyz", "xzy", "yxz", "yzx", "zyx"):  # the same turns in another order
        wrong = Rotation.from_euler(other, [per_axis[a] for a in other], degrees=True)
        assert _angle_deg(q, wrong) > 1.0


def test_chin_up_is_a_negative_x_quaternion_by_hand():
    (bundle,) = _Receiver().frames([_frame(head_pitch=10.0)])
    x, y, z, w = _bones(bundle)["Head"][3:]
    # a turn of -10 deg about +X: (sin(-5 deg), 0, 0, cos(5 deg))
    np.testing.assert_allclose((x, y, z, w), (-0.0871557, 0.0, 0.0, 0.9961947), atol=1e-6)
    face = Rotation.from_quat((x, y, z, w)).apply(UNITY_FORWARD)
    assert face[1] == pytest.approx(np.sin(np.radians(10.0)), abs=1e-6)  # the face goes up


def test_a_turn_and_a_tilt_to_the_own_left_move_toward_minus_x():
    turn = Rotation.from_quat(unity_rotation(0.0, 20.0, 0.0))
    tilt = Rotation.from_quat(unity_rotation(0.0, 0.0, 15.0))
    assert turn.apply(UNITY_FORWARD) @ OWN_LEFT == pytest.approx(np.sin(np.radians(20.0)))
    assert tilt.apply(UNITY_UP) @ OWN_LEFT == pytest.approx(np.sin(np.radians(15.0)))
    assert unity_rotation(0.0, 20.0, 0.0)[1] < 0.0  # a negative turn about Unity's +Y


def test_eyes_turn_by_the_gaze_with_no_roll():
    (bundle,) = _Receiver().frames([_frame(eye_yaw=12.0, eye_pitch=-8.0, head_pitch=5.0)])
    bones = _bones(bundle)
    for eye in ("LeftEye", "RightEye"):
        gaze = Rotation.from_quat(bones[eye][3:]).apply(UNITY_FORWARD)
        assert gaze @ OWN_LEFT > 0.19 and gaze[1] < -0.13  # to the own left and down
        np.testing.assert_allclose(_canonical(bones[eye][3:]), (-8.0, 12.0, 0.0), atol=F32_DEG)


def test_agrees_with_the_offline_rig_mirrored_in_x():
    """export/rig.py (BVH, OpenFace) is right-handed with +X the own left; Unity's +X is the
    own right, so the same turn is the rig's quaternion with q.y and q.z negated."""
    angles = {"head_pitch": -7.0, "head_yaw": 31.0, "head_roll": -4.0}
    channels = {c: np.array([angles.get(c, 0.0)]) for c in CHANNELS}
    rig = head_rotation(Animation(fps=1.0, duration_s=0.0, channels=channels, units={}))
    mirrored = rig.as_quat()[0] * np.array([1.0, -1.0, -1.0, 1.0])
    ours = unity_rotation(angles["head_pitch"], angles["head_yaw"], angles["head_roll"])
    assert _angle_deg(ours, Rotation.from_quat(mirrored)) < 1e-9


def test_positions_default_to_zero_and_bones_can_be_left_out():
    frame = _frame(head_pitch=3.0)
    (plain,) = _Receiver().frames([frame])
    assert all(pose[:3] == (0.0, 0.0, 0.0) for pose in _bones(plain).values())
    rest = {"Head": (0.0, 0.0625, -0.015625), "LeftEye": (-0.03125, 0.0625, 0.0625)}
    (placed,) = _Receiver().frames([frame], positions=rest)
    assert _bones(placed)["Head"][:3] == rest["Head"]
    assert _bones(placed)["LeftEye"][:3] == rest["LeftEye"]
    assert _bones(placed)["RightEye"][:3] == (0.0, 0.0, 0.0)
    (faces,) = _Receiver().frames([frame], bones=False)
    assert [a for a, _ in faces][:2] == ["/VMC/Ext/Blend/Val"] * 2 and not _bones(faces)
    assert faces == placed[3:]  # the same blend shapes either way


def _arkit_name(member_name: str) -> str:
    """pylivelinkface's names are ARKit's with a capital first letter (``JawOpen``)."""
    return member_name[0].lower() + member_name[1:]


def test_pylivelinkface_decodes_our_packets(engine_frames):
    """A second, independent Live Link Face reader (PyPI pylivelinkface): each value, looked up
    by that package's own names and order, is the frame's value rounded to float32."""
    pylivelinkface = pytest.importorskip("pylivelinkface")
    shapes = list(pylivelinkface.FaceBlendShape)
    assert [_arkit_name(m.name) for m in shapes[:52]] == list(BLENDSHAPES)  # the same order
    assert [m.name for m in shapes[52:]] == list(ROTATIONS)
    blinks = []
    for frame in engine_frames:
        ok, face = pylivelinkface.PyLiveLinkFace.decode(
            livelink_packet(frame, subject="paraface", fps=60)
        )
        assert ok and face.name == "paraface" and face._frames == frame.index and face.fps == 60
        values = arkit_values(frame)
        for member in shapes[:52]:
            assert face.get_blendshape(member) == np.float32(values[_arkit_name(member.name)])
        for member in shapes[52:]:  # HeadYaw ... RightEyeRoll, radians, the app's signs
            sent = values[member.name] * app_rotation(member.name)
            assert face.get_blendshape(member) == np.float32(sent)
        blink = face.get_blendshape(pylivelinkface.FaceBlendShape.EyeBlinkLeft)
        assert blink == pytest.approx(frame.channels["lid_close_left"], rel=2**-24, abs=1e-30)
        blinks.append(blink)
    assert max(blinks) > 0.9  # the example blinks, so not only zeros were compared


@pytest.mark.parametrize(
    ("fps", "rate"),
    [(60.0, (60, 1)), (30.0, (30, 1)), (29.97, (30000, 1001)), (59.94, (60000, 1001))],
)
def test_livelink_packets_carry_the_frame_rate_as_a_fraction(engine_frames, fps, rate):
    """A packet at 29.97 fps says 30000/1001 (the NTSC rate), not 30."""
    import struct

    from paraface.stream.outputs import frame_rate, livelink_packet

    assert frame_rate(fps) == rate
    packet = livelink_packet(engine_frames[0], subject="x", fps=fps)
    offset = 4 + 37 + 4 + 1  # version, device id, name length, the name "x"
    index, _sub, numerator, denominator = struct.unpack(">ifii", packet[offset : offset + 16])
    assert (index, numerator, denominator) == (engine_frames[0].index, *rate)


def _arkit(**values: float) -> dict[str, float]:
    frame = dict.fromkeys([*BLENDSHAPES, *ROTATIONS], 0.0)
    frame.update(values)
    return frame


@pytest.mark.parametrize(
    ("shape", "vowel"),
    [
        ({"jawOpen": 0.6}, "aa"),
        ({"jawOpen": 0.5, "mouthFunnel": 0.6}, "oh"),
        ({"jawOpen": 0.05, "mouthPucker": 0.6}, "ou"),
        ({"jawOpen": 0.05, "mouthStretchLeft": 0.5, "mouthStretchRight": 0.5}, "ih"),
        ({"jawOpen": 0.5, "mouthStretchLeft": 0.5, "mouthStretchRight": 0.5}, "ee"),
    ],
)
def test_each_mouth_shape_is_its_vrm_vowel(shape, vowel):
    """Open is A, open and rounded O, rounded and nearly shut U, spread and nearly shut I,
    spread and half open E; a shut mouth is none of them."""
    from paraface.export.vrm import vrm_expressions

    weights = vrm_expressions(_arkit(**shape), "vrm1")
    mouth = {k: weights[k] for k in ("aa", "ih", "ou", "ee", "oh")}
    assert max(mouth, key=mouth.get) == vowel and mouth[vowel] > 0.25
    assert sum(mouth.values()) <= 1.0 + 1e-9
    shut = vrm_expressions(_arkit(), "vrm0")
    assert all(shut[k] == 0.0 for k in ("A", "I", "U", "E", "O"))


def test_blinks_and_looks_map_to_their_presets_by_side():
    from paraface.export.vrm import vrm_expressions

    weights = vrm_expressions(
        _arkit(eyeBlinkLeft=1.0, eyeBlinkRight=0.3, LeftEyeYaw=10.0, RightEyeYaw=10.0), "vrm0"
    )
    assert weights["Blink"] == pytest.approx(0.3) and weights["Blink_L"] == pytest.approx(0.7)
    assert weights["Blink_R"] == 0.0
    from paraface.export.arkit import LOOK_FULL_DEG

    assert weights["LookLeft"] == pytest.approx(10.0 / LOOK_FULL_DEG) and weights["LookRight"] == 0
    down = vrm_expressions(_arkit(LeftEyePitch=-40.0, RightEyePitch=-40.0), "vrm1")
    assert down["lookDown"] == 1.0 and down["lookUp"] == 0.0


@pytest.mark.parametrize(
    ("names", "expected"), [("vrm0", "A"), ("vrm1", "aa"), ("arkit", "jawOpen")]
)
def test_the_command_sends_the_vmc_names_asked_for(names, expected):
    """A python-osc server reads the bundles of ``paraface stream --vmc-names``: the VRM
    presets by name, with the values the frames give, and only the set asked for."""
    import subprocess
    import threading

    from pythonosc.dispatcher import Dispatcher
    from pythonosc.osc_server import BlockingOSCUDPServer

    from paraface.export.vrm import vrm_expressions

    received: dict[str, list[float]] = {}
    dispatcher = Dispatcher()
    dispatcher.map("/VMC/Ext/Blend/Val", lambda _a, n, v: received.setdefault(n, []).append(v))
    server = BlockingOSCUDPServer(("127.0.0.1", 0), dispatcher)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    host, port = server.server_address
    run = subprocess.run(
        ["paraface", "stream", "--input", str(EXAMPLE), "--vmc", f"{host}:{port}",
         "--vmc-names", names, "--jsonl", "-q"],
        capture_output=True,
        check=True,
        timeout=120,
    )  # fmt: skip
    threading.Event().wait(0.5)
    server.shutdown()
    server.server_close()
    import orjson

    from paraface.stream.engine import Frame
    from paraface.stream.outputs import arkit_values

    frames = [orjson.loads(line) for line in run.stdout.splitlines()]
    assert expected in received and len(received[expected]) == len(frames)
    if names != "arkit":
        assert "jawOpen" not in received
        want = [
            vrm_expressions(arkit_values(Frame(f["frame"], f["time_s"], f["channels"])), names)[
                expected
            ]
            for f in frames
        ]
        np.testing.assert_allclose(received[expected], want, atol=2e-4)  # JSON's 1e-4 rounding
        assert max(received[expected]) > 0.2  # the mouth opens on A


EMOTIONS_VRM0 = ("Joy", "Sorrow", "Angry", "Surprised")  # the order sent, as VRM 1.0's below
EMOTIONS_VRM1 = ("happy", "sad", "angry", "surprised")


@pytest.mark.parametrize("version", ["vrm0", "vrm1"])
def test_emotion_presets_are_the_emotion_weights(version):
    """happy/Joy, sad/Sorrow, angry/Angry, surprised/Surprised take their emotion's weight;
    afraid and disgusted have no preset, and relaxed/Fun is never sent."""
    from paraface.export.vrm import vrm_expressions

    felt = {"happy": 0.7, "sad": 0.2, "angry": 0.0, "surprised": 0.4, "afraid": 1.0}
    weights = vrm_expressions(_arkit(), version, {**felt, "disgusted": 0.9})
    names = {"vrm0": EMOTIONS_VRM0, "vrm1": EMOTIONS_VRM1}[version]
    assert [weights[n] for n in names] == [0.7, 0.2, 0.0, 0.4]
    assert not {"Fun", "relaxed", "afraid", "disgusted", "fear", "disgust"} & set(weights)
    assert all(vrm_expressions(_arkit(), version)[n] == 0.0 for n in names)  # no emotion


def _offline_frames(emotion: str) -> list[Frame]:
    """The example animated offline with an emotion, as the frames the live outputs take."""
    import paraface

    animation = paraface.animate(EXAMPLE, phones="spectral", emotion=emotion).animation
    return [
        Frame(i, float(t), {c: float(v[i]) for c, v in animation.channels.items()})
        for i, t in enumerate(animation.times_s)
    ]


def test_vmc_sends_the_emotion_as_presets_and_arkit_shapes():
    """A python-osc server reads Joy and happy at the emotion's weight, and the ARKit shapes
    of its prototype, frame by frame."""
    frames = _offline_frames("happy:0.8")
    bundles = _Receiver().frames(frames)
    for frame, bundle in zip(frames, bundles, strict=True):
        values = dict(args for address, args in bundle if address == "/VMC/Ext/Blend/Val")
        weight = frame.channels["emotion_happy"]
        assert values["Joy"] == pytest.approx(weight, abs=1e-6)
        assert values["happy"] == pytest.approx(weight, abs=1e-6)
        assert values["Sorrow"] == values["sad"] == 0.0
        for name in ("mouthSmileLeft", "cheekSquintLeft", "eyeSquintRight"):
            assert values[name] == pytest.approx(frame.channels[name], abs=1e-6)
    assert max(f.channels["emotion_happy"] for f in frames) == pytest.approx(0.8)
    assert max(f.channels["cheekSquintLeft"] for f in frames) > 0.4


def test_livelink_packets_carry_the_emotions_shapes():
    """pylivelinkface reads sad's shapes (browInnerUp, the frowns, the chin's shrug) from our
    packets at the frame's values."""
    pylivelinkface = pytest.importorskip("pylivelinkface")
    shape = pylivelinkface.FaceBlendShape
    frames = _offline_frames("sad:0.7")
    seen = []
    for frame in frames[::10]:
        ok, face = pylivelinkface.PyLiveLinkFace.decode(
            livelink_packet(frame, subject="paraface", fps=30)
        )
        values = arkit_values(frame)
        assert ok
        for member in (shape.BrowInnerUp, shape.MouthFrownLeft, shape.MouthShrugLower):
            assert face.get_blendshape(member) == np.float32(values[_arkit_name(member.name)])
        seen.append(face.get_blendshape(shape.MouthFrownRight))
    assert max(seen) > 0.3
