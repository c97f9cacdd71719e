"""The Python API: one function per CLI command, with the same options.

Every option that shapes the outputs is a field of :class:`paraface.settings.Settings`:
give them as keyword arguments (``fps=60, phones="spectral"``) or as one ``settings``."""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from paraface.analysis import Analysis, analyze_signal
from paraface.analysis.serialize import analysis_to_json
from paraface.atomic import Writer, prepare_folder, write_set
from paraface.audio import Signal, load
from paraface.errors import InputError
from paraface.export import ExportOptions, export
from paraface.export.model import Content, Outputs
from paraface.performance import Performance, perform
from paraface.settings import Settings, check_jobs


def _paths(inputs: Iterable[str | Path] | str | Path) -> list[Path]:
    """One path given alone is one input, not a string's characters."""
    if isinstance(inputs, str | Path):
        return [Path(inputs)]
    return [Path(item) for item in inputs]


def _settings(settings: Settings | None, options: dict[str, Any]) -> Settings:
    if settings is not None and options:
        raise TypeError("give either settings or keyword options, not both")
    return settings if settings is not None else Settings.checked(**options)


def analyze(
    source: str | Path | Signal,
    *,
    settings: Settings | None = None,
    jobs: int | None = None,
    **options: Any,
) -> Analysis:
    """Analyse one recording (a path or a :class:`~paraface.audio.Signal`). ``options``:
    ``profile``, ``overrides``, ``pitch``, ``phones``, ``transcript``, ``alignment``.

    >>> a = analyze("examples/arctic_a0007.wav", phones="spectral")  # doctest: +SKIP
    >>> a.pitch.f0_hz.shape, a.pitch.tracker  # doctest: +SKIP
    ((401,), 'rapt')
    """
    chosen = _settings(settings, options)
    check_jobs(jobs)
    signal = source if isinstance(source, Signal) else load(source)
    return analyze_signal(
        signal,
        chosen.loaded_profile,
        pitch=chosen.pitch,  # type: ignore[arg-type]
        phones=chosen.phones,  # type: ignore[arg-type]
        transcript=chosen.transcript,
        alignment=chosen.alignment,
        jobs=jobs,
    )


def animate(
    source: str | Path | Signal | Analysis,
    *,
    settings: Settings | None = None,
    jobs: int | None = None,
    **options: Any,
) -> Performance:
    """Analyse a recording (or take an existing :class:`Analysis`), generate the
    behaviours and sample every channel at ``fps``. ``options``: any field of
    :class:`~paraface.settings.Settings`.

    >>> perf = animate("examples/arctic_a0007.wav", phones="spectral")  # doctest: +SKIP
    >>> perf.animation.channels["head_pitch"].shape, perf.schedule[0].kind  # doctest: +SKIP
    ((121,), 'saccade')
    """
    chosen = _settings(settings, options)
    analysis = (
        source if isinstance(source, Analysis) else analyze(source, settings=chosen, jobs=jobs)
    )
    return perform(
        analysis,
        chosen.loaded_profile,
        fps=chosen.fps,
        seed=chosen.seed,
        emotion=chosen.loaded_emotion,
    )


def animation_outputs(
    path: Path,
    settings: Settings,
    *,
    jobs: int | None = None,
    plot: bool = False,
    on_frame: Callable[[int, int], None] | None = None,
) -> tuple[Performance, Outputs]:
    """Animate one recording and make every output the settings ask for (``paraface
    animate`` and each line of ``paraface batch``)."""
    performance = animate(load(path), settings=settings, jobs=jobs)
    options = ExportOptions(
        source=path,
        mirror=settings.mirror,
        mesh=Path(settings.mesh) if settings.mesh else None,
        compare=settings.compare,
        progress=on_frame,
    )
    outputs = export(performance, settings.formats, options)
    if plot:
        from paraface.render.curves import plot_animation

        outputs["animation.png"] = lambda tmp: plot_animation(performance, tmp)
    return performance, outputs


