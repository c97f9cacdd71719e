"""Readers for captured performances: OpenFace 2.x CSV, Live Link Face CSV and paraface's
ARKit JSON, each into a :class:`Motion` (docs/formats.md has the layouts).

Mapping, the same in spirit for every format:

- lid closure: the mean of ``eyeBlinkLeft``/``Right``; OpenFace: ``AU45_r / 5`` (the
  intensity, which keeps a blink's depth and shape), else ``AU45_c`` (presence, 0/1).
- brow raise: the mean of ``browInnerUp`` and of the two ``browOuterUp``; OpenFace:
  ``(AU01_r + AU02_r) / 2 / 5`` (inner and outer frontalis).
- head (pitch, yaw, roll) and gaze (yaw, pitch) in degrees and paraface's signs (+ up,
  + to the own left): OpenFace ``pose_Rx/Ry/Rz`` and ``gaze_angle_x/y`` less the head's
  turn (radians, camera axes; the eye in the head); Live Link
  ``HeadPitch/Yaw/Roll`` and the mean of both eyes' yaw and pitch, stored as radians with
  the app's signs (yaw + to the own right, pitch + down:
  ``paraface.export.livelink.APP_SIGNS``); ARKit JSON ``rotations_deg``, paraface's own.

Frame 0 is taken to be the start of the audio.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from paraface.errors import InputError
from paraface.evaluate.motion import Motion
from paraface.export.arkit_json import FORMAT as ARKIT_FORMAT
from paraface.export.livelink import app_rotation

OPENFACE_SEPARATOR = ", "


def read_capture(path: str | Path) -> Motion:
    """Read any supported capture, chosen by its content; :class:`InputError` if it cannot."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8-sig")
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(path, f"cannot read the capture: {exc}") from None
    head = text.lstrip()[:1]
    try:
        if head == "{":
            return _arkit_json(text, path.name)
        first = text.splitlines()[0] if text else ""
        if first.startswith("Timecode,"):
            return _live_link(text, path.name)
        if "pose_Rx" in first:
            return _openface(text, path.name)
    except (KeyError, ValueError, TypeError, IndexError) as exc:
        raise InputError(path, f"not a readable capture: {_why(exc)}") from None
    raise InputError(path, "not an OpenFace CSV, a Live Link Face CSV or a paraface ARKit JSON")


def _why(exc: Exception) -> str:
    return f"missing {exc}" if isinstance(exc, KeyError) else str(exc)


def _table(text: str, separator: str) -> tuple[list[str], list[list[str]]]:
    lines = [line for line in text.splitlines() if line.strip()]
    if len(lines) < 2:
        raise ValueError("no frames")
    header = [name.strip() for name in lines[0].split(separator)]
    rows = [line.split(separator) for line in lines[1:]]
    for number, row in enumerate(rows, start=2):
        if len(row) != len(header):
            raise ValueError(f"line {number} has {len(row)} fields, the header {len(header)}")
    return header, rows


def _columns(header: list[str], rows: list[list[str]], names: list[str]) -> dict[str, np.ndarray]:
    """The named columns, found whatever their case (takes of the Live Link Face app say
    ``BlendshapeCount`` where others say ``BlendShapeCount``); other columns are ignored."""
    index = {name.lower(): i for i, name in enumerate(header)}
    missing = [n for n in names if n.lower() not in index]
    if missing:
        raise ValueError(f"missing column(s) {', '.join(missing)}")
    return {n: np.array([float(r[index[n.lower()]]) for r in rows]) for n in names}


def _check_fps(fps: float) -> float:
    if not np.isfinite(fps) or fps <= 0:
        raise ValueError(f"frame rate {fps!r} is not positive")
    return float(fps)


