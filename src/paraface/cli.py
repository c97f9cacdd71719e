"""The ``paraface`` command: a thin layer over :mod:`paraface.api`."""

from __future__ import annotations

import sys
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer
from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

from paraface import __version__
from paraface.channels import DEFAULT_FPS
from paraface.errors import InputError
from paraface.export import DEFAULT_FORMATS, FORMATS
from paraface.profile import Profile, preset_names, preset_text
from paraface.settings import Settings, check_seed

if TYPE_CHECKING:
    from paraface.api import Report

app = typer.Typer(
    add_completion=False,
    no_args_is_help=True,
    help="Non-verbal facial animation from speech (Albrecht, Haber & Seidel 2002).",
)
profiles_app = typer.Typer(
    help="List the profile presets, or print one.", invoke_without_command=True
)
app.add_typer(profiles_app, name="profiles")
err = Console(stderr=True, highlight=False)


def _version(value: bool) -> None:
    if value:
        print(f"paraface {__version__}")
        raise typer.Exit()


@app.callback()
def _main(
    version: Annotated[
        bool, typer.Option("--version", callback=_version, is_eager=True, help="Print the version.")
    ] = False,
) -> None:
    pass


def _parse_sets(values: list[str]) -> dict[str, str]:
    overrides = {}
    for item in values:
        key, sep, value = item.partition("=")
        if not sep or not key:
            raise InputError("--set", f"{item!r} is not of the form section.key=value")
        overrides[key.strip()] = value.strip()
    return overrides


def _finish(report: Report, quiet: bool) -> None:
    _report(
        report.warnings,
        [f"{f.source}: {f.problem}" for f in report.failures],
        None if quiet else f"wrote {len(report.written)} file(s)",
    )


def _report(warnings: Iterable[str], errors: list[str], summary: str | None) -> None:
    """Warnings, one ``error:`` line per failed input, the summary; exit status 2 when
    anything failed."""
    for w in warnings:
        print(f"warning: {w}", file=sys.stderr)
    for e in errors:
        print(f"error: {e}", file=sys.stderr)
    if summary:
        print(summary, file=sys.stderr)
    if errors:
        raise typer.Exit(2)


InputsArg = Annotated[
    list[Path], typer.Argument(metavar="INPUT...", help="Speech recordings (WAV, FLAC, OGG, MP3).")
]
OutputDirOpt = Annotated[Path, typer.Option("-o", "--output-dir", help="Folder for outputs.")]
PitchOpt = Annotated[str, typer.Option(help="Pitch tracker: rapt or praat.")]
PhonesOpt = Annotated[
    str,
    typer.Option(
        help="Phones: recognize (PocketSphinx phone loop), words (word recognition, "
        "surer lip closures, ~4x slower) or spectral (fast, no labels)."
    ),
]
TranscriptOpt = Annotated[
    str | None, typer.Option(help="Text, or a text file, to force-align (one input).")
]
AlignmentOpt = Annotated[
    Path | None, typer.Option(help="Praat/MFA TextGrid with words and phones (one input).")
]
ProfileOpt = Annotated[str, typer.Option(help="Preset name or TOML file.")]
EmotionOpt = Annotated[
    str | None,
    typer.Option(
        help="Emotion for the whole line (happy:0.6; happy sad angry surprised afraid "
        "disgusted neutral) or a track file (CSV or JSON of time_s, emotion, intensity)."
    ),
]
SetOpt = Annotated[
    list[str], typer.Option("--set", help="Override a profile value: section.key=value.")
]
JobsOpt = Annotated[
    int | None, typer.Option(metavar="N", help="Worker processes, 1 or more (default: all cores).")
]
QuietOpt = Annotated[bool, typer.Option("-q", "--quiet", help="No progress, no summary.")]
DEFAULT_FORMATS_TEXT = ",".join(DEFAULT_FORMATS)
FormatsOpt = Annotated[
    str, typer.Option(help=f"Comma-separated outputs, or all: {', '.join(FORMATS)}.")
]
MirrorOpt = Annotated[
    bool, typer.Option("--mirror", help="Swap Left and Right in the ARKit-named formats.")
]
MeshOpt = Annotated[
    Path | None, typer.Option(help="gltf: animate this .glb by its ARKit morph targets.")
]
FpsOpt = Annotated[float, typer.Option(metavar="FPS", help="Frames per second of the curves.")]


