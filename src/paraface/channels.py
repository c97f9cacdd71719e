"""The canonical animation channels (docs/formats.md): names, units, and the value at rest.

Angles are degrees, activations 0..1; "left" is always the character's own left.
Exporters convert from these to each format's names and conventions.
"""

from __future__ import annotations

DEG = "deg"
UNIT = "0..1"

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
    "tongue_out": UNIT,  # lip moistening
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
CHANNELS: tuple[str, ...] = tuple(CHANNEL_UNITS)
ANGLES = frozenset(c for c, u in CHANNEL_UNITS.items() if u == DEG)
LIDS = frozenset(c for c in CHANNELS if c.startswith("lid_"))


def intensity_key(channel: str) -> str:
    """The profile's ``[intensity]`` weight that scales ``channel``: left and right share one,
    and all ARKit mouth shapes share ``mouth``."""
    if channel.startswith("mouth"):
        return "mouth"
    return channel.removesuffix("_left").removesuffix("_right")
