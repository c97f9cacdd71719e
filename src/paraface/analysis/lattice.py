"""How sure the word recogniser is of a lip closure, from its word lattice.

The best word sequence may owe a P, B or M to one word among many near-equals ("homeless"
for "unless"). PocketSphinx weighs every word it considered by its posterior probability
(the lattice, written in HTK's format); the posterior of a closure is that of all the words
with a P, B or M at that time, not of the one word picked, so "beer" heard for "been" still
closes the lips. A closure below the profile's ``word_closure_min_posterior`` is opened to
its alveolar twin, whose mouth the neighbours' shapes make.
"""

from __future__ import annotations

import tempfile
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

from paraface.analysis.bursts import ALVEOLAR_TWIN
from paraface.analysis.model import Interval

OPENED = {**ALVEOLAR_TWIN, "M": "N"}  # each bilabial and the same sound made by the tongue
SPHINX_FRAME_S = 0.01  # PocketSphinx's frame period, its lattices' and alignments' unit
_NEAR_S = 0.08  # an alternative word's phones are placed by their share of it: a phone off


@dataclass(frozen=True)
class Link:
    """One word of the lattice, from ``start_s`` to ``end_s`` of the utterance."""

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
    """HTK lattice lines ``I=<node> t=<start s> W=<word>`` and ``J=<link> S=<from node>
    E=<to node> ... p=<posterior>``: a link carries its start node's word up to its end
    node's time (PocketSphinx's writer)."""
    nodes: dict[str, tuple[float, str]] = {}
    links = []
    for line in text.splitlines():
        fields = dict(field.split("=", 1) for field in line.split() if "=" in field)
        if line.startswith("I="):
            nodes[fields["I"]] = (float(fields["t"]), fields["W"])
        elif line.startswith("J="):
            links.append((fields["S"], fields["E"], float(fields.get("p", "0"))))
    return [
        Link(nodes[a][1], nodes[a][0], nodes[b][0], posterior)
        for a, b, posterior in links
        if posterior > 0.0
    ]


def bilabial_spans(
    links: Sequence[Link],
    pronounce: Callable[[str], str | None],
    place: Callable[[int, int, str], Interval],
) -> list[tuple[float, float, float]]:
    """``(start_s, end_s, posterior)`` in the recording of each P, B and M in the lattice's
    words, each phone given an equal share of its word (the lattice has no phone times);
    ``place(start_frame, frames, label)`` maps the utterance to the recording."""
    spans = []
    for link in links:
        phones = (pronounce(link.word) or "").split() if link.word[0] not in "!<[" else []
        share = (link.end_s - link.start_s) / max(len(phones), 1)
        for k, phone in enumerate(phones):
            if phone in OPENED:
                start = link.start_s + k * share
                frames = max(1, round(share / SPHINX_FRAME_S))
                at = place(round(start / SPHINX_FRAME_S), frames, phone)
                spans.append((at.start_s, at.end_s, link.posterior))
    return spans


def closure_posterior(phone: Interval, spans: Sequence[tuple[float, float, float]]) -> float:
    """How many P, B and M the lattice expects within ``_NEAR_S`` of ``phone``: the sum of
    their words' posteriors. Alternatives placed a little apart add up (their phones'
    times are estimates), which the likeliest single moment would not."""
    return sum(p for a, b, p in spans if a < phone.end_s + _NEAR_S and b > phone.start_s - _NEAR_S)


def opened_unsure(
    phones: Sequence[Interval],
    spans: Sequence[tuple[float, float, float]],
    min_posterior: float,
) -> list[Interval]:
    """``phones`` with each P, B or M of which the lattice expects fewer than
    ``min_posterior`` (:func:`closure_posterior`) made its alveolar twin (:data:`OPENED`)."""
    return [
        Interval(p.start_s, p.end_s, OPENED[p.label])
        if p.label in OPENED and closure_posterior(p, spans) < min_posterior
        else p
        for p in phones
    ]
