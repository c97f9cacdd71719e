"""BML: parsed with xml.etree; BML 1.0's namespace (faceFacs in its core extensions'), and
every behaviour of the schedule once, with its sync points in order and equal to the
schedule's within the written rounding; an emotion as its prototype's action units."""

from __future__ import annotations

import dataclasses
import xml.etree.ElementTree as ET

import numpy as np
import pytest
from conftest import EXAMPLE, RATE

import paraface
from paraface.audio import from_array
from paraface.behavior.model import Behavior
from paraface.export import ExportOptions
from paraface.export.bml import export_bml

BML = "{http://www.bml-initiative.org/bml/bml-1.0}"
EXT = "{http://www.bml-initiative.org/bml/coreextensions-1.0}"  # SAIBA's parser reads faceFacs here
PF = "{urn:paraface:bml:1}"
ROUNDING = 0.0005 + 1e-9
STROKE = {  # BML's name for the moment the peak is reached, per element
    "head": "stroke",
    "faceLexeme": "attackPeak",
    "faceFacs": "attackPeak",
    "gaze": "ready",
    "gazeShift": "end",
}


@pytest.fixture(scope="module")
def performance(example_signal):
    tiled = from_array(np.tile(example_signal.samples, 4), sample_rate=RATE, name="tiled")
    return paraface.animate(tiled, phones="spectral", profile="albrecht2002")


def parse(performance, options=None) -> ET.Element:
    text = export_bml(performance, options or ExportOptions())["bml"]
    assert text.startswith('<?xml version="1.0" encoding="UTF-8"?>')
    return ET.fromstring(text)


def sync(element: ET.Element) -> tuple[float, float, float]:
    local = element.tag.split("}")[1]
    stroke = STROKE.get(local, "stroke")
    return tuple(float(element.get(name)) for name in ("start", stroke, "end"))


def test_the_block_is_bml_1_0(performance):
    root = parse(performance, ExportOptions(source=EXAMPLE))
    assert root.tag == f"{BML}bml"
    assert root.get("id") == "bml_arctic_a0007" and root.get("characterId")
    ids = [child.get("id") for child in root]
    assert len(ids) == len(set(ids))


def test_every_behaviour_appears_once_with_its_sync_points(performance):
    root = parse(performance)
    expected = [b for b in performance.schedule if b.kind != "viseme"]
    assert len(root) == len(expected)
    kinds = {"head_nod", "head_tilt", "brow_raise", "brow_lower", "blink", "thinking", "saccade"}
    assert {b.kind for b in expected} >= kinds | {"lip_moisten"}
    for element, b in zip(root, expected, strict=True):
        assert element.get("id").rsplit("_", 1)[0] == b.kind
        start, stroke, end = sync(element)
        assert start <= stroke <= end
        if element.tag == f"{BML}gazeShift":
            assert b.stroke_s == b.end_s  # a saccade arrives and stays
        assert (start, stroke, end) == pytest.approx((b.start_s, b.stroke_s, b.end_s), abs=ROUNDING)
        if element.get("relax") is not None:
            assert float(element.get("relax")) == pytest.approx(b.relax_s, abs=ROUNDING)
        assert element.get("{urn:paraface:bml:1}cause") == b.cause


def _behavior(kind: str, **targets: float) -> Behavior:
    return Behavior(kind, "test", 1.0, 1.2, 1.4, 1.6, 0.5, targets or {"x": 0.5})


def test_each_kind_has_its_bml_element(performance):
    kinds = {
        "head_nod": (f"{BML}head", {"lexeme": "NOD"}),
        "head_turn": ("{urn:paraface:bml:1}headTurn", {}),
        "head_tilt": (f"{BML}head", {"lexeme": "TILT"}),
        "brow_raise": (f"{BML}faceLexeme", {"lexeme": "RAISE_BROWS"}),
        "brow_lower": (f"{BML}faceLexeme", {"lexeme": "LOWER_BROWS"}),
        "blink": (f"{EXT}faceFacs", {"au": "45", "side": "BOTH"}),
        "thinking": (f"{BML}gaze", {"target": "listener", "offsetDirection": "UPLEFT"}),
        "mutual_gaze": (f"{BML}gaze", {"target": "listener"}),
        "saccade": (f"{BML}gazeShift", {"target": "listener", "offsetDirection": "DOWNRIGHT"}),
        "lip_moisten": ("{urn:paraface:bml:1}lipMoisten", {}),
        "head_raise": ("{urn:paraface:bml:1}headRaise", {}),
        "a_new_kind": ("{urn:paraface:bml:1}behavior", {"{urn:paraface:bml:1}kind": "a_new_kind"}),
    }
    gaze = {"thinking": (10.0, 10.0), "saccade": (-5.0, -5.0), "mutual_gaze": (0.0, 0.0)}
    schedule = tuple(
        _behavior(k, eye_yaw=gaze[k][0], eye_pitch=gaze[k][1]) if k in gaze else _behavior(k)
        for k in kinds
    )
    root = parse(dataclasses.replace(performance, schedule=schedule))
    for element, (kind, (tag, attributes)) in zip(root, kinds.items(), strict=True):
        assert element.tag == tag, kind
        for name, value in attributes.items():
            assert element.get(name) == value, (kind, name)
        if element.tag == f"{BML}gaze" and kind == "mutual_gaze":
            assert element.get("offsetAngle") is None
        if kind == "thinking":
            assert float(element.get("offsetAngle")) == pytest.approx(np.hypot(10, 10), abs=0.05)


