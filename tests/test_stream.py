"""paraface stream: the incremental engine against the offline pipeline, and its outputs
read back by real receivers (a UDP socket decoding docs/formats.md's Live Link layout, a
python-osc server for VMC)."""

from __future__ import annotations

import io
import os
import signal
import socket
import struct
import subprocess
import sys
import threading

import numpy as np
import orjson
import pytest
import soundfile as sf
from conftest import (
    EXAMPLE,
    RATE,
    hold_vowels,
    insert_silences,
    long_voiced_centres,
    semitone_contour,
    streamed,
    synthesize,
    world,
)

import paraface
from paraface.analysis.online import OnlineAnalysis
from paraface.audio import from_array, load
from paraface.behavior import stream_seed
from paraface.errors import InputError
from paraface.profile import load_profile
from paraface.stream import StreamEngine
from paraface.stream.dropouts import Dropouts
from paraface.stream.outputs import JsonLines, LiveLink, Vmc, parse_address
from paraface.stream.run import run_stream
from paraface.stream.sources import pcm_blocks, sample_blocks
from paraface.synthesis.layers import compose

MATCH_S = 0.15  # the agreement window and the audio-visual timing tolerance


def _streamed(samples: np.ndarray) -> StreamEngine:
    return streamed(samples, load_profile("albrecht2002"))[0]


@pytest.fixture(scope="module")
def tiled(example_signal):
    samples = np.tile(example_signal.samples, 4)
    offline = paraface.animate(
        from_array(samples, sample_rate=RATE), phones="spectral", profile="albrecht2002"
    )
    return offline, _streamed(samples)


def _longest_wait_s(cause: str = "pause") -> float:
    """The look-ahead, and for what RAPT decides (filled pauses) the 10 ms its last frame
    may wait for the next pitch step (every 20 ms); an accent waits for the fall after its
    peak, at most ``accent_max_wait_s`` and that step."""
    params = load_profile("albrecht2002").stream
    wait = params.accent_max_wait_s if cause == "accent" else params.lookahead_s
    return wait + params.pitch_every_s - 0.01


def _matched(reference: list[float], found: list[float]) -> float:
    found_a = np.asarray(found)
    hits = [t for t in reference if found_a.size and np.min(np.abs(found_a - t)) <= MATCH_S]
    return len(hits) / len(reference)


def test_the_live_pitch_track_is_the_offline_one(tiled):
    """RAPT re-run on the newest 0.3 s only, settled after 0.15 s, within the range learned
    so far: the frames it keeps are those of the whole-file track (measured: voicing agrees
    on 99.3 % of the frames, voiced frames median 0.002 st apart)."""
    offline, engine = tiled
    reference = offline.analysis.pitch.f0_hz
    n = min(len(reference), engine.analysis.pitched)
    streamed = engine.analysis.f0_hz.span(0, n)
    reference = reference[:n]
    assert np.mean((reference > 0) == (streamed > 0)) >= 0.98
    both = (reference > 0) & (streamed > 0)
    apart = np.abs(12 * np.log2(streamed[both] / reference[both]))
    assert both.sum() >= 0.9 * (reference > 0).sum()
    assert np.mean(apart < 1.0) >= 0.99 and np.median(apart) < 0.05


def test_rapt_rests_while_the_microphone_hears_only_the_room(example_signal, monkeypatch):
    """A live microphone is quiet most of the time. RAPT runs every 20 ms in speech; in 4 s
    of room noise (-60 dBFS) inserted after the first sentence it runs only until the pause
    has settled, and the speech after it is tracked again."""
    import paraface.analysis.online as online_module

    calls: list[float] = []
    tracker = online_module.rapt

    def counted(signal, floor_hz, ceiling_hz):
        calls.append(len(calls))
        return tracker(signal, floor_hz, ceiling_hz)

    monkeypatch.setattr(online_module, "rapt", counted)
    one = example_signal.samples
    samples, [(start, end)] = insert_silences(one, [len(one) / RATE], [4.0], -60.0)
    samples = np.concatenate((samples, one))
    engine = StreamEngine(load_profile("albrecht2002"))
    during = []
    for k in range(0, len(samples), 160):
        before = len(calls)
        engine.push(samples[k : k + 160])
        if start + 0.5 <= k / RATE < end:
            during.append(len(calls) - before)
    assert sum(during) <= 5  # measured 0 once the pause is half a second old
    steps_outside = (len(samples) / RATE - 4.0) / 0.02
    assert len(calls) >= 0.8 * steps_outside  # measured 85 %: the example's own quiet ends
    nods = [b.start_s for b in engine.behaviors if b.kind == "head_nod"]
    before, after = sum(t < start for t in nods), sum(t >= end for t in nods)
    assert before >= 2 and abs(after - before) <= 1  # the same sentence nods alike after it


