"""Import a Live Link Face CSV (such as paraface's ``<stem>.livelink.csv``) into Blender.

A standalone Blender script (it needs ``bpy``; paraface never imports it). It keys
- every shape key of the mesh whose name is an ARKit blend shape (``eyeBlinkLeft``; the
  CSV's ``EyeBlinkLeft`` matches regardless of case), with one linear key per CSV row;
- the head and eye rotations onto a pose bone, else an object, named ``Head``, ``LeftEye``
  and ``RightEye``, if there is one, on top of the pose it has when you import.

The CSV is read as Unreal's LiveLinkFaceImporter reads it: ``Timecode`` (hh:mm:ss:ff.fff)
and ``BlendShapeCount`` first, other columns by name, 60 fps if any frame number exceeds
30, else 30. The scene takes the file's rate and its frame range the take's, so the rows land
on whole frames (``--keep-scene-fps`` keys at the scene's own rate instead: key frames are
``start + seconds * scene fps``).
Rotations are radians in the file. The character faces -Y with Z up (Blender's front
view): pitch + turns the chin up, yaw + toward the character's own left, roll + tilts the
head to its own left; bones get the same rotation expressed in their rest frames.

Run::

    blender face.blend --background --python import_livelink.py -- take.livelink.csv \\
        [--object Face] [--start-frame 1] [--keep-scene-fps] [--save out.blend]

Keys go through ``keyframe_insert`` (which makes the action in every Blender version) and
the F-curves are then filled in one call each: in Blender 4.4 and later through the
action slot's channelbag, before that through ``Action.fcurves``.
"""

from __future__ import annotations

import argparse
import math
import sys
from dataclasses import dataclass
from pathlib import Path

import bpy
from mathutils import Euler, Matrix, Quaternion

ROTATION_TARGETS = ("Head", "LeftEye", "RightEye")
AXES = ("Yaw", "Pitch", "Roll")
DEG_PER_UNIT = math.degrees(1.0)  # radians in the file (paraface.export.livelink's scale)
# the app's signs, as paraface.export.livelink.APP_SIGNS (this script runs inside Blender,
# without paraface): yaw + to the own right and pitch + down; roll + to the own left
APP_SIGNS = {"Yaw": -1.0, "Pitch": -1.0, "Roll": 1.0}


class LiveLinkError(Exception):
    """A file or scene the import cannot use; printed as one line."""


@dataclass(frozen=True)
class Take:
    rate: int  # frames per second, as the importer infers it
    times_s: list[float]  # of each row, from the first row
    columns: dict[str, list[float]]  # by CSV name


def read_take(path: Path) -> Take:
    """The CSV as LiveLinkFaceImporter reads it."""
    lines = [line for line in path.read_text(encoding="utf-8").splitlines() if line]
    if len(lines) < 2:
        raise LiveLinkError(f"{path}: no data rows")
    keys = lines[0].split(",")
    # the app itself writes "BlendshapeCount"; Unreal compares names without case
    if [key.lower() for key in keys[:2]] != ["timecode", "blendshapecount"]:
        raise LiveLinkError(f"{path}: the first columns must be Timecode,BlendShapeCount")
    rows = [line.split(",") for line in lines[1:]]
    stamps = []
    for number, row in enumerate(rows, 2):
        fields = row[0].split(":")
        if len(row) != len(keys) or len(fields) != 4:
            raise LiveLinkError(f"{path}: line {number} does not match the header")
        hours, minutes, seconds, frame = fields
        stamps.append((int(hours) * 3600 + int(minutes) * 60 + int(seconds), float(frame)))
    rate = 60 if any(frame > 30 for _, frame in stamps) else 30
    times = [whole + frame / rate for whole, frame in stamps]
    columns = {key: [float(row[i]) for row in rows] for i, key in enumerate(keys) if i >= 2}
    return Take(rate, [t - times[0] for t in times], columns)


def _fcurves(id_data: bpy.types.ID):
    """The F-curves of the action assigned to ``id_data`` (its slot's, in Blender 4.4+)."""
    animation = id_data.animation_data
    if hasattr(animation, "action_slot"):  # slotted actions: Blender 4.4 and later
        from bpy_extras.anim_utils import action_get_channelbag_for_slot

        return action_get_channelbag_for_slot(animation.action, animation.action_slot).fcurves
    return animation.action.fcurves


def key_curve(id_data, data_path: str, index: int | None, frames: list[float], values) -> None:
    """Replace the F-curve ``id_data.data_path[index]`` (``index`` None for a single value)
    by linear keys (frame, value)."""
    id_data.keyframe_insert(data_path, index=-1 if index is None else index, frame=frames[0])
    curve = _fcurves(id_data).find(data_path, index=index or 0)
    points = curve.keyframe_points
    points.clear()
    points.add(len(frames))
    points.foreach_set("co", [x for pair in zip(frames, values, strict=True) for x in pair])
    linear = points[0].bl_rna.properties["interpolation"].enum_items["LINEAR"].value
    points.foreach_set("interpolation", [linear] * len(frames))
    curve.update()


def head_rotation(yaw_deg: float, pitch_deg: float, roll_deg: float) -> Matrix:
    """Rotation in the character's space (faces -Y, Z up): roll, then pitch, then yaw."""
    return Euler(
        (math.radians(-pitch_deg), math.radians(roll_deg), math.radians(yaw_deg)), "YXZ"
    ).to_matrix()


