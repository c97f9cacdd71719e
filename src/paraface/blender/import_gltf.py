"""Import a paraface .glb into Blender with the scene at the take's frame rate and length.

glTF keeps time in seconds and has no frame rate, so Blender's importer keys the animation at
whatever rate the scene has (24 fps in a new file) and leaves the frame range at 1-250. This
script reads the rate and frame count paraface writes into the file (``asset.extras``), sets
the scene to them (29.97 as 30 / 1.001), and then imports:

    blender [scene.blend] --background --python import_gltf.py -- take.glb [--save out.blend]

A file without them (another exporter's) is imported at the scene's rate, as Blender would.
"""

from __future__ import annotations

import argparse
import json
import struct
import sys
from fractions import Fraction
from pathlib import Path

import bpy

GLB_MAGIC = 0x46546C67  # "glTF"
JSON_CHUNK = 0x4E4F534A  # "JSON"


def take_of(path: Path) -> tuple[float, int] | None:
    """(fps, frames) that paraface wrote into the .glb, or None."""
    data = path.read_bytes()
    magic, _version, _length = struct.unpack_from("<III", data, 0)
    if magic != GLB_MAGIC:
        return None
    size, kind = struct.unpack_from("<II", data, 12)
    if kind != JSON_CHUNK:
        return None
    document = json.loads(data[20 : 20 + size])
    take = (document.get("asset", {}).get("extras") or {}).get("paraface")
    if not take:
        return None
    return float(take["fps"]), int(take["frames"])


def set_scene_rate(scene, fps: float) -> None:
    """Blender's rate is fps / fps_base with a whole fps: 29.97 is 30 / 1.001."""
    for base in (1, 24, 30, 60):
        ntsc = base * 1000 / 1001
        if base > 1 and abs(fps - ntsc) < 5e-3:
            scene.render.fps, scene.render.fps_base = base, 1.001
            return
    rate = Fraction(fps).limit_denominator(1000)
    scene.render.fps = max(1, round(float(rate)))
    scene.render.fps_base = scene.render.fps / float(rate)


def import_gltf(path: Path) -> str:
    scene = bpy.context.scene
    take = take_of(path)
    if take is not None:
        set_scene_rate(scene, take[0])
    bpy.ops.import_scene.gltf(filepath=str(path))
    if take is not None:
        scene.frame_start, scene.frame_end = 1, take[1]
    rate = scene.render.fps / scene.render.fps_base
    return f"{path.name} at {rate:g} fps, frames {scene.frame_start}-{scene.frame_end}"


def main(argv: list[str]) -> None:
    parser = argparse.ArgumentParser(prog="import_gltf.py", description=__doc__.split("\n")[0])
    parser.add_argument("glb", type=Path)
    parser.add_argument("--save", type=Path, help="save the .blend here afterwards")
    args = parser.parse_args(argv)
    try:
        summary = import_gltf(args.glb)
    except (OSError, ValueError, RuntimeError) as exc:
        print(f"error: {args.glb}: {exc}", file=sys.stderr)
        sys.exit(2)
    print(f"import_gltf: {summary}")
    if args.save:
        bpy.ops.wm.save_as_mainfile(filepath=str(args.save.resolve()))


if __name__ == "__main__":
    main(sys.argv[sys.argv.index("--") + 1 :] if "--" in sys.argv else [])