def _progress(
    quiet: bool, n_inputs: int, verb: str, *, frames: bool = False
) -> tuple[Progress, object]:
    """A bar over the files when there are several; with ``frames``, also one over the
    frames of each file's preview, shown from its first frame."""
    progress = Progress(
        TextColumn("{task.description}"),
        BarColumn(),
        MofNCompleteColumn(),
        TimeRemainingColumn(),
        console=err,
        disable=quiet or (n_inputs < 2 and not frames),
        transient=True,
    )
    return progress, progress.add_task(verb, total=n_inputs, visible=n_inputs >= 2)


def _frame_bar(progress: Progress) -> Callable[[int, int], None]:
    task = progress.add_task("rendering preview", total=None, visible=False)

    def update(done: int, total: int) -> None:
        progress.update(task, completed=done, total=total, visible=done < total)  # type: ignore[arg-type]

    return update


def _settings(set_: list[str], **options: Any) -> Settings:
    """The run's settings from the command line: checked once, before any work."""
    return Settings.checked(overrides=_parse_sets(set_), **options)


def _run(
    command: Callable[..., Report],
    inputs: list[Path],
    *,
    verb: str,
    quiet: bool,
    settings: Settings,
    frames: bool = False,
    **options: Any,
) -> None:
    """Run ``command`` over the inputs with a progress bar (and, with ``frames``, one over
    the preview's frames)."""
    progress, task = _progress(quiet, len(inputs), verb, frames=frames)
    if frames:
        options["on_frame"] = _frame_bar(progress)
    with progress:
        report = command(
            inputs,
            settings=settings,
            on_file=lambda _path: progress.advance(task),  # type: ignore[arg-type]
            **options,
        )
    _finish(report, quiet)


@app.command()
def analyze(
    inputs: InputsArg,
    output_dir: OutputDirOpt = Path("."),
    plot: Annotated[bool, typer.Option("--plot", help="Also write <stem>.analysis.png.")] = False,
    pitch: PitchOpt = "rapt",
    phones: PhonesOpt = "recognize",
    transcript: TranscriptOpt = None,
    alignment: AlignmentOpt = None,
    profile: ProfileOpt = "neutral",
    set_: SetOpt = [],  # noqa: B006 - typer needs a literal default
    jobs: JobsOpt = None,
    quiet: QuietOpt = False,
) -> None:
    """Analyse speech: pitch, extrema, loudness, pauses, phones -> <stem>.analysis.json."""
    from paraface.api import analyze_files

    settings = _settings(
        set_,
        profile=profile,
        pitch=pitch,
        phones=phones,
        transcript=transcript,
        alignment=alignment,
    )
    _run(
        analyze_files,
        inputs,
        verb="analysing",
        quiet=quiet,
        settings=settings,
        output_dir=output_dir,
        plot=plot,
        jobs=jobs,
    )


