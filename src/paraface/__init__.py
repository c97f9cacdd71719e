"""paraface: the non-verbal life of a speaking face, from the speech recording alone.

Albrecht, Haber & Seidel (2002): head, brows, gaze, lids, blinks and lip moistening from
pitch, pauses and loudness, with the motion of a person on top.

The names below are imported when first used, so ``import paraface`` (and the command's
``--help`` and ``--version``) do not load SciPy and the pipeline.
"""

from __future__ import annotations

import importlib
from importlib.metadata import PackageNotFoundError, version
from typing import Any

try:
    __version__ = version("paraface")
except PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0.0.0"

_HOMES = {
    "Analysis": "paraface.analysis",
    "Behavior": "paraface.behavior",
    "InputError": "paraface.errors",
    "Performance": "paraface.performance",
    "Profile": "paraface.profile",
    "Report": "paraface.api",
    "Settings": "paraface.settings",
    "Signal": "paraface.audio",
    "analyze": "paraface.api",
    "analyze_files": "paraface.api",
    "animate": "paraface.api",
    "animate_files": "paraface.api",
    "from_array": "paraface.audio",
    "generate_behaviors": "paraface.behavior",
    "load": "paraface.audio",
    "load_profile": "paraface.profile",
    "preset_names": "paraface.profile",
}

__all__ = ["__version__", *sorted(_HOMES)]


def __getattr__(name: str) -> Any:
    if name not in _HOMES:
        raise AttributeError(f"module 'paraface' has no attribute {name!r}")
    value = getattr(importlib.import_module(_HOMES[name]), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted([*globals(), *_HOMES])
