"""What every exporter shares: its options, and what it returns."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Protocol

if TYPE_CHECKING:
    from paraface.performance import Performance

Content = str | bytes | Callable[[Path], None]
"""A file's text, its bytes, or a function that writes it to the path it is given."""

Outputs = dict[str, Content]
"""Output files by extension (``animation.json``, ``rhubarb.tsv`` ...)."""


@dataclass(frozen=True)
class ExportOptions:
    source: Path | None = None  # the input recording (audio for the preview, metadata)
    mirror: bool = False  # swap Left and Right (tools that mean the image's left)
    mesh: Path | None = None  # gltf: the user's own .glb to animate by its ARKit targets
    compare: bool = False  # preview: mouth only beside everything (the paper's Fig. 5)
    progress: Callable[[int, int], None] | None = None  # preview: (frames done, total)

    def recording(self, performance: Performance) -> str:
        """The input recording named in metadata: the source given, else the path the
        analysis read (an in-memory signal's name)."""
        return str(self.source or performance.analysis.path)


class Exporter(Protocol):
    def __call__(self, performance: Performance, options: ExportOptions) -> Outputs: ...
