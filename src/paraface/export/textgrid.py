"""``textgrid``: the analysis and the schedule as a Praat TextGrid (long text format), to look
at beside the waveform and pitch in Praat, or to read with any TextGrid library.

Tiers, in this order:

- ``phones``, ``words`` (IntervalTiers, MFA's names): ARPAbet phones and words; silence is an
  empty interval, as MFA writes it, so the file can go back in as ``--alignment``. ``words``
  is one empty interval when the analysis has no words.
- ``pauses`` (IntervalTier): ``silent`` or ``filled``, the rest empty.
- ``accents`` (PointTier): each prominent pitch maximum, labelled with its prominence in
  semitones (:data:`DECIMALS` decimals).
- one IntervalTier per behaviour kind (``blink``, ``head_nod``, ...), each behaviour from its
  start to its end, labelled ``<cause> <amplitude>``. Behaviours of one kind that overlap
  (a nod that starts before the last one has settled) go to further tiers of that kind,
  ``head_nod 2`` and so on, because an IntervalTier cannot overlap itself. Visemes are left
  out (the phones tier shows them), and so is a behaviour without duration.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from praatio import textgrid

from paraface.analysis.model import SILENCE, Analysis
from paraface.behavior.model import Behavior, Schedule
from paraface.export.model import ExportOptions, Outputs
from paraface.performance import Performance

DECIMALS = 2  # accent prominence (st) and behaviour amplitude in labels
TIME_DECIMALS = 4  # seconds, as in the analysis and animation files
LEFT_OUT = frozenset({"viseme"})


def behavior_lanes(schedule: Schedule) -> dict[str, list[Behavior]]:
    """Tier name -> behaviours that do not overlap, each in the first lane of its kind with
    room for it (lanes of one kind are named ``kind``, ``kind 2``, ...)."""
    lanes: dict[str, list[list[Behavior]]] = {}
    for b in sorted(schedule, key=lambda b: (b.kind, b.start_s, b.end_s)):
        if b.kind in LEFT_OUT or b.end_s <= b.start_s:
            continue
        kind_lanes = lanes.setdefault(b.kind, [])
        lane = next((lane for lane in kind_lanes if lane[-1].end_s <= b.start_s), None)
        if lane is None:
            kind_lanes.append([b])
        else:
            lane.append(b)
    return {
        kind if i == 0 else f"{kind} {i + 1}": lane
        for kind, kind_lanes in lanes.items()
        for i, lane in enumerate(kind_lanes)
    }


def grid(analysis: Analysis, schedule: Schedule) -> textgrid.Textgrid:
    end = analysis.duration_s
    tg = textgrid.Textgrid(minTimestamp=0.0, maxTimestamp=end)

    def intervals(name: str, entries: list[tuple[float, float, str]]) -> None:
        # times at the analysis file's precision, not a float's last bits (0.7000000000000001)
        timed = [
            (round(a, TIME_DECIMALS), round(min(b, end), TIME_DECIMALS), label)
            for a, b, label in entries
        ]
        tg.addTier(textgrid.IntervalTier(name, [e for e in timed if e[0] < e[1]], 0.0, end))

    spoken = [p for p in analysis.phones if p.label != SILENCE]
    intervals("phones", [(p.start_s, p.end_s, p.label) for p in spoken])
    intervals("words", [(w.start_s, w.end_s, w.label) for w in analysis.words])
    intervals("pauses", [(p.start_s, p.end_s, p.kind) for p in analysis.pauses])
    accents = [
        (round(e.time_s, TIME_DECIMALS), f"{e.prominence_st:.{DECIMALS}f}")
        for e in analysis.extrema
        if e.kind == "max" and e.prominent
    ]
    tg.addTier(textgrid.PointTier("accents", accents, 0.0, end))
    for name, lane in behavior_lanes(schedule).items():
        labels = [f"{b.cause} {b.amplitude:.{DECIMALS}f}" for b in lane]
        intervals(name, [(b.start_s, b.end_s, t) for b, t in zip(lane, labels, strict=True)])
    return tg


def _writer(tg: textgrid.Textgrid) -> Callable[[Path], None]:
    def write(path: Path) -> None:
        tg.save(str(path), format="long_textgrid", includeBlankSpaces=True, reportingMode="error")

    return write


def export_textgrid(performance: Performance, options: ExportOptions) -> Outputs:
    return {"TextGrid": _writer(grid(performance.analysis, performance.schedule))}
