"""paraface batch: inputs from folders, globs and manifests; failures reported and listed;
resumable after a kill; the same bytes on a Dask cluster."""

from __future__ import annotations

import csv
import json
import os
import shutil
import signal
import subprocess
import sys
import time

import pytest
import soundfile as sf
from conftest import EXAMPLE, EXAMPLE_TEXT

from paraface.batch import batch, gather
from paraface.batch.run import run_job, unreported
from paraface.settings import Settings

FAST = {"phones": "spectral", "formats": "json,rhubarb"}


@pytest.fixture()
def lines(tmp_path):
    """Five recordings in nested folders, one broken file, and a manifest."""
    root = tmp_path / "lines"
    for name in ("a", "b", "act1/c", "act1/d", "act2/e"):
        (root / name).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(EXAMPLE, root / f"{name}.wav")
    (root / "act2" / "broken.wav").write_bytes(b"not audio")
    return root


def test_folders_globs_and_manifests_become_jobs(lines, tmp_path):
    names = [job.name for job in gather([lines])]
    assert names == ["a", "act1/c", "act1/d", "act2/broken", "act2/e", "b"]
    assert [job.name for job in gather([str(lines / "act1" / "*.wav")])] == ["c", "d"]
    manifest = lines / "lines.csv"
    manifest.write_text(f"path,transcript,seed\na.wav,{EXAMPLE_TEXT},7\nact1/c.wav,,\n")
    jobs = gather([manifest])
    assert [(j.name, j.transcript, j.seed) for j in jobs] == [
        ("a", EXAMPLE_TEXT, 7),
        ("act1/c", None, None),
    ]


def test_what_names_nothing_is_a_failing_job_and_an_empty_folder_a_note(lines, tmp_path):
    manifest = lines / "lines.csv"
    manifest.write_text("path,seed\na.wav,seven\nb.wav,3\n")
    (tmp_path / "empty").mkdir()
    unreadable = tmp_path / "bad.csv"
    unreadable.write_text("file,seed\na.wav,1\n")
    notes: list[str] = []
    jobs = gather([manifest, tmp_path / "nowhere", tmp_path / "empty", unreadable], notes)
    assert [(j.name, j.seed, j.problem) for j in jobs] == [
        ("<line 2>", None, "seed 'seven' is not a whole number"),
        ("b", 3, None),
        (f"<{tmp_path / 'nowhere'}>", None, "no such file, folder or pattern"),
        (f"<{unreadable}>", None, "a manifest needs a header with a 'path' column"),
    ]
    assert notes == [f"{tmp_path / 'empty'}: no recordings in it (.flac, .mp3, .ogg, .wav)"]
    pattern = str(tmp_path / "e*")  # matches only the folder
    assert (
        gather([pattern], notes) == []
        and notes[1] == f"{pattern}: no recordings in it (.flac, .mp3, .ogg, .wav)"
    )
    assert [j.problem for j in gather([str(tmp_path / "empty" / "*.wav")])] == [
        "no such file, folder or pattern"
    ]