def test_quiet_speech_below_the_pause_threshold_is_still_tracked(example_signal, monkeypatch):
    """RAPT rests only at the noise floor: a sentence 25 dB softer than the rest, in room
    noise at -50 dBFS, much of its voicing below the pause threshold, gets the pitch and the
    nods it gets with RAPT always running (measured: 116 and 118 voiced frames, the same 25
    nods; resting below the threshold instead kept 85)."""
    one = example_signal.samples
    rng = np.random.default_rng(0)
    samples = np.concatenate([one, one, one, 10 ** (-25 / 20) * one, one])
    samples = (samples + 10 ** (-50 / 20) * rng.standard_normal(len(samples))).astype(np.float32)
    soft = slice(3 * len(one) // 160, 4 * len(one) // 160)

    def stream() -> tuple[np.ndarray, list[float]]:
        engine = _streamed(samples)
        nods = [b.start_s for b in engine.behaviors if b.kind == "head_nod"]
        return engine.analysis.f0_hz.span(soft.start, soft.stop), nods

    resting, resting_nods = stream()
    monkeypatch.setattr(OnlineAnalysis, "at_floor", lambda self, a, b: False)
    tracked, tracked_nods = stream()
    assert (tracked > 0).sum() >= 100
    assert (resting > 0).sum() >= 0.97 * (tracked > 0).sum()
    assert resting_nods == tracked_nods


def test_every_decision_waits_no_longer_than_the_look_ahead(tiled):
    """The algorithm's share of the latency, in stream time: a behaviour caused by the audio
    starts moving at most the look-ahead after the audio behind it, and what RAPT decides up
    to one pitch step more (RAPT runs every 20 ms, so the look-ahead's last frame may wait
    10 ms for it). An accent waits for the fall after its peak, at most accent_max_wait_s:
    most accents fall within the look-ahead (median 80 ms). The output frame (at most 1/60 s
    later), the 10 ms block and the processing make up the rest, and only they depend on
    the machine (benchmarks/stream_latency.py)."""
    _, engine = tiled
    waits: dict[bool, list[float]] = {True: [], False: []}
    for b, cause_s in zip(engine.behaviors, engine.causes, strict=True):
        if b.cause not in ("involuntary", "random"):
            waits[b.cause == "accent"].append(b.start_s - cause_s)
    offline, _ = tiled
    assert len(waits[True]) >= 2 * len([b for b in offline.schedule if b.kind == "head_nod"])
    assert min(waits[False]) >= 0.0 and max(waits[False]) <= _longest_wait_s() + 1e-9
    assert min(waits[True]) >= 0.0 and max(waits[True]) <= _longest_wait_s("accent") + 1e-9
    assert np.median(waits[True]) <= _longest_wait_s() + 1e-9


def test_a_held_vowel_gets_word_search_live_and_read_speech_none(tiled):
    """Held vowels ("errr") of 0.4, 0.7 and 1.0 s: word search starts once one has been
    steady for the offline minimum (0.2 s), decided after the look-ahead, and ends when the
    voice moves on; the example as read, four times over, has none (as offline)."""
    at = long_voiced_centres(world().voiced, min_frames=16)
    signal, truth = hold_vowels([at[0], at[2], at[4]], [0.4, 0.7, 1.0])
    engine = _streamed(signal.samples)
    profile = load_profile("albrecht2002")
    found = [b for b in engine.behaviors if (b.kind, b.cause) == ("thinking", "filled_pause")]
    assert len(found) == len(truth)
    for b, (start, end) in zip(found, truth, strict=True):
        decided = start + profile.pauses.filled_min_s + _longest_wait_s()
        assert decided - 0.03 <= b.start_s <= decided + 0.03  # measured 0.28-0.31 s after
        assert end <= b.end_s <= end + 0.25  # the vowel's end, then the gaze's way back
    waits = [
        b.start_s - c
        for b, c in zip(engine.behaviors, engine.causes, strict=True)
        if b.cause != "accent"
    ]
    assert max(waits) <= _longest_wait_s() + 1e-9
    _, read = tiled
    assert not [b for b in read.behaviors if b.cause == "filled_pause"]


def test_a_terminal_rise_raises_the_head_live_and_a_level_ending_does_not():
    """The offline question test's contours: the last voiced stretch climbing 6 st, or not.
    Live, the raise and the gaze to the listener start when the quiet after the rise has
    lasted the offline rule's pause (``question.min_pause_s``), and that pause gets no
    thinking."""
    w = world()
    n = len(w.f0)
    base = np.linspace(7.0, 5.0, n)
    last = np.flatnonzero(w.voiced)[-1]
    ramp = np.clip((np.arange(n) - (last - 40)) / 40.0, 0.0, 1.0)
    profile = load_profile("albrecht2002")
    hush = 1e-4 * np.random.default_rng(1).standard_normal(RATE * 2)  # 2 s more of quiet

    def streamed(contour: np.ndarray) -> StreamEngine:
        speech = synthesize(semitone_contour(contour, w.voiced), w.sp, w.ap).samples
        return _streamed(np.concatenate([speech, hush]))

    asked = streamed(base + 6.0 * ramp)
    raised = [b for b in asked.behaviors if b.cause == "terminal_rise"]
    assert sorted(b.kind for b in raised) == ["head_raise", "mutual_gaze"]
    # the voice ends at 3.40 s; quiet from 3.47 s by the pause threshold, decided 0.3 s on
    pause = profile.question.min_pause_s
    for b in raised:
        assert last * 0.01 + pause < b.start_s <= last * 0.01 + 0.05 + pause + 0.03
        assert b.stroke_s - b.start_s == pytest.approx(profile.head.min_rise_s)
    assert asked.summary()["thinking"] == 0  # 2.5 s of quiet, but it is the listener's turn
    stated = streamed(base)
    assert not [b for b in stated.behaviors if b.cause == "terminal_rise"]
    assert stated.summary()["thinking"] == 1


def test_nods_start_within_150_ms_of_the_offline_accents(tiled):
    offline, engine = tiled
    strokes = [b.stroke_s for b in offline.schedule if b.kind == "head_nod"]
    starts = [b.start_s for b in engine.behaviors if b.kind == "head_nod"]
    assert _matched(strokes, starts) >= 0.9  # measured 18 of 19
    # the stream nods more (measured 26 against 19): the spline of the stretch heard so far
    # has turns the whole stretch's spline smooths away, but each within half a second of
    # an offline accent, never outside speech
    assert _matched(starts, [s + d for s in strokes for d in np.arange(-0.3, 0.75, 0.15)]) == 1.0
    assert len(starts) <= 2 * len(strokes)


def test_brows_rise_with_the_nods_as_offline(tiled):
    offline, engine = tiled
    nods = [b for b in engine.behaviors if b.kind == "head_nod"]
    brows = [b for b in engine.behaviors if (b.kind, b.cause) == ("brow_raise", "accent")]
    # the same accents raise the brows (paper: both sections nod on every accent)
    assert [b.start_s for b in brows] == [b.start_s for b in nods]
    # once the speaker's median is learned (the second half), each offline raise has a
    # streamed one within 150 ms, and their sizes agree: the left brow follows the accent's
    # height (offline 0.19..0.67; measured difference <= 0.025), the right one is fixed
    # (0.4 times the loudness gain; offline's loudness curve dips more, measured <= 0.045)
    starts = np.array([b.start_s for b in brows])
    late = [b for b in offline.schedule if (b.kind, b.cause) == ("brow_raise", "accent")]
    late = [b for b in late if b.stroke_s > 8.0]
    assert len(late) >= 0.4 * len(brows) / 2  # the last two of the four sentences
    for ref in late:
        near = brows[int(np.argmin(np.abs(starts - ref.stroke_s)))]
        assert abs(near.start_s - ref.stroke_s) <= MATCH_S
        for side, tol in (("left", 0.05), ("right", 0.06)):
            key = f"brow_raise_{side}"
            assert near.targets[key] == pytest.approx(ref.targets[key], abs=tol)


def test_head_turns_wait_for_a_rising_nod(example_signal):
    samples = np.tile(example_signal.samples, 4)
    profile = load_profile("albrecht2002", {"turns.rate_per_min": 60})
    engine, _ = streamed(samples, profile, seed=1)
    turns = [b for b in engine.behaviors if b.kind in ("head_turn", "head_tilt")]
    nods = [b for b in engine.behaviors if b.kind == "head_nod"]
    assert len(turns) >= 3  # measured 4 in 16 s
    p = profile.turns
    for turn in turns:
        assert not any(n.start_s <= turn.start_s < n.stroke_s for n in nods)
        # the offline shape (turns.draw_turn): phases and sizes in the profile's ranges,
        # scaled by loudness at most by the head_yaw/head_roll weight (0.3)
        assert turn.stroke_s - turn.start_s == pytest.approx(p.rise_s)
        assert turn.end_s - turn.relax_s == pytest.approx(p.fall_s)
        assert p.min_hold_s - 1e-9 <= turn.relax_s - turn.stroke_s <= p.max_hold_s + 1e-9
        ((channel, value),) = turn.targets.items()
        top = p.max_roll_deg if channel == "head_roll" else p.max_yaw_deg
        assert 0.7 * p.min_fraction * top - 1e-9 <= abs(value) <= top + 1e-9
    # the head turns in the frames too: yaw or roll moves while the nods go on
    assert engine.summary()["turns"] == len(turns)


def test_pause_blinks_follow_the_offline_pauses(tiled):
    offline, engine = tiled
    pauses = [p.start_s for p in offline.analysis.pauses]
    blinks = [b.start_s for b in engine.behaviors if b.kind == "blink"]
    assert len(pauses) == 3
    assert _matched(pauses, blinks) == 1.0
    # the streamed pauses are the offline ones, to the frame
    starts = [start for start, _ in engine.pauses]
    assert np.allclose(starts[:3], pauses, atol=0.011)


def test_frames_are_continuous_at_the_output_rate(example_signal):
    samples = example_signal.samples
    _, frames = streamed(samples, load_profile("albrecht2002"))
    assert [f.index for f in frames] == list(range(len(frames)))
    assert len(frames) == pytest.approx(60 * len(samples) / RATE, abs=2)
    pitch = np.array([f.channels["head_pitch"] for f in frames])
    assert np.max(np.abs(np.diff(pitch))) < 0.5  # degrees per 1/60 s: eased, never a jump
    jaw = np.array([f.channels["jaw_open"] for f in frames])
    assert jaw.max() > 0.3 and jaw.min() >= 0.0


def test_every_frame_is_final_when_it_leaves(example_signal):
    """A frame is sent as soon as no later decision can start before it (the next analysis
    frame), so the sent frames are the final schedule's: composed again from every behaviour
    as decided and changed, they are the same (the mouth per frame aside)."""
    from paraface.stream.engine import MOUTH_CHANNELS

    profile = load_profile("albrecht2002")
    engine, frames = streamed(example_signal.samples, profile)
    assert engine.summary()["nods"] >= 4
    times = np.array([f.time_s for f in frames])
    again = compose(tuple(engine.behaviors), times, profile)
    for channel, values in again.items():
        if channel not in MOUTH_CHANNELS:
            sent = [f.channels[channel] for f in frames]
            np.testing.assert_allclose(sent, values, atol=1e-9, err_msg=channel)


def _receive(sock: socket.socket, into: list[bytes]) -> None:
    while (data := sock.recv(65536)) != b"end":
        into.append(data)


def _decode_livelink(packet: bytes) -> dict:
    """docs/formats.md's layout, read independently of the encoder."""
    (version,) = struct.unpack_from("<I", packet, 0)
    device = packet[4:41].decode()
    (name_len,) = struct.unpack_from(">i", packet, 41)
    name = packet[45 : 45 + name_len].decode()
    at = 45 + name_len
    frame, sub, fps, denominator, count = struct.unpack_from(">ifiiB", packet, at)
    values = struct.unpack_from(f">{count}f", packet, at + 17)
    assert at + 17 + 4 * count == len(packet)
    return dict(
        version=version, device=device, name=name, frame=frame, sub=sub, fps=fps,
        denominator=denominator, count=count, values=values,
    )  # fmt: skip


def test_livelink_packets_decode_by_formats_md(example_signal):
    receiver = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    receiver.bind(("127.0.0.1", 0))
    receiver.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 1 << 22)
    packets: list[bytes] = []
    thread = threading.Thread(target=_receive, args=(receiver, packets), daemon=True)
    thread.start()
    lines = io.BytesIO()
    out = LiveLink(receiver.getsockname(), subject="Ada", fps=60)
    run_stream(sample_blocks(load(EXAMPLE).samples, realtime=False), [out, JsonLines(lines)])
    # the end marker: datagrams on the loopback arrive in order, so it comes after the frames
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as last:
        last.sendto(b"end", receiver.getsockname())
    thread.join(timeout=10.0)
    receiver.close()
    frames = [orjson.loads(line) for line in lines.getvalue().splitlines()]
    assert out.dropped == 0 and len(packets) == len(frames) == out.sent
    decoded = [_decode_livelink(p) for p in packets]
    first = decoded[0]
    assert first["version"] == 6 and first["device"].startswith("$") and first["name"] == "Ada"
    assert (first["fps"], first["denominator"], first["count"]) == (60, 1, 61)
    assert [d["frame"] for d in decoded] == [f["frame"] for f in frames]
    # order of docs/formats.md: EyeBlinkLeft first, JawOpen 18th, HeadPitch 54th
    blink = np.array([d["values"][0] for d in decoded])
    jaw = np.array([d["values"][17] for d in decoded])
    head_pitch = np.array([d["values"][53] for d in decoded])
    ch = {c: np.array([f["channels"][c] for f in frames]) for c in frames[0]["channels"]}
    np.testing.assert_allclose(blink, ch["lid_close_left"], atol=1e-4)  # JSON rounds to 1e-4
    np.testing.assert_allclose(jaw, ch["jaw_open"], atol=1e-4)
    # radians, + chin down as the app has it (paraface's head_pitch is + chin up)
    np.testing.assert_allclose(head_pitch, -np.radians(ch["head_pitch"]), atol=1e-6)
    assert blink.max() > 0.9 and np.ptp(head_pitch) > 0.01


