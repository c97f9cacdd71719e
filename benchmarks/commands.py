"""Whole commands as a user runs them, on 60 s of varied real speech, beside RAPT alone.

The input: the benchmark corpus (``corpus.py``: the five LibriVox recordings, the example and
the two TTS paragraphs, each followed by 0.6 s of room noise) joined and cut to 60 s, a
16 kHz WAV. Each command is a fresh process timed from launch to exit (start-up included),
the best of ``--repeat``; RAPT alone is one pass (50-700 Hz, the tracker's first pass) over
the same samples in this process, the best of as many. Printed: wall and CPU seconds, and the
wall time as a multiple of RAPT alone measured in the same run. Then the live mode: the time
from launching ``paraface stream --input X.wav --jsonl`` to its first frame on stdout, and
the same with ``--phones recognize`` (lip sync from phones recognised live; no target).

Targets (issue 20): ``animate`` with recognition at most 9x RAPT alone, with ``--jobs 1`` at
most 18x; with ``--phones spectral`` at most 2x RAPT alone plus the start-up; the live mode's
first frame within 1 s of launch. The start-up is given two ways: ``paraface --version``
(the interpreter, click and paraface's command table), and the same ``animate --phones
spectral`` on the first second of the file, which costs what every run costs whatever its
length (the imports the work needs, SciPy's splines among them, the profile, the output
files) and only 1/60 of the work. ``--phones words`` (word
recognition, the surer lip closures) is timed beside them; it has no target.

Run: ``python benchmarks/commands.py [--repeat 3]``.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import soundfile as sf
from corpus import RATE, corpus

from paraface.analysis.pitch import rapt
from paraface.audio import load
from paraface.evaluate.constructed import room_noise

SECONDS = 60.0
# the console script a user runs, next to this interpreter (else the module)
_SCRIPT = Path(sys.executable).with_name("paraface")
PARAFACE = [str(_SCRIPT)] if _SCRIPT.exists() else [sys.executable, "-m", "paraface"]


def mixed(folder: Path) -> Path:
    """The corpus joined (each recording once, 0.6 s of room noise after each), repeated and
    cut to ``SECONDS``."""
    made = corpus()
    pieces = []
    room = room_noise(0.6, 3).astype(np.float32)
    for name, path in made.items():
        if name != "librivox_joined":
            pieces += [load(path).samples, room]
    joined = np.concatenate(pieces)
    samples = np.tile(joined, int(np.ceil(SECONDS * RATE / len(joined))))[: round(SECONDS * RATE)]
    target = folder / "mixed60.wav"
    sf.write(target, samples, RATE)
    return target


def first_second(wav: Path) -> Path:
    """The first second of ``wav``, beside it."""
    signal = load(wav)
    target = wav.with_name("first_second.wav")
    sf.write(target, signal.samples[: signal.sample_rate], signal.sample_rate)
    return target


def timed(command: list[str], repeat: int) -> tuple[float, float]:
    """The best wall and CPU seconds of ``repeat`` fresh runs of ``command``."""
    walls, cpus = [], []
    for _ in range(repeat):
        before = os.times()
        start = time.perf_counter()
        subprocess.run(command, check=True, capture_output=True)
        walls.append(time.perf_counter() - start)
        after = os.times()
        cpus.append(
            after.children_user
            - before.children_user
            + after.children_system
            - before.children_system
        )
    return min(walls), min(cpus)


def rapt_alone(wav: Path, repeat: int) -> tuple[float, float]:
    """The best wall and CPU seconds of one RAPT pass over ``wav``'s samples."""
    signal = load(wav)
    walls, cpus = [], []
    for _ in range(repeat):
        start, cpu = time.perf_counter(), time.process_time()
        rapt(signal, 50.0, 700.0)
        walls.append(time.perf_counter() - start)
        cpus.append(time.process_time() - cpu)
    return min(walls), min(cpus)


def first_frame(wav: Path, *options: str) -> float:
    """Seconds from launching the live mode on ``wav`` to its first JSON line."""
    start = time.perf_counter()
    process = subprocess.Popen(
        [*PARAFACE, "stream", "--input", str(wav), "--jsonl", *options],
        stdout=subprocess.PIPE,
        stderr=subprocess.DEVNULL,
    )
    assert process.stdout is not None
    line = process.stdout.readline()
    waited = time.perf_counter() - start
    if not line:
        raise SystemExit("paraface stream sent no frame")
    process.kill()
    process.wait()
    return waited


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3, help="runs of each; the best counts")
    args = parser.parse_args()
    folder = Path(tempfile.mkdtemp())
    try:
        wav = mixed(folder)
        out = folder / "out"
        base = [*PARAFACE, "animate", str(wav), "-o", str(out), "--formats", "json"]
        rows = {
            "paraface --version": [*PARAFACE, "--version"],
            "animate (recognition)": base,
            "animate (recognition, --jobs 1)": [*base, "--jobs", "1"],
            "animate --phones spectral": [*base, "--phones", "spectral"],
            "animate --phones spectral, 1 s": [
                *PARAFACE,
                "animate",
                str(first_second(wav)),
                "-o",
                str(out),
                "--formats",
                "json",
                "--phones",
                "spectral",
            ],
            "animate --phones words": [*base, "--phones", "words"],
        }
        times = {name: timed(command, args.repeat) for name, command in rows.items()}
        alone, alone_cpu = rapt_alone(wav, args.repeat)
        print(f"{SECONDS:.0f} s of varied speech, best of {args.repeat} (same run):\n")
        print("| command | wall s | CPU s | wall / RAPT alone |")
        print("|---|---:|---:|---:|")
        print(f"| RAPT alone (one pass, in-process) | {alone:.3f} | {alone_cpu:.3f} | 1.0 |")
        for name, (wall, cpu) in times.items():
            print(f"| `{name}` | {wall:.2f} | {cpu:.2f} | {wall / alone:.1f} |")
        startup = times["paraface --version"][0]
        recognise = times["animate (recognition)"][0] / alone
        single = times["animate (recognition, --jobs 1)"][0] / alone
        spectral = (times["animate --phones spectral"][0] - startup) / alone
        fixed = times["animate --phones spectral, 1 s"][0]
        beyond_fixed = (times["animate --phones spectral"][0] - fixed) / alone
        print(f"\nrecognition: {recognise:.1f}x RAPT alone (target 9x)")
        print(f"recognition, --jobs 1: {single:.1f}x (target 18x)")
        print(f"spectral, less the start-up: {spectral:.1f}x (target 2x)")
        print(f"spectral, less the same command on 1 s: {beyond_fixed:.1f}x")
        waits = [first_frame(wav) for _ in range(args.repeat)]
        print(f"live first frame after launch: best {min(waits):.2f} s (target 1 s)")
        waits = [first_frame(wav, "--phones", "recognize") for _ in range(args.repeat)]
        print(f"the same with --phones recognize: best {min(waits):.2f} s")
    finally:
        shutil.rmtree(folder, ignore_errors=True)


if __name__ == "__main__":
    main()
