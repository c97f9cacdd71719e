"""What a batch is made of: one job per recording, from folders, globs or a manifest CSV."""

from __future__ import annotations

import csv
import dataclasses
import glob
import os
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

from paraface.emotion_track import parse_emotion, track_file
from paraface.errors import InputError
from paraface.text_or_file import names_a_file

AUDIO_SUFFIXES = frozenset({".wav", ".flac", ".ogg", ".mp3"})
MANIFEST_COLUMNS = ("path", "transcript", "profile", "seed", "emotion")


@dataclass(frozen=True)
class Job:
    source: Path
    name: str  # outputs are <output dir>/<name>.<extension>; may contain sub-folders
    transcript: str | None = None
    profile: str | None = None  # this line's own profile, else the batch's
    seed: int | None = None
    emotion: str | None = None  # this line's own emotion or track, else the batch's
    problem: str | None = None  # a manifest line that cannot run (no recording, a bad
    # emotion): reported, not run


def gather(inputs: Iterable[str | Path], notes: list[str] | None = None) -> list[Job]:
    """Folders (searched recursively by audio extension, sub-folders kept in the output
    names), globs, audio files and manifest CSVs (a ``path`` column, optionally
    ``transcript``, ``profile``, ``seed`` and ``emotion``), in the order given.

    An input that names nothing, or a manifest that cannot be read, is a job that fails
    with its problem, so the rest of a batch goes on past a typo; a folder or pattern with
    no recordings in it adds a line to ``notes``, since a batch that finds nothing there
    was most likely pointed at the wrong place."""
    jobs: list[Job] = []
    for item in inputs:
        path = Path(item)
        if path.is_dir():
            found = sorted(p for p in path.rglob("*") if p.suffix.lower() in AUDIO_SUFFIXES)
            jobs += [Job(p, p.relative_to(path).with_suffix("").as_posix()) for p in found]
        elif path.suffix.lower() == ".csv" and path.is_file():
            try:
                jobs += read_manifest(path)
            except InputError as exc:
                jobs.append(Job(path, f"<{path}>", problem=exc.problem))
            continue
        elif path.exists():
            jobs.append(Job(path, path.stem))
            continue
        elif matches := sorted(glob.glob(str(item), recursive=True)):
            found = [Path(m) for m in matches if Path(m).is_file()]
            jobs += [Job(p, p.stem) for p in found]
        else:
            jobs.append(Job(path, f"<{item}>", problem="no such file, folder or pattern"))
            continue
        if not found and notes is not None:
            notes.append(f"{item}: no recordings in it ({', '.join(sorted(AUDIO_SUFFIXES))})")
    return _distinct_names(list({(job.source, job.name): job for job in jobs}.values()))


def _distinct_names(jobs: list[Job]) -> list[Job]:
    """Recordings of one name from different folders keep the folders in their output names
    (relative to the folder they share), so no line overwrites another."""
    by_name: dict[str, list[int]] = {}
    for k, job in enumerate(jobs):
        by_name.setdefault(job.name, []).append(k)
    for indices in by_name.values():
        sources = {jobs[k].source.resolve() for k in indices}
        if len(sources) < 2:
            continue
        common = Path(os.path.commonpath([str(s.parent) for s in sources]))
        for k in indices:
            name = jobs[k].source.resolve().relative_to(common).with_suffix("").as_posix()
            jobs[k] = dataclasses.replace(jobs[k], name=name)
    first: dict[str, Path] = {}
    for k, job in enumerate(jobs):  # one folder's speech.flac and speech.ogg: as animate does
        if job.name in first and job.problem is None:
            problem = f"its outputs would overwrite those of {first[job.name]}"
            jobs[k] = Job(job.source, f"<{job.source}>", problem=problem)
        else:
            first.setdefault(job.name, job.source)
    return jobs


def read_manifest(path: Path) -> list[Job]:
    """One recording per line; relative paths are relative to the manifest's folder."""
    try:
        with path.open(newline="", encoding="utf-8") as handle:
            rows = list(csv.DictReader(handle))
    except (OSError, UnicodeDecodeError, csv.Error) as exc:
        raise InputError(str(path), f"not a readable manifest ({exc})") from None
    if not rows or "path" not in rows[0]:
        raise InputError(str(path), "a manifest needs a header with a 'path' column")
    unknown = set(rows[0]) - set(MANIFEST_COLUMNS)
    if unknown:
        raise InputError(
            str(path), f"unknown columns {sorted(unknown)} (known: {', '.join(MANIFEST_COLUMNS)})"
        )
    jobs = []
    for line, row in enumerate(rows, start=2):
        given = (row["path"] or "").strip()
        place = f"{path}:{line}"
        if given in ("", ".", "..") or (path.parent / given).is_dir():
            what = "names no file" if given in ("", ".", "..") else f"{given} is a folder"
            jobs.append(Job(Path(place), f"<line {line}>", problem=f"{what}: give an audio file"))
            continue
        source = path.parent / given
        seed = (row.get("seed") or "").strip()
        if not seed.isdigit() and seed:
            problem = f"seed {seed!r} is not a whole number"
            jobs.append(Job(Path(place), f"<line {line}>", problem=problem))
            continue
        relative = Path((row["path"] or "").strip())
        inside = not relative.is_absolute() and ".." not in relative.parts
        try:
            emotion = _emotion(path, (row.get("emotion") or "").strip(), place)
        except InputError as exc:
            jobs.append(Job(Path(place), f"<line {line}>", problem=f"{source}: {exc.problem}"))
            continue
        jobs.append(
            Job(
                source,
                relative.with_suffix("").as_posix() if inside else relative.stem,
                transcript=_beside(path, (row.get("transcript") or "").strip()),
                profile=_beside(path, (row.get("profile") or "").strip()),
                seed=int(seed) if seed else None,
                emotion=emotion,
            )
        )
    return jobs


def _beside(manifest: Path, given: str) -> str | None:
    """A file named relative to the manifest's folder, by its absolute path; anything else
    (a preset's name, a transcript's text, an absolute path) as it is."""
    if not given:
        return None
    if names_a_file(given, manifest.parent):
        return str((manifest.parent / given).resolve())
    return given


def _emotion(manifest: Path, given: str, place: str) -> str | None:
    """``happy:0.6`` as it is, a track file by its absolute path (relative ones are relative
    to the manifest's folder), each checked now, so a bad one fails its line alone."""
    if not given:
        return None
    path = track_file(given, manifest.parent)
    if path is not None:
        given = str(path.resolve())
    parse_emotion(given, source=place)
    return given