@dataclass
class Report:
    """What a command over many inputs did: files written, and inputs that failed."""

    written: list[Path] = field(default_factory=list)
    failures: list[InputError] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return not self.failures


def _writer(content: Content) -> Writer:
    """Text, bytes, or a function given the path to write."""
    if isinstance(content, str):
        return lambda tmp: tmp.write_text(content, encoding="utf-8")
    if isinstance(content, bytes):
        return lambda tmp: tmp.write_bytes(content)
    return content


def write_outputs(output_dir: Path, stem: str, outputs: Outputs) -> list[Path]:
    """Each output as ``<output_dir>/<stem>.<extension>``: all of them, or none."""
    return write_set(
        {output_dir / f"{stem}.{ext}": _writer(content) for ext, content in outputs.items()}
    )


def _each_file(
    inputs: list[Path],
    work: Callable[[Path], tuple[Analysis, Outputs]],
    *,
    output_dir: str | Path,
    on_file: Callable[[Path], None] | None,
) -> Report:
    """Run ``work`` on every input and write what it returns; a bad input (or a failed
    write: its outputs are then all absent) is reported and the rest goes on. Two inputs of
    one name would write the same files: the second is refused."""
    report = Report()
    folder = prepare_folder(Path(output_dir))
    stems: dict[str, Path] = {}
    for path in inputs:
        if path.stem in stems:
            report.failures.append(
                InputError(path, f"its outputs would overwrite those of {stems[path.stem]}")
            )
            continue
        stems[path.stem] = path
        try:
            analysis, outputs = work(path)
            report.warnings += [f"{path}: {w}" for w in analysis.warnings]
            report.written += write_outputs(folder, path.stem, outputs)
        except InputError as exc:
            report.failures.append(exc)
        if on_file is not None:
            on_file(path)
    return report


def analyze_files(
    inputs: Iterable[str | Path],
    *,
    output_dir: str | Path = ".",
    plot: bool = False,
    settings: Settings | None = None,
    jobs: int | None = None,
    on_file: Callable[[Path], None] | None = None,
    **options: Any,
) -> Report:
    """``paraface analyze``: write ``<stem>.analysis.json`` (and ``<stem>.analysis.png``)
    for every input; a bad input is reported and the rest goes on."""
    chosen = _settings(settings, options)
    check_jobs(jobs)
    paths = _paths(inputs)
    chosen.one_recording(len(paths))

    def work(path: Path) -> tuple[Analysis, Outputs]:
        signal = load(path)
        analysis = analyze(signal, settings=chosen, jobs=jobs)
        outputs: Outputs = {"analysis.json": analysis_to_json(analysis)}
        if plot:
            from paraface.render.plot import plot_analysis

            outputs["analysis.png"] = lambda tmp: plot_analysis(analysis, signal, tmp)
        return analysis, outputs

    return _each_file(paths, work, output_dir=output_dir, on_file=on_file)


def animate_files(
    inputs: Iterable[str | Path],
    *,
    output_dir: str | Path = ".",
    plot: bool = False,
    settings: Settings | None = None,
    jobs: int | None = None,
    on_file: Callable[[Path], None] | None = None,
    on_frame: Callable[[int, int], None] | None = None,
    **options: Any,
) -> Report:
    """``paraface animate``: write each of the ``formats`` (default ``json``:
    ``<stem>.animation.json``; ``"all"`` for every one) and, with ``plot``,
    ``<stem>.animation.png`` for every input; a bad input is reported and the rest goes on.
    ``on_frame(done, total)`` follows the preview's rendering."""
    chosen = _settings(settings, options)
    check_jobs(jobs)
    paths = _paths(inputs)
    chosen.one_recording(len(paths))

    def work(path: Path) -> tuple[Analysis, Outputs]:
        performance, outputs = animation_outputs(
            path, chosen, jobs=jobs, plot=plot, on_frame=on_frame
        )
        return performance.analysis, outputs

    return _each_file(paths, work, output_dir=output_dir, on_file=on_file)