def test_vmc_bundles_reach_a_python_osc_server(example_signal):
    from pythonosc.dispatcher import Dispatcher
    from pythonosc.osc_server import BlockingOSCUDPServer

    values: dict[str, list[float]] = {}
    applies = []
    dispatcher = Dispatcher()
    dispatcher.map("/VMC/Ext/Blend/Val", lambda _a, n, v: values.setdefault(n, []).append(v))
    dispatcher.map("/VMC/Ext/Blend/Apply", lambda _a: applies.append(len(values["jawOpen"])))
    server = BlockingOSCUDPServer(("127.0.0.1", 0), dispatcher)  # one thread: in order
    server.socket.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 1 << 22)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    lines = io.BytesIO()
    out = Vmc(server.server_address)
    run_stream(sample_blocks(load(EXAMPLE).samples, realtime=False), [out, JsonLines(lines)])
    frames = [orjson.loads(line) for line in lines.getvalue().splitlines()]
    deadline = threading.Event()
    for _ in range(200):  # a loaded machine: up to 10 s for the server thread
        if len(applies) >= len(frames):
            break
        deadline.wait(0.05)
    server.shutdown()
    server.server_close()
    assert len(applies) == len(frames) == out.sent
    assert len(values) == 52 + 32  # the ARKit names and the VRM 0.x and 1.0 presets
    jaw = np.array(values["jawOpen"])
    np.testing.assert_allclose(jaw, [f["channels"]["jaw_open"] for f in frames], atol=1e-4)


