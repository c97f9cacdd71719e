"""Closures the word recogniser is unsure of, from its lattice (analysis/lattice.py)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import paraface
from paraface.analysis import phones
from paraface.analysis.lattice import (
    LatticeClosures,
    Link,
    bilabial_spans,
    lattice_links,
    opened_unsure,
    parse_htk,
)
from paraface.analysis.model import Interval
from paraface.audio import load

LIBRIVOX = Path("/usr/share/pocketsphinx/test/data/librivox")  # Debian: pocketsphinx-testdata

HTK = """VERSION=1.0
start=0
end=3
N=4\tL=4
I=0\tt=0.00\tW=!SENT_START\tv=1
I=1\tt=0.10\tW=map\tv=1
I=2\tt=0.10\tW=a\tv=2
I=3\tt=0.40\tW=!SENT_END\tv=1
J=0\tS=0\tE=1\ta=-1.0\tp=0.7
J=1\tS=0\tE=2\ta=-1.0\tp=0.3
J=2\tS=1\tE=3\ta=-2.0\tp=0.7
J=3\tS=2\tE=3\ta=-2.0\tp=0
"""


def _placed(start_s: float, end_s: float) -> tuple[float, float]:
    """Utterance time is the recording's (one span from 0)."""
    return round(start_s, 6), round(end_s, 6)


def test_an_htk_lattice_gives_each_link_its_start_word_times_and_posterior():
    """A link carries its start node's word from that node's time to its end node's, named
    as the dictionary names its pronunciation ("a(2)" for v=2); links of no posterior are
    left out."""
    links = parse_htk(HTK)
    assert [(w.word, w.start_s, w.end_s, w.posterior) for w in links] == [
        ("!SENT_START", 0.0, 0.1, 0.7),
        ("!SENT_START", 0.0, 0.1, 0.3),
        ("map", 0.1, 0.4, 0.7),
    ]
    assert parse_htk(HTK.replace("J=3\tS=2\tE=3\ta=-2.0\tp=0", "J=3\tS=2\tE=3\tp=0.3"))[-1] == Link(
        "a(2)", 0.1, 0.4, 0.3
    )


def test_a_words_bilabials_take_their_share_of_its_time():
    """ "map" over 0.1-0.4 s: M the first third, P the last; the writer's sentence marks have
    no phones (the dictionary is not asked)."""
    spans = bilabial_spans(parse_htk(HTK), {"map": "M AE P"}.__getitem__, _placed)
    assert spans == [(0.1, 0.2, 0.7), (0.3, 0.4, 0.7)]


def test_a_closure_opens_where_the_lattice_expects_too_few_bilabials_near_it():
    """Posteriors within 80 ms add up; a P, B or M below the threshold becomes /t/, /d/ or
    /n/, every other phone is left."""
    spans = [(3.2, 3.25, 0.9), (1.1, 1.15, 0.06), (2.0, 2.05, 0.5), (1.0, 1.05, 0.06)]
    closures = LatticeClosures(spans)
    assert closures.expected_near(Interval(1.0, 1.05, "M")) == pytest.approx(0.12)
    assert closures.expected_near(Interval(3.3, 3.32, "M")) == pytest.approx(0.9)
    assert closures.expected_near(Interval(3.34, 3.36, "M")) == 0.0  # 90 ms after it
    tier = [
        Interval(1.0, 1.05, "B"),  # 0.12: kept
        Interval(2.0, 2.05, "P"),  # 0.5: kept
        Interval(3.0, 3.05, "M"),  # 0.9 lies 0.15 s away: opened
        Interval(3.05, 3.1, "AA"),
        Interval(4.0, 4.05, "P"),  # nothing near: opened
    ]
    assert [p.label for p in opened_unsure(tier, closures, 0.1)] == ["B", "P", "N", "AA", "T"]
    assert [p.label for p in opened_unsure(tier, closures, 0.2)] == ["D", "P", "N", "AA", "T"]


def test_the_lattice_of_the_example_is_a_probability_at_every_moment(example_signal):
    """At any moment of the utterance its words are alternatives: their posteriors sum to
    1 (PocketSphinx computes them with the best path; before that each link's is 1)."""
    decoder = phones._word_decoder()
    splice = phones._Splice(example_signal, [(0.0, example_signal.duration_s)])
    phones._decode(decoder, splice.pcm)
    links = lattice_links(decoder)
    assert len(links) > 1000
    first, last = min(w.start_s for w in links), max(w.end_s for w in links)
    assert (
        first <= 0.1 and last >= example_signal.duration_s - 0.6
    )  # the last node: the sentence end
    for t in np.arange(first, last, 0.05):
        total = sum(w.posterior for w in links if w.start_s <= t < w.end_s)
        assert total == pytest.approx(1.0, abs=0.01)
    spans = bilabial_spans(links, decoder.lookup_word, splice.seconds)
    aligned_p = Interval(2.30, 2.37, "P")  # "superlative" (forced alignment)
    assert LatticeClosures(spans).expected_near(aligned_p) > 0.9
    aligned_and = Interval(0.43, 0.55, "N")  # "and": the phone loop hears an M there
    assert LatticeClosures(spans).expected_near(aligned_and) < 0.1


def test_a_misheard_words_closure_opens_and_a_real_one_stays():
    """LibriVox 0890, "unless to be rather ...", is heard as "homeless to be rather": the
    paper's preset closes the lips on the M of "homeless" (0.33 s), the default opens it to
    /n/ (the lattice hardly expects a bilabial there), and both keep the B of "be"."""
    path = LIBRIVOX / "sense_and_sensibility_01_austen_64kb-0890.wav"
    if not path.exists():
        pytest.skip("needs Debian's pocketsphinx-testdata (the LibriVox clips)")
    signal = load(path)
    heard = {}
    for profile in ("albrecht2002", "neutral"):
        analysis = paraface.analyze(signal, phones="words", profile=profile)
        assert [w.label for w in analysis.words[:3]] == ["homeless", "to", "be"]
        heard[profile] = [p for p in analysis.phones if p.start_s < 0.8]

    def near(tier, label: str, at_s: float) -> bool:  # within three 10 ms frames
        return any(p.label == label and abs(p.start_s - at_s) <= 0.03 for p in tier)

    closures = {k: [p.label for p in tier if p.label in "PBM"] for k, tier in heard.items()}
    assert closures == {"albrecht2002": ["M", "B"], "neutral": ["B"]}
    assert near(heard["albrecht2002"], "M", 0.33) and near(heard["albrecht2002"], "B", 0.70)
    assert near(heard["neutral"], "N", 0.33) and near(heard["neutral"], "B", 0.70)
