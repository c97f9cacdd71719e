"""MPEG-4 FAP file: header, one mask and one value line per frame at 25 fps, and values in
1e-5 rad and FAPU that follow the channels resampled at 25 fps; an emotion as the
low-level FAPs of its shapes (read as Xface's FAP file reader reads them)."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import EXAMPLE, RATE, behaviors_of

import paraface
from paraface.audio import from_array
from paraface.export import ExportOptions
from paraface.export.fap import FULL, export_fap
from paraface.synthesis import sample
from paraface.synthesis.model import n_frames

WRITTEN = [3, 6, 7, 12, 13, 18, *range(19, 27), *range(31, 39), 41, 42, 48, 49, 50, 53, 54,
           59, 60, 61, 62, 63]  # fmt: skip
ANGLE = np.pi / 180.0 * 1e5  # degrees to FAP angle units (1e-5 rad)


@pytest.fixture(scope="module")
def performance(example_signal):
    tiled = from_array(np.tile(example_signal.samples, 4), sample_rate=RATE, name="tiled")
    return paraface.animate(tiled, phones="spectral", fps=30.0, profile="albrecht2002")


def parse(text: str) -> tuple[list[str], dict[int, np.ndarray]]:
    """The header's fields, and every FAP's values by number (frames in order), as Greta's
    frame parser and Xface's FAPFile::open read them: the header on the first line, then
    strictly mask and value lines in pairs (Greta has no comment lines), one value per
    masked FAP."""
    lines = text.splitlines()
    assert all(line.strip() and not line.startswith("#") for line in lines)
    header = lines[0].split()
    rows: list[dict[int, list[int]]] = []
    for i, (mask_line, value_line) in enumerate(zip(lines[1::2], lines[2::2], strict=True)):
        mask = [int(v) for v in mask_line.split()]
        values = [int(v) for v in value_line.split()]
        assert len(mask) == 68 and set(mask) <= {0, 1}
        assert values[0] == i
        row, at = {}, 1
        for n in (n for n, m in enumerate(mask, 1) if m):
            row[n], at = values[at], at + 1
        assert at == len(values)
        rows.append(row)
    assert len(lines) == 1 + 2 * len(rows)
    faps = {n: np.array([r[n] for r in rows]) for n in rows[0]}
    return header, faps


def test_header_rate_and_masks(performance):
    header, faps = parse(export_fap(performance, ExportOptions(source=EXAMPLE))["fap"])
    frames = n_frames(performance.analysis.duration_s, 25.0)
    assert header == ["2.1", "arctic_a0007", "25", str(frames)]
    assert sorted(faps) == WRITTEN
    assert all(v.size == frames for v in faps.values())


def test_the_name_in_the_header_is_one_token_that_fits_xface(performance, tmp_path):
    """Xface reads the name with ``>>`` into 255 bytes: spaces become ``_``, length is cut."""
    source = tmp_path / ("take one " * 40 + "é.wav")
    header, _ = parse(export_fap(performance, ExportOptions(source=source))["fap"])
    assert len(header) == 4 and header[0] == "2.1"
    assert header[1].startswith("take_one_take_one") and len(header[1].encode()) <= 200


def test_values_follow_the_channels_at_25_fps(performance):
    _, faps = parse(export_fap(performance, ExportOptions())["fap"])
    ch = sample(
        performance.schedule,
        performance.profile,
        duration_s=performance.analysis.duration_s,
        fps=25.0,
    ).channels
    half = 0.5 + 1e-6  # the rounding to integers
    np.testing.assert_allclose(faps[48], -ch["head_pitch"] * ANGLE, atol=half)  # + down
    np.testing.assert_allclose(faps[49], ch["head_yaw"] * ANGLE, atol=half)  # + left
    np.testing.assert_allclose(faps[50], -ch["head_roll"] * ANGLE, atol=half)  # + right
    for fap in (23, 24):
        np.testing.assert_allclose(faps[fap], ch["eye_yaw"] * ANGLE, atol=half)
    for fap in (25, 26):
        np.testing.assert_allclose(faps[fap], -ch["eye_pitch"] * ANGLE, atol=half)
    np.testing.assert_allclose(faps[3], ch["jaw_open"] * FULL["jaw_MNS"] * 1024, atol=half)
    for i, side in enumerate(("left", "right")):
        lids = faps[19 + i] + faps[21 + i]  # top lid down plus bottom lid up, in IRISD/1024
        closing = (
            ch[f"lid_close_{side}"] * 1024 - ch[f"lid_wide_{side}"] * 1024 * FULL["lid_wide_IRISD"]
        )
        np.testing.assert_allclose(lids, closing, atol=2 * half)
        raised = ch[f"brow_raise_{side}"] * FULL["brow_raise_ENS"] * 1024
        np.testing.assert_allclose(faps[35 + i], raised, atol=half)  # the outer brow: raise only
        np.testing.assert_allclose(
            faps[37 + i], ch[f"brow_lower_{side}"] * FULL["brow_squeeze_ES"] * 1024, atol=half
        )
    assert np.abs(faps[48]).max() > 1000 and faps[3].max() > 100  # the example nods, speaks


def test_a_blink_closes_the_eye_by_one_iris_diameter_at_its_time(performance):
    _, faps = parse(export_fap(performance, ExportOptions())["fap"])
    checked = 0
    for blink in behaviors_of(performance, "blink"):
        closed = np.arange(np.ceil(blink.stroke_s * 25), np.floor(blink.relax_s * 25) + 1)
        for frame in closed.astype(int):
            assert faps[19][frame] + faps[21][frame] == pytest.approx(1024, abs=2)
            checked += 1
        before = int(np.floor(blink.start_s * 25))
        assert faps[19][before] + faps[21][before] < 1024 * 0.6
    assert checked >= 2


def _sampled(performance) -> dict[str, np.ndarray]:
    return sample(
        performance.schedule,
        performance.profile,
        duration_s=performance.analysis.duration_s,
        fps=25.0,
    ).channels


@pytest.fixture(scope="module")
def track(tmp_path_factory):
    """happy, then sad taking over: the two strongest change over the take."""
    path = tmp_path_factory.mktemp("track") / "track.csv"
    path.write_text("time_s,emotion,intensity\n0.0,happy,0.9\n2.0,sad,0.8\n")
    return paraface.animate(EXAMPLE, phones="spectral", emotion=str(path))


def test_no_emotion_writes_no_expression_fap(performance):
    _, faps = parse(export_fap(performance, ExportOptions())["fap"])
    assert 2 not in faps
    for fap in (18, 41, 42, 61, 62, 63):  # moved only by the emotions' shapes
        assert not faps[fap].any(), fap


def test_the_emotions_shapes_move_their_low_level_faps(track):
    _, faps = parse(export_fap(track, ExportOptions())["fap"])
    ch = _sampled(track)
    half = 0.5 + 1e-6
    for i, side in enumerate(("Left", "Right")):
        up = ch[f"mouthSmile{side}"] * FULL["smile_raise_MNS"] - (
            ch[f"mouthFrown{side}"] * FULL["frown_MNS"]
        )
        for fap in (12 + i, 59 + i):  # inner and outer lip corner, up
            np.testing.assert_allclose(faps[fap], up * 1024, atol=2 * half)
        np.testing.assert_allclose(
            faps[41 + i], ch[f"cheekSquint{side}"] * FULL["cheek_ENS"] * 1024, atol=half
        )
        assert faps[6 + i].max() > 50 and np.array_equal(faps[6 + i], faps[53 + i])
    np.testing.assert_allclose(faps[18], ch["mouthShrugLower"] * FULL["chin_MNS"] * 1024, atol=half)
    assert faps[12].max() > 100 and faps[12].min() < -20  # the smile lifts, the frown lowers
    assert faps[41].max() > 50 and faps[18].max() > 10
    assert faps[31].max() > faps[35].max() + 50  # sadness raises the inner brow (AU1)
