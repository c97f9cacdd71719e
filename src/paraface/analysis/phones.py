"""Phone and word timing from PocketSphinx: phone recognition, word recognition and forced
alignment.

The US-English acoustic model, the phone and word language models and the dictionary ship
inside the pocketsphinx 5 wheel, so nothing is downloaded.
"""

from __future__ import annotations

import bisect
import itertools
import re
import threading
from collections.abc import Callable, Sequence
from functools import partial, wraps
from pathlib import Path
from typing import Any, Literal, TypeVar

import numpy as np

from paraface.analysis.lattice import (
    LatticeClosures,
    bilabial_spans,
    lattice_links,
    opened_unsure,
)
from paraface.analysis.model import SILENCE, SPOKEN_NOISE, Interval, Pause
from paraface.analysis.workers import TakeTurns, process_count, start_child
from paraface.audio import Signal
from paraface.errors import InputError
from paraface.profile import PhoneParams
from paraface.text_or_file import names_a_file

_SPHINX_FRAME_S = 0.01
_NOISE_LABELS = {"+NSN+": SILENCE, "+SPN+": SPOKEN_NOISE}  # the model's noisedict
_EPSILON_S = 1e-6
_MIN_REMNANT_S = 0.015  # shorter pieces of a phone cut by a pause are dropped
_MIN_CUT_S = 0.05  # shorter stretches of silence are not worth a splice
_DITHER = np.random.default_rng(1).integers(-1, 2, size=1 << 16).astype(np.float64)

T = TypeVar("T")
Recognizer = Literal["recognize", "words"]  # the --phones modes that recognise
Tiers = tuple[list[Interval], list[Interval]]  # (words, phones)


def per_thread(build: Callable[..., T]) -> Callable[..., T]:
    """``build``'s result cached per thread and arguments: a PocketSphinx decoder is one
    utterance at a time, and threads that shared one (a Dask worker's, or the API called
    from a thread pool) failed with "Failed to start utterance processing"."""
    built = threading.local()

    @wraps(build)
    def cached(*args: Any) -> T:
        made = built.__dict__.setdefault("made", {})
        if args not in made:
            made[args] = build(*args)
        return made[args]

    return cached


def _model_dir() -> Path:
    import pocketsphinx

    return Path(pocketsphinx.get_model_path()) / "en-us"


def _decoder(**search):
    """A decoder with the bundled US-English acoustic model at 16 kHz and ``search``'s
    settings. Each kind is built once per thread (:func:`per_thread`; loading the model
    takes about 0.15 s) and before forking, so workers inherit it."""
    from pocketsphinx import Decoder

    model = _model_dir()
    return Decoder(hmm=str(model / "en-us"), samprate=16000, loglevel="FATAL", **search)


def sphinx_label(name: str) -> str:
    if name in _NOISE_LABELS:
        return _NOISE_LABELS[name]
    if name.startswith("+") or name in ("<s>", "</s>", "<sil>", "SIL"):
        return SILENCE
    return re.sub(r"\d", "", name).upper()


def pcm16(samples: np.ndarray, first: int) -> bytes:
    """16-bit samples for the decoder, dithered by one least significant bit: synthetic
    speech has runs of exact zeros, whose log spectrum the model never heard, and without
    the dither espeak-ng sentences lost most of their words ("my brother bought a map of
    Boston" heard as "drop the ball often"). The noise of a sample is fixed by its index in
    the recording or stream, ``first`` being that of ``samples[0]``, so it is the same in
    any chunk, process and block, and beside any other stream. (PocketSphinx's own dither
    draws from one generator per thread, so two live streams changed each other's phones.)"""
    noise = _DITHER[(first + np.arange(len(samples))) % _DITHER.size]
    scaled = np.clip(samples, -1.0, 1.0) * 32767.0 + noise
    return np.clip(scaled, -32768.0, 32767.0).astype("<i2").tobytes()


def build_phone_decoder(
    language_weight: float,
    insertion_penalty: float,
    beam: float,
    phone_beam: float,
    max_hmms: float,
    top_gaussians: float,
):
    """The all-phone recogniser with the bundled phone language model (a new one: the live
    mode's own; offline each thread keeps one, :data:`_phone_decoder`)."""
    return _decoder(
        allphone=str(_model_dir() / "en-us-phone.lm.bin"),
        lw=language_weight,
        pip=insertion_penalty,
        beam=beam,
        pbeam=phone_beam,
        maxhmmpf=int(max_hmms),
        topn=int(top_gaussians),
    )