def test_nobody_listening_never_stops_the_loop():
    probe = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    probe.bind(("127.0.0.1", 0))
    closed = probe.getsockname()
    probe.close()  # the port is now closed: sends may be refused
    out = LiveLink(closed, subject="x", fps=60)
    summary = run_stream(sample_blocks(load(EXAMPLE).samples, realtime=False), [out])
    assert summary.counts["frames"] == out.sent + out.dropped > 200


def test_pcm_on_stdin_is_resampled_to_the_same_length(example_signal):
    import soxr

    x48 = soxr.resample(example_signal.samples, RATE, 48_000)
    pcm = (np.clip(x48, -1, 1) * 32767).astype("<i2").tobytes()
    blocks = list(pcm_blocks(io.BytesIO(pcm), rate=48_000))
    total = sum(len(b) for b in blocks)
    assert total == pytest.approx(len(example_signal.samples), abs=16)
    with pytest.raises(InputError):
        list(pcm_blocks(io.BytesIO(b""), rate=100))


def test_jsonl_is_deterministic():
    def once() -> bytes:
        lines = io.BytesIO()
        run_stream(sample_blocks(load(EXAMPLE).samples, realtime=False), [JsonLines(lines)], seed=3)
        return lines.getvalue()

    assert once() == once()


def _first_dart_s(run: subprocess.CompletedProcess) -> float:
    """When the eyes first move by more than half a degree in one frame."""
    frames = [orjson.loads(line) for line in run.stdout.splitlines()]
    yaws = [f["channels"]["eye_yaw"] for f in frames]
    moves = zip(frames[1:], yaws, yaws[1:], strict=False)
    return next(f["time_s"] for f, a, b in moves if abs(b - a) > 0.5)


