"""How sure the word recogniser is of a lip closure, from its word lattice.

The best word sequence may owe a P, B or M to one word among many near-equals ("homeless"
for "unless"). PocketSphinx weighs every word it considered by its posterior probability
(the lattice, written in HTK's format); a closure's weight is the expected number of P, B
and M near it over all those words, not the confidence of the one word picked, so "beer"
heard for "been" still closes the lips. A closure weighing less than the profile's
``word_closure_min_expected`` is opened to its alveolar twin, whose mouth the neighbours'
shapes make.
"""

from __future__ import annotations

import bisect
import tempfile
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

from paraface.analysis.bursts import ALVEOLAR_TWIN
from paraface.analysis.model import Interval

OPENED = {**ALVEOLAR_TWIN, "M": "N"}  # each bilabial and the same sound made by the tongue
# A lattice word's phones are placed by equal shares of it, so a bilabial there may lie a
# phone away from the aligned one it stands for.
_NEAR_S = 0.08


@dataclass(frozen=True)
class Link:
    """One word of the lattice, from ``start_s`` to ``end_s`` of the utterance; ``word``
    names its pronunciation as the dictionary does ("a(2)" for the second)."""

    word: str
    start_s: float
    end_s: float
    posterior: float


def lattice_links(decoder) -> list[Link]:
    """The words of the decoder's last utterance with their posteriors (none where it made
    no lattice). The Python interface gives the lattice only as a file, and its posteriors
    only once the best path is searched (``hyp()``; before it each is 1)."""
    if decoder.hyp() is None:
        return []
    lattice = decoder.get_lattice()
    if lattice is None:
        return []
    with tempfile.TemporaryDirectory(prefix="paraface-") as folder:
        path = Path(folder) / "lattice.slf"
        lattice.write_htk(str(path))
        return parse_htk(path.read_text("utf-8"))


def parse_htk(text: str) -> list[Link]:
    """HTK lattice lines ``I=<node> t=<start s> W=<word> v=<pronunciation>`` and
    ``J=<link> S=<from node> E=<to node> ... p=<posterior>``: a link carries its start
    node's word up to its end node's time (PocketSphinx's writer)."""
    nodes: dict[str, tuple[float, str]] = {}
    links = []
    for line in text.splitlines():
        fields = dict(field.split("=", 1) for field in line.split() if "=" in field)
        if line.startswith("I="):
            variant = int(fields.get("v", "1"))
            word = fields["W"] if variant == 1 else f"{fields['W']}({variant})"
            nodes[fields["I"]] = (float(fields["t"]), word)
        elif line.startswith("J="):
            links.append((fields["S"], fields["E"], float(fields.get("p", "0"))))
    return [
        Link(nodes[a][1], nodes[a][0], nodes[b][0], posterior)
        for a, b, posterior in links
        if posterior > 0.0
    ]


Span = tuple[float, float, float]  # start_s, end_s, posterior


def bilabial_spans(
    links: Sequence[Link],
    pronounce: Callable[[str], str | None],
    place: Callable[[float, float], tuple[float, float]],
) -> list[Span]:
    """Each P, B and M of the lattice's words in the recording, with its word's posterior;
    each phone is given an equal share of its word (the lattice has no phone times).
    ``place`` maps a span of the utterance to the recording; the writer's own nodes
    (``!NULL``, ``!SENT_START``, ``!SENT_END``) have no phones."""
    spans = []
    for link in links:
        phones = [] if link.word.startswith("!") else (pronounce(link.word) or "").split()
        share = (link.end_s - link.start_s) / max(len(phones), 1)
        for k, phone in enumerate(phones):
            if phone in OPENED:
                start = link.start_s + k * share
                spans.append((*place(start, start + share), link.posterior))
    return spans


class LatticeClosures:
    """Where a lattice puts its P, B and M, asked about one phone after another."""

    def __init__(self, spans: Sequence[Span]) -> None:
        self._spans = sorted(spans)
        self._starts = [a for a, _, _ in self._spans]
        self._longest = max((b - a for a, b, _ in self._spans), default=0.0)

    def expected_near(self, phone: Interval) -> float:
        """How many P, B and M the lattice expects within ``_NEAR_S`` of ``phone``: the sum
        of their words' posteriors. Alternatives placed a little apart add up (their
        phones' times are estimates), which the likeliest single moment would not."""
        since = phone.start_s - _NEAR_S
        lo = bisect.bisect_left(self._starts, since - self._longest)
        hi = bisect.bisect_left(self._starts, phone.end_s + _NEAR_S)
        return sum(p for _, b, p in self._spans[lo:hi] if b > since)


def opened_unsure(
    phones: Sequence[Interval], closures: LatticeClosures, min_expected: float
) -> list[Interval]:
    """``phones`` with each P, B or M of which the lattice expects fewer than
    ``min_expected`` near it (:meth:`LatticeClosures.expected_near`) made its alveolar
    twin (:data:`OPENED`)."""
    return [
        Interval(p.start_s, p.end_s, OPENED[p.label])
        if p.label in OPENED and closures.expected_near(p) < min_expected
        else p
        for p in phones
    ]
