"""Running the jobs: one function per job (it runs in a worker process or on a Dask worker),
and the local and cluster drivers around it."""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor, as_completed
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass
from multiprocessing import get_context
from pathlib import Path

from paraface.api import animation_outputs, write_outputs
from paraface.batch.jobs import Job
from paraface.batch.resume import done_outputs, mark_done
from paraface.errors import InputError
from paraface.settings import Settings


@dataclass(frozen=True)
class JobResult:
    source: str
    written: tuple[str, ...] = ()
    skipped: bool = False
    error: str | None = None  # "<source>: <problem>"
    warnings: tuple[str, ...] = ()


def line_settings(job: Job, settings: Settings) -> Settings:
    """The batch's settings with what the job's manifest line gives of its own."""
    return settings.for_line(job.profile, job.seed, job.transcript, job.emotion)


def run_job(job: Job, settings: Settings, output_dir: str) -> JobResult:
    """Animate one recording and write its outputs, unless they are already up to date."""
    out = Path(output_dir)
    if job.problem is not None:
        return JobResult(str(job.source), error=f"{job.source}: {job.problem}")
    try:
        line = line_settings(job, settings)
        digest = line.digest()
        if done_outputs(out, job.name, job.source, digest) is not None:
            return JobResult(str(job.source), skipped=True)
        # jobs=1: the batch itself is parallel
        performance, outputs = animation_outputs(job.source, line, jobs=1)
        written = write_outputs(out, job.name, outputs)
        mark_done(out, job.name, job.source, digest, written)
        return JobResult(
            str(job.source),
            written=tuple(str(p) for p in written),
            warnings=tuple(f"{job.source}: {w}" for w in performance.analysis.warnings),
        )
    except InputError as exc:
        return JobResult(str(job.source), error=f"{exc.source}: {exc.problem}")
    except Exception as exc:  # one broken file must not stop a studio's batch
        return JobResult(
            str(job.source), error=f"{job.source}: internal error ({type(exc).__name__}: {exc})"
        )


def run_local(
    jobs: list[Job],
    settings: Settings,
    output_dir: Path,
    *,
    workers: int,
    on_result: Callable[[JobResult], None],
) -> None:
    """In this process for one worker; else a pool of clean processes (forkserver: the
    parent may already run threads, for the progress bar, that a plain fork would copy)."""
    if workers <= 1:
        for job in jobs:
            on_result(run_job(job, settings, str(output_dir)))
        return
    context = get_context("forkserver")
    context.set_forkserver_preload(["paraface.batch.run"])  # imported once, not per worker
    with ProcessPoolExecutor(workers, mp_context=context) as pool:
        futures = {pool.submit(run_job, job, settings, str(output_dir)): job for job in jobs}
        for future in as_completed(futures):
            try:
                result = future.result()
            except BrokenProcessPool:  # a worker was killed (the OOM killer): none runs now
                result = unreported(futures[future], settings, output_dir)
            on_result(result)


def unreported(job: Job, settings: Settings, output_dir: Path) -> JobResult:
    """A job whose result a broken pool lost. A broken pool fails every job it had not
    reported, even one a surviving worker had just finished, so the job's record decides:
    written where it is done, else failed, to be run again."""
    try:
        digest = line_settings(job, settings).digest()
        written = done_outputs(output_dir, job.name, job.source, digest)
    except (InputError, OSError):
        written = None
    if written is not None:
        return JobResult(str(job.source), written=tuple(str(p) for p in written))
    problem = "a worker process died (killed, or out of memory): run the batch again"
    return JobResult(str(job.source), error=f"{job.source}: {problem}")


def run_dask(
    jobs: list[Job],
    settings: Settings,
    output_dir: Path,
    *,
    scheduler: str,
    on_result: Callable[[JobResult], None],
) -> None:
    """The same jobs on an existing dask.distributed cluster (workers with paraface
    installed and the output folder reachable at the same path)."""
    try:
        from distributed import Client
        from distributed import as_completed as completed
    except ImportError:
        raise InputError(
            "--scheduler", "needs dask.distributed: pip install 'paraface[cluster]'"
        ) from None
    try:
        client = Client(scheduler, timeout="10s")
    except (OSError, ValueError) as exc:  # unreachable, or not an address
        raise InputError("--scheduler", f"cannot reach {scheduler} ({exc})") from None
    # workers run elsewhere, from another folder: every path they are given is absolute
    sent = [dataclasses.replace(job, source=job.source.absolute()) for job in jobs]
    with client:
        futures = client.map(
            run_job, sent, settings=settings, output_dir=str(output_dir.resolve()), pure=False
        )
        given = {future.key: job for future, job in zip(futures, jobs, strict=True)}
        for future in completed(futures):  # reported under the name the user gave
            result = dataclasses.replace(future.result(), source=str(given[future.key].source))
            on_result(result)
