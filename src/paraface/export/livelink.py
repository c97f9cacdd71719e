"""``livelink``: the Live Link Face CSV that Unreal's LiveLinkFaceImporter reads,
``<stem>.livelink.csv`` (docs/formats.md).

The importer checks that column 0 is ``Timecode`` and column 1 ``BlendShapeCount``, reads
every other column by name, and drops a row whose field count differs from the header's.
It has no frame-rate field: it assumes 60 fps when any frame number in the timecodes
exceeds 30, else 30. So the file is written at 30 fps when the animation's rate is at most
30 and at 60 fps otherwise (resampled from the schedule when the rate differs), except that
a take too short for frame number 31 to occur at 60 fps is written at 30 fps, the rate the
importer would assume for it.

Values come from :func:`paraface.export.arkit.arkit_curves`: blend shapes 0..1 with 4
decimals; rotations in radians with 5 decimals (0.0006 deg) and the app's signs, as its own
takes store them (docs/formats.md gives the evidence).
Timecodes start at 00:00:00:00.000 and advance one frame per row.
"""

from __future__ import annotations

import numpy as np

from paraface.export.arkit import BLENDSHAPES, ROTATIONS, arkit_curves
from paraface.export.model import ExportOptions, Outputs
from paraface.performance import Performance
from paraface.synthesis.model import n_frames


def _csv_order(names: tuple[str, ...]) -> tuple[str, ...]:
    """The app's CSV order (docs/formats.md): ARKit's, with names capitalised, except that
    JawRight comes before JawLeft and MouthRight before MouthLeft."""
    columns = [name[0].upper() + name[1:] for name in names]
    for left in ("JawLeft", "MouthLeft"):
        k = columns.index(left)
        columns[k], columns[k + 1] = columns[k + 1], columns[k]
    return tuple(columns)


COLUMNS: tuple[str, ...] = _csv_order(BLENDSHAPES + ROTATIONS)
HEADER = ",".join(("Timecode", "BlendShapeCount", *COLUMNS))
ARKIT_NAME = {name[0].upper() + name[1:]: name for name in BLENDSHAPES} | {n: n for n in ROTATIONS}
N_SHAPES = 52  # the first 52 columns are blend shapes, the last 9 rotations
SHAPE_DIGITS = 4
ROTATION_DIGITS = 5
DEG_PER_UNIT = float(np.degrees(1.0))  # the rotation columns are radians
# The app's signs against paraface's channels (docs/formats.md), the same for the head and
# both eyes: pitch + down and yaw + toward the own right (the eyes' read off real takes, the
# head's from Unreal's ARKit face conversion, which shares the frame); roll + to the own
# left, as paraface's. The Blender importer carries the same table.
APP_SIGNS: dict[str, float] = {"Yaw": -1.0, "Pitch": -1.0, "Roll": 1.0}


def app_rotation(name: str) -> float:
    """The factor from paraface's degrees to the app's value of rotation column ``name``
    (``HeadYaw`` ... ``RightEyeRoll``)."""
    (sign,) = [sign for axis, sign in APP_SIGNS.items() if name.endswith(axis)]
    return sign / DEG_PER_UNIT


RATES = (30, 60)
MIN_60FPS_FRAMES = 32  # frame number 31 (> 30) must occur for the importer to read 60 fps


def csv_rate(fps: float, duration_s: float) -> int:
    """The rate the file is written at: 30 or 60, the two the importer can tell apart."""
    if fps <= RATES[0] or n_frames(duration_s, RATES[1]) < MIN_60FPS_FRAMES:
        return RATES[0]
    return RATES[1]


def timecodes(n: int, rate: int) -> list[str]:
    """``hh:mm:ss:ff.fff`` of frames 0 .. n-1 at ``rate`` frames per second."""
    seconds, frame = np.divmod(np.arange(n), rate)
    hours, rest = np.divmod(seconds, 3600)
    minutes, secs = np.divmod(rest, 60)
    return [
        f"{h:02d}:{m:02d}:{s:02d}:{f:02d}.000"
        for h, m, s, f in zip(
            hours.tolist(), minutes.tolist(), secs.tolist(), frame.tolist(), strict=True
        )
    ]


def livelink_csv(performance: Performance, *, mirror: bool = False) -> str:
    """The whole CSV text: the header and one row per frame."""
    rate = csv_rate(performance.animation.fps, performance.analysis.duration_s)
    curves = arkit_curves(performance.at_fps(float(rate)), mirror=mirror)
    values = np.column_stack([curves[ARKIT_NAME[column]] for column in COLUMNS])
    values[:, N_SHAPES:] *= [app_rotation(column) for column in COLUMNS[N_SHAPES:]]
    values[:, :N_SHAPES] = np.round(values[:, :N_SHAPES], SHAPE_DIGITS)
    values[:, N_SHAPES:] = np.round(values[:, N_SHAPES:], ROTATION_DIGITS)
    values += 0.0  # no "-0.0000"
    row = ",".join(
        ["%s", str(len(COLUMNS))]
        + [f"%.{SHAPE_DIGITS}f"] * N_SHAPES
        + [f"%.{ROTATION_DIGITS}f"] * (len(COLUMNS) - N_SHAPES)
    )
    lines = [
        row % (code, *frame)
        for code, frame in zip(timecodes(len(values), rate), values.tolist(), strict=True)
    ]
    return "\n".join([HEADER, *lines]) + "\n"


def export_livelink(performance: Performance, options: ExportOptions) -> Outputs:
    return {"livelink.csv": livelink_csv(performance, mirror=options.mirror)}
