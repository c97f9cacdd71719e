"""Batch throughput: files per second with 1 and 2 local workers, and on a 2-worker Dask
LocalCluster, for 200 generated dialogue lines of 3-6 s.

Lines are cut from the bundled example (tiled, each from its own offset, with its own gain),
written as 16 kHz WAV. Target: 2 workers at least 1.7x the files per second of one. Then
the peak memory (the largest resident set of the batch's processes) for a one-hour
recording; target at most 1 GB.
Run: ``python benchmarks/batch.py [--lines 200] [--phones recognize|words|spectral] [--no-hour]``.
"""

from __future__ import annotations

import argparse
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import soundfile

from paraface.audio import load
from paraface.batch import batch

EXAMPLE = Path(__file__).resolve().parent.parent / "examples" / "arctic_a0007.wav"
MIN_SCALING = 1.7
MAX_HOUR_RSS_MB = 1024.0


def make_lines(folder: Path, count: int) -> float:
    """``count`` lines of 3-6 s; returns their total duration in seconds."""
    rng = np.random.default_rng(0)
    example = load(EXAMPLE).samples
    tiled = np.tile(example, 3)
    total = 0.0
    for i in range(count):
        length = int(rng.uniform(3.0, 6.0) * 16_000)
        start = int(rng.integers(0, tiled.size - length))
        soundfile.write(
            folder / f"line{i:04d}.wav",
            tiled[start : start + length] * rng.uniform(0.3, 1.0),
            16_000,
        )
        total += length / 16_000
    return total


def timed(**kwargs) -> float:
    start = time.perf_counter()
    report = batch(**kwargs)
    assert report.ok, report.failures[:3]
    return time.perf_counter() - start


def hour_peak_mb(work: Path) -> tuple[float, float]:
    """(seconds, peak resident MB) of ``paraface batch`` on an hour of speech, in its own
    process so the peak is the batch's alone."""
    folder = work / "hour"
    folder.mkdir()
    example = load(EXAMPLE).samples
    soundfile.write(folder / "hour.wav", np.tile(example, 900), 16_000, subtype="PCM_16")
    command = [
        sys.executable,
        "-m",
        "paraface",
        "batch",
        str(folder),
        "-o",
        str(work / "hour-out"),
        "-q",
        "--formats",
        "json,livelink,gltf",
    ]
    start = time.perf_counter()
    subprocess.run(command, check=True)
    seconds = time.perf_counter() - start
    return seconds, resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--lines", type=int, default=200)
    parser.add_argument("--phones", default="recognize", choices=("recognize", "words", "spectral"))
    parser.add_argument("--no-hour", action="store_true", help="skip the one-hour recording")
    args = parser.parse_args()
    hour = None
    work = Path(tempfile.mkdtemp(prefix="paraface-batch-"))
    try:
        lines = work / "lines"
        lines.mkdir()
        audio_s = make_lines(lines, args.lines)
        common = {"inputs": [lines], "phones": args.phones, "formats": "json"}
        rows = {}
        for jobs in (1, 2):
            rows[f"local, --jobs {jobs}"] = timed(
                output_dir=work / f"out{jobs}", jobs=jobs, **common
            )
        from distributed import LocalCluster

        with LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
        ) as cluster:
            rows["Dask LocalCluster, 2 workers"] = timed(
                output_dir=work / "dask", scheduler=cluster.scheduler_address, **common
            )
        rows["local, --jobs 2, all up to date"] = timed(output_dir=work / "out2", jobs=2, **common)
        if not args.no_hour:
            hour = hour_peak_mb(work)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    print(f"{args.lines} lines, {audio_s:.0f} s of audio, phones {args.phones}\n")
    print("| run | seconds | files/s | real time |")
    print("|---|---:|---:|---:|")
    for name, seconds in rows.items():
        print(f"| {name} | {seconds:.1f} | {args.lines / seconds:.1f} | {audio_s / seconds:.0f}x |")
    scaling = rows["local, --jobs 1"] / rows["local, --jobs 2"]
    verdict = "met" if scaling >= MIN_SCALING else "NOT met"
    print(f"\n- scaling from 1 to 2 workers ≥ {MIN_SCALING}x: {scaling:.2f}x — {verdict}")
    if hour is not None:
        seconds, peak = hour
        verdict = "met" if peak <= MAX_HOUR_RSS_MB else "NOT met"
        print(
            f"- one hour (recognition; json, livelink, gltf): {seconds:.0f} s, peak resident "
            f"{peak:.0f} MB ≤ {MAX_HOUR_RSS_MB:.0f} MB — {verdict}"
        )


if __name__ == "__main__":
    main()