@app.command()
def animate(
    inputs: InputsArg,
    output_dir: OutputDirOpt = Path("."),
    formats: FormatsOpt = DEFAULT_FORMATS_TEXT,
    plot: Annotated[bool, typer.Option("--plot", help="Also write <stem>.animation.png.")] = False,
    mirror: MirrorOpt = False,
    mesh: MeshOpt = None,
    fps: FpsOpt = DEFAULT_FPS,
    seed: Annotated[int, typer.Option(help="Seed of the random parts (turns, saccades ...).")] = 0,
    pitch: PitchOpt = "rapt",
    phones: PhonesOpt = "recognize",
    transcript: TranscriptOpt = None,
    alignment: AlignmentOpt = None,
    profile: ProfileOpt = "neutral",
    emotion: EmotionOpt = None,
    set_: SetOpt = [],  # noqa: B006 - typer needs a literal default
    jobs: JobsOpt = None,
    compare: Annotated[
        bool, typer.Option("--compare", help="preview: mouth only beside everything.")
    ] = False,
    quiet: QuietOpt = False,
) -> None:
    """Speech to non-verbal facial animation -> <stem>.animation.json (curves and schedule)."""
    from paraface.api import animate_files

    settings = _settings(
        set_,
        profile=profile,
        pitch=pitch,
        phones=phones,
        transcript=transcript,
        alignment=alignment,
        fps=fps,
        seed=seed,
        mirror=mirror,
        formats=formats,
        mesh=mesh,
        compare=compare,
        emotion=emotion,
    )
    _run(
        animate_files,
        inputs,
        verb="animating",
        quiet=quiet,
        settings=settings,
        output_dir=output_dir,
        plot=plot,
        jobs=jobs,
        frames=True,
    )


@app.command()
def batch(
    inputs: Annotated[
        list[str],
        typer.Argument(
            metavar="IN...", help="Folders (recursive), globs, audio files, manifest CSVs."
        ),
    ],
    output_dir: OutputDirOpt = Path("."),
    formats: FormatsOpt = DEFAULT_FORMATS_TEXT,
    fps: FpsOpt = DEFAULT_FPS,
    seed: Annotated[int, typer.Option(help="Seed (a manifest's seed column wins).")] = 0,
    pitch: PitchOpt = "rapt",
    phones: PhonesOpt = "recognize",
    mirror: MirrorOpt = False,
    mesh: MeshOpt = None,
    profile: ProfileOpt = "neutral",
    emotion: EmotionOpt = None,
    set_: SetOpt = [],  # noqa: B006 - typer needs a literal default
    jobs: JobsOpt = None,
    scheduler: Annotated[
        str | None, typer.Option(help="A dask.distributed scheduler, tcp://host:8786.")
    ] = None,
    quiet: QuietOpt = False,
) -> None:
    """Animate many recordings, resumably; failures go to OUT/failures.csv."""
    from paraface.batch import batch as run_batch

    progress = Progress(
        TextColumn("{task.description}"),
        BarColumn(),
        MofNCompleteColumn(),
        TextColumn("{task.fields[rate]}"),
        TimeRemainingColumn(),
        console=err,
        disable=quiet,
        transient=True,
    )
    task = progress.add_task("animating", total=None, rate="")

    def advance(_result: object) -> None:
        progress.advance(task)
        speed = progress.tasks[task].speed
        progress.update(task, rate=f"{speed:.1f} files/s" if speed else "")

    settings = _settings(
        set_,
        profile=profile,
        pitch=pitch,
        phones=phones,
        fps=fps,
        seed=seed,
        mirror=mirror,
        formats=formats,
        mesh=mesh,
        emotion=emotion,
    )
    with progress:
        report = run_batch(
            inputs,
            output_dir=output_dir,
            settings=settings,
            jobs=jobs,
            scheduler=scheduler,
            on_start=lambda n: progress.update(task, total=n),
            on_result=advance,
        )
    _report(
        report.warnings,
        [message for _source, message in report.failures],
        None
        if quiet
        else f"wrote {len(report.written)} file(s); {len(report.skipped)} recording(s) up to "
        f"date; {len(report.failures)} failed (listed in {output_dir / 'failures.csv'})",
    )


@profiles_app.callback()
def _profiles(ctx: typer.Context) -> None:
    if ctx.invoked_subcommand is None:
        for name in preset_names():
            print(name)


@profiles_app.command("show")
def profiles_show(name: Annotated[str, typer.Argument(help="Preset name.")]) -> None:
    """Print a preset's TOML."""
    sys.stdout.write(preset_text(name))


