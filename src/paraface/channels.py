"""The canonical animation channels (docs/formats.md): names, units, and the value at rest.

Angles are degrees, activations 0..1; "left" is always the character's own left.
Exporters convert from these to each format's names and conventions.
"""

from __future__ import annotations

DEG = "deg"
UNIT = "0..1"
DEFAULT_FPS = 30.0  # the curves' and files' frames; the live mode's rate is stream.fps

CHANNEL_UNITS: dict[str, str] = {
    "head_pitch": DEG,  # + chin up
    "head_yaw": DEG,  # + turn to own left
    "head_roll": DEG,  # + tilt to own left
    "eye_yaw": DEG,  # + look to own left (both eyes)
    "eye_pitch": DEG,  # + look up
    "lid_close_left": UNIT,  # 1 = closed
    "lid_close_right": UNIT,
    "lid_wide_left": UNIT,  # lids opened wider
    "lid_wide_right": UNIT,
    "brow_raise_left": UNIT,  # frontalis
    "brow_raise_right": UNIT,
    "brow_lower_left": UNIT,  # corrugator, frown
    "brow_lower_right": UNIT,
    "tongue_out": UNIT,  # lip moistening: 1 = far out; about 0.3 puts the tip at the lips
    "tongue_left": UNIT,  # the tip toward the own left corner of the mouth
    "tongue_right": UNIT,
    "jaw_open": UNIT,
}
MOUTH_CHANNELS: tuple[str, ...] = (  # lip sync: the jaw, and mouth shapes by ARKit name
    "jaw_open",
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
)
CHANNEL_UNITS.update({name: UNIT for name in MOUTH_CHANNELS if name != "jaw_open"})
FACE_CHANNELS: tuple[str, ...] = (  # expressions beyond the brows and lids, by ARKit name
    "brow_inner_raise",  # AU1 alone (sadness, fear); ARKit's browInnerUp adds it
    "eyeSquintLeft",  # AU6 and AU7: the lower lid pushed up
    "eyeSquintRight",
    "cheekSquintLeft",  # AU6: the cheek raised
    "cheekSquintRight",
    "noseSneerLeft",  # AU9
    "noseSneerRight",
    "mouthFrownLeft",  # AU15: the lip corners pulled down
    "mouthFrownRight",
    "mouthDimpleLeft",  # AU14
    "mouthDimpleRight",
    "mouthShrugLower",  # AU17: the chin boss pushes the lower lip up
    "mouthShrugUpper",
)
CHANNEL_UNITS.update({name: UNIT for name in FACE_CHANNELS})
EMOTIONS: tuple[str, ...] = ("happy", "sad", "angry", "surprised", "afraid", "disgusted")
EMOTION_CHANNELS: tuple[str, ...] = tuple(f"emotion_{name}" for name in EMOTIONS)
CHANNEL_UNITS.update({name: UNIT for name in EMOTION_CHANNELS})  # each emotion's weight now
CHANNELS: tuple[str, ...] = tuple(CHANNEL_UNITS)
ANGLES = frozenset(c for c, u in CHANNEL_UNITS.items() if u == DEG)
LIDS = frozenset(c for c in CHANNELS if c.startswith("lid_"))


def intensity_key(channel: str) -> str:
    """The profile's ``[intensity]`` weight that scales ``channel``: left and right share one,
    all ARKit mouth shapes share ``mouth``, the other expression shapes ``expression``."""
    if channel.startswith("mouth"):
        return "mouth"
    if channel == "brow_inner_raise":
        return "brow_raise"
    if channel.startswith("tongue"):
        return "tongue_out"
    if channel in FACE_CHANNELS or channel in EMOTION_CHANNELS:
        return "expression"
    return channel.removesuffix("_left").removesuffix("_right")
