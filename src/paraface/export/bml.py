"""``bml``: the behaviour schedule as one BML 1.0 block, for realizers of embodied agents
(Greta, SmartBody, AsapRealizer) and for reading what paraface decided and when.

One element per behaviour, in schedule order, with id ``<kind>_<n>``. Sync points are
seconds from the block's start (BML's absolute times), with :data:`DECIMALS` decimals; each
element uses the sync points BML gives it, and the schedule's stroke goes to the one that
means "the peak is reached" (:data:`ELEMENTS`). ``amount`` is 0..1: the activation, or for a
head movement its angle over :data:`HEAD_FULL_DEG`. Every element also carries the
cause and the exact amplitude (degrees or 0..1) as ``pf:cause`` and ``pf:amplitude``.

An emotion (an ``expression`` behaviour) is one ``<ext:faceFacs>`` per action unit of its
FACS prototype (:data:`paraface.behavior.expressions.PROTOTYPES`), ids
``expression_<n>_au<unit>``, all with the behaviour's sync points, ``side="BOTH"`` and
``amount`` = the unit's level x the profile's shape scale x the emotion's peak weight (at
most 1); ``pf:cause`` names the emotion. Action units rather than lexemes because BML 1.0's
face lexemes each stand for a group of units (``RAISE_BROWS`` is AU1 + AU2, sadness's brows
are AU1 + AU4) and none for most of the prototypes' (AU6, AU9, AU17 ...). ``faceFacs`` is a
BML 1.0 core extension, in :data:`EXT_NS` (the namespace the SAIBA reference parser reads it
in), and so is the blink's.

Gaze targets are named: ``listener``, the person spoken to, straight ahead; a look away is an
``offsetAngle`` (degrees) in an ``offsetDirection`` (LEFT = the character's own left).
Behaviours that BML 1.0 has no element for (a lip moistening, a head raise at a question's
end, any kind added later) go in paraface's own namespace :data:`PF_NS`, which realizers
skip. Visemes are left out: lip sync belongs to a realizer's ``<speech>``.
"""

from __future__ import annotations

import math
import re
import xml.etree.ElementTree as ET
from pathlib import Path

from paraface.behavior.expressions import PROTOTYPES
from paraface.behavior.model import Behavior
from paraface.channels import ANGLES
from paraface.export.model import ExportOptions, Outputs
from paraface.performance import Performance

BML_NS = "http://www.bml-initiative.org/bml/bml-1.0"
EXT_NS = "http://www.bml-initiative.org/bml/coreextensions-1.0"  # faceFacs lives here
PF_NS = "urn:paraface:bml:1"
ET.register_namespace("", BML_NS)  # BML's elements unprefixed, as the standard's examples
ET.register_namespace("ext", EXT_NS)
ET.register_namespace("pf", PF_NS)
B, EXT, PF = f"{{{BML_NS}}}", f"{{{EXT_NS}}}", f"{{{PF_NS}}}"  # qualified-name prefixes

DECIMALS = 3
CHARACTER_ID = "paraface"
GAZE_TARGET = "listener"
HEAD_FULL_DEG = 20.0  # amount 1 for a head movement of this size
LEFT_OUT = frozenset({"viseme"})

HEAD_SYNC = ("start", "stroke", "relax", "end")
FACE_SYNC = ("start", "attackPeak", "relax", "end")
GAZE_SYNC = ("start", "ready", "relax", "end")
SHIFT_SYNC = ("start", "end")  # a gaze shift stays where it arrives
ELEMENTS: dict[str, tuple[str, dict[str, str], tuple[str, ...]]] = {
    # kind: (tag, fixed attributes, names of start, stroke, relax, end; or of start, end)
    "head_nod": (B + "head", {"lexeme": "NOD"}, HEAD_SYNC),
    # a turn and back is no BML lexeme: SHAKE would play a "no"; realizers skip pf:
    "head_turn": (PF + "headTurn", {}, HEAD_SYNC),
    "head_tilt": (B + "head", {"lexeme": "TILT"}, HEAD_SYNC),
    "brow_raise": (B + "faceLexeme", {"lexeme": "RAISE_BROWS"}, FACE_SYNC),
    "brow_lower": (B + "faceLexeme", {"lexeme": "LOWER_BROWS"}, FACE_SYNC),
    "blink": (EXT + "faceFacs", {"au": "45", "side": "BOTH"}, FACE_SYNC),
    "expression": (EXT + "faceFacs", {"side": "BOTH"}, FACE_SYNC),  # one per action unit
    "thinking": (B + "gaze", {"target": GAZE_TARGET, "influence": "EYES"}, GAZE_SYNC),
    "mutual_gaze": (B + "gaze", {"target": GAZE_TARGET, "influence": "EYES"}, GAZE_SYNC),
    "saccade": (B + "gazeShift", {"target": GAZE_TARGET, "influence": "EYES"}, SHIFT_SYNC),
    "lip_moisten": (PF + "lipMoisten", {}, HEAD_SYNC),
    "head_raise": (PF + "headRaise", {}, HEAD_SYNC),
}
OTHER = (PF + "behavior", {}, HEAD_SYNC)  # a kind not in ELEMENTS, named by pf:kind
DIRECTIONS = ("LEFT", "UPLEFT", "UP", "UPRIGHT", "RIGHT", "DOWNRIGHT", "DOWN", "DOWNLEFT")


