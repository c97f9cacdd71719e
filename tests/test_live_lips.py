"""Live lip sync from recognised phones (``paraface stream --phones recognize``): the offline
phone loop run on the audio as it comes, its visemes blended as offline. Truth: the bundled
recording's forced alignment, and the offline recogniser on the same audio."""

from __future__ import annotations

import itertools
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from conftest import EXAMPLE, EXAMPLE_TEXT, RATE

import paraface
from paraface.analysis.model import SILENCE
from paraface.audio import from_array, load
from paraface.profile import load_profile
from paraface.stream import StreamEngine

BILABIALS = ("P", "B", "M")
GAP_S = 0.6
REPEATS = 3
CLOSED = 0.05  # mouthClose above this: the lips meet
LIBRIVOX = Path("/usr/share/pocketsphinx/test/data/librivox")  # Debian: pocketsphinx-testdata


@pytest.fixture(scope="module")
def neutral():
    return load_profile("neutral")


@pytest.fixture(scope="module")
def repeated(example_signal):
    """The example three times, each followed by 0.6 s of quiet room noise: pauses that end
    the live utterances, and enough speech for the decoder's normalisation to settle."""
    noise = np.random.default_rng(0).normal(0.0, 3e-4, round(GAP_S * RATE))
    one = np.concatenate((example_signal.samples, noise)).astype(np.float32)
    return from_array(np.tile(one, REPEATS), sample_rate=RATE, name="repeated")


def _stream(signal, profile, phones="recognize"):
    engine = StreamEngine(profile, phones=phones)
    frames, late_s = [], []
    x = signal.samples.astype(np.float32)
    for start in range(0, len(x), 160):
        got = engine.push(x[start : start + 160])
        late_s += [(start + 160) / RATE - f.time_s for f in got]
        frames += got
    return engine, frames + engine.finish(), np.array(late_s)


@pytest.fixture(scope="module")
def live(repeated, neutral):
    return _stream(repeated, neutral)


def _runs(frames) -> list[tuple[float, float]]:
    """The spans where the lips are closed."""
    times = np.array([f.time_s for f in frames])
    closed = np.array([f.channels["mouthClose"] > CLOSED for f in frames]).astype(int)
    edges = np.flatnonzero(np.diff(np.concatenate(([0], closed, [0]))))
    return [(times[a], times[b - 1]) for a, b in zip(edges[::2], edges[1::2], strict=True)]


def test_live_recognition_closes_the_lips_where_offline_recognition_does(repeated, live):
    """The same rules on the same audio: every bilabial the offline recogniser keeps (after
    the burst check) is a live one within 30 ms, and the other way round; each aligned /p/
    of "superlative" closes the lips live."""
    engine, frames, _ = live
    offline = [p.start_s for p in paraface.analyze(repeated).phones if p.label in BILABIALS]
    heard = [b.start_s for b in engine.behaviors if b.kind == "viseme" and b.cause in BILABIALS]
    assert len(offline) == len(heard) == 2 * REPEATS  # /m/ for the /n/ of "and", and the /p/
    assert np.max(np.abs(np.array(offline) - np.array(heard))) <= 0.03
    aligned = paraface.analyze(repeated, transcript=" ".join([EXAMPLE_TEXT] * REPEATS)).phones
    truth = [(p.start_s, p.end_s) for p in aligned if p.label in BILABIALS]
    assert len(truth) == REPEATS
    runs = _runs(frames)
    for start, end in truth:
        assert any(a < end and b > start for a, b in runs), (start, end, runs)


def test_the_recognised_mouth_waits_for_the_phones_after_it(repeated, live, neutral):
    """Every frame comes, in order, as many as the spectral mouth gives; each leaves once the
    phones up to ``lips_ahead_s`` after it are final, ``phones_settle_s`` after their end:
    in the median that much behind the audio, and a phone still going on is given once it
    has lasted 0.5 s."""
    _, frames, late = live
    _, spectral, _ = _stream(repeated, neutral, phones="spectral")
    assert [f.index for f in frames] == list(range(len(spectral)))
    wait = neutral.stream.phones_settle_s + neutral.stream.lips_ahead_s
    assert wait <= np.median(late) <= wait + 0.15
    assert np.max(late) <= wait + 0.5 + 0.05  # a phone still going on waits up to 0.5 s


