"""Resuming: a job whose outputs are newer than its input and were made with the same
settings is skipped. The record of a finished job is written last, atomically, so a batch
killed at any moment redoes exactly the jobs it had not finished."""

from __future__ import annotations

import json
from pathlib import Path

from paraface.atomic import write_text_atomically

RECORDS = ".paraface-batch"


def record_path(output_dir: Path, name: str) -> Path:
    return output_dir / RECORDS / f"{name}.json"


def recording(source: Path) -> dict[str, object]:
    """What tells one recording from another under the same output name: where it is, its
    size and its modification time (another file copied in, even an older one, differs)."""
    status = source.stat()
    return {"path": str(source.resolve()), "bytes": status.st_size, "mtime_ns": status.st_mtime_ns}


def done_outputs(output_dir: Path, name: str, source: Path, digest: str) -> list[Path] | None:
    """The outputs of a job finished with these settings from this recording, still newer
    than it; None where it is not done."""
    record = record_path(output_dir, name)
    try:
        data = json.loads(record.read_text("utf-8"))
        outputs = [output_dir / p for p in data["outputs"]]
        now = recording(source)
        done = (
            data["settings"] == digest
            and data["recording"] == now
            and all(p.stat().st_mtime_ns >= now["mtime_ns"] for p in outputs)
        )
    except (OSError, ValueError, KeyError, TypeError):
        return None
    return outputs if done else None


def mark_done(output_dir: Path, name: str, source: Path, digest: str, written: list[Path]) -> None:
    outputs = sorted(p.relative_to(output_dir).as_posix() for p in written)
    record = {"settings": digest, "recording": recording(source), "outputs": outputs}
    write_text_atomically(record_path(output_dir, name), json.dumps(record))
