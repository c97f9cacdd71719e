"""The live mode against the offline one on inputs whose truth is known: the example's
WORLD resynthesis (pyworld) with imposed pitch accents of several widths and fall rates,
inserted silences and held vowels. Each rule is written once (a decider per mode, one shape
function), so the same change of a profile value moves both modes the same way."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import streamed, synthesize

import paraface
from paraface.analysis.model import FRAME_PERIOD_S
from paraface.audio import from_array
from paraface.evaluate.constructed import (
    EXAMPLE,
    EXAMPLE_TEXT,
    _world,
    held_vowels,
    imposed_accents,
    inserted_silences,
    long_run_centres,
    synthesized,
    tiled,
)
from paraface.profile import load_profile
from paraface.stream import StreamEngine

RATE = 16_000
NEAR_S = 0.25  # a nod this close to its accent belongs to it (the window)
WIDTHS_S = (0.04, 0.07, 0.1, 0.15)  # full width at half maximum of the rise


def _stream(samples: np.ndarray, overrides: dict | None = None) -> StreamEngine:
    return streamed(samples, load_profile("albrecht2002", overrides))[0]


def _near(reference: list[float], found: list[float], tolerance_s: float) -> float:
    """The share of ``reference`` with one of ``found`` within ``tolerance_s``."""
    found_a = np.asarray(found)
    hits = [t for t in reference if found_a.size and np.min(np.abs(found_a - t)) <= tolerance_s]
    return len(hits) / len(reference)


@pytest.fixture(scope="module")
def world():
    pytest.importorskip("pyworld")
    return tiled(_world(EXAMPLE), 5)


@pytest.mark.parametrize("falls", [(1.0, 1.5, 2.0), (2.0, 3.0, 4.0)], ids=["fast", "slow"])
def test_imposed_accents_nod_in_both_modes(world, falls):
    """+5 st peaks, 40-150 ms wide, falling as fast as they rose or up to four times more
    slowly (a fall slower than the 70 ms look-ahead), at least 0.6 s apart on a flattened
    declination: the live mode nods within 0.25 s of at least 90 % of them with at least
    90 % of its nods near one (measured 100 % and 95-100 %; before one set of rules, about
    1 in 2 on the fast falls); offline nods on every one of the fast falls."""
    f0, peaks = imposed_accents(world, WIDTHS_S, falls)
    signal = synthesized(world, f0, "imposed")
    live = [b.start_s for b in _stream(signal.samples).behaviors if b.kind == "head_nod"]
    assert len(peaks) >= 16
    assert _near(peaks, live, NEAR_S) >= 0.9
    assert _near(live, peaks, NEAR_S) >= 0.9
    if falls[0] == 1.0:
        offline = paraface.animate(signal, phones="spectral", profile="albrecht2002").schedule
        strokes = [b.stroke_s for b in offline if b.kind == "head_nod"]
        assert _near(peaks, strokes, 0.05) == 1.0


def test_inserted_silences_blink_in_both_modes(world):
    """Silences of 0.25-1.5 s cut into the speech (room noise at -60 dBFS): a pause blink
    starts in every one offline, and live in at least 95 % of them, within the look-ahead
    and a pitch step of the silence's start."""
    example = synthesized(world, world.f0, "example")
    duration = example.duration_s
    at = list(np.linspace(1.2, duration - 1.2, 10))
    lengths = list(np.linspace(0.25, 1.5, 10))
    samples, truth = inserted_silences(example.samples, at, lengths)
    offline = paraface.animate(
        from_array(samples, sample_rate=RATE), phones="spectral", profile="albrecht2002"
    )
    live = _stream(samples)
    starts = [s for s, _ in truth]
    offline_blinks = [
        b.start_s for b in offline.schedule if (b.kind, b.cause) == ("blink", "pause")
    ]
    live_blinks = [b.start_s for b in live.behaviors if (b.kind, b.cause) == ("blink", "pause")]
    assert _near(starts, offline_blinks, 0.05) == 1.0
    wait = live.params.lookahead_s + live.params.pitch_every_s
    assert _near(starts, [t - wait / 2 for t in live_blinks], wait / 2 + 0.02) >= 0.95


