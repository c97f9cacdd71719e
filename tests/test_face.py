"""The drawn face, frame by frame, against what the animation says: closed lids hide the
iris, nods lift the features, frowns lower the brows, gaze moves the pupils, and the lips
meet at bilabials and part at open vowels."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from conftest import (
    EXAMPLE,
    PAPER,
    RATE,
    behaviors_of,
    insert_silences,
    long_voiced_centres,
    phone_tier,
    world,
)

from paraface.api import animate
from paraface.audio import from_array, load
from paraface.performance import perform
from paraface.profile import load_profile
from paraface.render import face
from paraface.render.face import FaceRenderer

SIZE = 512
PX = SIZE * face.UNIT  # pixels per head unit
CENTRE = (SIZE / 2, SIZE * face.CENTRE_Y)
EYES = (slice(150, 290), slice(110, 402))  # rows, columns of both eyes and brows
MOUTH = (slice(280, 400), slice(150, 362))


@pytest.fixture(scope="module")
def renderer():
    return FaceRenderer(SIZE)


@pytest.fixture(scope="module")
def example():
    return animate(EXAMPLE, phones="spectral", profile=PAPER)


def values_at(performance, i):
    return {name: float(curve[i]) for name, curve in performance.animation.channels.items()}


def mask(frame, rgb, region=(slice(None), slice(None)), tol=6):
    """Pixels of the solid colour ``rgb`` (antialiased edges are blends, so excluded)."""
    diff = np.abs(frame[region].astype(int) - np.array(rgb)).max(axis=2)
    return diff <= tol


def centroid(m):
    rows, cols = np.nonzero(m)
    return rows.mean(), cols.mean()


def test_the_face_is_drawn_as_rgb_at_its_size(renderer):
    frame = renderer.frame({})
    assert frame.shape == (SIZE, SIZE, 3) and frame.dtype == np.uint8
    assert mask(frame, face.IRIS, EYES).sum() > 400  # both irises, open at rest
    assert mask(frame, face.INTERIOR, MOUTH).sum() == 0  # lips together at rest


def test_at_a_blink_apex_no_iris_is_visible(renderer, example):
    lids = example.animation.channels["lid_close_left"]
    blinks = behaviors_of(example, "blink")
    assert blinks
    t = example.animation.times_s
    open_iris = mask(renderer.frame({}), face.IRIS, EYES).sum()
    for blink in blinks:
        inside = np.nonzero((t >= blink.start_s) & (t <= blink.end_s))[0]
        apex = inside[np.argmax(lids[inside])]
        assert lids[apex] >= 0.85
        shut = renderer.frame(values_at(example, apex))
        assert mask(shut, face.IRIS, EYES, tol=20).sum() == 0
        assert mask(shut, face.PUPIL, EYES, tol=10).sum() == 0
        before = renderer.frame(values_at(example, max(inside[0] - 1, 0)))
        assert mask(before, face.IRIS, EYES).sum() >= 0.7 * open_iris  # open just before


def test_a_nod_lifts_the_features_by_the_head_rotation(renderer, example):
    nod = max(behaviors_of(example, "head_nod"), key=lambda b: b.amplitude)
    i = int(np.argmax(example.animation.channels["head_pitch"]))
    pitch = values_at(example, i)["head_pitch"]
    assert pitch >= 0.8 * nod.amplitude >= 1.5  # big enough to move the features pixels
    at_nod = values_at(example, i)
    level = {**at_nod, "head_pitch": 0.0}
    expected = PX * 0.92 * math.sin(math.radians(pitch))  # eyes sit 0.92 units forward
    for colour, region in ((face.IRIS, EYES), (face.LIPS, MOUTH)):
        up = centroid(mask(renderer.frame(level), colour, region))[0]
        down = centroid(mask(renderer.frame(at_nod), colour, region))[0]
        assert up - down == pytest.approx(expected, abs=1.5)  # chin up: features move up


@pytest.mark.parametrize("amount", [0.3, 1.0])
def test_a_frown_draws_the_brows_down_and_in(renderer, amount):
    rest = mask(renderer.frame({}), face.BROW, EYES)
    frown = mask(renderer.frame({"brow_lower_left": amount, "brow_lower_right": amount}),
                 face.BROW, EYES)  # fmt: skip
    drop = centroid(frown)[0] - centroid(rest)[0]
    assert drop >= 0.06 * amount * PX  # lower by at least 0.06 head units at full frown
    cols = np.nonzero(frown.any(axis=0))[0]
    middle = SIZE / 2 - EYES[1].start
    inner_gap = cols[cols > middle].min() - cols[cols < middle].max()
    rest_cols = np.nonzero(rest.any(axis=0))[0]
    rest_gap = rest_cols[rest_cols > middle].min() - rest_cols[rest_cols < middle].max()
    assert inner_gap <= rest_gap - 2 * 0.05 * amount * PX  # both inner ends toward the nose


def test_a_raise_lifts_the_brows(renderer):
    rest = centroid(mask(renderer.frame({}), face.BROW, EYES))[0]
    left = mask(renderer.frame({"brow_raise_left": 1.0}), face.BROW, EYES)
    half = left.shape[1] // 2
    assert centroid(left[:, half:])[0] <= rest - 0.12 * PX  # own left = the viewer's right
    assert centroid(left[:, :half])[0] == pytest.approx(rest, abs=0.5)


@pytest.fixture(scope="module")
def thinking():
    """The example with two 1.5 s silences: long pauses, so the gaze looks away to think."""
    centres = [c * 0.01 for c in long_voiced_centres(world().voiced, min_frames=16)]
    samples, _ = insert_silences(load(EXAMPLE).samples, [centres[1], centres[4]], [1.5, 1.5], -60)
    return animate(
        from_array(samples, sample_rate=RATE, name="pauses"), phones="spectral", profile=PAPER
    )


def test_a_thinking_gaze_moves_the_pupils(renderer, thinking):
    spans = behaviors_of(thinking, "thinking")
    assert spans
    t = thinking.animation.times_s
    for span in spans:
        i = int(np.argmin(np.abs(t - 0.5 * (span.stroke_s + span.relax_s))))
        v = values_at(thinking, i)
        assert max(abs(v["eye_yaw"]), abs(v["eye_pitch"])) >= 8.0
        ahead = {**v, "eye_yaw": 0.0, "eye_pitch": 0.0}
        y0, x0 = centroid(mask(renderer.frame(ahead), face.PUPIL, EYES, tol=10))
        y1, x1 = centroid(mask(renderer.frame(v), face.PUPIL, EYES, tol=10))
        eyeball = face.EYEBALL * PX
        yaw, pitch = math.radians(v["eye_yaw"]), math.radians(v["eye_pitch"])
        tolerance = 2.0 + 0.15 * eyeball  # lids cover part of a pupil looking down or up
        assert x1 - x0 == pytest.approx(eyeball * math.sin(yaw), abs=tolerance)
        assert y0 - y1 == pytest.approx(eyeball * math.sin(pitch), abs=tolerance)


def test_lips_meet_at_bilabials_and_part_at_open_vowels(renderer, example):
    phones, duration = phone_tier([("AA", 0.2), ("M", 0.12), ("AA", 0.2), ("B", 0.1), ("AE", 0.2)])
    analysis = dataclasses.replace(
        example.analysis, phones=phones, duration_s=duration, phone_source="textgrid"
    )
    profile = load_profile("albrecht2002", {"intensity.jaw_open": 0.0, "intensity.mouth": 0.0})
    mouth = perform(analysis, profile, fps=30.0, rules={"lip_sync"})
    t = mouth.animation.times_s
    for phone in phones[1:-1]:
        i = int(np.argmin(np.abs(t - 0.5 * (phone.start_s + phone.end_s))))
        inside = mask(renderer.frame(values_at(mouth, i)), face.INTERIOR, MOUTH, tol=10).sum()
        if phone.label in ("M", "B"):
            assert inside == 0, phone
        else:
            assert inside >= 0.02 * PX * PX, phone  # an opening of at least 0.02 units^2


def test_the_tongue_shows_when_it_is_out(renderer):
    assert mask(renderer.frame({}), face.TONGUE, MOUTH).sum() == 0
    assert mask(renderer.frame({"tongue_out": 0.6}), face.TONGUE, MOUTH).sum() >= 100


def test_head_yaw_moves_the_features_to_the_own_left_and_roll_tilts_them(renderer):
    _, rest_x = centroid(mask(renderer.frame({}), face.IRIS, EYES))
    _, x = centroid(mask(renderer.frame({"head_yaw": 4.0}), face.IRIS, EYES))
    assert x - rest_x == pytest.approx(PX * 0.92 * math.sin(math.radians(4.0)), abs=1.0)
    tilted = mask(renderer.frame({"head_roll": 2.5}), face.IRIS, EYES)
    half = tilted.shape[1] // 2
    left_eye, right_eye = centroid(tilted[:, half:])[0], centroid(tilted[:, :half])[0]
    assert left_eye > right_eye + 2.0  # the top tilts to the own left: that eye goes down