def test_two_runs_are_byte_identical(performance):
    assert export_bml(performance, ExportOptions()) == export_bml(performance, ExportOptions())


def test_amount_is_an_activation_or_the_head_angle_over_its_full_size(performance):
    nod = Behavior("head_raise", "test", 1.0, 1.2, 1.4, 1.6, 5.0, {"head_pitch": 5.0})
    moisten = Behavior("lip_moisten", "test", 1.0, 1.2, 1.4, 1.6, 0.4, {"tongue_out": 0.4})
    root = parse(dataclasses.replace(performance, schedule=(nod, moisten)))
    assert [float(e.get("amount")) for e in root] == [0.25, 0.4]  # 5 of 20 degrees; 0.4


@pytest.mark.parametrize(
    ("track", "sync_s"),
    [
        ("happy:0.6", (0.0, 0.0, 4.0, 4.0)),  # held for the whole recording
        # rises over the track's 0.5 s from 1.0 s, then held
        ("time_s,emotion,intensity\n0,neutral,0\n1.0,happy,0.8\n", (1.0, 1.5, 4.0, 4.0)),
        # held (a repeated row changes nothing), then falls from 3.0 s
        (
            "time_s,emotion,intensity\n0,happy,0.8\n2.0,happy,0.8\n3.0,neutral,0\n",
            (0.0, 0.0, 3.0, 3.5),
        ),
    ],
)
def test_an_expressions_relax_is_where_its_weight_starts_to_fall(track, sync_s, tmp_path):
    """A realizer fades an expression from relax to end: one that holds to the end of the
    recording relaxes there, not where its weight first peaked."""
    if "\n" in track:
        (tmp_path / "track.csv").write_text(track)
        track = str(tmp_path / "track.csv")
    performance = paraface.animate(EXAMPLE, phones="spectral", emotion=track)
    (expression,) = [b for b in performance.schedule if b.kind == "expression"]
    found = (expression.start_s, expression.stroke_s, expression.relax_s, expression.end_s)
    assert found == pytest.approx(sync_s, abs=0.02)
    weight = performance.animation.channels["cheekSquintLeft"]
    times = performance.animation.times_s
    holding = (times >= expression.stroke_s) & (times <= expression.relax_s)
    assert np.ptp(weight[holding]) < 1e-6 and weight[holding].min() > 0.1
    root = parse(performance)
    relaxes = [float(e.get("relax")) for e in root if e.get("id").startswith("expression_1_au")]
    assert relaxes and relaxes == pytest.approx([sync_s[2]] * len(relaxes), abs=0.02)


@pytest.mark.parametrize(("emotion", "weight"), [("sad", 0.7), ("happy", 1.0)])
def test_an_emotion_is_its_prototypes_action_units(emotion, weight):
    """One ext:faceFacs per action unit of the prototype, at level x peak weight, with the
    expression's sync points; nothing else of the block changes."""
    from paraface.behavior.expressions import PROTOTYPES

    performance = paraface.animate(EXAMPLE, phones="spectral", emotion=f"{emotion}:{weight}")
    (expression,) = [b for b in performance.schedule if b.kind == "expression"]
    root = parse(performance)
    units = [e for e in root if e.get("id").startswith("expression_1_au")]
    assert [e.tag for e in units] == [f"{EXT}faceFacs"] * len(PROTOTYPES[emotion])
    assert [int(e.get("au")) for e in units] == sorted(PROTOTYPES[emotion])
    for element in units:
        level = PROTOTYPES[emotion][int(element.get("au"))]
        assert float(element.get("amount")) == pytest.approx(level * weight, abs=5e-4)
        assert element.get("side") == "BOTH" and element.get(f"{PF}cause") == emotion
        start, peak, end = sync(element)
        assert (start, peak, end) == pytest.approx(
            (expression.start_s, expression.stroke_s, expression.end_s), abs=ROUNDING
        )
        assert float(element.get("relax")) == pytest.approx(expression.relax_s, abs=ROUNDING)
    others = [b for b in performance.schedule if b.kind not in {"viseme", "expression"}]
    assert len(root) == len(others) + len(units)
