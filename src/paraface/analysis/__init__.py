"""Speech analysis, the first half of the pipeline: Signal -> Analysis (paper 3.1-3.5)."""

from __future__ import annotations

from pathlib import Path
from typing import Literal

from paraface.analysis.arousal import speech_frames, voice_arousal
from paraface.analysis.brightness import mel_brightness
from paraface.analysis.bursts import checked_stops
from paraface.analysis.contour import (
    contour_semitones,
    find_extrema,
    fit_contour,
    speaker_stats,
)
from paraface.analysis.frames import compute_frames
from paraface.analysis.loudness import relative_loudness
from paraface.analysis.model import Analysis, Interval
from paraface.analysis.pauses import edge_quiet, filled_pauses, silent_mask, silent_pauses
from paraface.analysis.phones import align, start_phone_recognition
from paraface.analysis.pitch import Tracker, start_pitch_tracking
from paraface.analysis.spectral import spectral_segments
from paraface.analysis.textgrid import read_alignment
from paraface.audio import Signal
from paraface.profile import Profile

PhoneMode = Literal["recognize", "words", "spectral"]
PHONE_MODES: tuple[PhoneMode, ...] = ("recognize", "words", "spectral")

__all__ = ["PHONE_MODES", "Analysis", "PhoneMode", "analyze_signal"]


def analyze_signal(
    signal: Signal,
    profile: Profile,
    *,
    pitch: Tracker = "rapt",
    phones: PhoneMode = "recognize",
    transcript: str | None = None,
    alignment: str | Path | None = None,
    jobs: int | None = None,
) -> Analysis:
    """Pitch, contour and extrema, loudness, pauses, phones and words of one recording.

    Phones come from ``alignment`` (a TextGrid) if given, else from forced alignment of
    ``transcript``, else from ``phones``: "recognize" (the phone loop), "words" (word
    recognition, then the words' phones aligned; about five times slower, and the words
    are kept) or "spectral". Recognition of long recordings runs in worker processes
    while pitch is tracked here; otherwise pitch is tracked in a worker while the rest is
    computed here. ``jobs`` caps the processes.
    """
    recognizing = alignment is None and transcript is None and phones in ("recognize", "words")
    pending_track = start_pitch_tracking(
        signal, profile.pitch, tracker=pitch, jobs=1 if recognizing else jobs
    )
    frames = compute_frames(signal, window_s=profile.loudness.window_s)
    silent = silent_mask(frames, profile.pauses)
    silences = silent_pauses(signal, frames, silent, profile.pauses)
    words: tuple[Interval, ...] = ()
    pending_phones = None
    if alignment is not None:
        source = "textgrid"
        words, phone_tier, cut = read_alignment(alignment, signal.duration_s)
    elif transcript is not None:
        source = "align"
        words, phone_tier = align(signal, transcript)
    elif recognizing:
        source = phones
        # the recogniser hears 0.3 s of the quiet before the first speech and after the
        # last: an utterance's onset needs more than a pause edge's 0.1 s (with 0.1 s, 81 %
        # of the example's boundaries are within 20 ms of the alignment's; with 0.3 s, 90 %)
        edges = edge_quiet(silent, signal.duration_s, 2 * profile.phones.chunk_pad_s)
        unheard = sorted([*edges, *silences], key=lambda p: p.start_s)
        pending_phones = start_phone_recognition(
            signal,
            unheard,
            profile.phones,
            recognizer=phones,  # type: ignore[arg-type]  # "recognize" or "words" here
            jobs=jobs,
        )
    else:
        source = "spectral"
        phone_tier = spectral_segments(
            frames, silent, silences, profile.phones, duration_s=signal.duration_s
        )
    loudness = relative_loudness(
        frames, profile.loudness, digital_silence_dbfs=profile.pauses.digital_silence_dbfs
    )
    track = pending_track()
    measured = contour_semitones(track.f0_hz, profile.contour)
    contour = fit_contour(measured, profile.contour)
    speaker = speaker_stats(track, profile.contour)
    extrema = find_extrema(measured, contour, speaker.prominence_threshold_st, profile.contour)
    if pending_phones is not None:
        words, recognised = pending_phones()
        phone_tier = checked_stops(recognised, frames, profile.phones)
    # a filler word counts where it was given; a recognised "uh" may be any short word
    given = words if source in ("align", "textgrid") else ()
    filled = filled_pauses(frames, track, silent, profile.pauses, given)
    pauses = tuple(sorted([*silences, *filled], key=lambda p: (p.start_s, p.end_s)))
    warnings = signal.warnings
    if alignment is not None and cut > signal.duration_s:
        warnings += (
            f"{alignment}: the alignment runs past the end of the recording "
            f"(to {cut:.2f} s of {signal.duration_s:.2f} s): cut there",
        )
    if not track.voiced.any() or speaker.f0_median_hz == 0.0 or silent.all():
        warnings += ("no speech found: the recording is silence or noise",)
    return Analysis(
        path=signal.path,
        duration_s=signal.duration_s,
        sample_rate_hz=signal.source_sample_rate,
        pitch=track,
        contour=contour,
        extrema=extrema,
        loudness=loudness,
        pauses=pauses,
        phones=phone_tier,
        words=words,
        speaker=speaker,
        phone_source=source,  # type: ignore[arg-type]
        warnings=warnings,
        # read only by lip sync without phone labels
        brightness=mel_brightness(frames.mel_db) if source == "spectral" else None,
        arousal=voice_arousal(
            track.f0_hz, frames.power_db, speech_frames(silent, pauses, len(track.f0_hz))
        ),
    )
