"""Exporters: one module per format, registered here by name (one line per format)."""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING

from paraface.export.model import Content, Exporter, ExportOptions, Outputs

if TYPE_CHECKING:
    from paraface.performance import Performance


def _lazy(module: str, function: str) -> Exporter:
    """An exporter imported when first used: skia, ffmpeg and pygltflib are for the formats
    that need them, and the registry itself imports nothing heavy, so ``paraface --help``
    can list the formats without loading the pipeline."""

    def exporter(performance: Performance, options: ExportOptions) -> Outputs:
        return getattr(importlib.import_module(module), function)(performance, options)

    return exporter


DEFAULT_FORMATS = ("json",)
FORMATS: dict[str, Exporter] = {
    "json": _lazy("paraface.export.animation_json", "export_json"),  # curves and schedule
    "gltf": _lazy("paraface.export.gltf", "export_gltf"),  # <stem>.glb, ARKit-targeted head
    "rhubarb": _lazy("paraface.export.rhubarb", "export_rhubarb"),  # mouth cues, TSV and JSON
    "livelink": _lazy("paraface.export.livelink", "export_livelink"),  # Live Link Face CSV
    "arkit-json": _lazy("paraface.export.arkit_json", "export_arkit_json"),  # ARKit per frame
    "bvh": _lazy("paraface.export.bvh", "export_bvh"),  # head and eyes on a skeleton
    "openface": _lazy("paraface.export.openface", "export_openface"),  # OpenFace 2.x CSV
    "fap": _lazy("paraface.export.fap", "export_fap"),  # MPEG-4 FAPs at 25 fps
    "bml": _lazy("paraface.export.bml", "export_bml"),  # the schedule as BML 1.0
    "textgrid": _lazy("paraface.export.textgrid", "export_textgrid"),  # Praat tiers
    "preview": _lazy("paraface.export.preview", "export_preview"),  # drawn face, MP4
}

__all__ = ["DEFAULT_FORMATS", "FORMATS", "Content", "ExportOptions", "Outputs", "export"]


def export(performance: Performance, formats: tuple[str, ...], options: ExportOptions) -> Outputs:
    outputs: Outputs = {}
    for name in formats:
        outputs.update(FORMATS[name](performance, options))
    return outputs
