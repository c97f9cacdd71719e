"""Every bad and odd run a user can make gets one ``error:`` line and exit status 2, or
completes with every output; no traceback, no partial output set, no lost file
(``reliability_cases.py`` lists the runs, ``benchmarks/reliability.py`` runs them all as
commands). Most run in this process through the command's own entry point; the ones about
standard input and pipes run as processes."""

from __future__ import annotations

import errno
import sys

import numpy as np
import pytest
import soundfile as sf
from conftest import EXAMPLE
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from reliability_cases import CASES, Case, run

import paraface.atomic
from paraface.api import animate_files
from paraface.cli import main
from paraface.profile import SECTIONS

IN_PROCESS = [c for c in CASES if c.stdin is None and not c.pipe_to_head]
AS_PROCESS = [c for c in CASES if c not in IN_PROCESS]


def _command(args: list[str], monkeypatch, capsys) -> tuple[int, str, str]:
    """``paraface ARGS`` through the command's entry point: (exit status, stdout, stderr)."""
    monkeypatch.setattr(sys, "argv", ["paraface", *args])
    capsys.readouterr()
    try:
        main()
        status = 0
    except SystemExit as exited:
        status = int(exited.code or 0)
    out, err = capsys.readouterr()
    return status, out, err


def _in_process(case: Case, folder, monkeypatch, capsys) -> tuple[int, str, str, set]:
    folder.mkdir(parents=True, exist_ok=True)
    case.setup(folder)
    before = {p for p in folder.rglob("*") if p.is_file()}
    monkeypatch.chdir(folder)
    args = [a.replace("{d}", str(folder)) for a in case.args]
    return (*_command(args, monkeypatch, capsys), before)


@pytest.mark.parametrize("case", IN_PROCESS, ids=[c.name for c in IN_PROCESS])
def test_each_case_ends_as_promised(case, tmp_path, monkeypatch, capsys):
    folder = tmp_path / "case"
    status, out, err, before = _in_process(case, folder, monkeypatch, capsys)
    errors = [line for line in err.splitlines() if line.startswith("error:")]
    assert "Traceback" not in err
    named = [folder / o for o in case.outputs]
    if case.expect == "error":
        assert status == 2 and errors, err
        assert not [p for p in named if p.exists()]  # no output of a failed input
    else:
        assert status == 0 and not errors, err
        assert all(p.exists() for p in named)
    assert not before - {p for p in folder.rglob("*") if p.is_file()}  # nothing of theirs lost
    if case.check is not None:
        assert case.check(folder, out, err), err


@pytest.mark.parametrize("case", AS_PROCESS, ids=[c.name for c in AS_PROCESS])
def test_each_stream_case_ends_as_promised(case, tmp_path):
    outcome = run(case, tmp_path / "case", timeout_s=120)
    assert outcome.passed and not outcome.traceback, outcome.stderr


def test_a_full_disk_leaves_no_part_of_a_set_and_the_next_input_goes_on(tmp_path, monkeypatch):
    """The disk fills while the first input's second file is put in place: neither of its
    files stays, its one error names the file, and the second input is written whole."""
    samples, rate = sf.read(EXAMPLE, dtype="float32")
    for name in ("a", "b"):
        sf.write(tmp_path / f"{name}.wav", samples, rate)
    real = paraface.atomic.os.replace
    calls = []

    def filling(src, dst):
        calls.append(dst)
        if len(calls) == 2:
            raise OSError(errno.ENOSPC, "No space left on device", str(dst))
        return real(src, dst)

    monkeypatch.setattr(paraface.atomic.os, "replace", filling)
    out = tmp_path / "out"
    report = animate_files(
        [tmp_path / "a.wav", tmp_path / "b.wav"],
        output_dir=out,
        formats="json,livelink",
        phones="spectral",
    )
    assert [f.problem for f in report.failures] == ["cannot be written (No space left on device)"]
    assert sorted(p.name for p in out.iterdir()) == ["b.animation.json", "b.livelink.csv"]


KEYS = [
    (section, f.name)
    for section, cls in SECTIONS.items()
    for f in cls.__dataclass_fields__.values()
]
VALUES = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True, width=32),
    st.integers(-(10**20), 10**20),
    st.sampled_from(["auto", "", "x", "1e400", "-0"]),
)


@pytest.fixture(scope="module")
def short_recording(tmp_path_factory):
    folder = tmp_path_factory.mktemp("short")
    samples, rate = sf.read(EXAMPLE, dtype="float32")
    sf.write(folder / "line.wav", samples[: rate * 2], rate)
    return folder / "line.wav"


@settings(
    max_examples=30,
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)
@given(
    fps=st.one_of(st.floats(-10, 2000, allow_nan=False), st.sampled_from([0.0, 29.97])),
    seed=st.integers(-5, 2**64),
    sets=st.lists(st.tuples(st.sampled_from(KEYS), VALUES), max_size=2),
    jobs=st.one_of(st.none(), st.integers(-2, 3)),
)
def test_any_options_give_complete_outputs_or_one_error_line(
    short_recording, tmp_path_factory, monkeypatch, capsys, fps, seed, sets, jobs
):
    """Options and profile values drawn at random: exit 0 with every output, or exit 2 with
    one line and no output at all, never a traceback."""
    out = tmp_path_factory.mktemp("out")
    args = ["animate", str(short_recording), "-o", str(out), "-q", "--phones", "spectral"]
    args += ["--fps", repr(fps), "--seed", str(seed), "--formats", "json,bvh"]
    for (section, key), value in sets:
        args += ["--set", f"{section}.{key}={value}"]
    if jobs is not None:
        args += ["--jobs", str(jobs)]
    status, _, err = _command(args, monkeypatch, capsys)
    written = sorted(p.name for p in out.iterdir())
    assert "Traceback" not in err
    if status == 0:
        assert written == ["line.animation.json", "line.bvh"]
    else:
        assert status == 2 and written == []
        assert len([x for x in err.splitlines() if x.startswith("error:")]) == 1, err
    assert np.isfinite(fps) or status == 2


@pytest.mark.parametrize("dbfs", [-45.0, -60.0, -70.0])
def test_quiet_speech_is_analysed_as_at_a_usual_level(dbfs):
    """The example 25-50 dB quieter than it was recorded (a distant microphone): the same
    voicing (within 3 %) and the same accents (within one), offline and live; only where
    speech sinks under the digital-silence floor is there nothing, and then a warning."""
    from paraface.analysis import analyze_signal
    from paraface.audio import from_array
    from paraface.profile import load_profile
    from paraface.stream import StreamEngine

    samples, rate = sf.read(EXAMPLE, dtype="float32")
    profile = load_profile("albrecht2002")

    def measured(x):
        a = analyze_signal(from_array(x, sample_rate=rate), profile, phones="spectral")
        engine = StreamEngine(profile)
        for start in range(0, len(x), 160):
            engine.push(x[start : start + 160])
        accents = sum(e.prominent and e.kind == "max" for e in a.extrema)
        return int((a.pitch.f0_hz > 0).sum()), accents, engine.summary()["nods"], a.warnings

    usual = measured(samples)
    quiet = measured(samples * 10 ** (dbfs / 20) / np.sqrt(np.mean(samples**2)))
    assert abs(quiet[0] - usual[0]) <= 0.03 * usual[0]
    assert abs(quiet[1] - usual[1]) <= 1 and abs(quiet[2] - usual[2]) <= 1
    assert quiet[3] == ()
    gone = measured(samples * 10 ** (-95 / 20) / np.sqrt(np.mean(samples**2)))
    assert any("no speech found" in w for w in gone[3])