def _stream_profile(
    name: str, overrides: dict[str, Any], options: dict[str, tuple[str, float | None]]
) -> Profile:
    """The profile with the stream's own options over it, loaded once; a bad value of an
    option is reported by the option's name."""
    from paraface.profile import load_profile

    given = {key: value for key, value in options.values() if value is not None}
    try:
        return load_profile(name, {**overrides, **given})
    except InputError as exc:
        for option, (key, value) in options.items():
            if value is not None and exc.problem.startswith(f"{key} "):
                raise InputError(option, exc.problem) from None
        raise


def main() -> None:
    """Every error a user can cause ends here as one line and exit status 2: a bad input or
    option (InputError), and a file or folder the system refuses (OSError)."""
    try:
        app(standalone_mode=True)
    except InputError as exc:
        print(f"error: {exc.source}: {exc.problem}", file=sys.stderr)
        sys.exit(2)
    except OSError as exc:
        print(f"error: {exc.filename or 'paraface'}: {exc.strerror or exc}", file=sys.stderr)
        sys.exit(2)


def _silence_stdout() -> None:
    """After a broken pipe, Python would complain when it flushes stdout at exit."""
    import os

    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, sys.stdout.fileno())


@app.command()
def evaluate(
    inputs: InputsArg,
    output_dir: OutputDirOpt = Path("."),
    profile: ProfileOpt = "neutral",
    seed: Annotated[int, typer.Option(help="Seed of the random parts (turns, saccades ...).")] = 0,
    capture: Annotated[
        Path | None,
        typer.Option(help="OpenFace CSV, Live Link Face CSV or ARKit JSON of the input (one)."),
    ] = None,
    constructed: Annotated[
        bool, typer.Option("--constructed", help="Also check the analysis on constructed truth.")
    ] = False,
    set_: SetOpt = [],  # noqa: B006 - typer needs a literal default
    quiet: QuietOpt = False,
) -> None:
    """Measure paraface against human behaviour and known truth -> report.md and figures."""
    from paraface.evaluate import evaluate as run_evaluation

    result = run_evaluation(
        inputs,
        output_dir=output_dir,
        profile=profile,
        overrides=_parse_sets(set_),
        seed=seed,
        capture=capture,
        constructed=constructed,
    )
    _report(
        result.warnings,
        [f"{f.source}: {f.problem}" for f in result.failures],
        None if quiet else f"wrote {result.report}",
    )


