"""The bad and odd runs a user can make, each with what must happen: shared by
``tests/test_reliability.py`` (one test per case) and ``benchmarks/reliability.py`` (the
whole list with counts).

Each case builds its files in a fresh folder and runs one ``paraface`` command there. The
verdicts: ``error``: exit status 2, one ``error:`` line per failed input and no traceback,
and no output of a failed input (a partial set counts as one); ``ok``: exit status 0 and
every output asked for; cases may add a check of their own (a warning, a file kept).
"""

from __future__ import annotations

import shutil
import sys
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import soundfile as sf

EXAMPLE = Path(__file__).resolve().parent.parent / "examples" / "arctic_a0007.wav"
RATE = 16_000
ANIMATE = ["animate", "{d}/speech.wav", "-o", "{d}/out"]  # the commonest run, its options after


@dataclass(frozen=True)
class Case:
    name: str
    args: list[str]  # after "paraface"; {d} is the case's folder
    expect: str  # "error" or "ok"
    setup: Callable[[Path], None] = lambda d: None
    outputs: list[str] = field(default_factory=list)  # files that must exist (ok) or not
    stdin: str | None = None  # "closed" or None
    check: Callable[[Path, str, str], bool] | None = None  # (folder, stdout, stderr) -> ok
    pipe_to_head: bool = False


def _speech(d: Path, name: str = "speech.wav", rms_dbfs: float | None = None) -> Path:
    samples, rate = sf.read(EXAMPLE, dtype="float32")
    if rms_dbfs is not None:
        samples = samples * 10 ** (rms_dbfs / 20) / np.sqrt(np.mean(samples**2))
    target = d / name
    target.parent.mkdir(parents=True, exist_ok=True)
    sf.write(target, samples, rate)
    return target


def _file(name: str, content: bytes) -> Callable[[Path], None]:
    def make(d: Path) -> None:
        _speech(d)
        (d / name).write_bytes(content)

    return make


