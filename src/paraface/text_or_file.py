"""Options that take a text or a file (a transcript given as words or as a path): which of
the two a value is. A leaf, so that the analysis and the batch ask it without depending on
the settings."""

from __future__ import annotations

from pathlib import Path


def names_a_file(value: str, folder: Path | None = None) -> bool:
    """Whether ``value`` names a file, in ``folder`` or the current one: a short one-line
    value that is a file's path."""
    path = Path(value) if folder is None else folder / value
    return "\n" not in value and len(value) < 4096 and path.is_file()