def test_quiet_is_silence_given_as_it_goes_on(repeated, live):
    """Each 0.6 s gap ends the decoder's utterance and is heard as silence alone, given in
    pieces as the quiet goes on (the frames in it need not wait for its end); the phones
    tile the stream without gaps or overlaps."""
    engine, _, _ = live
    one = repeated.duration_s / REPEATS
    visemes = [b for b in engine.behaviors if b.kind == "viseme"]
    for k in range(1, REPEATS + 1):
        gap = (k * one - GAP_S + 0.2, k * one - 0.05)  # past the last word's release
        inside = [b for b in visemes if b.start_s < gap[1] and b.end_s > gap[0]]
        assert inside and all(b.cause == SILENCE for b in inside), inside
    starts = np.array([b.start_s for b in visemes])
    ends = np.array([b.end_s for b in visemes])
    assert np.allclose(starts[1:], ends[:-1], atol=1e-4)


def test_silence_alone_streams_every_frame_at_rest(neutral):
    """Digital silence has no speech level to learn: the frames still come, about two
    seconds behind (the audio kept for when a level is known), and the mouth rests."""
    engine, frames, late = _stream(from_array(np.zeros(3 * RATE), sample_rate=RATE), neutral)
    assert [f.index for f in frames] == list(range(181))
    assert max(f.channels["jaw_open"] for f in frames) == 0.0
    assert np.max(late) <= 2.0 + 0.1 + neutral.stream.lips_ahead_s + 0.05  # kept, a piece
    assert not [b for b in engine.behaviors if b.kind == "viseme" and b.cause != SILENCE]


def test_live_recognition_gives_the_same_frames_every_time(example_signal, neutral):
    _, first, _ = _stream(example_signal, neutral)
    _, again, _ = _stream(example_signal, neutral)
    assert [f.channels for f in first] == [f.channels for f in again]


def test_an_unknown_live_phone_mode_is_refused(neutral):
    with pytest.raises(ValueError, match="spectral, recognize"):
        StreamEngine(neutral, phones="words")