def test_files_streamed_one_by_one_do_not_share_their_draws(example_signal, tmp_path):
    """A file is known before it is streamed, so the default seeds by its samples as offline
    by the recording: two lines with one seed start their eye darts at different times,
    the same line twice at the same; the paper's preset draws by the seed alone."""
    other = tmp_path / "other.wav"
    cut = example_signal.samples[int(0.3 * RATE) :]  # the same voice, another line
    sf.write(other, cut, RATE)
    first = _paraface("stream", "--input", str(EXAMPLE), "--jsonl", "-q")
    again = _paraface("stream", "--input", str(EXAMPLE), "--jsonl", "-q")
    second = _paraface("stream", "--input", str(other), "--jsonl", "-q")
    assert first.stdout == again.stdout
    assert abs(_first_dart_s(first) - _first_dart_s(second)) > 0.05
    neutral, paper = load_profile("neutral"), load_profile("albrecht2002")
    assert stream_seed(example_signal.samples, paper, 4) == 4
    assert stream_seed(example_signal.samples, neutral, 4) != stream_seed(cut, neutral, 4)
    assert stream_seed(example_signal.samples, neutral, 4)[0] == 4


def test_addresses(monkeypatch):
    assert parse_address("--vmc", "10.0.0.2:39540", 1) == ("10.0.0.2", 39540)
    assert parse_address("--vmc", "localhost", 39539) == ("127.0.0.1", 39539)
    assert parse_address("--vmc", ":39540", 1) == ("127.0.0.1", 39540)
    with pytest.raises(InputError):
        parse_address("--vmc", "host:99999", 1)
    with pytest.raises(InputError, match="IPv6 is not supported"):
        parse_address("--livelink", "::1", 11111)
    with pytest.raises(InputError, match="1 to 1023 bytes"):
        LiveLink(("127.0.0.1", 11111), subject="x" * 1024, fps=60.0)

    def no_such_host(host, *args):
        raise socket.gaierror(socket.EAI_NONAME, "Name or service not known")

    monkeypatch.setattr(socket, "getaddrinfo", no_such_host)
    with pytest.raises(InputError) as caught:
        parse_address("--livelink", "studio-pc.invalid:11111", 1)
    assert caught.value.source == "--livelink"
    assert caught.value.problem.startswith("cannot find host 'studio-pc.invalid'")


