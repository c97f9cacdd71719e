"""Latency and CPU of ``paraface stream``, with wall-clock timestamps in and out.

The example (tiled to ``--seconds``) is played at real speed in 10 ms blocks. Each block is
stamped with the time its last sample was heard (so a late wake-up counts against us); each
frame is stamped after its Live Link packet left for a receiving socket. For every
behaviour the engine decided, the latency is from the block holding the audio behind it
(an accent's maximum, a pause's first quiet frame) to the first frame that moves; for the
jaw, from the first block of each speech onset to the first frame with the jaw open.
Targets: at most 150 ms, CPU at most 25 % of one core at real time (how far the live
behaviours agree with the offline ones needs no real time: ``live_agreement.py``).

Several runs in one invocation, each with the median, 95th percentile and maximum latency:
the worst case on a shared machine differs from run to run. A block whose frames left more
than ``SLOW_MS`` after its audio was heard stalled; each run also gives the maximum over the
behaviours with no stalled block between their cause and their frame, which is what the
software itself adds. Then the CPU with a microphone that hears only the room, and a
NumPy-only loop paced the same way, which shows the machine's own stalls.

Run: ``python benchmarks/stream_latency.py [--seconds 16] [--runs 3] [--lookahead-ms 70]``.
"""

from __future__ import annotations

import argparse
import socket
import threading
import time
from dataclasses import dataclass

import numpy as np

from paraface.audio import ANALYSIS_RATE_HZ, load
from paraface.profile import Profile, load_profile
from paraface.stream import StreamEngine
from paraface.stream.outputs import LiveLink
from paraface.stream.sources import BLOCK_S

EXAMPLE = "examples/arctic_a0007.wav"
MAX_LATENCY_S = 0.15
MAX_CPU = 0.25
MATCH_S = 0.15
SLOW_MS = 20.0  # a block this slow was stalled: the work itself takes about 2 ms


@dataclass
class Run:
    engine: StreamEngine
    entered: np.ndarray  # per block: when its last sample was heard
    left: dict[int, float]  # per frame index: when its packet left
    sent_in: dict[int, int]  # per frame index: the block that sent it
    behind: np.ndarray  # per block: seconds from its audio being heard to its frames sent
    cpu_s: float
    own_s: np.ndarray  # per block: this thread's CPU seconds


def play(samples: np.ndarray, profile: Profile) -> Run:
    """One run at real time, the streaming thread's CPU and every timestamp in and out."""
    receiver = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    receiver.bind(("127.0.0.1", 0))
    receiver.settimeout(0.5)

    def drain() -> None:
        while True:
            try:
                receiver.recv(65536)
            except OSError:
                return

    threading.Thread(target=drain, daemon=True).start()
    out = LiveLink(receiver.getsockname(), subject="bench", fps=round(profile.stream.fps))
    engine = StreamEngine(profile)
    step = round(BLOCK_S * ANALYSIS_RATE_HZ)
    entered, left, sent_in, behind, work, own = [], {}, {}, [], [], []
    cpu = time.thread_time()  # this thread only: the receiver thread is not paraface
    begin = time.perf_counter()
    for start in range(0, len(samples), step):
        due = begin + (start + step) / ANALYSIS_RATE_HZ  # the block's last sample was heard
        delay = due - time.perf_counter()
        if delay > 0:
            time.sleep(delay)
        entered.append(due)  # the audio existed from then on, even if this thread woke late
        woke, mine = time.perf_counter(), time.thread_time()
        for frame in engine.push(samples[start : start + step]):
            out.send(frame)
            left[frame.index] = time.perf_counter()
            sent_in[frame.index] = len(entered) - 1
        work.append(time.perf_counter() - max(due, woke))
        behind.append(time.perf_counter() - due)
        own.append(time.thread_time() - mine)
    cpu = time.thread_time() - cpu
    out.close()
    receiver.close()
    w, c = 1000 * np.array(work), 1000 * np.array(own)
    print(
        f"  processing per 10 ms block (engine and send): median {np.median(w):.2f} ms, "
        f"99th percentile {np.percentile(w, 99):.2f} ms, max {w.max():.2f} ms; "
        f"its own CPU: median {np.median(c):.2f} ms, max {c.max():.2f} ms"
    )
    slow = w > SLOW_MS
    if slow.any():
        print(
            f"  blocks over {SLOW_MS:.0f} ms: {int(slow.sum())}, wall {np.median(w[slow]):.0f} ms "
            f"median, of it this thread's CPU {np.median(c[slow]):.1f} ms median; CPU without "
            f"them {100 * c[~slow].sum() / 1000 / (len(w) * BLOCK_S):.1f} % of one core"
        )
    return Run(engine, np.array(entered), left, sent_in, np.array(behind), cpu, np.array(own))