_phone_decoder = per_thread(build_phone_decoder)


def decoder_settings(params: PhoneParams) -> tuple[float, ...]:
    return (
        params.recognizer_language_weight,
        params.recognizer_phone_insertion_penalty,
        params.recognizer_beam,
        params.recognizer_phone_beam,
        params.recognizer_max_hmms_per_frame,
        params.recognizer_top_gaussians,
    )


@per_thread
def _word_decoder():
    """The word recogniser with the bundled trigram language model and dictionary, at
    PocketSphinx's own search settings (not tuned on paraface's benchmarks)."""
    model = _model_dir()
    return _decoder(lm=str(model / "en-us.lm.bin"), dict=str(model / "cmudict-en-us.dict"))


class _Splice:
    """A chunk's heard spans joined into one utterance, and the way back from a time in
    the utterance to the recording: a segment ends in the span it starts in, since the
    cut-out pause between spans is silence."""

    def __init__(self, signal: Signal, spans: list[tuple[float, float]]) -> None:
        rate = signal.sample_rate
        self._kept = [(round(a * rate), round(b * rate)) for a, b in spans]
        self.pcm = b"".join(pcm16(signal.samples[a:b], a) for a, b in self._kept)
        self._origins = np.array([a for a, _ in self._kept]) / rate
        self._lengths = np.array([b - a for a, b in self._kept]) / rate
        self._starts = np.concatenate(([0.0], np.cumsum(self._lengths)[:-1]))

    def interval(self, start_frame: int, frames: int, label: str) -> Interval:
        start = start_frame * _SPHINX_FRAME_S
        k = int(np.searchsorted(self._starts, start, side="right")) - 1
        end = min((start_frame + frames) * _SPHINX_FRAME_S - self._starts[k], self._lengths[k])
        origin = float(self._origins[k])
        into = start - float(self._starts[k])
        return Interval(round(origin + into, 4), round(origin + float(end), 4), label)

    def seconds(self, start_s: float, end_s: float) -> tuple[float, float]:
        """A span of the utterance in the recording (:meth:`interval`, in seconds)."""
        first = round(start_s / _SPHINX_FRAME_S)
        at = self.interval(first, max(1, round(end_s / _SPHINX_FRAME_S) - first), "")
        return at.start_s, at.end_s


def _decode(decoder, pcm: bytes) -> None:
    """One utterance. The feature state is reset first (PocketSphinx's noise estimate
    otherwise carries over from the previous utterance), so the result does not depend on
    what the decoder heard before and any process may decode any chunk."""
    decoder.reinit_feat()
    decoder.start_utt()
    decoder.process_raw(pcm, full_utt=True)
    decoder.end_utt()


def _recognize_phones_chunk(splice: _Splice, settings: tuple[float, ...]) -> Tiers:
    """All-phone decoding of one chunk's heard spans, spliced, as an utterance of its own."""
    decoder = _phone_decoder(*settings)
    _decode(decoder, splice.pcm)
    phones = [
        splice.interval(
            seg.start_frame, seg.end_frame + 1 - seg.start_frame, sphinx_label(seg.word)
        )
        for seg in decoder.seg()
    ]
    return [], phones


def _recognize_words_chunk(
    splice: _Splice, settings: tuple[float, ...], min_closures_expected: float
) -> Tiers:
    """Word recognition of one chunk, then the recognised words force-aligned as a
    transcript would be: the phones of real words, which is what keeps the lips from
    closing on a /m/ the phone loop hears in an /l/. A closure the lattice hardly expects
    opens (:mod:`paraface.analysis.lattice`). A chunk in which no word is heard, or whose
    words do not align (a word cut off at the chunk's end), is decoded by the phone loop
    instead."""
    decoder = _word_decoder()
    try:
        _decode(decoder, splice.pcm)
    except RuntimeError:  # as in _forced
        return _recognize_phones_chunk(splice, settings)
    hypothesis = decoder.hyp()
    heard = [] if hypothesis is None else hypothesis.hypstr.split()
    # the aligner is a decoder of its own: this one's lattice is kept for the closures
    alignment = _forced(splice.pcm, heard) if heard else None
    if alignment is None:
        return _recognize_phones_chunk(splice, settings)
    words, phones = _tiers(alignment, splice.interval)
    if min_closures_expected > 0.0:
        spans = bilabial_spans(lattice_links(decoder), decoder.lookup_word, splice.seconds)
        phones = opened_unsure(phones, LatticeClosures(spans), min_closures_expected)
    return words, phones