def test_long_pauses_bring_thinking_then_the_gaze_back(tiled):
    offline, engine = tiled
    profile = load_profile("albrecht2002")
    pauses = offline.analysis.pauses
    gazes = [b for b in engine.behaviors if b.kind == "thinking"]
    assert len(gazes) == len(pauses) == 3  # every pause here is longer than min_pause_s
    for gaze, pause in zip(gazes, pauses, strict=True):
        # begins once the quiet has lasted min_pause_s, ends as speech resumes
        assert gaze.start_s == pytest.approx(pause.start_s + profile.thinking.min_pause_s, abs=0.02)
        assert gaze.relax_s == pytest.approx(pause.end_s, abs=0.06)
    returns = [b for b in engine.behaviors if b.cause == "gaze_return"]
    assert len(returns) == 3 and all(
        b.targets == {"eye_yaw": 0.0, "eye_pitch": 0.0} for b in returns
    )


def test_saccades_stay_within_the_offline_limits(tiled):
    _, engine = tiled
    gaze = load_profile("albrecht2002").gaze
    moves = [b for b in engine.behaviors if (b.kind, b.cause) == ("saccade", "random")]
    assert len(moves) >= 8  # about one per 1.3 s of fixation and movement
    assert max(b.amplitude for b in moves) <= gaze.max_magnitude_deg
    positions = [np.hypot(b.targets["eye_yaw"], b.targets["eye_pitch"]) for b in moves]
    assert max(positions) <= gaze.max_eccentricity_deg + 1e-9
    assert not any(
        t.start_s <= b.start_s < t.relax_s
        for b in moves
        for t in engine.behaviors
        if t.kind == "thinking"
    )