def control_stalls(seconds: float) -> None:
    """The machine's own stalls: a fixed NumPy workload of about a block's cost, paced like
    the stream, with nothing of paraface in it. On a virtual machine its slow blocks count
    as this thread's CPU too."""
    a = np.random.default_rng(0).random(8000)
    work, begin = [], time.perf_counter()
    for k in range(round(seconds / BLOCK_S)):
        delay = begin + (k + 1) * BLOCK_S - time.perf_counter()
        if delay > 0:
            time.sleep(delay)
        start = time.perf_counter()
        for _ in range(6):
            np.fft.rfft(a, 16384)
        work.append(time.perf_counter() - start)
    w = 1000 * np.array(work)
    print(
        f"control (NumPy only, paced the same): median {np.median(w):.2f} ms per block, "
        f"blocks over {SLOW_MS:.0f} ms: {int((w > SLOW_MS).sum())}, max {w.max():.0f} ms"
    )


def idle_cpu(speech: np.ndarray, seconds: float, profile: Profile) -> None:
    """A live microphone hears the room most of the time: CPU over ``seconds`` of -60 dBFS
    noise at real time, after one sentence to learn the levels from."""
    rng = np.random.default_rng(0)
    room = (1e-3 * rng.standard_normal(round(seconds * ANALYSIS_RATE_HZ))).astype(np.float32)
    print(f"idle: one sentence, then {seconds:.1f} s of room noise at -60 dBFS")
    quiet = play(np.concatenate((speech, room)), profile).own_s[-round(seconds / BLOCK_S) :]
    print(f"  CPU of the streaming thread in the room noise {100 * quiet.sum() / seconds:.1f} %")


def first_moving_frame(start_s: float, fps: float) -> int:
    return int(np.floor(start_s * fps + 1e-9)) + 1