def test_a_failing_file_is_listed_and_the_rest_goes_on(lines, tmp_path):
    out = tmp_path / "out"
    report = batch([lines], output_dir=out, jobs=2, **FAST)
    assert [source for source, _ in report.failures] == [str(lines / "act2" / "broken.wav")]
    assert "not a readable audio file" in report.failures[0][1]
    assert len(report.written) == 5 * 3
    for name in ("a", "b", "act1/c", "act1/d", "act2/e"):
        data = json.loads((out / f"{name}.animation.json").read_text())
        assert data["format"] == "paraface.animation/1"
        assert (out / f"{name}.rhubarb.tsv").exists()
    rows = list(csv.reader((out / "failures.csv").open()))
    assert rows[0] == ["path", "message"] and rows[1][0] == str(lines / "act2" / "broken.wav")
    run = subprocess.run(
        [
            sys.executable,
            "-m",
            "paraface",
            "batch",
            str(lines),
            "-o",
            str(out),
            "-q",
            "--phones",
            "spectral",
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert run.returncode == 2 and "broken.wav: not a readable audio file" in run.stderr


def test_a_second_run_skips_what_is_up_to_date(lines, tmp_path):
    out = tmp_path / "out"
    batch([lines / "a.wav", lines / "b.wav"], output_dir=out, jobs=1, **FAST)
    first = (out / "a.animation.json").stat().st_mtime_ns
    again = batch([lines / "a.wav", lines / "b.wav"], output_dir=out, jobs=1, **FAST)
    assert again.skipped == [str(lines / "a.wav"), str(lines / "b.wav")] and again.written == []
    assert (out / "a.animation.json").stat().st_mtime_ns == first
    other = batch([lines / "a.wav"], output_dir=out, jobs=1, fps=60.0, **FAST)  # new settings
    assert other.skipped == [] and json.loads((out / "a.animation.json").read_text())["fps"] == 60
    later = time.time() + 5
    os.utime(lines / "b.wav", (later, later))  # a newer recording
    assert batch([lines / "b.wav"], output_dir=out, jobs=1, **FAST).skipped == []


def test_a_rerun_redoes_a_line_whose_recording_or_named_files_changed(lines, tmp_path):
    """Up to date means made from this recording with these files: a transcript edited in
    place, or another recording copied in under the name (even an older file), is redone."""
    out = tmp_path / "out"
    transcript = tmp_path / "a.txt"
    transcript.write_text(EXAMPLE_TEXT)
    line = {"output_dir": out, "jobs": 1, "transcript": str(transcript), **FAST}
    assert batch([lines / "a.wav"], **line).written
    assert batch([lines / "a.wav"], **line).skipped == [str(lines / "a.wav")]
    transcript.write_text(EXAMPLE_TEXT.replace("superlative", "comparative"))  # same mtime?
    assert batch([lines / "a.wav"], **line).skipped == []
    other = tmp_path / "elsewhere" / "a.wav"  # a shorter recording, older than the outputs
    other.parent.mkdir()
    samples, rate = sf.read(EXAMPLE)
    sf.write(other, samples[: rate * 2], rate)
    os.utime(other, (1e9, 1e9))
    shutil.copy2(other, lines / "a.wav")
    plain = {"output_dir": out, "jobs": 1, **FAST}
    batch([lines / "a.wav"], **plain)
    assert batch([lines / "a.wav"], **plain).skipped == [str(lines / "a.wav")]
    shutil.copy2(EXAMPLE, lines / "a.wav")
    os.utime(lines / "a.wav", (1e9, 1e9))
    assert batch([lines / "a.wav"], **plain).skipped == []
    assert json.loads((out / "a.animation.json").read_text())["duration_s"] == 4.0


def test_a_manifest_names_files_relative_to_itself(lines, tmp_path, monkeypatch):
    (lines / "mine.toml").write_text('extends = "neutral"\n[head]\nmax_nod_deg = 0.5\n')
    (lines / "a.txt").write_text(EXAMPLE_TEXT)
    manifest = lines / "lines.csv"
    manifest.write_text("path,transcript,profile\na.wav,a.txt,mine.toml\n")
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    (elsewhere / "a.txt").write_text("something else entirely")
    monkeypatch.chdir(elsewhere)
    (job,) = gather([manifest])
    assert job.transcript == str(lines / "a.txt") and job.profile == str(lines / "mine.toml")
    report = batch([manifest], output_dir=tmp_path / "out", jobs=1, **FAST)
    assert report.ok, report.failures


def test_two_recordings_of_one_name_in_one_folder_are_one_failure(tmp_path):
    folder = tmp_path / "lines"
    folder.mkdir()
    samples, rate = sf.read(EXAMPLE)
    sf.write(folder / "speech.flac", samples, rate)
    sf.write(folder / "speech.ogg", samples, rate)
    report = batch([folder], output_dir=tmp_path / "out", jobs=1, **FAST)
    assert [source for source, _ in report.failures] == [str(folder / "speech.ogg")]
    assert "would overwrite those of" in report.failures[0][1]
    assert len(report.written) == 3  # speech.flac's json and two rhubarb files


def test_a_worker_that_dies_fails_the_lines_left_and_the_batch_reports_them(tmp_path):
    """The out-of-memory killer takes a worker: no traceback, every line is either written
    or listed as failed, failures.csv is written, status 2; a rerun finishes the rest."""
    psutil = pytest.importorskip("psutil")
    source = tmp_path / "many"
    source.mkdir()
    for i in range(12):
        shutil.copy(EXAMPLE, source / f"line{i}.wav")
    out = tmp_path / "out"
    command = [sys.executable, "-m", "paraface", "batch", str(source), "-o", str(out), "-q"]
    process = subprocess.Popen(
        [*command, "--jobs", "2", "--phones", "spectral"], stderr=subprocess.PIPE, text=True
    )
    records = out / ".paraface-batch"
    deadline = time.time() + 120
    while time.time() < deadline and len(list(records.glob("*.json"))) < 2:
        time.sleep(0.05)
    workers = []  # the pool's workers are the forkserver's children
    while time.time() < deadline and not workers:
        for child in psutil.Process(process.pid).children(recursive=True):
            try:  # a child may end between the listing and the question
                if child.ppid() != process.pid:
                    workers.append(child)
            except psutil.NoSuchProcess:
                continue
    assert workers, "no pool worker found"
    workers[-1].kill()
    _, err = process.communicate(timeout=300)
    assert process.returncode == 2 and "Traceback" not in err
    failed = [line for line in err.splitlines() if line.startswith("error:")]
    assert failed and all("a worker process died" in line for line in failed)
    # done is what has its record: a worker killed between its files and its record has
    # not finished, and is listed as failed
    written = {p.stem for p in records.glob("*.json")}
    rows = list(csv.reader((out / "failures.csv").open()))[1:]
    assert len(written) + len(rows) == 12 and len(rows) == len(failed)
    rerun = batch([source], output_dir=out, jobs=1, phones="spectral")
    assert rerun.ok and len(rerun.skipped) == len(written)


def test_a_killed_batch_redoes_only_what_was_unfinished(tmp_path):
    source = tmp_path / "many"
    source.mkdir()
    for i in range(8):
        shutil.copy(EXAMPLE, source / f"line{i}.wav")
    out = tmp_path / "out"
    command = [
        sys.executable,
        "-m",
        "paraface",
        "batch",
        str(source),
        "-o",
        str(out),
        "-q",
        "--jobs",
        "1",
        "--phones",
        "spectral",
    ]
    process = subprocess.Popen(command, stderr=subprocess.DEVNULL)
    records = out / ".paraface-batch"
    deadline = time.time() + 120
    while time.time() < deadline and len(list(records.glob("*.json"))) < 3:
        time.sleep(0.05)
    process.send_signal(signal.SIGKILL)
    process.wait()
    done = sorted(p.stem for p in records.glob("*.json"))
    assert 3 <= len(done) < 8, "the batch should be killed half-way"
    left = list(out.rglob("*.part"))  # what the killed writer left, as an hour later
    hour_ago = time.time() - 3700
    for path in left:
        os.utime(path, (hour_ago, hour_ago))
    writing = out / ".paraface-someone.else.part"  # another run's, being written now
    writing.write_bytes(b"half")
    report = batch([source], output_dir=out, jobs=1, phones="spectral")
    assert sorted(os.path.basename(s)[:-4] for s in report.skipped) == done
    assert len(report.written) == 8 - len(done)
    for i in range(8):  # every output complete, none left half-written
        assert json.loads((out / f"line{i}.animation.json").read_text())["format"]
    assert [p for p in out.rglob("*.part")] == [writing]  # the live one is not touched


def test_a_dask_cluster_gives_the_same_bytes(lines, tmp_path, monkeypatch):
    """Also with inputs named relative to a folder the workers were not started in."""
    distributed = pytest.importorskip("distributed")
    batch([lines / "a.wav", lines / "act1"], output_dir=tmp_path / "local", jobs=2, **FAST)
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster:
        monkeypatch.chdir(lines)
        report = batch(
            ["a.wav", "act1"],
            output_dir=tmp_path / "cluster",
            scheduler=cluster.scheduler_address,
            **FAST,
        )
    assert report.ok, report.failures
    assert len(report.written) == 9
    for name in ("a", "c", "d"):  # a folder's files are named relative to it
        for ext in ("animation.json", "rhubarb.tsv", "rhubarb.json"):
            local = (tmp_path / "local" / f"{name}.{ext}").read_bytes()
            assert (tmp_path / "cluster" / f"{name}.{ext}").read_bytes() == local


def test_export_options_reach_every_line_and_count_as_settings(lines, tmp_path):
    out = tmp_path / "out"
    plain = batch(
        [lines / "a.wav"], output_dir=out, jobs=1, phones="spectral", formats="arkit-json"
    )
    assert json.loads((out / "a.arkit.json").read_text())["mirror"] is False and plain.ok
    mirrored = batch(
        [lines / "a.wav"],
        output_dir=out,
        jobs=1,
        phones="spectral",
        formats="arkit-json",
        mirror=True,
    )
    assert mirrored.skipped == []  # a new setting: redone, not skipped
    assert json.loads((out / "a.arkit.json").read_text())["mirror"] is True


def test_a_line_with_the_batch_settings_loads_no_profile_of_its_own():
    """A line that changes nothing is the batch's settings, whose profile is already
    loaded: the batch parses the profile once, not for each of its lines."""
    settings = Settings.checked(profile="expressive", seed=3)
    assert settings.for_line(None, None, None) is settings
    assert settings.for_line("expressive", 3, None) is settings
    other = settings.for_line("reserved", None, None)
    assert other.loaded_profile.name == "reserved" and other.seed == 3


def test_a_line_the_broken_pool_lost_is_written_where_its_record_says_it_is_done(lines, tmp_path):
    """A broken pool fails every line it had not reported, even one a surviving worker had
    just finished: such a line is reported written (its record is there), the rest failed."""
    out = tmp_path / "out"
    settings = Settings.checked(**FAST)
    done, lost = gather([lines / "a.wav", lines / "b.wav"])
    finished = run_job(done, settings, str(out))
    reported = unreported(done, settings, out)
    assert reported.error is None and sorted(reported.written) == sorted(finished.written)
    assert len(finished.written) == 3  # json and rhubarb's two
    failed = unreported(lost, settings, out)
    assert failed.written == () and "a worker process died" in failed.error
    changed = settings.for_line(None, 7, None)  # other settings: not done with these
    assert unreported(done, changed, out).error is not None
