"""TextGrid: read back with praatio (and with paraface's own alignment reader); the tiers
equal the analysis and the schedule."""

from __future__ import annotations

import itertools
import re

import numpy as np
import pytest
from conftest import EXAMPLE, EXAMPLE_TEXT, RATE
from praatio import textgrid

import paraface
from paraface.analysis.model import SILENCE
from paraface.analysis.textgrid import read_alignment
from paraface.api import write_outputs
from paraface.audio import from_array
from paraface.export import ExportOptions
from paraface.export.textgrid import export_textgrid

EXACT = 1e-9


@pytest.fixture(scope="module")
def tiled(example_signal):
    """The example four times over, with pauses between: thinking, moistening, a tilt."""
    signal = from_array(np.tile(example_signal.samples, 4), sample_rate=RATE, name="tiled")
    return paraface.animate(signal, phones="spectral", profile="albrecht2002")


@pytest.fixture(scope="module")
def aligned():
    """The example aligned to its transcript: words and ARPAbet phones."""
    return paraface.animate(EXAMPLE, transcript=EXAMPLE_TEXT, profile="albrecht2002")


def write(performance, path):
    outputs = export_textgrid(performance, ExportOptions())
    (target,) = write_outputs(path, "out", outputs)
    assert target.read_text().startswith('File type = "ooTextFile"\nObject class = "TextGrid"')
    return target, textgrid.openTextgrid(str(target), includeEmptyIntervals=True)


def entries(grid, name):
    return [tuple(e) for e in grid.getTier(name).entries]


def test_phones_and_words_are_the_analysis(aligned, tmp_path):
    path, grid = write(aligned, tmp_path)
    assert list(grid.tierNames[:4]) == ["phones", "words", "pauses", "accents"]
    phones = entries(grid, "phones")
    assert len(phones) == len(aligned.analysis.phones)
    for (start, end, label), phone in zip(phones, aligned.analysis.phones, strict=True):
        assert start == pytest.approx(phone.start_s, abs=EXACT)
        assert end == pytest.approx(phone.end_s, abs=EXACT)
        assert label == ("" if phone.label == SILENCE else phone.label)
    words = [e for e in entries(grid, "words") if e[2]]
    assert [w[2] for w in words] == EXAMPLE_TEXT.split()
    for (start, end, _), word in zip(words, aligned.analysis.words, strict=True):
        assert (start, end) == pytest.approx((word.start_s, word.end_s), abs=EXACT)
    # paraface reads its own file back as an MFA alignment
    read_words, read_phones, _ = read_alignment(path, aligned.analysis.duration_s)
    assert read_phones == aligned.analysis.phones and read_words == aligned.analysis.words


def test_pauses_and_accents_are_the_analysis(tiled, tmp_path):
    _, grid = write(tiled, tmp_path)
    pauses = [e for e in entries(grid, "pauses") if e[2]]
    assert len(pauses) == len(tiled.analysis.pauses) >= 3
    for (start, end, label), pause in zip(pauses, tiled.analysis.pauses, strict=True):
        assert (start, end) == pytest.approx((pause.start_s, pause.end_s), abs=EXACT)
        assert label == pause.kind
    assert isinstance(grid.getTier("accents"), textgrid.PointTier)
    prominent = [e for e in tiled.analysis.extrema if e.kind == "max" and e.prominent]
    accents = entries(grid, "accents")
    assert len(accents) == len(prominent) > 10
    for (time, label), accent in zip(accents, prominent, strict=True):
        assert time == pytest.approx(accent.time_s, abs=EXACT)
        assert float(label) == pytest.approx(accent.prominence_st, abs=0.005 + EXACT)


def test_every_behaviour_is_one_interval_on_a_tier_of_its_kind(tiled, tmp_path):
    _, grid = write(tiled, tmp_path)
    found: dict[tuple[str, float, float, str], int] = {}
    for name in grid.tierNames[4:]:
        tier = grid.getTier(name)
        assert isinstance(tier, textgrid.IntervalTier)
        kind = name.split(" ")[0]
        labelled = [e for e in tier.entries if e.label]
        for a, b in itertools.pairwise(labelled):
            assert a.end <= b.start  # an IntervalTier never overlaps itself
        for e in labelled:
            key = (kind, round(e.start, 9), round(e.end, 9), e.label)  # as written: 4 decimals
            found[key] = found.get(key, 0) + 1
    behaviours = [b for b in tiled.schedule if b.kind != "viseme"]
    assert sum(found.values()) == len(behaviours)
    assert {"head_nod 2", "brow_raise 2"} <= set(grid.tierNames)  # overlapping nods and raises
    for b in behaviours:
        key = (b.kind, round(b.start_s, 4), round(b.end_s, 4), f"{b.cause} {b.amplitude:.2f}")
        assert found.get(key, 0) >= 1, b


def test_times_are_written_at_the_analysis_files_precision(tiled, tmp_path):
    """0.1 ms, as the JSON files: not a float's last bits (0.7000000000000001)."""
    path, _ = write(tiled, tmp_path)
    numbers = re.findall(r"(?:xmin|xmax|number) = ([0-9.eE+-]+)", path.read_text())
    assert numbers and all(len(n.partition(".")[2]) <= 4 for n in numbers)
