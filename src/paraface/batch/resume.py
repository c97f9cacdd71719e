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


def is_done(output_dir: Path, name: str, source: Path, digest: str) -> bool:
    record = record_path(output_dir, name)
    try:
        data = json.loads(record.read_text("utf-8"))
        outputs = [output_dir / p for p in data["outputs"]]
        newest_input = source.stat().st_mtime
        return data["settings"] == digest and all(
            p.stat().st_mtime >= newest_input for p in outputs
        )
    except (OSError, ValueError, KeyError, TypeError):
        return False


def mark_done(output_dir: Path, name: str, digest: str, written: list[Path]) -> None:
    outputs = sorted(p.relative_to(output_dir).as_posix() for p in written)
    write_text_atomically(
        record_path(output_dir, name), json.dumps({"settings": digest, "outputs": outputs})
    )
