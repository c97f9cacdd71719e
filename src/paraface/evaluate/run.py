"""``paraface evaluate``: paraface against human behaviour, constructed truth and a captured
performance, written as ``report.md`` and PNG figures. Everything is measured before anything
is written, so a bad input leaves no partial report."""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from paraface import __version__
from paraface.api import animate
from paraface.atomic import prepare_folder, write_set, write_text_atomically
from paraface.audio import load
from paraface.errors import InputError
from paraface.evaluate import figures, report
from paraface.evaluate.behaviour import (
    SACCADE_FLOOR_DEG,
    Statistic,
    from_motion,
    from_performance,
    statistics,
)
from paraface.evaluate.capture import read_capture
from paraface.evaluate.constructed import Check, constructed_checks
from paraface.evaluate.motion import from_animation
from paraface.profile import load_profile
from paraface.settings import check_seed

REPORT = "report.md"


@dataclass(frozen=True)
class CaptureComparison:
    name: str
    captured: list[Statistic]
    animated: list[Statistic]


@dataclass(frozen=True)
class Evaluation:
    """What ``evaluate`` measured, and the files it wrote (the report last)."""

    written: list[Path]
    pooled: list[Statistic]
    per_input: dict[str, list[Statistic]]
    constructed: list[Check]
    capture: CaptureComparison | None
    failures: list[InputError] = field(default_factory=list)  # inputs left out of the report
    warnings: list[str] = field(default_factory=list)

    @property
    def report(self) -> Path:
        return self.written[-1]


def _names(paths: list[Path]) -> list[str]:
    """File names, made unique when two inputs share one."""
    names: list[str] = []
    for path in paths:
        name = path.name
        while name in names:
            name = f"{path.parent.name}/{name}"
        names.append(name)
    return names


def evaluate(
    inputs: Iterable[str | Path],
    *,
    output_dir: str | Path = ".",
    profile: str | Path = "neutral",
    overrides: Mapping[str, Any] | None = None,
    seed: int = 0,
    capture: str | Path | None = None,
    constructed: bool = False,
) -> Evaluation:
    """Animate each input and measure the behaviour against the human figures; with
    ``constructed`` also measure the analysis on the constructed set; with ``capture`` (one
    input) compare the captured performance with paraface's animation of the same audio.
    Writes ``report.md`` and figures to ``output_dir``.

    >>> result = evaluate(["examples/arctic_a0007.wav"], output_dir="eval")  # doctest: +SKIP
    >>> result.report.name, result.pooled[0].label  # doctest: +SKIP
    ('report.md', 'blinks per minute')
    """
    paths = [Path(p) for p in inputs]
    if not paths:
        raise InputError("INPUT", "no recording given")
    if capture is not None and len(paths) != 1:
        raise InputError("--capture", f"belongs to one recording, but {len(paths)} were given")
    chosen = load_profile(profile, overrides)
    check_seed(seed)
    captured = read_capture(capture) if capture is not None else None
    out = prepare_folder(Path(output_dir))
    failures: list[InputError] = []
    performances, kept = [], []
    for path in paths:  # a bad input is reported; the report covers the others
        try:
            performances.append(animate(load(path), profile=chosen, seed=seed))
            kept.append(path)
        except InputError as exc:
            failures.append(exc)
    if not performances:
        raise failures[0]
    paths = kept
    names = _names(paths)
    materials = [from_performance(perf, n) for perf, n in zip(performances, names, strict=True)]
    pooled = statistics(materials)
    per_input = {m.name: statistics([m]) for m in materials}
    checks = constructed_checks(chosen) if constructed else []

    outputs: dict[str, Callable[[Path], None]] = {
        "saccades.png": lambda tmp: figures.saccade_histogram(
            {"paraface": np.concatenate([m.saccades_deg for m in materials])}, 0.0, tmp
        ),
        "blinks.png": lambda tmp: figures.blink_raster(
            [(m.name, m.blink_onsets_s, m.duration_s) for m in materials], tmp
        ),
        "brows.png": lambda tmp: figures.brow_and_log_f0(performances[0], names[0], tmp),
    }
    sections = [report.behaviour_section(pooled, per_input, list(outputs))]
    if constructed:
        sections.append(report.constructed_section(checks))
    comparison = None
    warnings = []
    if captured is not None:
        analysis = performances[0].analysis
        off_s = abs(captured.duration_s - analysis.duration_s)
        if off_s > max(1.0, 0.05 * analysis.duration_s):  # another take, or a clip of one
            warnings.append(
                f"{capture}: the capture lasts {captured.duration_s:.2f} s and the recording "
                f"{analysis.duration_s:.2f} s: is it of the same take?"
            )
        theirs = from_motion(captured, analysis)
        ours = from_motion(from_animation(performances[0].animation, names[0]), analysis)
        comparison = CaptureComparison(captured.source, statistics([theirs]), statistics([ours]))
        outputs["capture_saccades.png"] = lambda tmp: figures.saccade_histogram(
            {"capture": theirs.saccades_deg, "paraface": ours.saccades_deg}, SACCADE_FLOOR_DEG, tmp
        )
        outputs["capture_blinks.png"] = lambda tmp: figures.blink_raster(
            [
                ("capture", theirs.blink_onsets_s, theirs.duration_s),
                ("paraface", ours.blink_onsets_s, ours.duration_s),
            ],
            tmp,
        )
        sections.append(
            report.capture_section(
                captured.source,
                (theirs.duration_s, ours.duration_s),
                comparison.captured,
                comparison.animated,
                ["capture_saccades.png", "capture_blinks.png"],
            )
        )
    title = [
        f"paraface {__version__}, profile `{chosen.name}`, seed {seed}; "
        f"inputs: {', '.join(f'`{n}`' for n in names)}."
    ]
    text = report.render(title, sections)

    written = write_set({out / name: write for name, write in outputs.items()})
    written.append(write_text_atomically(out / REPORT, text))  # last: the report is complete
    return Evaluation(written, pooled, per_input, checks, comparison, failures, warnings)
