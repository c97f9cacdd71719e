"""Analysis against constructed truth: WORLD (pyworld) resyntheses of the bundled example
with a pitch contour, silences and held vowels chosen here, so every answer is known.

- pitch: the example's voicing on a gentle declination with +4..+6 st Gaussian bumps (sd
  40 ms) at the centres of its long voiced runs; gross pitch error (> 20 % off, frames
  voiced in both) and voicing error (frames whose voiced/unvoiced decision differs);
- accents: those bumps against the prominent maxima found, matched within 50 ms;
- silent pauses: silences of 0.2-2 s (noise at -60 dBFS) cut into the recording;
- filled pauses: one WORLD frame held for 0.4-1 s, an "errr";
- phone boundaries: recognised phones against the forced alignment of the transcript.

Events (pauses) match when each covers at least half of the other; every truth event and
every detection is matched at most once.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import cache
from pathlib import Path

import numpy as np

from paraface.analysis.model import FRAME_PERIOD_S, Analysis
from paraface.analysis.runs import true_runs
from paraface.api import analyze
from paraface.audio import Signal, from_array, load
from paraface.errors import InputError
from paraface.profile import Profile

EXAMPLE = Path(__file__).resolve().parents[1] / "data" / "arctic_a0007.wav"  # package data
EXAMPLE_TEXT = "and you always want to see it in the superlative degree"
RATE = 16_000
ACCENT_SIZES_ST = tuple(np.linspace(4.0, 6.0, 7))
ACCENT_TOLERANCE_S = 0.05
SILENCE_LENGTHS_S = tuple(np.round(np.linspace(0.2, 2.0, 7), 2))  # one per long voiced run
SILENCE_NOISE_DBFS = -60.0
HELD_LENGTHS_S = tuple(np.round(np.linspace(0.4, 1.0, 7), 2))
BOUNDARY_TOLERANCE_S = 0.02
GROSS_ERROR = 0.2
MIN_OVERLAP = 0.5
LONG_RUN_FRAMES = 16


@dataclass(frozen=True)
class Check:
    """One measured figure with what it is counted over (``hits`` of ``total``)."""

    key: str
    label: str
    hits: int
    total: int

    @property
    def value(self) -> float:
        return self.hits / self.total if self.total else float("nan")


@dataclass(frozen=True, eq=False)
class World:
    """WORLD analysis of a recording: f0 (DIO + StoneMask), spectral envelope, aperiodicity."""

    f0: np.ndarray
    sp: np.ndarray
    ap: np.ndarray

    @property
    def voiced(self) -> np.ndarray:
        return self.f0 > 0


# espeak-ng paragraphs (SSML) with pauses and filled pauses, statements and questions
TTS_PARAGRAPHS = {
    "tts_explain": (
        "So, the thing about the old bridge is that nobody really knows who built it. "
        '<break time="700ms"/> Um, <break time="300ms"/> some people say it was the Romans. '
        '<break time="500ms"/> Others think it is much younger than that, maybe four hundred '
        'years old. <break time="1200ms"/> Anyway, it is still standing, and that is what matters.'
    ),
    "tts_questions": (
        'Have you ever been to the coast in winter? <break time="800ms"/> It is cold, of course, '
        'but the light is beautiful. <break time="400ms"/> Uh, <break time="400ms"/> we went last '
        'year, and we walked for hours. <break time="600ms"/> Would you like to come with us next '
        'time? <break time="900ms"/> We could leave on Friday morning.'
    ),
}


def spoken(name: str) -> np.ndarray | None:
    """``TTS_PARAGRAPHS[name]`` read by espeak-ng (160 words a minute) at 16 kHz, after 0.5 s
    of room noise and with room noise under it (-60 dBFS); None without espeak-ng."""
    import shutil
    import subprocess
    import tempfile

    import soundfile as sf
    import soxr

    if shutil.which("espeak-ng") is None:
        return None
    with tempfile.TemporaryDirectory() as folder:
        raw = Path(folder) / "tts.wav"
        text = TTS_PARAGRAPHS[name]
        subprocess.run(["espeak-ng", "-m", "-s", "160", "-w", str(raw), text], check=True)
        samples, rate = sf.read(raw, dtype="float32")
    samples = soxr.resample(samples, rate, RATE).astype(np.float32)
    lead, under = room_noise(0.5, 1), room_noise(len(samples) / RATE, 2)
    return np.concatenate([lead, samples + under]).astype(np.float32)


def room_noise(seconds: float, seed: int) -> np.ndarray:
    """``seconds`` of room noise at 16 kHz, white, s.d. 1e-3 (-60 dBFS), in float64: what
    the constructed and benchmark signals put between and under their phrases."""
    return 1e-3 * np.random.default_rng(seed).standard_normal(round(seconds * RATE))


def spoken_words(name: str) -> str:
    """The words of a TTS paragraph, without its SSML (its transcript)."""
    import re

    return " ".join(re.sub(r"<[^>]+>", " ", TTS_PARAGRAPHS[name]).split())


def _pyworld():
    try:
        import pyworld
    except ImportError:
        raise InputError(
            "--constructed", "needs pyworld: pip install 'paraface[evaluate]'"
        ) from None
    return pyworld


def example_world() -> World:
    """The bundled example's WORLD analysis (computed once)."""
    return _world(EXAMPLE)


