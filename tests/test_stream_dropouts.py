"""Dropouts: a live source that stalls, a microphone that overflows, samples that are not
numbers. The face keeps moving at the output rate and nothing broken reaches an output."""

from __future__ import annotations

import os
import sys
import threading
import time
import types

import numpy as np
import pytest
from conftest import RATE

from paraface.profile import load_profile
from paraface.stream import StreamEngine
from paraface.stream.dropouts import Dropouts
from paraface.stream.run import run_stream
from paraface.stream.sources import mic_blocks, pcm_blocks

STALL_S = 1.0
LEAD_S = 0.2  # the writer is this far ahead, so a hiccup of a loaded machine is no stall


class _Timed:
    """An output that notes when each frame left."""

    def __init__(self) -> None:
        self.frames: list[tuple[object, float]] = []

    def send(self, frame) -> None:
        self.frames.append((frame, time.perf_counter()))

    def close(self) -> None:
        pass


def _write_paced(fd: int, parts: list[np.ndarray], lead_s: float) -> None:
    """A TTS engine: writes each part at real speed, ``lead_s`` ahead of the clock, and falls
    silent for STALL_S between the parts."""
    with os.fdopen(fd, "wb") as pipe:
        written = 0.0
        for n, part in enumerate(parts):
            if n:
                time.sleep(STALL_S)
            begin = time.perf_counter() - written  # each part leads the clock again
            pcm = (np.clip(part, -1, 1) * 32767).astype("<i2")
            for start in range(0, len(pcm), 160):
                delay = begin + written - lead_s - time.perf_counter()
                if delay > 0:
                    time.sleep(delay)
                pipe.write(pcm[start : start + 160].tobytes())
                pipe.flush()
                written += 160 / RATE


def test_a_stalled_pipe_keeps_frames_flowing_and_resumes(example_signal):
    speech = example_signal.samples
    parts = [speech[:RATE], speech[RATE : 2 * RATE]]
    read_fd, write_fd = os.pipe()
    writer = threading.Thread(target=_write_paced, args=(write_fd, parts, LEAD_S), daemon=True)
    out = _Timed()
    with os.fdopen(read_fd, "rb", buffering=0) as source:
        writer.start()
        summary = run_stream(pcm_blocks(source, rate=RATE), [out], live=True)
    writer.join()
    frames = [f for f, _ in out.frames]
    left = np.array([t for _, t in out.frames])
    times = np.array([f.time_s for f in frames])
    assert [f.index for f in frames] == list(range(len(frames)))
    # the stall was filled with silence: most of the second, once, and the stream time
    # kept to the wall clock (the writer led it by 0.2 s, the stall is noticed 0.2 s late)
    d = summary.dropouts
    assert d.stalls == 1
    assert STALL_S - LEAD_S - 0.35 <= d.stalled_s <= STALL_S - LEAD_S
    assert summary.audio_s == pytest.approx(2.0 + d.stalled_s, abs=0.02)
    assert len(frames) == pytest.approx(60 * summary.audio_s, abs=2)
    # frames kept leaving through the stall: the longest wait is the writer's lead (0.2 s)
    # plus dropout_after_s (0.2 s) (this shared machine can add up to ~0.15 s at any
    # moment); without the silence it is the whole second
    assert np.max(np.diff(left)) < 0.6
    # each frame left at its own time: from 0.2 s early (the lead) to 0.2 s late, plus what
    # the machine adds
    lag = (left - left[0]) - (times - times[0])
    assert lag.max() < 0.4
    # the face stayed alive in the stall (the pause blink) and spoke again after it
    stall = (times > 1.0) & (times < 1.0 + d.stalled_s)
    lids = np.array([f.channels["lid_close_left"] for f in frames])
    jaw = np.array([f.channels["jaw_open"] for f in frames])
    assert lids[stall].max() > 0.9
    assert jaw[stall][-20:-5].max() < 0.05 and jaw[times > 1.0 + d.stalled_s].max() > 0.3


def test_nan_samples_are_silence_and_never_reach_an_output(example_signal):
    speech = example_signal.samples
    broken, zeroed = speech.copy(), speech.copy()
    broken[RATE : RATE + 160] = np.nan
    broken[RATE + 800] = np.inf
    zeroed[RATE : RATE + 160] = zeroed[RATE + 800 : RATE + 960] = 0.0  # the blocks with one

    def frames(samples: np.ndarray) -> tuple[StreamEngine, np.ndarray]:
        engine = StreamEngine(load_profile("albrecht2002"))
        out = []
        for start in range(0, len(samples), 160):
            out += engine.push(samples[start : start + 160])
        return engine, np.array([list(f.channels.values()) for f in out])

    engine, got = frames(broken)
    _, expected = frames(zeroed)
    assert engine.nonfinite_blocks == 2
    assert np.all(np.isfinite(got))
    np.testing.assert_array_equal(got, expected)  # exactly as if the blocks were silent


def test_a_microphone_overflow_is_counted_and_filled(monkeypatch):
    """The sounddevice callback path, with a stand-in device that reports one overflow."""

    class Status:
        def __init__(self, overflow: bool) -> None:
            self.input_overflow = overflow

    class InputStream:
        def __init__(self, *, samplerate, channels, dtype, blocksize, callback) -> None:
            assert (samplerate, channels, blocksize) == (RATE, 1, 160)
            self.callback = callback

        def __enter__(self):
            for n in range(3):
                self.callback(np.full((160, 1), 0.5, np.float32), 160, None, Status(n == 1))
            return self

        def __exit__(self, *exc) -> None:
            pass

    monkeypatch.setitem(sys.modules, "sounddevice", types.SimpleNamespace(InputStream=InputStream))
    dropouts = Dropouts()
    blocks = mic_blocks(dropouts)
    got = [next(blocks) for _ in range(4)]
    assert dropouts.overflows == 1
    assert [float(b.max()) for b in got] == [0.5, 0.0, 0.5, 0.5]  # silence before the block


def test_histories_are_bounded_and_the_summary_counts_everything(example_signal, monkeypatch):
    """An hour must keep its memory (benchmarks/stream_soak.py): the engine keeps only the
    newest decisions; here the bound is made small enough to reach in 8 s."""
    import paraface.stream.engine as engine_module

    def run() -> tuple[StreamEngine, list]:
        engine = StreamEngine(load_profile("albrecht2002"))
        samples = np.tile(example_signal.samples, 2)
        frames = []
        for start in range(0, len(samples), 160):
            frames += [f.channels for f in engine.push(samples[start : start + 160])]
        return engine, frames

    full, frames = run()
    monkeypatch.setattr(engine_module, "KEEP_DECIDED", 8)
    bounded, bounded_frames = run()
    assert len(full.behaviors) > 8 and len(bounded.behaviors) == len(bounded.causes) == 8
    assert bounded.summary() == full.summary()
    assert bounded_frames == frames  # forgetting the past changes no output
    assert len(bounded.analysis.power_db.values) == len(
        full.analysis.power_db.values
    )  # fixed-size logs
