"""Write outputs so that a crash, a full disk or a bad input never leaves a partial file, or
a partial set of files, behind."""

from __future__ import annotations

import contextlib
import os
import tempfile
import time
from collections.abc import Callable, Mapping
from pathlib import Path

from paraface.errors import InputError

PREFIX = ".paraface-"  # paraface's own temporary files, and nobody else's
SUFFIX = ".part"

Writer = Callable[[Path], None]


STALE_AFTER_S = 3600.0  # a temporary nobody has written to for this long was left behind


def remove_stale_temporaries(folder: Path, *, older_than_s: float = STALE_AFTER_S) -> None:
    """Delete the temporary files a killed writer left anywhere under ``folder`` (the ones
    named ``.paraface-<target name>.<random>.part``; a user's own files never match). Only
    those untouched for ``older_than_s``: another run may be writing into the same folder
    (a file being written is touched as it grows; the longest, a preview video, within
    seconds)."""
    if not folder.is_dir():
        return
    now = time.time()
    for stale in folder.rglob(f"{PREFIX}*{SUFFIX}"):
        with contextlib.suppress(OSError):  # gone already: its writer renamed it
            if now - stale.stat().st_mtime > older_than_s:
                stale.unlink(missing_ok=True)


def prepare_folder(folder: Path) -> Path:
    """The output folder, made if needed: one clear error if it cannot be."""
    for parent in [folder, *folder.parents]:
        if parent.exists() and not parent.is_dir():
            where = "is a file" if parent == folder else f"lies under a file ({parent})"
            raise InputError(folder, f"cannot be the output folder: it {where}")
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(folder, f"cannot be made ({exc.strerror})") from None
    return folder


def write_set(outputs: Mapping[Path, Writer]) -> list[Path]:
    """Every output written to a temporary file beside its target, then all renamed into
    place: all of them, or (on any error: a full disk, a folder that cannot be written) none
    of them, and the error as one :class:`InputError`."""
    temporaries: dict[Path, Path] = {}
    placed: list[Path] = []
    try:
        _drop_stale(list(outputs))
        for target, write in outputs.items():
            target.parent.mkdir(parents=True, exist_ok=True)
            fd, name = tempfile.mkstemp(
                prefix=f"{PREFIX}{target.name}.", suffix=SUFFIX, dir=target.parent
            )
            os.close(fd)
            temporaries[target] = Path(name)
            write(temporaries[target])
            os.chmod(temporaries[target], 0o666 & ~_umask())  # mkstemp makes 0600
        for target, tmp in temporaries.items():
            os.replace(tmp, target)
            placed.append(target)
    except OSError as exc:
        _undo(temporaries, placed)
        raise InputError(exc.filename or "output", f"cannot be written ({exc.strerror})") from None
    except BaseException:
        _undo(temporaries, placed)
        raise
    return placed


def _undo(temporaries: dict[Path, Path], placed: list[Path]) -> None:
    for tmp in temporaries.values():
        tmp.unlink(missing_ok=True)
    for target in placed:  # a set is complete or absent
        target.unlink(missing_ok=True)


def _drop_stale(targets: list[Path]) -> None:
    """The temporaries an earlier, killed write of these same targets left behind (named
    ``<PREFIX><target name>.<random, no dot><SUFFIX>``): one scan of each folder."""
    by_folder: dict[Path, set[str]] = {}
    for target in targets:
        by_folder.setdefault(target.parent, set()).add(target.name)
    for folder, names in by_folder.items():
        for stale in folder.glob(f"{PREFIX}*{SUFFIX}"):
            if stale.name[len(PREFIX) : -len(SUFFIX)].rpartition(".")[0] in names:
                stale.unlink(missing_ok=True)


def write_atomically(target: Path, write: Writer) -> Path:
    """Call ``write(tmp)`` on a temporary file beside ``target``, then rename it into place."""
    return write_set({target: write})[0]


def _umask() -> int:
    """The process's umask, read without setting it where Linux tells it: setting it, even
    back at once, would open the permissions of files other threads make meanwhile."""
    with contextlib.suppress(OSError, ValueError):
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("Umask:"):
                return int(line.split()[1], 8)
    mask = os.umask(0)
    os.umask(mask)
    return mask


def write_text_atomically(target: Path, text: str) -> Path:
    return write_atomically(target, lambda tmp: tmp.write_text(text, encoding="utf-8"))