@app.command()
def stream(
    input_: Annotated[
        str,
        typer.Option(
            "--input", help="A recording, 'mic' (sounddevice), or '-' for raw s16le PCM on stdin."
        ),
    ],
    realtime: Annotated[
        bool, typer.Option("--realtime", help="Play a file at real speed, not as fast as possible.")
    ] = False,
    rate: Annotated[
        int | None, typer.Option(help="Sample rate of PCM on stdin (Hz). [default: 16000]")
    ] = None,
    livelink: Annotated[
        str | None, typer.Option(help="Send Live Link Face UDP to HOST:PORT (Unreal).")
    ] = None,
    subject: Annotated[str, typer.Option(help="Live Link subject name.")] = "paraface",
    vmc: Annotated[str | None, typer.Option(help="Send VMC over OSC to HOST:PORT.")] = None,
    vmc_bones: Annotated[
        bool,
        typer.Option(
            "--vmc-bones/--no-vmc-bones",
            help="VMC: also send Head and eye rotations (off: blend shapes only).",
        ),
    ] = True,
    vmc_names: Annotated[
        str,
        typer.Option(
            help="VMC blend shapes: arkit (perfect-sync avatars), vrm0 or vrm1 (the VRM "
            "expression presets: A I U E O, Blink, LookUp ...), or all."
        ),
    ] = "all",
    jsonl: Annotated[bool, typer.Option("--jsonl", help="Write JSON lines to stdout.")] = False,
    fps: Annotated[
        float | None, typer.Option(help="Output frames per second (stream.fps, 60).")
    ] = None,
    lookahead_ms: Annotated[
        float | None,
        typer.Option(help="How long decisions wait for what follows (stream.lookahead_s, 70 ms)."),
    ] = None,
    phones: Annotated[
        str,
        typer.Option(
            help="Lip sync: spectral (the mouth from the sound, at once) or recognize "
            "(phones recognised as the audio comes: the lips close on P, B and M; the "
            "frames about 0.3 s behind the audio)."
        ),
    ] = "spectral",
    profile: ProfileOpt = "neutral",
    emotion: EmotionOpt = None,
    seed: Annotated[
        int,
        typer.Option(
            help="Seed of the random parts (involuntary blinks, saccades, thinking gaze)."
        ),
    ] = 0,
    set_: SetOpt = [],  # noqa: B006 - typer needs a literal default
    quiet: QuietOpt = False,
) -> None:
    """Animate live audio: motion out while the voice is still playing (Ctrl-C ends)."""
    from paraface.audio import load
    from paraface.behavior import stream_seed
    from paraface.emotion_track import parse_emotion
    from paraface.stream import outputs as out
    from paraface.stream import sources
    from paraface.stream.dropouts import Dropouts
    from paraface.stream.engine import LIVE_PHONES
    from paraface.stream.run import run_stream

    chosen = _stream_profile(
        profile,
        _parse_sets(set_),
        {
            "--lookahead-ms": ("stream.lookahead_s", lookahead_ms and lookahead_ms / 1000.0),
            "--fps": ("stream.fps", fps),
        },
    )
    stream_fps = chosen.stream.fps
    if phones not in LIVE_PHONES:
        raise InputError("--phones", f"{phones!r} is not one of {', '.join(LIVE_PHONES)}")
    out.check_vmc_names(vmc_names)  # a bad value is an error with or without --vmc
    targets: list[out.Output] = []
    if livelink:
        address = out.parse_address("--livelink", livelink, out.LIVELINK_PORT)
        targets.append(out.LiveLink(address, subject=subject, fps=stream_fps))
    if vmc:
        address = out.parse_address("--vmc", vmc, out.VMC_PORT)
        targets.append(out.Vmc(address, bones=vmc_bones, names=vmc_names))
    if jsonl:
        targets.append(out.JsonLines())
    if not targets:
        raise InputError("stream", "no output: give --livelink, --vmc or --jsonl")
    dropouts = Dropouts()
    if rate is not None and input_ != "-":
        raise InputError("--rate", "is the rate of PCM on stdin: it goes with --input -")
    if realtime and input_ in ("-", "mic"):
        raise InputError("--realtime", "plays a file at real speed: a pipe or mic is live already")
    samples = None  # a file's, known before it is streamed
    if input_ == "mic":
        blocks = sources.mic_blocks(dropouts)
    elif input_ == "-":
        if sys.stdin is None or sys.stdin.closed:
            raise InputError("--input -", "standard input is closed: pipe PCM into paraface")
        blocks = sources.pcm_blocks(rate=16000 if rate is None else rate)
    else:
        if Path(input_).is_dir():
            raise InputError(input_, "is a folder, not an audio file")
        if not Path(input_).is_file():
            raise InputError(input_, "no such file")
        samples = load(input_).samples
        blocks = sources.sample_blocks(samples, realtime=realtime)
    check_seed(seed)
    drawn = seed if samples is None else stream_seed(samples, chosen, seed)
    track = None if emotion is None else parse_emotion(emotion)
    try:
        summary = run_stream(
            blocks,
            targets,
            profile=chosen,
            seed=drawn,
            emotion=track,
            phones=phones,  # type: ignore[arg-type]
            live=input_ in ("mic", "-"),  # a file at real speed is paced here: it cannot stall
            dropouts=dropouts,
        )
    except BrokenPipeError:  # the reader went away (| head): stop quietly, as tools do
        _silence_stdout()
        raise typer.Exit(0) from None
    if not quiet:
        print(summary.line(), file=sys.stderr)
