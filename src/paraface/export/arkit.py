"""Canonical channels to ARKit's 52 blend shapes and the head and eye rotations.

- ``eyeBlink*`` = ``lid_close_*``; ``eyeWide*`` = ``lid_wide_*``.
- ``browOuterUp*`` = ``brow_raise_*``; ``browDown*`` = ``brow_lower_*``. ARKit has one
  ``browInnerUp`` for both sides: the mean of the two raises, because the frontalis raises
  the inner brow with the outer one (AU1 + AU2) and a single shape must stand for both,
  plus ``brow_inner_raise`` (AU1 alone, as in sadness and fear), at most 1.
- ``eyeLook*`` (the lid and skin shapes that go with a gaze): ``eye_yaw`` to the
  character's own left is ``eyeLookOutLeft`` and ``eyeLookInRight``, to the right
  ``eyeLookInLeft`` and ``eyeLookOutRight``; ``eye_pitch`` up is ``eyeLookUp*``, down
  ``eyeLookDown*``. Full weight at ``LOOK_FULL_DEG``, the app's own scale: its takes store
  an eye's rotation as 0.611 rad (35°) times its ``eyeLook*`` shape (docs/formats.md); the
  eyeball rotation itself goes to the eye rotation channels.
- ``jawOpen`` = ``jaw_open``, ``tongueOut`` = ``tongue_out``; lip sync's mouth channels
  already carry their ARKit names, and so do the expression shapes (squints, sneers,
  frowns, dimples, shrugs). ARKit has no shape for the tongue's tip moving sideways
  (``tongue_left``/``tongue_right``). Shapes paraface does not drive are 0.
- Rotations in degrees, the canonical signs: pitch + chin (or gaze) up, yaw + toward the
  character's own left, roll + tilt to the own left. Both eyes get the same rotation.

"Left" is the character's own left. ``mirror=True`` swaps Left and Right and negates yaw and
roll, for tools that mean the image's left.
"""

from __future__ import annotations

import numpy as np

from paraface.synthesis.model import Animation

BLENDSHAPES: tuple[str, ...] = (
    "eyeBlinkLeft",
    "eyeLookDownLeft",
    "eyeLookInLeft",
    "eyeLookOutLeft",
    "eyeLookUpLeft",
    "eyeSquintLeft",
    "eyeWideLeft",
    "eyeBlinkRight",
    "eyeLookDownRight",
    "eyeLookInRight",
    "eyeLookOutRight",
    "eyeLookUpRight",
    "eyeSquintRight",
    "eyeWideRight",
    "jawForward",
    "jawLeft",
    "jawRight",
    "jawOpen",
    "mouthClose",
    "mouthFunnel",
    "mouthPucker",
    "mouthLeft",
    "mouthRight",
    "mouthSmileLeft",
    "mouthSmileRight",
    "mouthFrownLeft",
    "mouthFrownRight",
    "mouthDimpleLeft",
    "mouthDimpleRight",
    "mouthStretchLeft",
    "mouthStretchRight",
    "mouthRollLower",
    "mouthRollUpper",
    "mouthShrugLower",
    "mouthShrugUpper",
    "mouthPressLeft",
    "mouthPressRight",
    "mouthLowerDownLeft",
    "mouthLowerDownRight",
    "mouthUpperUpLeft",
    "mouthUpperUpRight",
    "browDownLeft",
    "browDownRight",
    "browInnerUp",
    "browOuterUpLeft",
    "browOuterUpRight",
    "cheekPuff",
    "cheekSquintLeft",
    "cheekSquintRight",
    "noseSneerLeft",
    "noseSneerRight",
    "tongueOut",
)  # fmt: skip  (ARKit's own order, as in Live Link Face's packets)
ROTATIONS: tuple[str, ...] = (
    "HeadYaw", "HeadPitch", "HeadRoll", "LeftEyeYaw", "LeftEyePitch", "LeftEyeRoll",
    "RightEyeYaw", "RightEyePitch", "RightEyeRoll",
)  # fmt: skip
LOOK_FULL_DEG = 35.0


def arkit_curves(animation: Animation, *, mirror: bool = False) -> dict[str, np.ndarray]:
    """Every ARKit blend shape (0..1) and rotation (degrees), one value per frame."""
    ch = animation.channels
    zero = np.zeros_like(ch["head_pitch"])
    out = {name: zero for name in BLENDSHAPES}
    for side, own in (("Left", "left"), ("Right", "right")):
        out[f"eyeBlink{side}"] = ch[f"lid_close_{own}"]
        out[f"eyeWide{side}"] = ch[f"lid_wide_{own}"]
        out[f"browOuterUp{side}"] = ch[f"brow_raise_{own}"]
        out[f"browDown{side}"] = ch[f"brow_lower_{own}"]
        out[f"eyeLookUp{side}"] = np.clip(ch["eye_pitch"] / LOOK_FULL_DEG, 0.0, 1.0)
        out[f"eyeLookDown{side}"] = np.clip(-ch["eye_pitch"] / LOOK_FULL_DEG, 0.0, 1.0)
    to_left = np.clip(ch["eye_yaw"] / LOOK_FULL_DEG, 0.0, 1.0)
    to_right = np.clip(-ch["eye_yaw"] / LOOK_FULL_DEG, 0.0, 1.0)
    out["eyeLookOutLeft"], out["eyeLookInRight"] = to_left, to_left
    out["eyeLookInLeft"], out["eyeLookOutRight"] = to_right, to_right
    out["browInnerUp"] = np.minimum(
        0.5 * (ch["brow_raise_left"] + ch["brow_raise_right"]) + ch["brow_inner_raise"], 1.0
    )
    out["jawOpen"] = ch["jaw_open"]
    out["tongueOut"] = ch["tongue_out"]
    for name in BLENDSHAPES:
        if name in ch:  # the mouth and expression shapes, already named as ARKit names them
            out[name] = ch[name]
    out["HeadYaw"], out["HeadPitch"], out["HeadRoll"] = (
        ch["head_yaw"],
        ch["head_pitch"],
        ch["head_roll"],
    )
    for eye in ("LeftEye", "RightEye"):
        out[f"{eye}Yaw"], out[f"{eye}Pitch"], out[f"{eye}Roll"] = (
            ch["eye_yaw"],
            ch["eye_pitch"],
            zero,
        )
    return _mirrored(out) if mirror else out


def _mirrored(curves: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    swapped = {}
    for name, values in curves.items():
        other = name.replace("Left", "\0").replace("Right", "Left").replace("\0", "Right")
        swapped[other] = values
    for name in ("HeadYaw", "HeadRoll", "LeftEyeYaw", "RightEyeYaw"):
        swapped[name] = -swapped[name]
    return {name: swapped[name] for name in curves}