def latencies(run: Run, fps: float) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Per behaviour kind, seconds from the block with its cause to its first moving frame,
    and whether a block on the way (from the cause's to the one that sent the frame) was
    done more than ``SLOW_MS`` after its audio was heard: a stall. Unlike the per-block
    processing figures, which time from the wake-up, this counts a late wake-up too."""
    step = round(BLOCK_S * ANALYSIS_RATE_HZ)
    stalled = run.behind > SLOW_MS / 1e3
    by_kind: dict[str, list[tuple[float, bool]]] = {}
    for b, cause_s in zip(run.engine.behaviors, run.engine.causes, strict=True):
        if b.cause in ("involuntary", "random"):
            continue  # no audio causes it
        block = min(int(cause_s * ANALYSIS_RATE_HZ) // step, len(run.entered) - 1)
        frame = first_moving_frame(b.start_s, fps)
        if frame in run.left:
            on_the_way = bool(stalled[block : run.sent_in[frame] + 1].any())
            latency = run.left[frame] - run.entered[block]
            by_kind.setdefault(f"{b.kind}/{b.cause}", []).append((latency, on_the_way))
    return {
        kind: (np.array([x for x, _ in pairs]), np.array([on for _, on in pairs]))
        for kind, pairs in by_kind.items()
    }


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--seconds", type=float, default=16.0)
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--lookahead-ms", type=float, default=None)
    args = parser.parse_args()
    one = load(EXAMPLE).samples
    samples = np.tile(one, int(np.ceil(args.seconds * ANALYSIS_RATE_HZ / len(one))))
    samples = samples[: round(args.seconds * ANALYSIS_RATE_HZ)]
    # every prominent accent nods: the detector's latency is measured, not the default's draw
    # of which accents move (on the example it may draw none)
    overrides = {"head.select_mid_st": 0.0, "head.select_width_st": 0.0}
    if args.lookahead_ms is not None:
        overrides["stream.lookahead_s"] = args.lookahead_ms / 1e3
    profile = load_profile("neutral", overrides)
    params = profile.stream
    duration = len(samples) / ANALYSIS_RATE_HZ
    print(
        f"{args.runs} run(s) of {duration:.1f} s at real time, "
        f"look-ahead {1000 * params.lookahead_s:.0f} ms, {params.fps:g} fps"
    )
    worst = worst_unstalled = 0.0
    for number in range(1, args.runs + 1):
        run = play(samples, profile)
        share = 100 * run.cpu_s / duration
        print(f"run {number}: CPU of the streaming thread {share:.1f} % of one core")
        every, stalls = [], []
        for kind, (values, stalled) in sorted(latencies(run, params.fps).items()):
            v = 1000 * values
            every.append(v)
            stalls.append(stalled)
            print(
                f"  latency {kind}: n={len(v)} median {np.median(v):.0f} ms, "
                f"95th percentile {np.percentile(v, 95):.0f} ms, max {v.max():.0f} ms"
            )
        if not every:
            print("  no behaviour caused by the audio reached a frame")
            continue
        v, stalled = np.concatenate(every), np.concatenate(stalls)
        over = v > 1000 * MAX_LATENCY_S
        clean = v[~stalled]
        worst = max(worst, float(v.max()))
        worst_unstalled = max(worst_unstalled, float(clean.max()) if clean.size else 0.0)
        print(
            f"  all {len(v)}: max {v.max():.0f} ms; over {1000 * MAX_LATENCY_S:.0f} ms: "
            f"{int(over.sum())}, of them {int((over & stalled).sum())} with a stalled block on "
            f"the way; the {clean.size} with none: max {clean.max() if clean.size else 0:.0f} ms"
        )
        jaw_latency(samples, run, profile)
    idle_cpu(one, duration, profile)
    control_stalls(duration)
    print(
        f"worst latency over the runs {worst:.0f} ms, {worst_unstalled:.0f} ms where no block "
        f"on the way stalled (target <= {1000 * MAX_LATENCY_S:.0f} ms); "
        f"CPU target <= {100 * MAX_CPU:.0f} %"
    )


def jaw_latency(samples: np.ndarray, run: Run, profile: Profile) -> None:
    """Speech onsets (ends of the engine's pauses) to the first frame with the jaw open."""
    reference = StreamEngine(profile)
    frames, step = [], round(BLOCK_S * ANALYSIS_RATE_HZ)
    for start in range(0, len(samples), step):
        frames += reference.push(samples[start : start + step])
    jaw = np.array([f.channels["jaw_open"] for f in frames])
    onsets = [end for _, end in reference.pauses if end is not None]
    values = []
    for onset in onsets:
        block = int(onset * ANALYSIS_RATE_HZ) // step
        after = np.flatnonzero((np.arange(len(jaw)) / profile.stream.fps >= onset) & (jaw > 0.05))
        if after.size and int(after[0]) in run.left:
            values.append(run.left[int(after[0])] - run.entered[block])
    if values:
        v = 1000 * np.array(values)
        print(f"  latency jaw/onset: n={len(v)} median {np.median(v):.0f} ms, max {v.max():.0f} ms")


if __name__ == "__main__":
    main()
