"""One exception type for every problem a user can fix, so the CLI can print one line."""

from __future__ import annotations

from pathlib import Path


class InputError(Exception):
    """A bad input file or option: reported as ``error: <source>: <problem>``, exit status 2."""

    def __init__(self, source: str | Path, problem: str) -> None:
        self.source = str(source)
        self.problem = problem
        super().__init__(f"{self.source}: {problem}")