def test_ctrl_c_ends_cleanly_with_a_summary(example_signal):
    def interrupted():
        yield from np.array_split(example_signal.samples[:RATE], 100)
        raise KeyboardInterrupt

    lines = io.BytesIO()
    summary = run_stream(interrupted(), [JsonLines(lines)])
    assert summary.interrupted and summary.audio_s == pytest.approx(1.0)
    assert "interrupted" in summary.line()
    assert len(lines.getvalue().splitlines()) == summary.counts["frames"] > 50


@pytest.mark.parametrize("fps", [30.0, 60.0, 120.0])
def test_a_stream_that_ends_sends_every_frame_up_to_its_end_as_offline(example_signal, fps):
    """The last frames wait for analysis frames whose window runs past the audio: at the
    end they are padded as offline, so the stream has offline's frames, the last at the
    end (it lost 1-2: 479 of 481 at 120 fps over 4 s)."""
    lines = io.BytesIO()
    profile = load_profile("neutral", {"stream.fps": fps})
    blocks = np.array_split(example_signal.samples, 400)
    summary = run_stream(blocks, [JsonLines(lines)], profile=profile)
    frames = [orjson.loads(line) for line in lines.getvalue().splitlines()]
    expected = int(np.floor(example_signal.duration_s * fps + 1e-9)) + 1  # offline's count
    assert len(frames) == summary.counts["frames"] == expected
    assert frames[-1]["time_s"] == pytest.approx(example_signal.duration_s, abs=1e-6)
    assert summary.audio_s == pytest.approx(example_signal.duration_s)


def test_a_ctrl_c_while_sending_counts_only_the_frames_sent(example_signal):
    """The engine has decided a batch of frames when Ctrl-C lands between two of them:
    the summary counts what went out."""

    class Interrupted(JsonLines):
        def send(self, frame):
            if frame.index == 100:
                raise KeyboardInterrupt
            super().send(frame)

    lines = io.BytesIO()
    summary = run_stream(np.array_split(example_signal.samples, 40), [Interrupted(lines)])
    assert summary.interrupted
    assert summary.counts["frames"] == len(lines.getvalue().splitlines()) == 100


def _paraface(*args: str, stdin: bytes | None = None) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "paraface", *args], input=stdin, capture_output=True, timeout=120
    )


def test_the_command_pipes_pcm_to_json_lines(example_signal):
    pcm = (np.clip(example_signal.samples, -1, 1) * 32767).astype("<i2").tobytes()
    run = _paraface("stream", "--input", "-", "--rate", "16000", "--jsonl", stdin=pcm)
    assert run.returncode == 0, run.stderr
    frames = [orjson.loads(line) for line in run.stdout.splitlines()]
    assert len(frames) == pytest.approx(60 * example_signal.duration_s, abs=2)
    assert run.stderr.decode().startswith("stream done: 4.00 s of audio")


def _pcm(example_signal, seconds: float) -> bytes:
    reps = int(np.ceil(seconds / example_signal.duration_s))
    samples = np.tile(example_signal.samples, reps)[: round(seconds * RATE)]
    return (np.clip(samples, -1, 1) * 32767).astype("<i2").tobytes()


def _streaming_from_an_open_pipe(pcm: bytes) -> subprocess.Popen:
    """``paraface stream --input - --jsonl`` given ``pcm`` on a pipe left open, once its
    first frame is out."""
    process = subprocess.Popen(
        [sys.executable, "-m", "paraface", "stream", "--input", "-", "--jsonl"],
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
    )
    assert process.stdin is not None and process.stdout is not None
    process.stdin.write(pcm)
    process.stdin.flush()
    assert process.stdout.readline().startswith(b'{"frame":0')
    return process


