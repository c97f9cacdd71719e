"""``fap``: MPEG-4 Facial Animation Parameters, the ``.fap`` text file that Greta and Xface
play.

The file: the header ``2.1 <name> <fps> <frames>`` on the first line, then per frame a mask
line of 68 integers (1 = the FAP is given) and a value line: the frame index (from 0) and,
in FAP order, one integer per masked FAP. The mask is the same on every frame. No comment
lines: Greta discards the first line unread and takes every later one as half of a
mask/value pair, so a ``#`` line anywhere loses the whole file (read in Greta's
AnimationParametersFrameParser, 2026-12-19); Xface skips ``#`` lines only before the header. Written
at :data:`FPS` (Greta plays at its own fixed rate, 25 fps, whatever the header says),
resampled from the schedule.

Units: angles in 1e-5 rad; displacements in FAPU, a neutral-face distance / 1024: IRISD
(iris diameter) for the lids, ENS (eye-nose separation) for the brows, cheeks and nose, ES
(eye separation) for the brow squeeze, MNS (mouth-nose separation) for the jaw, the chin and
the lip corners' rise, MW (mouth width) for their stretch. "l"/"r" is the character's own
left and right. The scale of a full (1.0) activation is in :data:`FULL`; directions are
MPEG-4's (down, left, up, ... positive as in the FAP table):

- 3 open_jaw (MNS, down): ``jaw_open``;
- 6/7 stretch_l/r_cornerlip and 53/54 the outer lip's (MW, outward): ``mouthSmile``,
  ``mouthStretch`` and ``mouthDimple``; 12/13 raise_l/r_cornerlip and 59/60 the outer lip's
  (MNS, up): ``mouthSmile`` minus ``mouthFrown``;
- 18 depress_chin (MNS, up: the chin boss pushed up): ``mouthShrugLower``;
- 19/20 close_t_l/r_eyelid (IRISD, down): ``lid_close`` x the upper lid's share of a closed eye
  (the neutral lids touch the iris, so the two lids together travel one IRISD), minus
  ``lid_wide`` x the wide-open lift; 21/22 close_b_l/r_eyelid (IRISD, up): the lower lid's
  share, plus ``eyeSquint``;
- 23/24 yaw_l/r_eyeball (left): ``eye_yaw``; 25/26 pitch_l/r_eyeball (down): ``-eye_pitch``;
- 31-36 raise_l/r_i/m/o_eyebrow (ENS, up): ``brow_raise`` minus ``brow_lower`` weighted per
  part (the corrugator pulls the inner brow down most, the outer not at all), plus
  ``brow_inner_raise`` on the inner part (half on the middle); 37/38 squeeze_l/r_eyebrow
  (ES, toward the nose): ``brow_lower``;
- 41/42 lift_l/r_cheek (ENS, up): ``cheekSquint``;
- 48 head_pitch (down): ``-head_pitch``; 49 head_yaw (left): ``head_yaw``;
  50 head_roll (right): ``-head_roll``;
- 61/62 stretch_l/r_nose (ENS, outward) and 63 raise_nose (ENS, up): ``noseSneer``.

An emotion goes out as the low-level FAPs of its shapes, not as FAP 2 (expression): FAP 2
takes six values (two expressions, their intensities, two flags), which Greta's reader,
reading one integer per FAP, would misread, and Xface skips every low-level FAP of a frame
that has FAP 2, so the blinks, gaze, jaw and brows would stop for as long as an emotion
shows (docs/formats.md).
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from paraface.export.model import ExportOptions, Outputs
from paraface.performance import Performance

FPS = 25.0
N_FAPS = 68
VERSION = "2.1"
FAPU_STEPS = 1024  # one FAPU is the neutral-face distance / 1024
ANGLE_UNIT_RAD = 1e-5
FULL = {  # a full activation in its FAPU distance (the choice of scale; MPEG-4 sets none)
    "jaw_MNS": 1.5,  # jaw_open = 1 drops the jaw one and a half mouth-nose separations
    "upper_lid_IRISD": 0.9,  # a closed eye: the upper lid travels 0.9 IRISD ...
    "lower_lid_IRISD": 0.1,  # ... and the lower lid 0.1, together one iris diameter
    "lid_wide_IRISD": 0.2,  # lid_wide = 1 lifts the upper lid a fifth of the iris
    "squint_IRISD": 0.15,  # eyeSquint = 1 pushes the lower lid up 0.15 IRISD
    "brow_raise_ENS": 0.4,  # brow_raise = 1 lifts each part of the brow 0.4 ENS
    "brow_squeeze_ES": 0.1,  # brow_lower = 1 pulls each brow 0.1 ES toward the nose
    "smile_raise_MNS": 0.3,  # mouthSmile = 1 lifts each lip corner 0.3 MNS ...
    "smile_stretch_MW": 0.1,  # ... and pulls it out 0.1 MW
    "stretch_MW": 0.12,  # mouthStretch = 1 pulls the corner out 0.12 MW
    "dimple_MW": 0.04,  # mouthDimple = 1 draws the corner back and out 0.04 MW
    "frown_MNS": 0.2,  # mouthFrown = 1 pulls the corner down 0.2 MNS
    "chin_MNS": 0.2,  # mouthShrugLower = 1 pushes the chin boss up 0.2 MNS
    "cheek_ENS": 0.15,  # cheekSquint = 1 lifts the cheek 0.15 ENS
    "nose_stretch_ENS": 0.05,  # noseSneer = 1 widens each nostril 0.05 ENS ...
    "nose_raise_ENS": 0.1,  # ... and lifts the nose 0.1 ENS (the mean of both sides)
}
BROW_LOWER_ENS = {"i": 0.3, "m": 0.2, "o": 0.0}  # brow_lower = 1 lowers inner, middle, outer
INNER_RAISE_SHARE = {"i": 1.0, "m": 0.5, "o": 0.0}  # brow_inner_raise (AU1) per brow part
SIDES = (("left", "Left"), ("right", "Right"))  # paraface's suffix and ARKit's


def _fapu(activation: np.ndarray, distance: float) -> np.ndarray:
    return activation * distance * FAPU_STEPS


def _eyes(channels: dict[str, np.ndarray]) -> dict[int, np.ndarray]:
    """Lids, eyeballs and brows, FAPs 19-38."""
    to_angle = np.pi / 180.0 / ANGLE_UNIT_RAD
    faps = {}
    for i, (side, arkit) in enumerate(SIDES):
        close, wide = channels[f"lid_close_{side}"], channels[f"lid_wide_{side}"]
        raise_, lower = channels[f"brow_raise_{side}"], channels[f"brow_lower_{side}"]
        inner = channels["brow_inner_raise"]
        faps[19 + i] = _fapu(close, FULL["upper_lid_IRISD"]) - _fapu(wide, FULL["lid_wide_IRISD"])
        faps[21 + i] = _fapu(close, FULL["lower_lid_IRISD"]) + _fapu(
            channels[f"eyeSquint{arkit}"], FULL["squint_IRISD"]
        )
        faps[23 + i] = channels["eye_yaw"] * to_angle
        faps[25 + i] = -channels["eye_pitch"] * to_angle
        for j, part in enumerate(("i", "m", "o")):
            up = raise_ + INNER_RAISE_SHARE[part] * inner
            faps[31 + 2 * j + i] = _fapu(up, FULL["brow_raise_ENS"]) - _fapu(
                lower, BROW_LOWER_ENS[part]
            )
        faps[37 + i] = _fapu(lower, FULL["brow_squeeze_ES"])
    return faps


def _mouth(channels: dict[str, np.ndarray]) -> dict[int, np.ndarray]:
    """The jaw, the lip corners (inner and outer contour alike) and the chin."""
    faps = {3: _fapu(channels["jaw_open"], FULL["jaw_MNS"])}
    for i, (_, arkit) in enumerate(SIDES):
        smile = channels[f"mouthSmile{arkit}"]
        out = (
            _fapu(smile, FULL["smile_stretch_MW"])
            + _fapu(channels[f"mouthStretch{arkit}"], FULL["stretch_MW"])
            + _fapu(channels[f"mouthDimple{arkit}"], FULL["dimple_MW"])
        )
        up = _fapu(smile, FULL["smile_raise_MNS"]) - _fapu(
            channels[f"mouthFrown{arkit}"], FULL["frown_MNS"]
        )
        faps[6 + i], faps[53 + i] = out, out
        faps[12 + i], faps[59 + i] = up, up
    faps[18] = _fapu(channels["mouthShrugLower"], FULL["chin_MNS"])
    return faps


def _cheeks_and_nose(channels: dict[str, np.ndarray]) -> dict[int, np.ndarray]:
    faps = {}
    for i, (_, arkit) in enumerate(SIDES):
        faps[41 + i] = _fapu(channels[f"cheekSquint{arkit}"], FULL["cheek_ENS"])
        faps[61 + i] = _fapu(channels[f"noseSneer{arkit}"], FULL["nose_stretch_ENS"])
    sneer = 0.5 * (channels["noseSneerLeft"] + channels["noseSneerRight"])
    faps[63] = _fapu(sneer, FULL["nose_raise_ENS"])
    return faps


def fap_values(channels: dict[str, np.ndarray]) -> dict[int, np.ndarray]:
    """Low-level FAP number -> float values per frame, in FAP units, for every one written."""
    to_angle = np.pi / 180.0 / ANGLE_UNIT_RAD
    faps = {**_mouth(channels), **_eyes(channels), **_cheeks_and_nose(channels)}
    faps[48] = -channels["head_pitch"] * to_angle
    faps[49] = channels["head_yaw"] * to_angle
    faps[50] = -channels["head_roll"] * to_angle
    return dict(sorted(faps.items()))


def _name(performance: Performance, options: ExportOptions) -> str:
    stem = Path(options.recording(performance)).stem
    # one token (Xface reads the name with >>) that fits Xface's 255-byte buffer
    return re.sub(r"\s+", "_", stem).encode()[:200].decode(errors="ignore") or "paraface"


def export_fap(performance: Performance, options: ExportOptions) -> Outputs:
    animation = performance.at_fps(FPS)
    columns = fap_values(animation.channels)
    values = np.rint(np.column_stack(list(columns.values()))).astype(np.int64)
    mask = " ".join("1" if n in columns else "0" for n in range(1, N_FAPS + 1))
    lines = [f"{VERSION} {_name(performance, options)} {FPS:g} {values.shape[0]}"]
    for i, row in enumerate(values.tolist()):
        lines.append(mask)
        lines.append(" ".join(map(str, (i, *row))))
    return {"fap": "\n".join(lines) + "\n"}
