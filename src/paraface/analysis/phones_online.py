"""Live phone recognition: the offline phone loop (:mod:`paraface.analysis.phones`: the same
decoder, settings and labels) fed as the audio comes, one utterance per stretch of speech.

An utterance starts ``phones.chunk_pad_s`` before the first frame above the pause
threshold, as an offline chunk keeps that much silence before speech, and ends once
``stream.phones_cut_quiet_s`` of quiet has been heard; the quiet at its end, and any before
its first speech, is silence, as offline the energy detector's pauses are. Inside an
utterance a phone is final once the decoder has heard ``stream.phones_settle_s`` past its
end: the best path rarely changes that far back. The decoder's normalisation carries from
one utterance to the next, so it adapts to the speaker. Recognised /p/ and /b/ are checked
against their release burst, as offline (:mod:`paraface.analysis.bursts`)."""

from __future__ import annotations

import numpy as np

from paraface.analysis.bursts import (
    ALVEOLAR_TWIN,
    burst_frames,
    checked_stop,
    checks_bursts,
    release_high_share_db,
)
from paraface.analysis.model import FRAME_PERIOD_S, SILENCE, Interval
from paraface.analysis.online import MEL_FRAMES, OnlineAnalysis
from paraface.analysis.phones import build_phone_decoder, decoder_settings, pcm16, sphinx_label
from paraface.audio import ANALYSIS_RATE_HZ
from paraface.profile import Profile

HOP = round(FRAME_PERIOD_S * ANALYSIS_RATE_HZ)  # samples per 10 ms frame
_SEG_EVERY = 2  # frames between looks at the decoder's best path (it is walked each time)
# samples kept while no level is known: the levels come 0.5 s into a stream, and after a
# long steady quiet only once speech has been heard (1.3 s into it, measured)
_KEEP_UNTOLD = 2 * ANALYSIS_RATE_HZ
_LONG_PHONE_S = 0.5  # a phone still going on this long (a hum, a held vowel) is given in pieces
_LONGEST_UTTERANCE_S = 20.0  # then the next quiet frame ends it (the decoder's path grows)
_MIN_PHONE_S = 0.015  # shorter pieces of a phone, cut where an earlier one ended, are dropped
_SILENCE_PIECE_S = 0.1  # a pause is given as silence this long at a time
# The cepstral mean the decoder starts from. Live it normalises by a running mean that it
# renews only every few seconds, and the model's own start (40, 3, -1, 0, ...) is far from
# speech: the first utterances were heard badly (14 of the 30 LibriVox and example bilabials
# against 22 offline). This is the median of the offline means over the bundled example and
# the two espeak-ng paragraphs of benchmarks/corpus.py (none of them LibriVox); from it, 20
# of 30 (2026-12-20).
_SPEECH_CEPSTRAL_MEAN = (
    "55.61,-1.47,-3.10,17.15,-7.46,-2.37,0.62,-14.21,-3.82,-9.21,4.06,-4.18,-5.23"
)