def _forced(pcm: bytes, words: list[str]):
    """The aligner's segments for ``words`` spoken in ``pcm``, or None where they do not
    fit even with wide beams (:func:`_wide_align_decoder`). Both passes start from reset
    features (:func:`_decode`), so an alignment does not depend on what the aligner heard
    before in this process."""
    alignment = _aligned_by(_align_decoder(), pcm, words)
    return alignment if alignment is not None else _aligned_by(_wide_align_decoder(), pcm, words)


def _aligned_by(decoder, pcm: bytes, words: list[str]):
    decoder.set_align_text(" ".join(words))
    try:
        _decode(decoder, pcm)
        if decoder.hyp() is None:
            return None
        decoder.set_alignment()
        _decode(decoder, pcm)
    except RuntimeError:  # PocketSphinx cannot end the utterance: no path through the words
        return None
    return decoder.get_alignment()


def _tiers(alignment, place: Callable[[int, int, str], Interval]) -> Tiers:
    """Words (fillers and sentence marks left out) and phones of an alignment, each placed
    by ``place(start_frame, frames, label)``."""
    words, phones = [], []
    for word in alignment:
        name = re.sub(r"\(\d+\)$", "", word.name)
        if not name.startswith(("<", "+", "[")):
            words.append(place(word.start, word.duration, name))
        phones += [place(p.start, p.duration, sphinx_label(p.name)) for p in word]
    return words, phones


def heard_spans(
    bounds: tuple[float, float], pauses: list[Pause], pad_s: float
) -> list[tuple[float, float]]:
    """The parts of a chunk the recogniser hears: all but the interiors of its silent
    pauses. It keeps ``pad_s`` next to the speech on either side of a pause, enough to
    place the silence there, and skips the rest (all of it at the chunk's own ends):
    decoding silence costs as much as decoding speech."""
    start, end = bounds
    spans = []
    cursor = start
    for p in pauses:
        cut_from = cursor if p.start_s <= start else max(p.start_s + pad_s, cursor)
        cut_to = end if p.end_s >= end else min(p.end_s - pad_s, end)
        if p.kind == "silent" and cut_to - cut_from >= _MIN_CUT_S:
            if cut_from > cursor:
                spans.append((cursor, cut_from))
            cursor = cut_to
    if end > cursor:
        spans.append((cursor, end))
    return spans


def chunk_bounds(
    duration_s: float, pauses: list[Pause], pad_s: float, min_chunk_s: float
) -> list[tuple[float, float]]:
    """Cut in the middle of silent pauses longer than twice ``pad_s``, once a chunk has
    reached ``min_chunk_s``: each chunk starts and ends in silence and is long enough for
    the recogniser's cepstral mean normalisation, so decoding chunks apart loses nothing."""
    cuts = [0.0]
    for p in pauses:
        middle = (p.start_s + p.end_s) / 2
        long_enough = middle - cuts[-1] >= min_chunk_s and duration_s - middle >= min_chunk_s / 2
        if p.kind == "silent" and p.duration_s >= 2 * pad_s and long_enough:
            cuts.append(middle)
    cuts.append(duration_s)
    return list(itertools.pairwise(cuts))


def start_phone_recognition(
    signal: Signal,
    pauses: list[Pause],
    params: PhoneParams,
    *,
    recognizer: Recognizer = "recognize",
    jobs: int | None = None,
) -> Callable[[], tuple[tuple[Interval, ...], tuple[Interval, ...]]]:
    """PocketSphinx recognition of chunks cut at pauses, all-phone or by words; returns a
    function that waits for ``(words, phones)`` (no words from the phone loop).

    With several chunks and ``jobs`` > 1, ``jobs - 1`` worker processes are forked here and
    start decoding at once, while the caller tracks pitch; calling the returned function
    makes this process decode too. Each process takes the chunk with the most to hear that
    nobody has taken yet, so they finish together. The decoder is built before forking:
    every process starts with it ready.
    """
    settings = decoder_settings(params)
    _phone_decoder(*settings)
    if recognizer == "words":
        _word_decoder()
        _align_decoder()
    recognize = (
        partial(
            _recognize_words_chunk,
            settings=settings,
            min_closures_expected=params.word_closure_min_expected,
        )
        if recognizer == "words"
        else partial(_recognize_phones_chunk, settings=settings)
    )
    pad = params.chunk_pad_s
    chunks = [
        heard_spans(bounds, pauses, pad)
        for bounds in chunk_bounds(signal.duration_s, pauses, pad, params.chunk_min_s)
    ]
    heard_s = [sum(b - a for a, b in spans) for spans in chunks]
    longest_first = sorted(range(len(chunks)), key=lambda i: -heard_s[i])
    processes = min(process_count(jobs), len(chunks))
    if processes < 2:
        return lambda: _joined(
            [recognize(_Splice(signal, c)) for c in chunks], pauses, signal.duration_s
        )
    turns = TakeTurns()
    task = partial(_take_chunks, signal, chunks, longest_first, recognize, turns)
    helpers = [start_child(task) for _ in range(processes - 1)]

    def collect() -> tuple[Interval, ...]:
        decoded = task()
        for helper in helpers:
            decoded.update(helper())
        return _joined([decoded[i] for i in range(len(chunks))], pauses, signal.duration_s)

    return collect


