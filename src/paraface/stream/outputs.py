"""Where frames go: Live Link Face UDP (Unreal), VMC over OSC (VTuber apps), JSON lines.

Every ARKit-named value comes from :func:`paraface.export.arkit.arkit_curves`, so the mapping
is defined once. UDP sockets are non-blocking and a send that fails (nobody listening, a
full buffer) is counted and dropped: the live loop never waits for a receiver.
"""

from __future__ import annotations

import contextlib
import socket
import struct
import sys
import uuid
from collections.abc import Mapping
from fractions import Fraction
from typing import IO, TYPE_CHECKING, Protocol

import numpy as np
import orjson
from scipy.spatial.transform import Rotation

from paraface.channels import CHANNEL_UNITS
from paraface.errors import InputError
from paraface.export.arkit import BLENDSHAPES, ROTATIONS, arkit_curves
from paraface.export.livelink import app_rotation
from paraface.export.vrm import VRM_VERSIONS, emotion_weights, vrm_expressions
from paraface.stream.engine import Frame
from paraface.synthesis.model import Animation

if TYPE_CHECKING:
    from pythonosc.osc_message import OscMessage

LIVELINK_VERSION = 6
LIVELINK_PORT = 11111
VMC_PORT = 39539


class Output(Protocol):
    def send(self, frame: Frame) -> None: ...
    def close(self) -> None: ...


def arkit_values(frame: Frame) -> dict[str, float]:
    """The 52 blend shapes (0..1) and 9 rotations (degrees) of one frame, ARKit order."""
    channels = {c: np.array([v]) for c, v in frame.channels.items()}
    animation = Animation(fps=1.0, duration_s=0.0, channels=channels, units=dict(CHANNEL_UNITS))
    return {name: float(v[0]) for name, v in arkit_curves(animation).items()}


def parse_address(option: str, value: str, default_port: int) -> tuple[str, int]:
    """``HOST:PORT`` (or ``HOST``) to an IPv4 address and port, the host looked up once
    here: given a name, every send would look it up again, and a name that does not resolve
    would hold each frame for the look-up. A bad port or an unknown host is an InputError."""
    if value.count(":") > 1 or value.startswith("["):
        raise InputError(
            option, f"{value!r}: IPv6 is not supported; give an IPv4 address or a name"
        )
    host, sep, port = value.rpartition(":")
    if not sep:
        host, port = value, str(default_port)
    if not port.isdigit() or not 0 < int(port) < 65536:
        raise InputError(option, f"{value!r} is not HOST:PORT with a port in 1..65535")
    try:
        found = socket.getaddrinfo(
            host or "127.0.0.1", int(port), socket.AF_INET, socket.SOCK_DGRAM
        )
    except (socket.gaierror, UnicodeError) as exc:
        raise InputError(option, f"cannot find host {host!r} ({exc})") from None
    return found[0][4][0], int(port)


class _Udp:
    def __init__(self, address: tuple[str, int]) -> None:
        self.address = address
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.setblocking(False)
        self.sent = self.dropped = 0

    def _send(self, payload: bytes) -> None:
        try:
            self.sock.sendto(payload, self.address)
            self.sent += 1
        except OSError:  # refused, unreachable, buffer full: drop, never block
            self.dropped += 1

    def close(self) -> None:
        self.sock.close()


def frame_rate(fps: float) -> tuple[int, int]:
    """The packet's frame rate as numerator and denominator: the NTSC rates (29.97, 59.94)
    as 30000/1001 and 60000/1001, others as the nearest fraction over at most 1000."""
    for base in (24, 30, 60):
        if abs(fps - base * 1000 / 1001) < 5e-3:
            return base * 1000, 1001
    fraction = Fraction(fps).limit_denominator(1000)
    return fraction.numerator, fraction.denominator


def livelink_packet(frame: Frame, *, subject: str, fps: float) -> bytes:
    """One Live Link Face packet (version 6) as docs/formats.md lays it out: the version little-
    endian, the rest big-endian. The device id is derived from the subject name, so the same
    stream gives the same bytes."""
    values = arkit_values(frame)
    device = ("$" + str(uuid.uuid5(uuid.NAMESPACE_URL, f"paraface:{subject}"))).encode()
    name = subject.encode("utf-8")
    shapes = [values[n] for n in BLENDSHAPES]
    shapes += [values[n] * app_rotation(n) for n in ROTATIONS]  # radians, the app's signs
    return b"".join(
        (
            struct.pack("<I", LIVELINK_VERSION),
            device,
            struct.pack(">i", len(name)),
            name,
            struct.pack(">ifiiB", frame.index, 0.0, *frame_rate(fps), len(shapes)),
            struct.pack(f">{len(shapes)}f", *shapes),
        )
    )