def _openface(text: str, name: str) -> Motion:
    header, rows = _table(text, OPENFACE_SEPARATOR)
    wanted = ["timestamp", "pose_Rx", "pose_Ry", "pose_Rz", "gaze_angle_x", "gaze_angle_y"]
    names = {name.strip().lower() for name in header}
    wanted += ["AU01_r", "AU02_r", "AU45_r" if "au45_r" in names else "AU45_c"]
    c = _columns(header, rows, wanted)
    steps = np.diff(c["timestamp"])
    if steps.size == 0 or np.any(steps <= 0):
        raise ValueError("timestamps do not increase")
    blink = c["AU45_r"] / 5.0 if "AU45_r" in c else c["AU45_c"]
    # OpenFace's camera axes: Rx grows as the chin drops, Ry as the head turns to its own
    # right, Rz as it tilts to its own left. Its gaze angles are the eyes' direction seen
    # from the camera, the head's turn in them: taken off, the eye in the head remains, as
    # paraface's gaze channels and the other readers give it.
    head = np.column_stack([-c["pose_Rx"], -c["pose_Ry"], c["pose_Rz"]])
    gaze = np.column_stack([c["gaze_angle_x"] + c["pose_Ry"], c["pose_Rx"] - c["gaze_angle_y"]])
    return Motion(
        source=name,
        fps=_check_fps(steps.size / float(c["timestamp"][-1] - c["timestamp"][0])),
        head_deg=np.degrees(head),
        gaze_deg=np.degrees(gaze),
        blink=blink,
        brow=(c["AU01_r"] + c["AU02_r"]) / 10.0,
    )


def _timecode_fields(timecodes: list[str]) -> np.ndarray:
    fields = []
    for tc in timecodes:
        parts = tc.strip().split(":")
        if len(parts) != 4:  # hh:mm:ss:ff, the frame with or without its fraction (.fff)
            raise ValueError(f"timecode {tc!r} is not hh:mm:ss:ff or hh:mm:ss:ff.fff")
        fields.append([float(p) for p in parts])
    return np.array(fields)


def _live_link(text: str, name: str) -> Motion:
    header, rows = _table(text, ",")
    if [h.lower() for h in header[:2]] != ["timecode", "blendshapecount"]:
        raise ValueError("columns 0 and 1 must be Timecode and BlendShapeCount")
    rotations = ["HeadPitch", "HeadYaw", "HeadRoll", "LeftEyeYaw", "RightEyeYaw"]
    rotations += ["LeftEyePitch", "RightEyePitch"]
    shapes = ["EyeBlinkLeft", "EyeBlinkRight", "BrowInnerUp", "BrowOuterUpLeft"]
    shapes += ["BrowOuterUpRight"]
    c = _columns(header[1:], [r[1:] for r in rows], rotations + shapes)
    tc = _timecode_fields([r[0] for r in rows])
    fps = 60.0 if np.any(tc[:, 3] > 30) else 30.0  # the importer's own rule
    deg = {k: c[k] / app_rotation(k) for k in rotations}
    return Motion(
        source=name,
        fps=fps,
        head_deg=np.column_stack([deg["HeadPitch"], deg["HeadYaw"], deg["HeadRoll"]]),
        gaze_deg=np.column_stack(
            [
                0.5 * (deg["LeftEyeYaw"] + deg["RightEyeYaw"]),
                0.5 * (deg["LeftEyePitch"] + deg["RightEyePitch"]),
            ]
        ),
        blink=0.5 * (c["EyeBlinkLeft"] + c["EyeBlinkRight"]),
        brow=_brow(c["BrowInnerUp"], c["BrowOuterUpLeft"], c["BrowOuterUpRight"]),
    )


def _brow(inner: np.ndarray, outer_left: np.ndarray, outer_right: np.ndarray) -> np.ndarray:
    return 0.5 * (inner + 0.5 * (outer_left + outer_right))


def _arkit_json(text: str, name: str) -> Motion:
    doc = json.loads(text)
    if doc.get("format") != ARKIT_FORMAT:
        raise ValueError(f"format is {doc.get('format')!r}, not {ARKIT_FORMAT!r}")
    shapes, rot = doc["blendShapes"], doc["rotations_deg"]

    def curve(group: dict, key: str) -> np.ndarray:
        values = np.asarray(group[key], dtype=float)
        if values.shape != (int(doc["frames"]),):
            raise ValueError(f"{key} has {values.size} values, frames is {doc['frames']}")
        return values

    return Motion(
        source=name,
        fps=_check_fps(float(doc["fps"])),
        head_deg=np.column_stack([curve(rot, k) for k in ("HeadPitch", "HeadYaw", "HeadRoll")]),
        gaze_deg=np.column_stack(
            [
                0.5 * (curve(rot, "LeftEyeYaw") + curve(rot, "RightEyeYaw")),
                0.5 * (curve(rot, "LeftEyePitch") + curve(rot, "RightEyePitch")),
            ]
        ),
        blink=0.5 * (curve(shapes, "eyeBlinkLeft") + curve(shapes, "eyeBlinkRight")),
        brow=_brow(
            curve(shapes, "browInnerUp"),
            curve(shapes, "browOuterUpLeft"),
            curve(shapes, "browOuterUpRight"),
        ),
    )
