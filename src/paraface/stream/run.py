"""The live loop: a source into the engine, the frames out to every output, a summary at the
end (also on Ctrl-C). ``paraface stream`` is this function."""

from __future__ import annotations

import gc
import time
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field

import numpy as np

from paraface.emotion_track import EmotionTrack
from paraface.profile import Profile, load_profile
from paraface.stream.dropouts import Dropouts, steady
from paraface.stream.engine import LivePhones, StreamEngine
from paraface.stream.outputs import Output


@dataclass
class Summary:
    audio_s: float = 0.0
    wall_s: float = 0.0
    cpu_s: float = 0.0
    interrupted: bool = False
    counts: dict[str, float | int] = field(default_factory=dict)
    dropped: int = 0
    dropouts: Dropouts = field(default_factory=Dropouts)

    def line(self) -> str:
        nonfinite = int(self.counts.get("nonfinite_blocks", 0))
        parts = [f"{k} {v}" for k, v in self.counts.items() if k != "nonfinite_blocks"]
        load = 100.0 * self.cpu_s / self.audio_s if self.audio_s else 0.0
        end = "interrupted" if self.interrupted else "done"
        return (
            f"stream {end}: {self.audio_s:.2f} s of audio in {self.wall_s:.2f} s, "
            f"CPU {load:.1f} % of real time; {', '.join(parts)}; "
            f"{self.dropouts.text(nonfinite)}; {self.dropped} packet(s) dropped"
        )


def run_stream(
    blocks: Iterable[np.ndarray],
    outputs: Sequence[Output],
    *,
    profile: str | Profile = "neutral",
    seed: int | Sequence[int] = 0,
    emotion: str | EmotionTrack | None = None,
    phones: LivePhones = "spectral",
    live: bool = False,
    dropouts: Dropouts | None = None,
) -> Summary:
    """Stream ``blocks`` to ``outputs`` (``phones``: :class:`StreamEngine`'s). A ``live``
    source (microphone, stdin) is read in a thread and its stalls are filled with silence;
    ``dropouts`` may already hold what the source itself counted (microphone overflows)."""
    chosen = profile if isinstance(profile, Profile) else load_profile(profile)
    engine = StreamEngine(chosen, seed=seed, emotion=emotion, phones=phones)
    summary = Summary(dropouts=dropouts or Dropouts())
    if live:
        blocks = steady(blocks, summary.dropouts, after_s=engine.params.dropout_after_s)
    gc.freeze()  # what exists now is never collected again: the collector's pauses stay short
    wall, cpu = time.perf_counter(), time.process_time()
    sent = 0  # frames every output has had: a Ctrl-C between two sends leaves it true

    def send(frames: list) -> None:
        nonlocal sent
        for frame in frames:
            for out in outputs:
                out.send(frame)
            sent = frame.index + 1

    try:
        for block in blocks:
            send(engine.push(block))
        send(engine.finish())  # the source has ended: the last frames, up to its end
    except KeyboardInterrupt:
        summary.interrupted = True
    finally:
        for out in outputs:
            out.close()
    summary.wall_s = time.perf_counter() - wall
    summary.cpu_s = time.process_time() - cpu
    summary.counts = engine.summary() | {"frames": sent}
    summary.audio_s = float(summary.counts.pop("audio_s"))
    summary.dropped = sum(getattr(out, "dropped", 0) for out in outputs)
    return summary