class OnlinePhones:
    """Give it the audio with :meth:`hear` and each analysis frame with :meth:`step`; the
    phones come out final and in order, each once."""

    def __init__(self, analysis: OnlineAnalysis, profile: Profile) -> None:
        self.analysis, self.params = analysis, profile.phones
        stream = profile.stream
        self._settle = round(stream.phones_settle_s / FRAME_PERIOD_S)
        self._cut = round(stream.phones_cut_quiet_s / FRAME_PERIOD_S)
        self._pad = round(self.params.chunk_pad_s / FRAME_PERIOD_S)
        self._decoder = build_phone_decoder(*decoder_settings(self.params))
        self._decoder.set_cmn(_SPEECH_CEPSTRAL_MEAN)
        self._audio = np.zeros(0, dtype=np.float32)  # the newest samples, not yet fed
        self._audio_start = 0  # absolute sample index of _audio[0]
        self._utterance: int | None = None  # its first sample, while one is open
        self._speech_from = 0  # its first frame above the threshold
        self._quiet = 0  # frames of quiet at its end so far
        self._fed = 0  # samples fed to the decoder or passed over
        self._looked = -1  # frames up to here were looked at for speech
        self.final_s = 0.0  # every phone up to here has been given out
        self._last: Interval | None = None  # the phone given last
        self._last_open = False  # it is a piece of a phone still going on

    def hear(self, block: np.ndarray) -> None:
        """The next samples (16 kHz), kept until a frame's step feeds or passes them."""
        self._audio = np.concatenate((self._audio, np.asarray(block, dtype=np.float32)))

    def step(self, frame: int) -> list[Interval]:
        """After analysis frame ``frame``: the decoder hears up to the frame's end; returns
        the phones that became final."""
        end = (frame + 1) * HOP
        if self._utterance is None:
            if self.analysis.threshold_db is None:  # speech is not told yet: keep the audio
                self._pass_to(end - _KEEP_UNTOLD)
                return self._silence_to(self._fed / ANALYSIS_RATE_HZ, _SILENCE_PIECE_S)
            heard = range(max(self._fed // HOP, self._looked + 1), frame + 1)
            self._looked = frame
            first = next((i for i in heard if self.analysis.is_speech(i)), None)
            if first is None:  # what may be the next utterance's lead-in is kept
                self._pass_to(end - self._pad * HOP)
                return self._silence_to(end / ANALYSIS_RATE_HZ, _SILENCE_PIECE_S)
            start = max(self._fed, (first - self._pad) * HOP)
            self._pass_to(start)
            phones = self._silence_to(start / ANALYSIS_RATE_HZ)
            self._decoder.start_utt()
            self._utterance, self._speech_from, self._quiet = start, first, 0
            self._feed_to(end)
            return phones
        self._feed_to(end)
        self._quiet = 0 if self.analysis.is_speech(frame) else self._quiet + 1
        heard_s = (self._fed - self._utterance) / ANALYSIS_RATE_HZ
        long = heard_s >= _LONGEST_UTTERANCE_S and self._quiet > 0
        if self._quiet >= self._cut or long or heard_s >= 1.5 * _LONGEST_UTTERANCE_S:
            return self._close()
        if self._quiet >= self._settle:  # what came before the quiet is final, the quiet silence
            quiet_from = (self._fed - self._quiet * HOP) / ANALYSIS_RATE_HZ
            phones = self._given(None, until_s=quiet_from)
            return phones + self._silence_to(self._fed / ANALYSIS_RATE_HZ, _SILENCE_PIECE_S)
        if frame % _SEG_EVERY:
            return []
        decoded = (self._fed - self._utterance) // HOP
        return self._given(decoded - self._settle)

    def _pass_to(self, sample: int) -> None:
        """Drop the audio before ``sample`` unheard (the quiet between utterances)."""
        drop = min(max(sample - self._audio_start, 0), self._audio.size)
        self._audio, self._audio_start = self._audio[drop:], self._audio_start + drop
        self._fed = max(self._fed, sample)

    def _feed_to(self, sample: int) -> None:
        take = min(max(sample - self._audio_start, 0), self._audio.size)
        if take:
            self._decoder.process_raw(pcm16(self._audio[:take], self._audio_start), full_utt=False)
            self._audio, self._audio_start = self._audio[take:], self._audio_start + take
            self._fed = self._audio_start

    def _close(self) -> list[Interval]:
        """End the utterance: every phone is final, the quiet at its end silence."""
        self._decoder.end_utt()
        quiet_from = (self._fed - self._quiet * HOP) / ANALYSIS_RATE_HZ
        phones = self._given(None, until_s=quiet_from)
        phones += self._silence_to(self._fed / ANALYSIS_RATE_HZ)
        self._utterance = None
        self.final_s = self._fed / ANALYSIS_RATE_HZ
        return phones

    def _silence_to(self, end_s: float, at_least_s: float = _MIN_PHONE_S) -> list[Interval]:
        """Silence from the last phone given to ``end_s`` (a pause, or the quiet before an
        utterance's first speech), if it lasts ``at_least_s``: a pause is given in pieces
        as it goes on, so the mouth's frames in it need not wait for its end."""
        if end_s - self.final_s < at_least_s:
            return []
        silence = Interval(round(self.final_s, 4), round(end_s, 4), SILENCE)
        self.final_s, self._last, self._last_open = end_s, silence, False
        return [silence]

    def _given(self, before: int | None, until_s: float | None = None) -> list[Interval]:
        """The decoder's phones that end by utterance frame ``before`` (all where None) and
        were not given yet, cut at ``until_s``; the quiet before the utterance's first speech
        is silence."""
        assert self._utterance is not None
        origin = self._utterance / ANALYSIS_RATE_HZ
        speech_s = self._speech_from * FRAME_PERIOD_S
        phones: list[Interval] = []
        for seg in self._decoder.seg() or ():
            label = sphinx_label(seg.word)
            end_frame = seg.end_frame + 1
            still_open = before is not None and end_frame > before
            if still_open:
                # a phone still going on is final as far as a finished one would be, once it
                # is long: a silence after 0.1 s, any other after 0.5 s
                piece_s = origin + before * FRAME_PERIOD_S - self.final_s
                if piece_s < (_SILENCE_PIECE_S if label == SILENCE else _LONG_PHONE_S):
                    break
                end_frame = before
            began_s = origin + seg.start_frame * FRAME_PERIOD_S
            start = self.final_s  # where the phone before it was cut, if the path moved since
            end = origin + end_frame * FRAME_PERIOD_S
            if until_s is not None:
                end = min(end, until_s)
            if end <= speech_s:
                label = SILENCE
            given = self._last
            moved = not still_open and not self._last_open and began_s < start
            if moved and given is not None and given.label == label:
                continue  # the path moved the end of a phone given already: no second one
            if end - start < _MIN_PHONE_S:
                continue
            phone = self._checked(Interval(round(start, 4), round(end, 4), label))
            if phones and phones[-1].label == SILENCE == phone.label:
                phone = Interval(phones.pop().start_s, phone.end_s, SILENCE)
            phones.append(phone)
            self.final_s, self._last, self._last_open = end, phone, still_open
        return phones

    def _checked(self, phone: Interval) -> Interval:
        """A /p/ or /b/ against its burst, where its frames are still in the mel history."""
        if phone.label not in ALVEOLAR_TWIN or not checks_bursts(self.params):
            return phone
        a, b = burst_frames(phone, self.analysis.frames)
        if a < self.analysis.frames - MEL_FRAMES:
            return phone
        power = self.analysis.power_db.span(a, b)
        share = release_high_share_db(power, lambda k: self.analysis.mel_db(a + k))
        return checked_stop(phone, share, self.params)