def _truncated(d: Path) -> None:
    whole = _speech(d, "whole.wav").read_bytes()
    (d / "speech.wav").write_bytes(whole[: 44 + (len(whole) - 44) // 3])


def _two_formats(d: Path) -> None:
    samples, rate = sf.read(EXAMPLE, dtype="float32")
    sf.write(d / "speech.flac", samples, rate)
    sf.write(d / "speech.ogg", samples, rate)


def _same_names(d: Path) -> None:
    _speech(d / "a", "line.wav")
    _speech(d / "b", "line.wav")


def _manifest(rows: str) -> Callable[[Path], None]:
    def make(d: Path) -> None:
        _speech(d)
        (d / "lines.csv").write_text("path\n" + rows)

    return make


def _user_tmp(d: Path) -> None:
    _speech(d)
    (d / "out").mkdir()
    (d / "out" / ".notes.tmp").write_text("mine")


def _url_like(d: Path) -> None:
    _speech(d, "file:speech.wav")
    rng = np.random.default_rng(0)
    sf.write(d / "speech.wav", (0.1 * rng.standard_normal(RATE)).astype(np.float32), RATE)


def _long_textgrid(d: Path) -> None:
    """A TextGrid whose words and phones run to 100 s beside a 4 s recording."""
    _speech(d)

    def tier(name: str, labels: tuple[str, str]) -> str:
        cells = "".join(
            f"        intervals [{k + 1}]:\n            xmin = {a}\n            xmax = {b}\n"
            f'            text = "{label}"\n'
            for k, (a, b, label) in enumerate(((0, 2, labels[0]), (2, 100, labels[1])))
        )
        return (
            f'        class = "IntervalTier"\n        name = "{name}"\n'
            f"        xmin = 0\n        xmax = 100\n        intervals: size = 2\n{cells}"
        )

    (d / "words.TextGrid").write_text(
        'File type = "ooTextFile"\nObject class = "TextGrid"\n\nxmin = 0\nxmax = 100\n'
        "tiers? <exists>\nsize = 2\nitem []:\n"
        f"    item [1]:\n{tier('words', ('and', 'degree'))}"
        f"    item [2]:\n{tier('phones', ('AH', 'IY'))}"
    )


def _sounds_like_speech(video: Path) -> bool:
    """The preview's sound is the example's speech, not the noise of the file whose name
    the URL-like one hides: its envelope follows the example's."""
    import subprocess

    import imageio_ffmpeg

    wav = video.with_suffix(".check.wav")
    subprocess.run(
        [
            imageio_ffmpeg.get_ffmpeg_exe(),
            *("-loglevel", "error", "-y", "-i", str(video), "-ac", "1", "-ar", str(RATE)),
            str(wav),
        ],
        check=True,
    )
    heard, _ = sf.read(wav, dtype="float32")
    wav.unlink()
    spoken, _ = sf.read(EXAMPLE, dtype="float32")
    n = min(len(heard), len(spoken)) // 160 * 160
    envelopes = [np.sqrt(np.mean(x[:n].reshape(-1, 160) ** 2, axis=1)) for x in (heard, spoken)]
    return float(np.corrcoef(*envelopes)[0, 1]) > 0.8


def _warned(word: str) -> Callable[[Path, str, str], bool]:
    return lambda d, out, err: any(
        line.startswith("warning:") and word in line for line in err.splitlines()
    )


JSON = "out/speech.animation.json"
CASES = [
    Case(
        "seed -1",
        [*ANIMATE, "--seed", "-1"],
        "error",
        _speech,
        [JSON],
    ),
    Case(
        "seed 2**64",
        [*ANIMATE, "--seed", "18446744073709551616"],
        "error",
        _speech,
        [JSON],
    ),
    Case(
        "pitch floor over ceiling",
        [
            *ANIMATE,
            "--set",
            "pitch.search_floor_hz=400",
            "--set",
            "pitch.search_ceiling_hz=100",
        ],
        "error",
        _speech,
        [JSON],
    ),
    Case(
        "profile min over max",
        [*ANIMATE, "--profile", "{d}/p.toml"],
        "error",
        _file("p.toml", b'extends = "neutral"\n[head]\nmin_rise_s = 0.9\nmax_rise_s = 0.3\n'),
        [JSON],
    ),
    Case(
        "profile not UTF-8",
        [*ANIMATE, "--profile", "{d}/p.toml"],
        "error",
        _file("p.toml", b'extends = "neutral"\n# caf\xe9\n'),
        [JSON],
    ),
    Case(
        "transcript not UTF-8",
        [*ANIMATE, "--transcript", "{d}/t.txt"],
        "error",
        _file("t.txt", b"and you always want to see it in the superlative degr\xe9e\n"),
        [JSON],
    ),
    Case(
        "output folder is a file",
        ANIMATE,
        "error",
        _file("out", b"x"),
    ),
    Case(
        "output folder under a file",
        ["animate", "{d}/speech.wav", "-o", "{d}/out/deeper"],
        "error",
        _file("out", b"x"),
    ),
    Case(
        "batch output folder is a file",
        ["batch", "{d}/speech.wav", "-o", "{d}/out", "--phones", "spectral"],
        "error",
        _file("out", b"x"),
    ),
    Case(
        "batch manifest rows empty, . and ..",
        ["batch", "{d}/lines.csv", "-o", "{d}/out", "--phones", "spectral"],
        "error",
        _manifest('speech.wav\n""\n.\n..\n'),
        [],
        check=lambda d, out, err: (
            (d / "out" / "speech.animation.json").exists() and err.count("error:") == 3
        ),
    ),
    Case(
        "batch with a scheduler that is not an address",
        ["batch", "{d}/speech.wav", "-o", "{d}/out", "--scheduler", "notanaddress"],
        "error",
        _speech,
        check=lambda d, out, err: "--scheduler: cannot reach notanaddress" in err,
    ),
    Case(
        "batch with a missing input among others",
        ["batch", "{d}/speech.wav", "{d}/typo.wav", "-o", "{d}/out", "--phones", "spectral"],
        "error",
        _speech,
        [],
        check=lambda d, out, err: (
            (d / "out" / "speech.animation.json").exists()
            and err.count("error:") == 1
            and f"{d}/typo.wav: no such file, folder or pattern" in err
        ),
    ),
    Case(
        "batch of a folder with no recordings",
        ["batch", "{d}/empty", "-o", "{d}/out", "--phones", "spectral"],
        "ok",
        lambda d: (d / "empty").mkdir(),
        [],
        check=lambda d, out, err: f"warning: {d}/empty: no recordings in it" in err,
    ),
    Case(
        "batch same names in two folders",
        ["batch", "{d}/a", "{d}/b", "-o", "{d}/out", "--phones", "spectral"],
        "ok",
        _same_names,
        check=lambda d, out, err: len(list((d / "out").rglob("*.animation.json"))) == 2,
    ),
    Case(
        "batch leaves a user's .tmp file",
        ["batch", "{d}/speech.wav", "-o", "{d}/out", "--phones", "spectral"],
        "ok",
        _user_tmp,
        ["out/speech.animation.json"],
        check=lambda d, out, err: (d / "out" / ".notes.tmp").exists(),
    ),
    Case(
        "two inputs with one name",
        ["animate", "{d}/speech.ogg", "{d}/speech.flac", "-o", "{d}/out", "--phones", "spectral"],
        "error",
        _two_formats,
        [],
        check=lambda d, out, err: (
            (d / "out" / "speech.animation.json").exists() and err.count("error:") == 1
        ),
    ),
    Case(
        "truncated WAV",
        [*ANIMATE, "--phones", "spectral"],
        "ok",
        _truncated,
        [JSON],
        check=_warned("truncated"),
    ),
    Case(
        "quiet speech at -60 dBFS",
        [
            *ANIMATE,
            "--phones",
            "spectral",
            "--profile",
            "albrecht2002",
        ],
        "ok",
        lambda d: _speech(d, rms_dbfs=-60.0),
        [JSON],
        check=lambda d, out, err: '"head_nod"' in (d / JSON).read_text(),
    ),
    Case(
        "a name that looks like a URL",
        [
            "animate",
            "{d}/file:speech.wav",
            "-o",
            "{d}/out",
            "--formats",
            "json,preview",
            "--phones",
            "spectral",
        ],
        "ok",
        _url_like,
        ["out/file:speech.animation.json", "out/file:speech.preview.mp4"],
    ),
    Case(
        "a relative name that looks like a URL",
        [
            "animate",
            "file:speech.wav",
            "-o",
            "out",
            "--formats",
            "json,preview",
            "--phones",
            "spectral",
        ],
        "ok",
        _url_like,
        ["out/file:speech.animation.json", "out/file:speech.preview.mp4"],
        check=lambda d, out, err: _sounds_like_speech(d / "out" / "file:speech.preview.mp4"),
    ),
    Case(
        "a missing file that looks like a URL",
        ["animate", "file:nothere.wav", "-o", "{d}/out", "--formats", "json,preview"],
        "error",
        lambda d: None,
        ["out/file:nothere.animation.json"],
    ),
    Case(
        "jobs 0",
        [*ANIMATE, "--jobs", "0"],
        "error",
        _speech,
        [JSON],
    ),
    Case(
        "jobs -1",
        ["batch", "{d}/speech.wav", "-o", "{d}/out", "--jobs", "-1"],
        "error",
        _speech,
        [JSON],
    ),
    Case(
        "alignment past the recording",
        [*ANIMATE, "--alignment", "{d}/words.TextGrid"],
        "ok",
        _long_textgrid,
        [JSON],
        check=_warned("past the end"),
    ),
    Case(
        "a 1 MB transcript",
        [*ANIMATE, "--transcript", "{d}/t.txt"],
        "error",
        _file("t.txt", b"word " * 200_000),
        [JSON],
    ),
    Case(
        "evaluate with one bad input",
        ["evaluate", "{d}/speech.wav", "{d}/nothere.wav", "-o", "{d}/report"],
        "error",
        _speech,
        [],
        check=lambda d, out, err: (d / "report" / "report.md").exists(),
    ),
    Case(
        "a rig without the gltf format",
        [*ANIMATE, "--formats", "json", "--mesh", "{d}/rig.glb"],
        "error",
        _speech,
        [JSON],
        check=lambda d, out, err: "--mesh: only the gltf format uses a rig" in err,
    ),
    Case(
        "stream with a bad --vmc-names and no --vmc",
        ["stream", "--input", "{d}/speech.wav", "--jsonl", "--vmc-names", "vrm2"],
        "error",
        _speech,
        check=lambda d, out, err: "--vmc-names: 'vrm2' is not one of" in err and not out,
    ),
    Case(
        "stream to a host that does not resolve",
        ["stream", "--input", "{d}/speech.wav", "--livelink", "studio pc:11111"],
        "error",
        _speech,
        check=lambda d, out, err: "--livelink: cannot find host 'studio pc'" in err,
    ),
    Case(
        "stream --rate with a file",
        ["stream", "--input", "{d}/speech.wav", "--jsonl", "--rate", "22050"],
        "error",
        _speech,
        check=lambda d, out, err: "--rate: is the rate of PCM on stdin" in err and not out,
    ),
    Case(
        "stream from a folder",
        ["stream", "--input", "{d}", "--jsonl"],
        "error",
        _speech,
        check=lambda d, out, err: "folder" in err,
    ),
    Case(
        "stream with stdin closed",
        ["stream", "--input", "-", "--jsonl"],
        "error",
        _speech,
        stdin="closed",
    ),
    Case(
        "stream into head -1",
        ["stream", "--input", "{d}/speech.wav", "--jsonl"],
        "ok",
        _speech,
        pipe_to_head=True,
        check=lambda d, out, err: len(out.splitlines()) == 1,
    ),
]


def paraface_command() -> list[str]:
    exe = shutil.which("paraface")
    return [exe] if exe else [sys.executable, "-m", "paraface.cli"]


@dataclass(frozen=True)
class Outcome:
    passed: bool
    status: int
    traceback: bool
    partial: bool  # an input's outputs left in part
    lost: bool  # a file that was there before is gone
    stderr: str


def run(case: Case, folder: Path, timeout_s: float = 180.0) -> Outcome:
    import subprocess

    folder.mkdir(parents=True, exist_ok=True)
    case.setup(folder)
    before = {p for p in folder.rglob("*") if p.is_file()}
    args = [a.replace("{d}", str(folder)) for a in case.args]
    command = [*paraface_command(), *args]
    if case.pipe_to_head:
        shell = " ".join(_quote(c) for c in command) + " | head -1"
        done = subprocess.run(
            ["bash", "-o", "pipefail", "-c", shell],
            cwd=folder,
            capture_output=True,
            text=True,
            timeout=timeout_s,
        )
    else:
        closed = case.stdin == "closed"
        done = subprocess.run(
            command,
            cwd=folder,
            capture_output=True,
            text=True,
            timeout=timeout_s,
            stdin=None if closed else subprocess.DEVNULL,
            preexec_fn=_close_stdin if closed else None,
        )
    err = done.stderr
    traceback = "Traceback" in err or ("Error:" in err and "error:" not in err)
    lines = [x for x in err.splitlines() if x.startswith("error:")]
    after = {p for p in folder.rglob("*") if p.is_file()}
    lost = bool(before - after)
    named = [folder / o for o in case.outputs]
    if case.expect == "error":
        present = [p for p in named if p.exists()]
        partial = bool(present)
        passed = done.returncode == 2 and bool(lines) and not traceback and not partial
    else:
        partial = any(not p.exists() for p in named)
        passed = done.returncode == 0 and not traceback and not partial and not lines
    if case.check is not None:
        passed = passed and case.check(folder, done.stdout, err)
    return Outcome(passed, done.returncode, traceback, partial, lost, err)


def _quote(text: str) -> str:
    import shlex

    return shlex.quote(text)


def _close_stdin() -> None:
    """In the child, before paraface starts: no standard input at all."""
    import os

    os.close(0)