def test_a_pipe_that_goes_on_ends_cleanly_on_ctrl_c_and_when_the_reader_leaves(example_signal):
    """A TTS engine's pipe still open when the stream ends: Ctrl-C, or the reader of the
    frames going away (``| head -1``), ends with status 0 and no interpreter crash (the
    thread reading stdin must hold no lock the exit waits for)."""
    ctrl_c = _streaming_from_an_open_pipe(_pcm(example_signal, 1.0))  # then nothing more
    ctrl_c.send_signal(signal.SIGINT)
    _, err = ctrl_c.communicate(timeout=60)
    assert ctrl_c.returncode == 0, err
    assert err.decode().startswith("stream interrupted:") and b"Fatal" not in err

    head = _streaming_from_an_open_pipe(_pcm(example_signal, 20.0))  # more than is read
    assert head.stdout is not None and head.stderr is not None and head.stdin is not None
    head.stdout.close()  # as head -1 does
    err = head.stderr.read()
    head.wait(timeout=60)
    assert head.returncode == 0, err
    assert b"Fatal" not in err and b"Traceback" not in err
    head.stdin.close()


def test_a_closed_standard_output_is_one_error_line():
    run = subprocess.run(
        [sys.executable, "-m", "paraface", "stream", "--input", str(EXAMPLE), "--jsonl"],
        stdin=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        preexec_fn=lambda: os.close(1),
        timeout=120,
    )
    assert run.returncode == 2
    assert run.stderr.decode() == "error: --jsonl: standard output is closed\n"


@pytest.mark.parametrize(("flag", "bones_per_frame"), [((), 3), (("--no-vmc-bones",), 0)])
def test_the_command_sends_vmc_bones_unless_told_not_to(flag, bones_per_frame):
    from pythonosc.dispatcher import Dispatcher
    from pythonosc.osc_server import BlockingOSCUDPServer

    seen = {"bones": 0, "applies": 0}
    dispatcher = Dispatcher()
    dispatcher.map("/VMC/Ext/Bone/Pos", lambda *_: seen.__setitem__("bones", seen["bones"] + 1))
    dispatcher.map(
        "/VMC/Ext/Blend/Apply", lambda *_: seen.__setitem__("applies", seen["applies"] + 1)
    )
    server = BlockingOSCUDPServer(("127.0.0.1", 0), dispatcher)  # one thread: exact counts
    server.socket.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 1 << 22)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    host, port = server.server_address
    run = _paraface("stream", "--input", str(EXAMPLE), "--vmc", f"{host}:{port}", *flag)
    wait = threading.Event()
    for _ in range(200):  # the server thread may lag on a loaded machine
        if seen["applies"] >= 200:
            break
        wait.wait(0.05)
    server.shutdown()
    server.server_close()
    assert run.returncode == 0, run.stderr
    assert seen["applies"] >= 200  # 239 frames; a bundle is received whole or not at all
    assert seen["bones"] == bones_per_frame * seen["applies"]


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (("--input", "missing.wav", "--jsonl"), "error: missing.wav: no such file"),
        (("--input", str(EXAMPLE)), "error: stream: no output"),
        (("--input", str(EXAMPLE), "--vmc", "host:0"), "error: --vmc: 'host:0' is not HOST:PORT"),
        (("--input", str(EXAMPLE), "--jsonl", "--lookahead-ms", "400"), "error: --lookahead-ms"),
        (("--input", str(EXAMPLE), "--jsonl", "--fps", "500"), "error: --fps"),
        (
            ("--input", str(EXAMPLE), "--jsonl", "--set", "stream.lookahead_s=0.3"),
            "error: profile neutral: stream.lookahead_s = 0.3",
        ),
    ],
)
def test_bad_options_are_one_line_exit_2(args, message):
    run = _paraface("stream", *args)
    assert run.returncode == 2
    assert run.stderr.decode().strip().startswith(message)
    assert len(run.stderr.decode().strip().splitlines()) == 1


def test_the_microphone_without_portaudio_is_a_clear_error():
    try:
        import sounddevice  # noqa: F401
    except (ImportError, OSError):
        pass
    else:
        pytest.skip("sounddevice and PortAudio are installed: the error path is not reachable")
    from paraface.stream.sources import mic_blocks

    with pytest.raises(InputError, match="PortAudio"):
        next(mic_blocks(Dropouts()))
