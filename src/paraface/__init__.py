"""paraface: the non-verbal life of a speaking face, from the speech recording alone.

Albrecht, Haber & Seidel (2002): head, brows, gaze, lids, blinks and lip moistening from
pitch, pauses and loudness.
"""

from importlib.metadata import PackageNotFoundError, version

from paraface.analysis import Analysis
from paraface.api import Report, analyze, analyze_files, animate, animate_files
from paraface.audio import Signal, from_array, load
from paraface.behavior import Behavior, generate_behaviors
from paraface.errors import InputError
from paraface.performance import Performance
from paraface.profile import Profile, load_profile, preset_names
from paraface.settings import Settings

try:
    __version__ = version("paraface")
except PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0.0.0"

__all__ = [
    "Analysis",
    "Behavior",
    "InputError",
    "Performance",
    "Profile",
    "Report",
    "Settings",
    "Signal",
    "__version__",
    "analyze",
    "analyze_files",
    "animate",
    "animate_files",
    "from_array",
    "generate_behaviors",
    "load",
    "load_profile",
    "preset_names",
]
