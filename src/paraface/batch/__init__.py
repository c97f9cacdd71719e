"""``paraface batch``: many recordings, resumable, on local processes or a Dask cluster."""

from __future__ import annotations

import csv
import io
import os
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from paraface.atomic import prepare_folder, remove_stale_temporaries, write_text_atomically
from paraface.batch.jobs import Job, gather
from paraface.batch.run import JobResult, run_dask, run_local
from paraface.settings import Settings, check_jobs

FAILURES = "failures.csv"

__all__ = ["BatchReport", "Job", "batch", "gather"]


@dataclass
class BatchReport:
    written: list[str] = field(default_factory=list)
    skipped: list[str] = field(default_factory=list)  # up to date from an earlier run
    failures: list[tuple[str, str]] = field(default_factory=list)  # (source, message)
    warnings: list[str] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return not self.failures


def batch(
    inputs: Iterable[str | Path],
    *,
    output_dir: str | Path,
    settings: Settings | None = None,
    jobs: int | None = None,
    scheduler: Any = None,
    on_start: Callable[[int], None] | None = None,
    on_result: Callable[[JobResult], None] | None = None,
    **options: Any,
) -> BatchReport:
    """Animate every recording found in ``inputs`` into ``output_dir``; a failing file is
    reported and listed in ``<output_dir>/failures.csv`` and the rest goes on. ``options``:
    any field of :class:`~paraface.settings.Settings` (a manifest line's profile, seed,
    transcript and emotion win over them).

    ``jobs``: local worker processes (default: all cores). ``scheduler``: a
    dask.distributed scheduler address (``tcp://host:8786``) or cluster instead.
    """
    if settings is None:
        settings = Settings.checked(**options)  # a bad option stops the batch at once
    check_jobs(jobs)
    out = prepare_folder(Path(output_dir))
    notes: list[str] = []
    todo = gather(inputs, notes)
    remove_stale_temporaries(out)  # what a batch killed in this folder left half-written
    if on_start is not None:
        on_start(len(todo))
    results: dict[str, JobResult] = {}

    def collect(result: JobResult) -> None:
        results[result.source] = result
        if on_result is not None:
            on_result(result)

    if scheduler is not None:
        run_dask(todo, settings, out, scheduler=scheduler, on_result=collect)
    else:
        workers = jobs or os.cpu_count() or 1
        run_local(todo, settings, out, workers=min(workers, max(len(todo), 1)), on_result=collect)
    report = BatchReport(warnings=notes)
    for job in todo:  # in input order, whatever order the workers finished in
        r = results[str(job.source)]
        report.written += r.written
        report.warnings += r.warnings
        if r.skipped:
            report.skipped.append(r.source)
        if r.error is not None:
            report.failures.append((r.source, r.error))
    _write_failures(out, report.failures)
    return report


def _write_failures(out: Path, failures: list[tuple[str, str]]) -> None:
    """Always rewritten, so a rerun that fixed everything leaves only the header."""
    text = io.StringIO()
    writer = csv.writer(text, lineterminator="\n")
    writer.writerow(["path", "message"])
    writer.writerows(failures)
    write_text_atomically(out / FAILURES, text.getvalue())