def _take_chunks(
    signal: Signal,
    chunks: list[list[tuple[float, float]]],
    order: list[int],
    recognize: Callable[[_Splice], Tiers],
    turns: TakeTurns,
) -> dict[int, Tiers]:
    """Decode chunks in ``order`` until none is left, skipping those others took."""
    decoded = {}
    while (turn := turns.take()) < len(order):
        decoded[order[turn]] = recognize(_Splice(signal, chunks[order[turn]]))
    return decoded


def recognize_phones(
    signal: Signal, pauses: list[Pause], params: PhoneParams, *, jobs: int | None = None
) -> tuple[Interval, ...]:
    """Phone recognition, waiting for the result (see :func:`start_phone_recognition`)."""
    return start_phone_recognition(signal, pauses, params, jobs=jobs)()[1]


def silence_pauses(phones: Sequence[Interval], pauses: Sequence[Pause]) -> list[Interval]:
    """The phone tier with every silent pause made silence: the energy detector is surer
    of a pause than the recogniser, which puts phantom phones into quiet (a fricative
    where a pause begins, for one). What is left of a phone outside a pause is kept when
    it lasts at least ``_MIN_REMNANT_S``."""
    quiet = [Interval(p.start_s, p.end_s, SILENCE) for p in pauses if p.kind == "silent"]
    if not quiet:
        return list(phones)
    out: list[Interval] = []
    k = 0  # the first pause that does not end before the current phone
    for phone in phones:
        start = phone.start_s
        while k < len(quiet) and quiet[k].end_s <= start:
            k += 1
        if k == len(quiet) or quiet[k].start_s >= phone.end_s:  # most phones: no pause in it
            out.append(phone)
            continue
        j = k
        while j < len(quiet) and quiet[j].start_s < phone.end_s:
            if quiet[j].start_s - start >= _MIN_REMNANT_S:
                out.append(Interval(start, quiet[j].start_s, phone.label))
            start = max(start, quiet[j].end_s)
            j += 1
        if phone.end_s - start >= _MIN_REMNANT_S:
            out.append(Interval(start, phone.end_s, phone.label))
    return sorted([*out, *quiet], key=lambda i: i.start_s)


def words_outside_pauses(words: Sequence[Interval], pauses: Sequence[Pause]) -> list[Interval]:
    """Recognised words with the silent pauses taken off their ends, as their phones are
    (:func:`silence_pauses`): the recogniser lets a word run 20-100 ms into the quiet. A
    pause inside a word leaves it whole; a word left shorter than ``_MIN_REMNANT_S`` goes."""
    quiet = sorted((p.start_s, p.end_s) for p in pauses if p.kind == "silent")
    starts = [a for a, _ in quiet]  # pauses do not overlap: each end can lie in one alone
    out = []
    for word in words:
        start, end = word.start_s, word.end_s
        k = bisect.bisect_right(starts, start) - 1  # the pause begun at or before the start
        if k >= 0 and start < quiet[k][1]:
            start = quiet[k][1]
        k = bisect.bisect_left(starts, end) - 1  # the pause begun before the end
        if k >= 0 and end <= quiet[k][1]:
            end = quiet[k][0]
        if end - start >= _MIN_REMNANT_S:
            out.append(Interval(start, end, word.label))
    return out