def _time(t: float) -> str:
    return f"{t:.{DECIMALS}f}"


def _offset(b: Behavior) -> dict[str, str]:
    """A gaze away from the listener: its size and one of BML's eight directions."""
    yaw, pitch = b.targets.get("eye_yaw", 0.0), b.targets.get("eye_pitch", 0.0)
    angle = math.hypot(yaw, pitch)
    if angle == 0.0:
        return {}
    sector = round(math.degrees(math.atan2(pitch, yaw)) / 45.0) % 8  # 0 = own left, 2 = up
    return {"offsetAngle": f"{angle:.1f}", "offsetDirection": DIRECTIONS[sector]}


def _amount(b: Behavior) -> float:
    """0..1: an activation as it is, an angle (degrees) over :data:`HEAD_FULL_DEG`."""
    full = HEAD_FULL_DEG if next(iter(b.targets)) in ANGLES else 1.0
    return min(1.0, abs(b.amplitude) / full)


def _timing(b: Behavior, sync: tuple[str, ...]) -> dict[str, str]:
    """The behaviour's sync points by the names its element gives them."""
    times = (b.start_s, b.stroke_s, b.relax_s, b.end_s) if len(sync) == 4 else (b.start_s, b.end_s)
    return {name: _time(t) for name, t in zip(sync, times, strict=True)}


def _ours(b: Behavior) -> dict[str, str]:
    return {PF + "cause": b.cause, PF + "amplitude": f"{b.amplitude:.4g}"}


def element(b: Behavior, ident: str) -> ET.Element:
    tag, fixed, sync = ELEMENTS.get(b.kind, OTHER)
    attributes = {"id": ident, **fixed}
    if b.kind not in ELEMENTS:
        attributes[PF + "kind"] = b.kind
    attributes.update(_timing(b, sync))
    if tag in {B + "gaze", B + "gazeShift"}:
        attributes.update(_offset(b))
    else:
        attributes["amount"] = f"{_amount(b):.3f}"
    return ET.Element(tag, attributes | _ours(b))


def expression_elements(b: Behavior, ident: str, scale: float) -> list[ET.Element]:
    """An emotion as its prototype's action units, each at its level x ``scale`` (the
    profile's shape scale) x the emotion's peak weight."""
    tag, fixed, sync = ELEMENTS["expression"]
    return [
        ET.Element(
            tag,
            {
                "id": f"{ident}_au{unit}",
                "au": str(unit),
                **fixed,
                **_timing(b, sync),
                "amount": f"{min(1.0, level * scale * b.amplitude):.3f}",
            }
            | _ours(b),
        )
        for unit, level in sorted(PROTOTYPES[b.cause].items())
    ]


def block_id(performance: Performance, options: ExportOptions) -> str:
    stem = Path(options.recording(performance)).stem
    return "bml_" + re.sub(r"[^A-Za-z0-9_.-]", "_", stem)


def document(performance: Performance, options: ExportOptions) -> ET.Element:
    root = ET.Element(
        B + "bml", {"id": block_id(performance, options), "characterId": CHARACTER_ID}
    )
    scale = performance.profile.emotion.shape_scale
    counts: dict[str, int] = {}
    for b in performance.schedule:
        if b.kind in LEFT_OUT:
            continue
        counts[b.kind] = counts.get(b.kind, 0) + 1
        ident = f"{b.kind}_{counts[b.kind]}"
        if b.kind == "expression":
            root.extend(expression_elements(b, ident, scale))
        else:
            root.append(element(b, ident))
    return root


def export_bml(performance: Performance, options: ExportOptions) -> Outputs:
    root = document(performance, options)
    ET.indent(root)
    text = ET.tostring(root, encoding="unicode")
    return {"bml": f'<?xml version="1.0" encoding="UTF-8"?>\n{text}\n'}
