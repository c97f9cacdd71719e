"""How long does writing each export format take for a long recording?

Times every registered format except ``preview`` (a video, timed on its own) on the same
performance of a long signal, from the performance to the files on disk (through the
atomic writers the CLI uses), plus the livelink CSV of a 25 fps animation (resampled to
30 fps) and of a 60 fps one. Target: all formats together in under 1 s for 60 s of speech.

Run: ``python benchmarks/exports.py [--seconds 60] [--repeat 5]``.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from analysis import EXAMPLE, best_time, options, recognised

from paraface.api import write_outputs
from paraface.export import FORMATS, ExportOptions
from paraface.export.model import Exporter
from paraface.performance import Performance, perform

MAX_TOTAL_S = 1.0
SKIPPED = {"preview"}


def write_all(exporter: Exporter, performance: Performance, folder: Path) -> None:
    write_outputs(folder, "bench", exporter(performance, ExportOptions()))


def main() -> None:
    args = options(__doc__).parse_args()
    signal, profile, analysis = recognised(args.seconds)
    at = {fps: perform(analysis, profile, fps=fps) for fps in (25.0, 30.0, 60.0)}
    names = [name for name in FORMATS if name not in SKIPPED]
    with tempfile.TemporaryDirectory() as folder:
        times = {
            name: best_time(
                lambda n=name: write_all(FORMATS[n], at[30.0], Path(folder)), args.repeat
            )
            for name in names
        }
        extra = {
            f"livelink from {fps:g} fps": best_time(
                lambda p=at[fps]: write_all(FORMATS["livelink"], p, Path(folder)), args.repeat
            )
            for fps in (25.0, 60.0)
        }
    print(
        f"Input: {EXAMPLE.name} tiled to {signal.duration_s:.1f} s; 30 fps; "
        f"best of {args.repeat}; cpu count {os.cpu_count()}\n"
    )
    print("| format | seconds |")
    print("|---|---:|")
    for name, seconds in {**times, **extra}.items():
        print(f"| {name} | {seconds:.4f} |")
    total = sum(times.values())
    verdict = "met" if total < MAX_TOTAL_S else "NOT met"
    skipped = ", ".join(sorted(SKIPPED))
    print(f"- all formats but {skipped}: {total:.3f} s < {MAX_TOTAL_S} s — {verdict}")


if __name__ == "__main__":
    main()