MAX_SUBJECT_BYTES = 1023  # Unreal keeps a subject as an FName, at most 1023 characters


class LiveLink(_Udp):
    def __init__(self, address: tuple[str, int], *, subject: str, fps: float) -> None:
        if not subject or len(subject.encode("utf-8")) > MAX_SUBJECT_BYTES:
            raise InputError("--subject", f"give a name of 1 to {MAX_SUBJECT_BYTES} bytes")
        super().__init__(address)
        self.subject, self.fps = subject, fps

    def send(self, frame: Frame) -> None:
        self._send(livelink_packet(frame, subject=self.subject, fps=self.fps))


# --- VMC bones (protocol.vmc.info, Marionette spec: /VMC/Ext/Bone/Pos) -------------------
#
# ``/VMC/Ext/Bone/Pos name p.x p.y p.z q.x q.y q.z q.w`` is a bone's *local* pose, named as
# Unity's HumanBodyBones. Unity is left-handed, +X right, +Y up, +Z forward, and a humanoid
# faces +Z, so the character's own left is -X. Unity's rotation matrices are the usual ones
# (its ``Quaternion.Euler(90, 0, 0)`` turns forward (0, 0, 1) to (0, -1, 0), ``Euler(0, 90, 0)``
# turns it to +X), so from the canonical signs of docs/formats.md:
#
# - X angle = -head_pitch: a positive turn about +X swings the face down, chin up is negative;
# - Y angle = -head_yaw: a positive turn about +Y swings the face to +X, the own right;
# - Z angle = +head_roll: a positive turn about +Z swings the top of the head to -X, own left.
#
# The order is Unity's ``Quaternion.Euler``: Z, then X, then Y about the parent's axes
# (q = qy · qx · qz), the turn-nod-tilt order of export/rig.py. This is export/rig.py's rotation
# with the X axis mirrored (q.x kept, q.y and q.z negated). The rotation is the local one
# because VRM0 humanoid bones have no rest rotation (every local rotation 0 is the T-pose); the
# eyes are children of Head and their angles are relative to it, as ARKit's are.
#
# Positions. The message must carry one (the spec tells receivers to ignore a message with too
# few arguments), but the bone's local rest position belongs to the receiver's model, which the
# sender does not know. A receiver that retargets (VMagicMirror, by its manual) uses the rotations;
# receivers that copy the position (EVMC4U with "Bone Position Synchronize", the spec's sample)
# misplace the bone with any value not taken from that very model. paraface sends (0, 0, 0),
# as face-only senders do (iFacialMocap's desktop app, which tells EVMC4U users to turn that
# option off), unless the caller passes the model's positions.
#
# Sources: protocol.vmc.info (english, marionette-spec), Unity's Quaternion.Euler reference,
# vrm.dev (Unity/VRM axes; VRM0 humanoid rest pose), iFacialMocap's and VMagicMirror's VMC pages.

VMC_BONES = ("Head", "LeftEye", "RightEye")  # HumanBodyBones names, also the ARKit prefixes
Vec3 = tuple[float, float, float]
Quat = tuple[float, float, float, float]


def unity_rotation(pitch_deg: float, yaw_deg: float, roll_deg: float) -> Quat:
    """Canonical pitch/yaw/roll (degrees, docs/formats.md signs) to a Unity quaternion (x, y, z, w):
    ``Quaternion.Euler(-pitch, -yaw, roll)``, i.e. intrinsic Y, X, Z as in export/rig.py."""
    turn = Rotation.from_euler("YXZ", [-yaw_deg, -pitch_deg, roll_deg], degrees=True)
    x, y, z, w = turn.as_quat()
    return float(x), float(y), float(z), float(w)


def vmc_bone_rotations(values: Mapping[str, float]) -> dict[str, Quat]:
    """Local rotations of Head, LeftEye and RightEye, from a frame's ARKit values."""
    return {
        bone: unity_rotation(values[f"{bone}Pitch"], values[f"{bone}Yaw"], values[f"{bone}Roll"])
        for bone in VMC_BONES
    }


