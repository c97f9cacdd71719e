"""The Python API: one function per CLI command, with the same options."""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from paraface.analysis import Analysis, PhoneMode, analyze_signal
from paraface.analysis.pitch import Tracker
from paraface.analysis.serialize import analysis_to_json
from paraface.atomic import write_atomically, write_text_atomically
from paraface.audio import Signal, load
from paraface.errors import InputError
from paraface.profile import Profile, load_profile


def analyze(
    source: str | Path | Signal,
    *,
    profile: str | Path | Profile = "neutral",
    overrides: Mapping[str, Any] | None = None,
    pitch: Tracker = "rapt",
    phones: PhoneMode = "recognize",
    transcript: str | None = None,
    alignment: str | Path | None = None,
    jobs: int | None = None,
) -> Analysis:
    """Analyse one recording (a path or a :class:`~paraface.audio.Signal`).

    >>> a = analyze("examples/arctic_a0007.wav", phones="spectral")  # doctest: +SKIP
    >>> a.pitch.f0_hz.shape, a.pitch.tracker  # doctest: +SKIP
    ((401,), 'rapt')
    """
    signal = source if isinstance(source, Signal) else load(source)
    chosen = profile if isinstance(profile, Profile) else load_profile(profile, overrides)
    return analyze_signal(
        signal,
        chosen,
        pitch=pitch,
        phones=phones,
        transcript=transcript,
        alignment=alignment,
        jobs=jobs,
    )


@dataclass
class Report:
    """What a command over many inputs did: files written, and inputs that failed."""

    written: list[Path] = field(default_factory=list)
    failures: list[InputError] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return not self.failures


def analyze_files(
    inputs: Iterable[str | Path],
    *,
    output_dir: str | Path = ".",
    plot: bool = False,
    profile: str | Path = "neutral",
    overrides: Mapping[str, Any] | None = None,
    pitch: Tracker = "rapt",
    phones: PhoneMode = "recognize",
    transcript: str | None = None,
    alignment: str | Path | None = None,
    jobs: int | None = None,
    on_file: Callable[[Path], None] | None = None,
) -> Report:
    """``paraface analyze``: write ``<stem>.analysis.json`` (and ``<stem>.analysis.png``)
    for every input; a bad input is reported and the rest goes on."""
    out = Path(output_dir)
    report = Report()
    chosen = load_profile(profile, overrides)
    paths = [Path(item) for item in inputs]
    for option, value in (("--transcript", transcript), ("--alignment", alignment)):
        if value is not None and len(paths) != 1:
            raise InputError(option, f"belongs to one recording, but {len(paths)} were given")
    for path in paths:
        try:
            signal = load(path)
            analysis = analyze(
                signal,
                profile=chosen,
                pitch=pitch,
                phones=phones,
                transcript=transcript,
                alignment=alignment,
                jobs=jobs,
            )
            report.warnings += [f"{path}: {w}" for w in analysis.warnings]
            report.written.append(
                write_text_atomically(
                    out / f"{path.stem}.analysis.json", analysis_to_json(analysis)
                )
            )
            if plot:
                from paraface.render.plot import plot_analysis

                report.written.append(
                    write_atomically(
                        out / f"{path.stem}.analysis.png",
                        lambda tmp, a=analysis, s=signal: plot_analysis(a, s, tmp),
                    )
                )
        except InputError as exc:
            report.failures.append(exc)
        if on_file is not None:
            on_file(path)
    return report