@cache
def _world(path: Path) -> World:
    pyworld = _pyworld()
    x = load(path).samples.astype(np.float64)
    f0, t = pyworld.dio(x, RATE, frame_period=FRAME_PERIOD_S * 1000, f0_floor=60.0, f0_ceil=400.0)
    f0 = pyworld.stonemask(x, f0, t, RATE)
    return World(f0, pyworld.cheaptrick(x, f0, t, RATE), pyworld.d4c(x, f0, t, RATE))


def declination(n: int) -> np.ndarray:
    """A gentle declination from 7 to 5 semitones re 100 Hz (150 to 133 Hz): no accents."""
    return np.linspace(7.0, 5.0, n)


def semitones_to_hz(st: np.ndarray, voiced: np.ndarray) -> np.ndarray:
    """f0 in Hz from semitones re 100 Hz, 0 where unvoiced."""
    return np.where(voiced, 100.0 * 2.0 ** (st / 12.0), 0.0)


def long_run_centres(voiced: np.ndarray, min_frames: int = 16) -> list[int]:
    """Centre frames of voiced runs at least ``min_frames`` long."""
    return [(a + b) // 2 for a, b in true_runs(voiced) if b - a >= min_frames]


def synthesize(f0: np.ndarray, sp: np.ndarray, ap: np.ndarray, name: str = "synth") -> Signal:
    """WORLD resynthesis with the pitch ``f0`` (Hz, 0 unvoiced)."""
    y = _pyworld().synthesize(
        np.ascontiguousarray(f0),
        np.ascontiguousarray(sp),
        np.ascontiguousarray(ap),
        RATE,
        FRAME_PERIOD_S * 1000,
    )
    return from_array(y, sample_rate=RATE, name=name)


def accented_f0(w: World, sizes_st: Sequence[float]) -> tuple[np.ndarray, list[int]]:
    """f0 (Hz, 0 where the example is unvoiced): 7 to 5 st re 100 Hz, plus the bumps; and the
    bumps' frames."""
    voiced = w.f0 > 0
    centres = long_run_centres(voiced, LONG_RUN_FRAMES)[: len(sizes_st)]
    t = np.arange(len(w.f0))
    st = declination(len(w.f0))
    for centre, size in zip(centres, sizes_st, strict=True):
        st = st + size * np.exp(-0.5 * ((t - centre) / 4.0) ** 2)
    return semitones_to_hz(st, voiced), centres


def inserted_silences(
    samples: np.ndarray,
    at_s: Sequence[float],
    lengths_s: Sequence[float],
    noise_dbfs: float | None = SILENCE_NOISE_DBFS,
) -> tuple[np.ndarray, list[tuple[float, float]]]:
    """The recording cut at ``at_s`` with room noise of ``noise_dbfs`` (None: digital zeros)
    of ``lengths_s`` put in; the true pauses."""
    rng = np.random.default_rng(1)
    pieces, truth, cursor, shift = [], [], 0, 0.0
    for at, length in zip(at_s, lengths_s, strict=True):
        cut = round(at * RATE)
        n = round(length * RATE)
        quiet = np.zeros(n) if noise_dbfs is None else rng.normal(0.0, 10 ** (noise_dbfs / 20), n)
        pieces += [samples[cursor:cut], quiet]
        truth.append((at + shift, at + shift + length))
        shift += length
        cursor = cut
    pieces.append(samples[cursor:])
    return np.concatenate(pieces), truth


def breath_noise(rng: np.random.Generator, n: int, rms: float) -> np.ndarray:
    """An in-breath of ``n`` samples: noise through a broad resonance (centre 0.7-2 kHz, one
    octave and more wide) and a 4-5.5 kHz low-pass, swelling over its first 30-50 % and
    fading over the rest; ``rms`` over its loudest half."""
    from scipy.signal import butter, sosfilt

    centre = rng.uniform(700.0, 2000.0)
    low, high = centre / rng.uniform(1.6, 2.4), min(centre * rng.uniform(1.6, 2.4), 7000.0)
    shaped = sosfilt(
        butter(1, [low, high], btype="band", fs=RATE, output="sos"), rng.normal(size=n)
    )
    shaped = sosfilt(butter(2, rng.uniform(4000.0, 5500.0), fs=RATE, output="sos"), shaped)
    peak = int(n * rng.uniform(0.3, 0.5))
    envelope = np.concatenate(
        (
            np.sin(np.linspace(0, np.pi / 2, peak)) ** 2,
            np.cos(np.linspace(0, np.pi / 2, n - peak)) ** 2,
        )
    )
    y = shaped * envelope
    loudest_half = envelope >= np.median(envelope)
    return y * rms / np.sqrt(np.mean(y[loudest_half] ** 2))


def inserted_breaths(
    phrases: Sequence[tuple[np.ndarray, float, float]],
    lengths_s: Sequence[float],
    below_db: Sequence[float],
    *,
    seed: int = 2,
) -> tuple[np.ndarray, list[tuple[float, float]]]:
    """Phrases (samples, and where their speech starts and ends, from a forced alignment)
    joined by in-breaths of ``lengths_s`` at ``below_db`` under the speech level (the 95th
    percentile of the phrases' 10 ms frame power), each between 0.03-0.12 s of room noise
    (-60 dBFS); the true pauses, from the end of one phrase's speech to the start of the
    next one's (their own leading and trailing quiet included)."""
    rng = np.random.default_rng(seed)
    speech_db = _speech_level_db(np.concatenate([samples for samples, _, _ in phrases]))
    room_sd = 10 ** (SILENCE_NOISE_DBFS / 20)
    pieces, truth, cursor, speech_end = [], [], 0, 0.0
    for k, (phrase, first, last) in enumerate(phrases):
        if k:
            rms = 10 ** ((speech_db - below_db[(k - 1) % len(below_db)]) / 20)
            n = round(lengths_s[(k - 1) % len(lengths_s)] * RATE)
            before, after = (
                rng.normal(0.0, room_sd, round(rng.uniform(0.03, 0.12) * RATE)) for _ in "ab"
            )
            pieces += [before, breath_noise(rng, n, rms), after]
            cursor += len(before) + n + len(after)
            truth.append((speech_end, cursor / RATE + first))
        pieces.append(phrase)
        speech_end = cursor / RATE + last
        cursor += len(phrase)
    return np.concatenate(pieces), truth


def _frame_power_db(samples: np.ndarray) -> np.ndarray:
    hop = round(FRAME_PERIOD_S * RATE)
    frames = samples[: len(samples) // hop * hop].astype(np.float64).reshape(-1, hop)
    return 10 * np.log10(np.mean(frames**2, axis=1) + 1e-20)


def _speech_level_db(samples: np.ndarray) -> float:
    """The 95th percentile of 10 ms frame power: the level the pause rule calls speech."""
    return float(np.percentile(_frame_power_db(samples), 95))


def held_vowels(
    w: World, at_frames: Sequence[int], lengths_s: Sequence[float]
) -> tuple[Signal, list[tuple[float, float]]]:
    """One WORLD frame (spectrum, aperiodicity, f0) repeated at each of ``at_frames``."""
    parts: tuple[list, list, list] = ([], [], [])
    truth, cursor, shift = [], 0, 0
    for at, length in zip(at_frames, lengths_s, strict=True):
        n = round(length / FRAME_PERIOD_S)
        for part, track in zip(parts, (w.f0, w.sp, w.ap), strict=True):
            part += [track[cursor:at], np.repeat(track[at : at + 1], n, axis=0)]
        truth.append(((at + shift) * FRAME_PERIOD_S, (at + shift + n) * FRAME_PERIOD_S))
        shift += n
        cursor = at
    for part, track in zip(parts, (w.f0, w.sp, w.ap), strict=True):
        part.append(track[cursor:])
    f0, sp, ap = (np.concatenate(p) for p in parts)
    return synthesize(f0, sp, ap, "held_vowels"), truth


def match_times(truth: Sequence[float], found: Sequence[float], tolerance_s: float) -> int:
    """How many pairs match within ``tolerance_s``, each used once, closest pairs first."""
    pairs = sorted((abs(f - t), i, j) for i, t in enumerate(truth) for j, f in enumerate(found))
    used_t, used_f = set(), set()
    for distance, i, j in pairs:
        if distance <= tolerance_s and i not in used_t and j not in used_f:
            used_t.add(i)
            used_f.add(j)
    return len(used_t)


def events_overlap(a: tuple[float, float], b: tuple[float, float]) -> bool:
    """Each of the two intervals has at least half of its length inside the other."""
    inter = min(a[1], b[1]) - max(a[0], b[0])
    return (
        inter > 0 and inter >= MIN_OVERLAP * (a[1] - a[0]) and inter >= MIN_OVERLAP * (b[1] - b[0])
    )


def match_events(truth: Sequence[tuple[float, float]], found: Sequence[tuple[float, float]]) -> int:
    used: set[int] = set()
    for t in truth:
        j = next((j for j, f in enumerate(found) if j not in used and events_overlap(t, f)), None)
        if j is not None:
            used.add(j)
    return len(used)


def _precision_recall(
    key: str, label: str, matched: int, n_truth: int, n_found: int
) -> list[Check]:
    return [
        Check(f"{key}_precision", f"{label} precision", matched, n_found),
        Check(f"{key}_recall", f"{label} recall", matched, n_truth),
    ]


def _analysed(signal: Signal, profile: Profile) -> Analysis:
    return analyze(signal, profile=profile, phones="spectral")


def pitch_checks(w: World, profile: Profile) -> list[Check]:
    f0, centres = accented_f0(w, ACCENT_SIZES_ST)
    analysis = _analysed(synthesize(f0, w.sp, w.ap, "accents"), profile)
    est = analysis.pitch.f0_hz[: len(f0)]
    truth = f0[: len(est)]
    both = (est > 0) & (truth > 0)
    gross = int(np.sum(np.abs(est[both] / truth[both] - 1.0) > GROSS_ERROR))
    voicing = int(np.sum((est > 0) != (truth > 0)))
    maxima = [e.time_s for e in analysis.extrema if e.kind == "max" and e.prominent]
    accents = [c * FRAME_PERIOD_S for c in centres]
    matched = match_times(accents, maxima, ACCENT_TOLERANCE_S)
    return [
        Check("gross_pitch_error", "gross pitch error (> 20 % off)", gross, int(both.sum())),
        Check("voicing_error", "voicing error", voicing, len(est)),
        *_precision_recall("accent", "accent", matched, len(accents), len(maxima)),
    ]


def pause_checks(w: World, example: Signal, profile: Profile) -> list[Check]:
    centres = long_run_centres(w.f0 > 0, LONG_RUN_FRAMES)
    at = [c * FRAME_PERIOD_S for c in centres[: len(SILENCE_LENGTHS_S)]]
    samples, silences = inserted_silences(example.samples, at, SILENCE_LENGTHS_S)
    found = [
        (p.start_s, p.end_s)
        for p in _analysed(from_array(samples, sample_rate=RATE, name="silences"), profile).pauses
        if p.kind == "silent"
    ]
    signal, held = held_vowels(w, centres[: len(HELD_LENGTHS_S)], HELD_LENGTHS_S)
    filled = [(p.start_s, p.end_s) for p in _analysed(signal, profile).pauses if p.kind == "filled"]
    return [
        *_precision_recall(
            "silent_pause", "silent pause", match_events(silences, found), len(silences), len(found)
        ),
        *_precision_recall(
            "filled_pause", "filled pause", match_events(held, filled), len(held), len(filled)
        ),
    ]


def boundary_checks(example: Signal, profile: Profile) -> list[Check]:
    """Inner boundaries of the aligned phones that have a recognised one within 20 ms."""
    aligned = analyze(example, profile=profile, transcript=EXAMPLE_TEXT)
    recognised = analyze(example, profile=profile, phones="recognize")
    ends = aligned.phone_boundaries_s[1:-1]
    theirs = np.array(recognised.phone_boundaries_s)
    near = sum(bool(np.min(np.abs(theirs - t)) <= BOUNDARY_TOLERANCE_S + 1e-9) for t in ends)
    return [Check("phone_boundaries", "phone boundaries within 20 ms", near, len(ends))]


def constructed_checks(profile: Profile, example: str | Path = EXAMPLE) -> list[Check]:
    """Every check on the constructed set, in report order."""
    path = Path(example)
    if not path.is_file():
        raise InputError(path, "the bundled example is needed for --constructed")
    w = _world(path)
    signal = load(path)
    return [
        *pitch_checks(w, profile),
        *pause_checks(w, signal, profile),
        *boundary_checks(signal, profile),
    ]


def tiled(w: World, times: int) -> World:
    """The example's WORLD analysis repeated: longer speech of the same voice."""
    return World(*(np.concatenate([track] * times) for track in (w.f0, w.sp, w.ap)))


def imposed_accents(
    w: World,
    widths_s: Sequence[float],
    fall_factors: Sequence[float],
    *,
    size_st: float = 5.0,
    min_gap_s: float = 0.6,
    max_width_share: float = np.inf,
) -> tuple[np.ndarray, list[float]]:
    """f0 (Hz) of ``w``'s voicing on a gentle declination, flattened, with ``size_st``
    peaks: each rises as a Gaussian of full width at half maximum ``widths_s[i]`` (taken in
    turn, and at most ``max_width_share`` of its voiced run, so that the rise is heard) and
    falls ``fall_factors[i]`` times as slowly. Peaks sit at the centres of long voiced runs,
    at least ``min_gap_s`` apart; returns f0 and the peak times."""
    voiced = w.f0 > 0
    t = np.arange(len(w.f0))
    st = declination(len(w.f0))
    peaks: list[tuple[int, int]] = []  # centre, run length
    for a, b in true_runs(voiced):
        centre = (a + b) // 2
        if b - a < LONG_RUN_FRAMES:
            continue
        if not peaks or (centre - peaks[-1][0]) * FRAME_PERIOD_S >= min_gap_s:
            peaks.append((centre, b - a))
    for i, (centre, run) in enumerate(peaks):
        width = min(widths_s[i % len(widths_s)], max_width_share * run * FRAME_PERIOD_S)
        sd = width / 2.355 / FRAME_PERIOD_S
        fall = fall_factors[(i // len(widths_s)) % len(fall_factors)]
        scale = np.where(t < centre, sd, sd * fall)
        st = st + size_st * np.exp(-0.5 * ((t - centre) / scale) ** 2)
    return semitones_to_hz(st, voiced), [c * FRAME_PERIOD_S for c, _ in peaks]


def pitch_blips(
    f0: np.ndarray, at_frames: Sequence[int], lengths: Sequence[int], sizes_st: Sequence[float]
) -> tuple[np.ndarray, list[int]]:
    """``f0`` (Hz) with blips: ``lengths[i]`` frames raised by ``sizes_st[i]`` around each of
    ``at_frames`` where the whole blip is voiced (microprosody at a voiced consonant); and
    the frames where one was put."""
    out, placed = f0.copy(), []
    for at, n, size in zip(at_frames, lengths, sizes_st, strict=True):
        span = slice(at - n // 2, at - n // 2 + n)
        if np.all(out[span] > 0):
            out[span] = out[span] * 2.0 ** (size / 12.0)
            placed.append(at)
    return out, placed


def phrase_end_rises(
    w: World, rises: Sequence[tuple[str, float, float]], *, rise_s: float = 0.35
) -> tuple[Signal, list[tuple[float, str]]]:
    """One phrase per ``(kind, size_st, pause_s)`` of ``rises``: ``w`` resynthesised on a
    gentle declination, its last ``rise_s`` of voicing rising by ``size_st``: "final" rises
    straight up (a question's, to the top of the range), "continuation" ones first fall a
    semitone and then rise (a fall-rise, ending mid-range). Each phrase (``w``'s voiced span,
    with 0.1 s before and 0.05 s after it) is followed by ``pause_s`` of room noise
    (-60 dBFS); returns the signal and where each phrase's voicing ends, with its kind."""
    frames = np.flatnonzero(w.f0 > 0)
    w = World(*(track[max(frames[0] - 10, 0) : frames[-1] + 6] for track in (w.f0, w.sp, w.ap)))
    voiced = w.f0 > 0
    last = int(np.flatnonzero(voiced)[-1])
    n = round(rise_s / FRAME_PERIOD_S)
    ramp = np.linspace(0.0, 1.0, n)
    smooth = ramp * ramp * (3 - 2 * ramp)  # smoothstep: no corner at either end
    rng = np.random.default_rng(4)
    pieces, truth, cursor = [], [], 0
    for kind, size, pause_s in rises:
        st = declination(len(w.f0))
        shape = np.zeros(len(w.f0))
        if kind == "final":
            shape[last - n + 1 : last + 1] = size * smooth
        else:
            dip = n // 3
            shape[last - n + 1 : last - n + 1 + dip] = -np.sin(np.linspace(0, np.pi / 2, dip))
            shape[last - n + 1 + dip : last + 1] = (
                -1.0 + (size + 1.0) * smooth[: n - dip] / smooth[n - dip - 1]
            )
        samples = synthesize(semitones_to_hz(st + shape, voiced), w.sp, w.ap).samples
        truth.append((cursor / RATE + last * FRAME_PERIOD_S, kind))
        room = rng.normal(0.0, 10 ** (SILENCE_NOISE_DBFS / 20), round(pause_s * RATE))
        pieces += [samples, room]
        cursor += len(samples) + len(room)
    joined = np.concatenate(pieces).astype(np.float32)
    return from_array(joined, sample_rate=RATE, name="phrase_ends"), truth


VOICED_CONSONANTS = frozenset(
    ("B", "D", "G", "V", "DH", "Z", "ZH", "JH", "M", "N", "NG", "L", "R", "W", "Y")
)


def blipped_accents(
    times: int, widths_s: Sequence[float], falls: Sequence[float]
) -> tuple[Signal, list[float], int]:
    """The example's WORLD resynthesis ``times`` over with +5 st accents (``widths_s``,
    ``falls`` as :func:`imposed_accents`, each at most 40 % of its voiced run) and a blip of
    10-30 ms and 2-3 st at each voiced consonant of its forced alignment at least 0.2 s from
    an accent: the signal, the accents' times and the number of blips put in."""
    from paraface.analysis.phones import align

    one = example_world()
    world = tiled(one, times)
    f0, peaks = imposed_accents(world, widths_s, falls, max_width_share=0.4)
    _, phones = align(load(EXAMPLE), EXAMPLE_TEXT)
    at = [
        k * len(one.f0) + round((ph.start_s + ph.end_s) / 2 / FRAME_PERIOD_S)
        for k in range(times)
        for ph in phones
        if ph.label in VOICED_CONSONANTS
    ]
    at = [a for a in at if min(abs(a * FRAME_PERIOD_S - p) for p in peaks) >= 0.2]
    rng = np.random.default_rng(7)
    lengths = rng.integers(1, 4, len(at)).tolist()
    sizes = rng.uniform(2.0, 3.0, len(at)).tolist()
    blipped, placed = pitch_blips(f0, at, lengths, sizes)
    return synthesized(world, blipped, "blips"), peaks, len(placed)


def synthesized(w: World, f0: np.ndarray, name: str) -> Signal:
    """``w`` resynthesised with the pitch ``f0``."""
    return synthesize(f0, w.sp, w.ap, name)
