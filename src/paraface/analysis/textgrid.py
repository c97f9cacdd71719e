"""Read Praat/MFA alignments: ``words`` and ``phones`` interval tiers, via praatio."""

from __future__ import annotations

import re
from pathlib import Path

from praatio import textgrid

from paraface.analysis.model import PHONE_LABELS, SILENCE, SPOKEN_NOISE, Interval
from paraface.analysis.phones import tidy
from paraface.errors import InputError

_SILENCE_TEXTS = {"", "sil", "sp", "<eps>", "<sil>", "silence", "pau"}
_NOISE_TEXTS = {"spn", "<unk>", "nsn"}


def read_alignment(
    path: str | Path, duration_s: float
) -> tuple[tuple[Interval, ...], tuple[Interval, ...], float]:
    """``(words, phones, end_s)`` from a TextGrid, cut at the recording's end; ``end_s`` is
    where the alignment itself ended. Empty intervals are silence (as MFA writes them)."""
    path = Path(path)
    if not path.is_file():
        raise InputError(path, "no such file")
    try:
        grid = textgrid.openTextgrid(str(path), includeEmptyIntervals=True)
    except Exception as exc:  # praatio raises several types for malformed files
        raise InputError(path, f"not a readable TextGrid ({exc})") from None
    phones_tier = _find_tier(grid, "phones", path)
    if phones_tier is None:
        raise InputError(path, f"has no 'phones' tier (tiers: {', '.join(grid.tierNames)})")
    words_tier = _find_tier(grid, "words", path)
    words = [
        Interval(float(e.start), float(e.end), e.label.strip())
        for e in (words_tier.entries if words_tier else ())
        if e.label.strip().lower() not in _SILENCE_TEXTS
    ]
    phones = []
    for e in phones_tier.entries:
        label = _phone_label(e.label)
        if label not in PHONE_LABELS:
            raise InputError(
                path, f"phone {e.label!r} at {float(e.start):.3f} s is not an ARPAbet label"
            )
        phones.append(Interval(float(e.start), float(e.end), label))
    end_s = max((i.end_s for i in (*words, *phones)), default=0.0)
    heard = tuple(
        Interval(w.start_s, min(w.end_s, duration_s), w.label)
        for w in words
        if w.start_s < duration_s
    )
    return heard, tidy(phones, duration_s), end_s


def _find_tier(grid, name: str, path: Path) -> textgrid.IntervalTier | None:
    """The tier named ``name`` or ``<speaker> - name`` (MFA's multi-speaker naming)."""
    for tier_name in grid.tierNames:
        if tier_name.lower() == name or tier_name.lower().endswith(f" - {name}"):
            tier = grid.getTier(tier_name)
            if not isinstance(tier, textgrid.IntervalTier):
                raise InputError(path, f"tier {tier_name!r} is not an interval tier")
            return tier
    return None


def _phone_label(text: str) -> str:
    t = text.strip()
    if t.lower() in _SILENCE_TEXTS:
        return SILENCE
    if t.lower() in _NOISE_TEXTS:
        return SPOKEN_NOISE
    return re.sub(r"\d", "", t).upper()