def _joined(
    pieces: list[Tiers], pauses: list[Pause], duration_s: float
) -> tuple[tuple[Interval, ...], tuple[Interval, ...]]:
    words = sorted((w for piece, _ in pieces for w in piece), key=lambda w: w.start_s)
    phones = sorted((p for _, piece in pieces for p in piece), key=lambda p: p.start_s)
    return tuple(words_outside_pauses(words, pauses)), tidy(
        silence_pauses(phones, pauses), duration_s
    )


def tidy(phones: list[Interval], duration_s: float) -> tuple[Interval, ...]:
    """Make the phone tier cover 0..duration without gaps or overlaps; merge adjacent silence."""
    out: list[Interval] = []
    cursor = 0.0
    for p in phones:
        start, end = max(p.start_s, cursor), min(p.end_s, duration_s)
        if end <= start:
            continue
        if start > cursor + _EPSILON_S:
            out.append(Interval(cursor, start, SILENCE))
        else:
            start = cursor  # a sliver of a gap is no silence: close it
        out.append(Interval(start, end, p.label))
        cursor = end
    if cursor < duration_s - _EPSILON_S:
        out.append(Interval(cursor, duration_s, SILENCE))
    elif out:
        out[-1] = Interval(out[-1].start_s, duration_s, out[-1].label)
    merged: list[Interval] = []
    for p in out:
        if merged and p.label == SILENCE and merged[-1].label == SILENCE:
            merged[-1] = Interval(merged[-1].start_s, p.end_s, SILENCE)
        else:
            merged.append(p)
    return tuple(merged)


MAX_TRANSCRIPT_BYTES = 200_000  # about 30 000 words: more than four hours of speech


def read_transcript(transcript: str) -> tuple[str, str]:
    """``(source, text)``: a path to a text file is read, anything else is the text itself.
    A text longer than any recording's is refused at once (aligning it would take minutes
    and gigabytes before it failed)."""
    path = Path(transcript)
    source, text = "transcript", transcript
    if names_a_file(transcript):
        source = str(path)
        if path.stat().st_size > MAX_TRANSCRIPT_BYTES:
            raise InputError(source, f"a transcript of over {MAX_TRANSCRIPT_BYTES} bytes")
        try:
            text = path.read_text("utf-8")
        except UnicodeDecodeError as exc:
            raise InputError(source, f"not UTF-8 text (byte {exc.start})") from None
        except OSError as exc:
            raise InputError(source, f"cannot be read ({exc.strerror})") from None
    if len(text.encode("utf-8")) > MAX_TRANSCRIPT_BYTES:
        raise InputError(source, f"a transcript of over {MAX_TRANSCRIPT_BYTES} bytes")
    return source, text


def normalise_words(text: str) -> list[str]:
    """Lower case, punctuation dropped, apostrophes inside words kept ("I'd", "don't")."""
    return re.findall(r"[a-z0-9]+(?:'[a-z]+)?", text.lower().replace("\u2019", "'"))


@per_thread
def _align_decoder():
    """The forced aligner: the dictionary, no language model."""
    return _decoder(dict=str(_model_dir() / "cmudict-en-us.dict"), lm=None, bestpath=False)


@per_thread
def _wide_align_decoder():
    """The aligner tried where the first finds no path: it keeps hypotheses 10^-100 below
    the best instead of 10^-48. Speech unlike the model's (espeak-ng written without room
    noise) lost the one path through its words at the default beams in 2 of 7 sentences,
    and in none at these."""
    return _decoder(
        dict=str(_model_dir() / "cmudict-en-us.dict"),
        lm=None,
        bestpath=False,
        beam=1e-100,
        pbeam=1e-100,
        wbeam=1e-80,
    )


def align(signal: Signal, transcript: str) -> tuple[tuple[Interval, ...], tuple[Interval, ...]]:
    """Forced alignment of a transcript with PocketSphinx: ``(words, phones)``."""
    source, text = read_transcript(transcript)
    words = normalise_words(text)
    if not words:
        raise InputError(source, "the transcript has no words")
    decoder = _align_decoder()
    unknown = [w for w in words if decoder.lookup_word(w) is None]
    if unknown:
        raise InputError(
            source, f"not in the pronunciation dictionary: {', '.join(sorted(set(unknown)))}"
        )
    whole = _Splice(signal, [(0.0, signal.duration_s)])
    alignment = _forced(whole.pcm, words)
    if alignment is None:
        raise InputError(signal.path, "forced alignment failed: the transcript does not fit")
    word_tier, phone_tier = _tiers(alignment, whole.interval)
    return tuple(word_tier), tidy(phone_tier, signal.duration_s)