def test_held_vowels_bring_word_search_in_both_modes(world):
    """Held vowels of 0.4-1.0 s: offline a filled pause and word search on each; live the
    same look begins on each while it is held."""
    from paraface.analysis.runs import true_runs

    runs = [(a + b) // 2 for a, b in true_runs(world.f0 > 0) if b - a >= 16][:20:4]
    signal, truth = held_vowels(world, runs, list(np.linspace(0.4, 1.0, len(runs))))
    offline = paraface.animate(signal, phones="spectral", profile="albrecht2002").schedule
    live = _stream(signal.samples).behaviors
    for schedule in (offline, live):
        looks = [b for b in schedule if (b.kind, b.cause) == ("thinking", "filled_pause")]
        assert len(looks) == len(truth)
        for look, (start, end) in zip(looks, truth, strict=True):
            assert start - 0.5 <= look.start_s <= end and look.relax_s >= end - 0.05


@pytest.mark.parametrize(
    ("key", "values", "kind", "measure"),
    [
        ("head.max_nod_deg", (3.0, 6.0), "head_nod", lambda b: b.targets["head_pitch"] / b.gain),
        ("blinks.close_s", (0.125, 0.2), "blink", lambda b: b.stroke_s - b.start_s),
        ("thinking.up_probability", (0.0, 1.0), "thinking", lambda b: b.targets["eye_pitch"]),
    ],
)
def test_one_profile_change_moves_both_modes(example_signal, key, values, kind, measure):
    """A maintainer changes one number; the offline and the live behaviour change alike:
    the ratio of the mean measure after to before is the same in both modes, within 10 %
    (offline the phases of a blink bend to phone boundaries). Two sentences with 2 s of
    room noise (-60 dBFS) between them, long enough to think in."""
    room = 1e-3 * np.random.default_rng(0).standard_normal(2 * RATE)
    samples = np.concatenate([example_signal.samples, room, example_signal.samples])
    samples = samples.astype(np.float32)
    signal = from_array(samples, sample_rate=RATE)

    def offline(value: float) -> float:
        perf = paraface.animate(
            signal, phones="spectral", overrides={key: value}, profile="albrecht2002"
        )
        return float(np.mean([measure(b) for b in perf.schedule if b.kind == kind]))

    def live(value: float) -> float:
        found = [measure(b) for b in _stream(samples, {key: value}).behaviors if b.kind == kind]
        return float(np.mean(found))

    before, after = values
    ratio = offline(after) / offline(before)
    assert abs(ratio - 1.0) > 0.2  # the change shows
    assert live(after) / live(before) == pytest.approx(ratio, rel=0.1)


def _roughness(x: np.ndarray) -> float:
    """RMS second difference over RMS first difference: about 0.25 for smooth motion
    sampled evenly, about 0.55 when every other frame takes a double step."""
    return float(np.sqrt(np.mean(np.diff(x, 2) ** 2)) / np.sqrt(np.mean(np.diff(x) ** 2)))


def test_the_live_head_moves_as_evenly_as_offline_at_60_fps(example_signal):
    """The live head's continuous motion is kept at 100 Hz; 60 fps frames that took the
    newest value stepped 1, 2, 2, 1, ... frames of it (roughness 0.53-0.56 against offline's
    0.26-0.27 on this signal). Carried on by its last step, it is as even as offline."""
    samples = np.tile(example_signal.samples, 4)
    profile = paraface.load_profile("neutral")
    _, frames = streamed(samples, profile)
    offline = paraface.animate(
        paraface.audio.from_array(samples, sample_rate=example_signal.sample_rate),
        phones="spectral",
        fps=60.0,
    )
    for axis in ("head_yaw", "head_pitch", "head_roll"):
        live = np.array([f.channels[axis] for f in frames])
        assert _roughness(live) < _roughness(offline.animation.channels[axis]) + 0.12


def _rise_then_accent(w, phrases: int) -> tuple[paraface.Signal, list[float], list[float]]:
    """Phrases of a held vowel (one WORLD frame of the example, 1.2 s, 0.5 s of silence
    between), each with two peaks on a flat 120 Hz: at 0.35 s a rise of 6 st that falls only
    1.5 st (its prominence, the smaller of the two, is 1.5 st: no accent at a threshold of
    2 st), then at 0.65 s a rise to +10 st that falls back to the base (5.5 st prominent).
    Returns the signal and the two peaks' times."""
    at = long_run_centres(w.f0 > 0, 16)[2]
    n, gap = 120, 50
    t = np.arange(n)

    def bump(centre: int, sd: float) -> np.ndarray:
        return np.exp(-0.5 * ((t - centre) / sd) ** 2)

    first = np.where(t < 35, 6.0 * bump(35, 4.0), 4.5 + 1.5 * bump(35, 4.0))
    second = np.where(t < 65, 4.5 + 5.5 * bump(65, 5.0), 10.0 * bump(65, 5.0))
    st = np.where(t < 50, first, second)
    f0 = np.concatenate([np.zeros(gap), 120.0 * 2.0 ** (st / 12.0)] * phrases + [np.zeros(gap)])
    sp = np.repeat(w.sp[at : at + 1], len(f0), axis=0)
    ap = np.repeat(w.ap[at : at + 1], len(f0), axis=0)
    ap[f0 == 0] = 1.0  # silence: no periodic part
    sp[f0 == 0] *= 1e-6
    signal = synthesize(f0, sp, ap, "rise_then_accent")
    starts = [(gap + k * (n + gap)) * FRAME_PERIOD_S for k in range(phrases)]
    return signal, [s + 0.35 for s in starts], [s + 0.65 for s in starts]


def test_live_nods_choose_accents_by_their_prominence_as_offline(world):
    """The default nods only on the most prominent accents, by the smaller of rise and fall.
    Live, where the fall is heard after the peak, the choice waits for it: a rise of 6 st
    that falls 1.5 st moves nothing in either mode, and the accent after it (5.5 st, a nod
    with probability 0.88) nods in both at that rate. Before, the live mode chose by the rise
    alone and nodded on the first peak of nearly every phrase."""
    signal, false_peaks, accents = _rise_then_accent(world, 16)
    overrides = {"contour.prominence_threshold_st": 2.0}
    live, offline = [], []
    for seed in range(3):
        engine, _ = streamed(signal.samples, load_profile("neutral", overrides), seed=seed)
        live += [
            c for b, c in zip(engine.behaviors, engine.causes, strict=True) if b.kind == "head_nod"
        ]
        perf = paraface.animate(signal, phones="spectral", overrides=overrides, seed=seed)
        offline += [b.stroke_s for b in perf.schedule if b.kind == "head_nod"]
    for found in (live, offline):
        on_false = sum(1 for c in found if min(abs(c - p) for p in false_peaks) <= 0.1)
        on_accent = sum(1 for c in found if min(abs(c - p) for p in accents) <= 0.1)
        assert on_false <= 2, found
        assert 0.7 * 48 <= on_accent <= 48


def test_live_pause_blinks_wait_for_a_pause(world):
    """Gaps of room noise cut into vowels: 90 ms ones (a stop closure's length) are no
    pause offline and, with the default, bring no pause blink live; 0.35 s ones blink in
    both modes. Before, the stream told a pause after 70 ms of quiet and blinked in the
    short gaps too (the paper's preset still does, by its look-ahead)."""
    example = synthesized(world, world.f0, "example")
    at = []  # inside long voiced runs, at least 1 s apart: away from the example's pauses
    for centre in long_run_centres(world.f0 > 0, 16):
        if not at or centre * FRAME_PERIOD_S - at[-1] >= 1.0:
            at.append(centre * FRAME_PERIOD_S)
    at = at[:12]
    lengths = [0.09, 0.35] * (len(at) // 2)
    assert len(lengths) >= 10
    samples, truth = inserted_silences(example.samples, at, lengths)
    short = [start for start, end in truth if end - start < 0.1]
    long = [start for start, end in truth if end - start > 0.3]
    offline = paraface.animate(from_array(samples, sample_rate=RATE), phones="spectral")
    engine, _ = streamed(samples, load_profile("neutral"))
    for causes in (
        [b.start_s for b in offline.schedule if (b.kind, b.cause) == ("blink", "pause")],
        [c for b, c in zip(engine.behaviors, engine.causes, strict=True) if b.cause == "pause"],
    ):
        assert _near(short, causes, 0.05) == 0.0, causes
        assert _near(long, causes, 0.05) >= 5 / 6, causes
    paper = _stream(samples)
    paper_causes = [
        c for b, c in zip(paper.behaviors, paper.causes, strict=True) if b.cause == "pause"
    ]
    assert _near(short, paper_causes, 0.05) >= 0.5


def test_live_lips_round_and_spread_as_the_spectral_fallback_does(world):
    """The example's /uw/ of "you" and /iy/ of "see" (its forced alignment) each held for
    0.6 s: without phone labels, the lips round on the held /uw/ (darker than the speaker's
    usual) and spread on the /iy/, offline (the spectral fallback) and live by the same rule
    per frame (live pucker 0.08, stretch 0.24; offline 0.24 and 0.07). Before, the stream
    moved the jaw alone."""
    from paraface.analysis.phones import align

    example = paraface.audio.load(EXAMPLE)
    _, phones = align(example, EXAMPLE_TEXT)
    middles: dict[str, float] = {}  # the first of each at least 0.1 s long: "you", "see"
    for p in phones:
        if p.label in ("UW", "IY") and p.end_s - p.start_s >= 0.1:
            middles.setdefault(p.label, (p.start_s + p.end_s) / 2)
    assert 0.6 < middles["UW"] < 0.75 and 1.55 < middles["IY"] < 1.75
    uw, iy = (round(middles[v] / FRAME_PERIOD_S) for v in ("UW", "IY"))
    signal, [held_uw, held_iy] = held_vowels(world, [uw, iy], [0.6, 0.6])
    offline = paraface.animate(signal, phones="spectral").animation
    _, frames = streamed(signal.samples, load_profile("neutral"))
    times = {"live": np.array([f.time_s for f in frames])}
    times["offline"] = np.arange(len(offline.channels["jaw_open"])) / offline.fps
    for mode in ("live", "offline"):
        for (start, end), rounded in ((held_uw, True), (held_iy, False)):
            inside = (times[mode] > start + 0.15) & (times[mode] < end - 0.05)

            def mean(channel: str, mode: str = mode, inside: np.ndarray = inside) -> float:
                if mode == "offline":
                    return float(offline.channels[channel][inside].mean())
                return float(np.mean([frames[k].channels[channel] for k in np.flatnonzero(inside)]))

            pucker, stretch = mean("mouthPucker"), mean("mouthStretchLeft")
            if rounded:
                assert pucker > 0.05 and stretch < 0.01, (mode, pucker, stretch)
            else:
                assert stretch > 0.05 and pucker < 0.01, (mode, pucker, stretch)