def _bone_message(name: str, position: Vec3, rotation: Quat) -> OscMessage:
    from pythonosc.osc_message_builder import OscMessageBuilder

    message = OscMessageBuilder("/VMC/Ext/Bone/Pos")
    message.add_arg(name, "s")
    for value in (*position, *rotation):
        message.add_arg(float(value), "f")
    return message.build()


VMC_NAMES = ("all", "arkit", "vrm0", "vrm1")


def vmc_bundle(
    frame: Frame,
    *,
    bones: bool = True,
    positions: Mapping[str, Vec3] | None = None,
    names: str = "all",
) -> bytes:
    """One OSC bundle: ``/VMC/Ext/Bone/Pos`` for Head, LeftEye and RightEye (unless
    ``bones=False``), ``/VMC/Ext/Blend/Val name value`` for each blend shape by the names
    asked for (ARKit's, the VRM presets', or all), then ``/VMC/Ext/Blend/Apply``. A
    bundle, so a receiver applies a whole frame at once.

    ``positions``: each bone's local rest position in the receiver's model (metres, Unity
    axes), if known; otherwise (0, 0, 0), as face-only senders do. Receivers that copy the
    position into the bone (EVMC4U's "Bone Position Synchronize") then need that option off.
    ``names``: the blend shapes by ARKit's 52 names (a "perfect sync" avatar), by the VRM
    0.x or 1.0 expression presets (:mod:`paraface.export.vrm`: a standard VRM avatar), or all
    of them (a receiver ignores the names its avatar lacks); the VRM emotion presets follow
    the frame's ``emotion_*`` channels.
    """
    from pythonosc.osc_bundle_builder import IMMEDIATELY, OscBundleBuilder
    from pythonosc.osc_message_builder import OscMessageBuilder

    bundle = OscBundleBuilder(IMMEDIATELY)
    values = arkit_values(frame)
    if bones:
        rest = positions or {}
        for name, rotation in vmc_bone_rotations(values).items():
            bundle.add_content(_bone_message(name, rest.get(name, (0.0, 0.0, 0.0)), rotation))
    shapes: dict[str, float] = {}
    if names in ("all", "arkit"):
        shapes.update((name, values[name]) for name in BLENDSHAPES)
    felt = emotion_weights(frame.channels)
    for version in VRM_VERSIONS:
        if names in ("all", version):
            shapes.update(vrm_expressions(values, version, felt))
    for name, value in shapes.items():
        message = OscMessageBuilder("/VMC/Ext/Blend/Val")
        message.add_arg(name, "s")
        message.add_arg(value, "f")
        bundle.add_content(message.build())
    bundle.add_content(OscMessageBuilder("/VMC/Ext/Blend/Apply").build())
    return bundle.build().dgram


def check_vmc_names(names: str) -> None:
    if names not in VMC_NAMES:
        raise InputError("--vmc-names", f"{names!r} is not one of {', '.join(VMC_NAMES)}")


class Vmc(_Udp):
    def __init__(
        self,
        address: tuple[str, int],
        *,
        bones: bool = True,
        positions: Mapping[str, Vec3] | None = None,
        names: str = "all",
    ) -> None:
        try:
            import pythonosc  # noqa: F401
        except ImportError as exc:
            raise InputError("--vmc", "needs python-osc: pip install 'paraface[stream]'") from exc
        check_vmc_names(names)
        super().__init__(address)
        self.bones, self.positions, self.names = bones, dict(positions or {}), names

    def send(self, frame: Frame) -> None:
        self._send(vmc_bundle(frame, bones=self.bones, positions=self.positions, names=self.names))


def jsonl_line(frame: Frame) -> bytes:
    """``{"frame", "time_s", "channels"}``, values rounded to 1e-4, one line."""
    channels = {c: round(v, 4) for c, v in frame.channels.items()}
    line = {"frame": frame.index, "time_s": round(frame.time_s, 6), "channels": channels}
    return orjson.dumps(line) + b"\n"


class JsonLines:
    def __init__(self, stream: IO[bytes] | None = None) -> None:
        if stream is None and sys.stdout is None:  # started with stdout closed (>&-)
            raise InputError("--jsonl", "standard output is closed")
        self.stream = stream if stream is not None else sys.stdout.buffer

    def send(self, frame: Frame) -> None:
        self.stream.write(jsonl_line(frame))
        self.stream.flush()

    def close(self) -> None:
        with contextlib.suppress(BrokenPipeError):  # the reader has gone: nothing to say
            self.stream.flush()
