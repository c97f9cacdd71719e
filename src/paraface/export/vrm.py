"""The VRM expression presets a standard VRM avatar understands, from paraface's ARKit values:
the five mouth vowels, the blinks and the four looks (VRM 0.x: ``A I U E O``, ``Blink``,
``Blink_L``, ``Blink_R``, ``LookUp`` ...; VRM 1.0: ``aa ih ou ee oh``, ``blink``,
``blinkLeft``, ``blinkRight``, ``lookUp`` ...). An ARKit ("perfect sync") avatar reads the
52 ARKit names instead; a plain VRM avatar ignores those and needs these.

The mouth is a blend of the vowels by what the lips and jaw do (chosen: VRM gives each vowel
one shape, the ARKit channels describe a mouth): open and unrounded is A, open and rounded
O, rounded and nearly closed U, spread and nearly closed I, spread and half open E; the five
sum to at most the jaw's opening, so a closed mouth shows none. Left is the avatar's own
left (VRM's ``Blink_L`` closes its own left eye); the looks reach 1 where ARKit's eyeLook
shapes do.
"""

from __future__ import annotations

from collections.abc import Mapping

from paraface.export.arkit import LOOK_FULL_DEG  # as ARKit's eyeLook shapes

VRM0 = {
    "aa": "A", "ih": "I", "ou": "U", "ee": "E", "oh": "O",
    "blink": "Blink", "blinkLeft": "Blink_L", "blinkRight": "Blink_R",
    "lookUp": "LookUp", "lookDown": "LookDown", "lookLeft": "LookLeft", "lookRight": "LookRight",
}  # fmt: skip
VRM_VERSIONS = ("vrm0", "vrm1")


def vrm_expressions(values: Mapping[str, float], version: str) -> dict[str, float]:
    """The presets' weights (0..1) for one frame of ARKit values (blend shapes 0..1, eye
    rotations in degrees), named as ``version`` ("vrm0" or "vrm1") names them."""
    jaw = values["jawOpen"]
    rounded = max(values["mouthFunnel"], values["mouthPucker"])
    spread = 0.5 * (values["mouthStretchLeft"] + values["mouthStretchRight"])
    spread = max(spread, 0.5 * (values["mouthSmileLeft"] + values["mouthSmileRight"]))
    closed = 1.0 - min(1.0, 2.0 * jaw)  # how nearly shut the jaw is (0 from half open)
    mouth = {  # in VRM's order: A I U E O
        "aa": jaw * (1.0 - rounded) * (1.0 - spread),
        "ih": spread * closed,
        "ou": rounded * closed,
        "ee": spread * (1.0 - closed) * (1.0 - rounded),
        "oh": jaw * rounded,
    }
    total = sum(mouth.values())
    limit = min(1.0, jaw + rounded * closed + spread * closed)
    if total > limit > 0:
        mouth = {k: v * limit / total for k, v in mouth.items()}
    left, right = values["eyeBlinkLeft"], values["eyeBlinkRight"]
    pitch = 0.5 * (values["LeftEyePitch"] + values["RightEyePitch"])
    yaw = 0.5 * (values["LeftEyeYaw"] + values["RightEyeYaw"])
    looks = {
        "lookUp": _share(pitch),
        "lookDown": _share(-pitch),
        "lookLeft": _share(yaw),  # + yaw: toward the own left
        "lookRight": _share(-yaw),
    }
    both = min(left, right)
    out = {**mouth, "blink": both, "blinkLeft": left - both, "blinkRight": right - both, **looks}
    out = {k: float(min(max(v, 0.0), 1.0)) + 0.0 for k, v in out.items()}
    return {VRM0[k]: v for k, v in out.items()} if version == "vrm0" else out


def _share(degrees: float) -> float:
    return min(max(degrees / LOOK_FULL_DEG, 0.0), 1.0)
