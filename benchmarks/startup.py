"""What a user waits for before any work: the CPU time of ``paraface --version``, of
``paraface --help``, of ``python -c "import paraface"`` and of ``paraface animate`` up to
its first line of help, each a fresh process, the median of five runs (targets: 0.3 s
and 0.5 s of CPU for the first and third; the heavy modules load when a command needs
them).

Run: ``python benchmarks/startup.py``.
"""

from __future__ import annotations

import os
import shutil
import statistics
import subprocess
import sys

RUNS = 5


def cpu_of(command: list[str]) -> float:
    """User plus system CPU seconds of one fresh process."""
    before = os.times()
    subprocess.run(command, check=True, capture_output=True)
    after = os.times()
    return (after.children_user - before.children_user) + (
        after.children_system - before.children_system
    )


def main() -> None:
    exe = shutil.which("paraface") or "paraface"
    commands = {
        "paraface --version": [exe, "--version"],
        "paraface --help": [exe, "--help"],
        "python -c 'import paraface'": [sys.executable, "-c", "import paraface"],
        "paraface animate --help": [exe, "animate", "--help"],
        "python -c 'import paraface.api' (the pipeline)": [
            sys.executable,
            "-c",
            "import paraface.api",
        ],
    }
    for label, command in commands.items():
        times = [cpu_of(command) for _ in range(RUNS)]
        print(f"{label:48s} CPU median {statistics.median(times):.3f} s (of {RUNS})")


if __name__ == "__main__":
    main()