def test_the_command_streams_recognised_lips_and_refuses_an_unknown_mode(neutral):
    """``paraface stream --phones recognize`` sends every frame of the example, its lips
    closing on the /p/; an unknown mode is one line and status 2, before any output."""
    command = [sys.executable, "-m", "paraface", "stream", "--input", str(EXAMPLE), "--jsonl"]
    done = subprocess.run([*command, "--phones", "recognize"], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    frames = [json.loads(line) for line in done.stdout.splitlines()]
    assert [f["frame"] for f in frames] == list(range(241))
    closed = [f["time_s"] for f in frames if f["channels"]["mouthClose"] > CLOSED]
    assert any(2.3 <= t <= 2.47 for t in closed)  # the /p/ of "superlative"
    refused = subprocess.run([*command, "--phones", "words"], capture_output=True, text=True)
    assert refused.returncode == 2 and refused.stdout == ""
    assert refused.stderr.strip().splitlines() == [
        "error: --phones: 'words' is not one of spectral, recognize"
    ]


def test_every_utterance_gets_its_lead_in(example_signal, neutral):
    """Between utterances the audio before speech is kept, so each utterance starts with
    ``phones.chunk_pad_s`` of it, as an offline chunk does: on the example three times over,
    joined by its own room tone (quiet enough to be a pause), the live bilabials are the
    offline ones, the /m/ of "and" after the first too."""
    tone = np.tile(example_signal.samples[: round(0.35 * RATE)], 3)
    joined = np.concatenate([example_signal.samples, tone] * 2 + [example_signal.samples])
    signal = from_array(joined.astype(np.float32), sample_rate=RATE, name="toned")
    engine, _, _ = _stream(signal, neutral)
    offline = [p.start_s for p in paraface.analyze(signal).phones if p.label in BILABIALS]
    heard = [b.start_s for b in engine.behaviors if b.kind == "viseme" and b.cause in BILABIALS]
    assert len(offline) == len(heard) == 2 * REPEATS
    assert np.max(np.abs(np.array(offline) - np.array(heard))) <= 0.03


def test_the_frames_do_not_depend_on_the_block_size(example_signal, neutral):
    """A frame is blended from the visemes it waited for, not from those that happened to
    be known when it left: 160-sample and 4096-sample blocks give the same frames."""
    x = example_signal.samples.astype(np.float32)

    def frames(block: int) -> list[dict[str, float]]:
        engine = StreamEngine(neutral, phones="recognize")
        out = []
        for start in range(0, len(x), block):
            out += engine.push(x[start : start + block])
        return [f.channels for f in out + engine.finish()]

    small, large = frames(160), frames(4096)
    assert len(small) == len(large) == 241
    worst = max(abs(a[c] - b[c]) for a, b in zip(small, large, strict=True) for c in a)
    assert worst < 1e-9


def test_a_sound_held_for_seconds_does_not_hold_the_frames(example_signal, neutral):
    """A phone still going on is given in pieces once it has lasted 0.5 s: 6 s of a steady
    buzz between two sentences keeps the frames within a piece of the usual wait."""
    t = np.arange(6 * RATE) / RATE
    buzz = 0.1 * (2.0 * ((120.0 * t) % 1.0) - 1.0)  # a 120 Hz sawtooth
    x = np.concatenate([example_signal.samples, buzz, example_signal.samples])
    _, frames, late = _stream(from_array(x.astype(np.float32), sample_rate=RATE), neutral)
    wait = neutral.stream.phones_settle_s + neutral.stream.lips_ahead_s
    assert len(frames) == round(60 * len(x) / RATE) + 1
    assert np.max(late) <= wait + 0.5 + 0.05


def test_a_phone_the_path_lengthened_is_not_given_twice(repeated, live):
    """When the best path moves the end of a phone already given, what it adds goes to the
    next phone: no two visemes in a row share a label (offline has no such pair either)."""
    engine, _, _ = live
    offline = [p.label for p in paraface.analyze(repeated).phones if p.label != SILENCE]
    assert not [a for a, b in itertools.pairwise(offline) if a == b]
    labels = [b.cause for b in engine.behaviors if b.kind == "viseme" and b.cause != SILENCE]
    assert not [a for a, b in itertools.pairwise(labels) if a == b]


def test_two_streams_in_one_thread_do_not_change_each_others_phones(neutral):
    """Two LibriVox clips streamed block by block side by side: the first gives the same
    visemes as alone. Decoders that dithered from PocketSphinx's own generator (one per
    thread) did not: a /b/ of the first became /w/ at 4.04 s, a /p/ a /k/ at 4.48 s."""
    clips = [LIBRIVOX / f"sense_and_sensibility_01_austen_64kb-{n}.wav" for n in ("0920", "0870")]
    if not all(c.exists() for c in clips):
        pytest.skip("needs Debian's pocketsphinx-testdata (the LibriVox clips)")
    first, second = (load(c).samples.astype(np.float32) for c in clips)

    def visemes(engine: StreamEngine) -> list[tuple[str, float]]:
        return [(b.cause, b.start_s) for b in engine.behaviors if b.kind == "viseme"]

    alone = StreamEngine(neutral, phones="recognize")
    for at in range(0, len(first), 160):
        alone.push(first[at : at + 160])
    alone.finish()
    engines = [StreamEngine(neutral, phones="recognize") for _ in range(2)]
    for at in range(0, max(len(first), len(second)), 160):
        for engine, samples in zip(engines, (first, second), strict=True):
            if at < len(samples):
                engine.push(samples[at : at + 160])
    for engine in engines:
        engine.finish()
    assert len(visemes(alone)) > 40
    assert visemes(engines[0]) == visemes(alone)