def _rotation_target(name: str, mesh: bpy.types.Object):
    """(ID to key, data-path prefix, the bone's rest frame or None) for ``name``, if any."""
    armature = mesh.find_armature()
    candidates = [armature] if armature else []
    candidates += [o for o in bpy.context.scene.objects if o.type == "ARMATURE"]
    for candidate in candidates:
        bone = candidate.pose.bones.get(name)
        if bone is not None:
            rest = bone.bone.matrix_local.to_3x3().normalized()
            return candidate, f'pose.bones["{bone.name}"].', rest
    target = bpy.context.scene.objects.get(name)
    return (target, "", None) if target is not None else None


def key_rotation(target, take: Take, name: str, frames: list[float]) -> None:
    owner, prefix, rest = target
    holder = owner.path_resolve(prefix[:-1]) if prefix else owner
    mode = holder.rotation_mode
    if mode == "AXIS_ANGLE":
        raise LiveLinkError(f"{name}: set its rotation mode to quaternion or Euler")
    base = (
        holder.rotation_quaternion.to_matrix()
        if mode == "QUATERNION"
        else holder.rotation_euler.to_matrix()
    )
    zeros = [0.0] * len(frames)
    angles = zip(*(take.columns.get(f"{name}{axis}", zeros) for axis in AXES), strict=True)
    channels: list[list[float]] = []
    previous: Quaternion | Euler | None = None
    for row in angles:
        yaw, pitch, roll = (v * DEG_PER_UNIT * APP_SIGNS[a] for v, a in zip(row, AXES, strict=True))
        turn = head_rotation(yaw, pitch, roll)
        if rest is not None:
            turn = rest.inverted() @ turn @ rest
        pose = turn @ base
        if mode == "QUATERNION":
            value = pose.to_quaternion()
            if previous is not None:
                value.make_compatible(previous)
        else:
            value = pose.to_euler(mode, previous) if previous is not None else pose.to_euler(mode)
        previous = value
        channels.append(list(value))
    path = prefix + ("rotation_quaternion" if mode == "QUATERNION" else "rotation_euler")
    for index, values in enumerate(zip(*channels, strict=True)):
        key_curve(owner, path, index, frames, values)


def import_livelink(
    path: Path, *, mesh_name: str | None = None, start_frame: float = 1.0, set_fps: bool = True
) -> str:
    """Key the take onto the mesh (the active object unless named); returns what was keyed."""
    take = read_take(path)
    scene = bpy.context.scene
    mesh = bpy.data.objects.get(mesh_name) if mesh_name else bpy.context.active_object
    if mesh is None or mesh.type != "MESH" or mesh.data.shape_keys is None:
        raise LiveLinkError(f"{mesh_name or 'the active object'}: not a mesh with shape keys")
    if set_fps:
        scene.render.fps, scene.render.fps_base = take.rate, 1.0
    fps = scene.render.fps / scene.render.fps_base
    frames = [start_frame + t * fps for t in take.times_s]
    scene.frame_start, scene.frame_end = round(frames[0]), round(frames[-1])
    key = mesh.data.shape_keys
    by_name = {column.lower(): column for column in take.columns}
    shapes = 0
    for block in key.key_blocks[1:]:
        column = by_name.get(block.name.lower())
        if column is not None:
            key_curve(key, f'key_blocks["{block.name}"].value', None, frames, take.columns[column])
            shapes += 1
    if not shapes:
        raise LiveLinkError(f"{mesh.name}: no shape key is named by a column of {path.name}")
    rotations = []
    for name in ROTATION_TARGETS:
        target = _rotation_target(name, mesh)
        if target is not None:
            key_rotation(target, take, name, frames)
            rotations.append(f"{name} ({'bone' if target[2] is not None else 'object'})")
    return (
        f"{len(frames)} rows at {take.rate} fps onto {shapes} shape keys of {mesh.name}"
        f" and the rotations of {', '.join(rotations) or 'nothing'}"
    )


def main(argv: list[str]) -> None:
    parser = argparse.ArgumentParser(prog="import_livelink.py", description=__doc__.split("\n")[0])
    parser.add_argument("csv", type=Path)
    parser.add_argument("--object", help="the mesh with ARKit shape keys (default: active)")
    parser.add_argument("--start-frame", type=float, default=1.0)
    parser.add_argument(
        "--keep-scene-fps",
        action="store_true",
        help="key at the scene's rate (default: the scene takes the file's rate)",
    )
    parser.add_argument("--save", type=Path, help="save the .blend here afterwards")
    args = parser.parse_args(argv)
    try:
        summary = import_livelink(
            args.csv,
            mesh_name=args.object,
            start_frame=args.start_frame,
            set_fps=not args.keep_scene_fps,
        )
    except (LiveLinkError, OSError, ValueError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        sys.exit(2)
    print(f"import_livelink: keyed {summary}")
    if args.save:
        bpy.ops.wm.save_as_mainfile(filepath=str(args.save.resolve()))


if __name__ == "__main__":
    main(sys.argv[sys.argv.index("--") + 1 :] if "--" in sys.argv else [])
