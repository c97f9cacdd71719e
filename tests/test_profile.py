"""Profiles: the paper's preset is complete, the default extends it; bad values are refused
with key and range."""

from __future__ import annotations

import dataclasses

import pytest

from paraface.errors import InputError
from paraface.profile import SECTIONS, load_profile, preset_names, preset_text


def test_the_paper_preset_sets_every_key_with_a_comment():
    profile = load_profile("albrecht2002")
    text = preset_text("albrecht2002")
    for section, cls in SECTIONS.items():
        for f in dataclasses.fields(cls):
            assert getattr(getattr(profile, section), f.name) is not None
            assert f"\n{f.name} = " in text
    assert text.count("#") >= 20
    assert {"albrecht2002", "neutral", "reserved", "expressive"} <= set(preset_names())


def test_the_default_is_the_paper_with_human_motion():
    """neutral changes only the keys beyond the paper (and the nods' selection and shape):
    every key it sets is commented, and what it leaves is the paper's value."""
    paper, human = load_profile("albrecht2002"), load_profile("neutral")
    assert 'extends = "albrecht2002"' in preset_text("neutral")
    assert paper.pitch == human.pitch and paper.lipsync == human.lipsync
    assert paper.motion.sway_yaw_deg == 0.0 < human.motion.sway_yaw_deg
    assert paper.draws.per_recording == 0.0 < human.draws.per_recording


def test_overrides_are_applied_and_parsed():
    profile = load_profile(
        "neutral", {"contour.knot_spacing_s": "0.3", "pauses.min_silence_s": 0.2}
    )
    assert profile.contour.knot_spacing_s == 0.3
    assert profile.pauses.min_silence_s == 0.2


@pytest.mark.parametrize(
    ("overrides", "message"),
    [
        ({"pitch.floor_factor": "2"}, "pitch.floor_factor = 2: allowed is a number in 0.3..1"),
        ({"pitch.floor_factor": "low"}, "pitch.floor_factor = 'low': allowed is a number"),
        ({"contour.prominence_threshold_st": "auto"}, None),
        ({"pitch.search_floor_hz": "auto"}, "allowed is a number in 20..400"),
        ({"nosuch.key": 1}, "unknown section 'nosuch' in 'nosuch.key' \\(known: pitch, "),
        ({"pitch": 1}, "override 'pitch' is not of the form section.key"),
        ({"pitch.nosuch": 1}, "unknown key pitch.nosuch"),
        (
            {"stream.lookahead_s": 0.2},
            r"stream.lookahead_s = 0.2: allowed is a number in 0.02..0.15",
        ),
        ({"stream.fps": 0}, r"stream.fps = 0: allowed is a number in 1..120"),
    ],
)
def test_bad_values_name_key_and_range(overrides, message):
    if message is None:
        assert load_profile("neutral", overrides).contour.prominence_threshold_st == "auto"
        return
    with pytest.raises(InputError, match=message):
        load_profile("neutral", overrides)


def test_the_stream_section_is_set_from_the_command_line_form():
    profile = load_profile("neutral", {"stream.lookahead_s": "0.12"})
    assert profile.stream.lookahead_s == 0.12
    assert load_profile("neutral").stream.lookahead_s <= 0.15  # the latency budget


def test_a_profile_file_extends_a_preset(tmp_path):
    path = tmp_path / "calm.toml"
    path.write_text('extends = "neutral"\n[contour]\nprominence_min_st = 2.5\n')
    profile = load_profile(path)
    assert profile.name == "calm" and profile.contour.prominence_min_st == 2.5
    assert profile.pitch == load_profile("neutral").pitch


def test_a_broken_profile_file_is_refused(tmp_path):
    path = tmp_path / "broken.toml"
    path.write_text("[contour\n")
    with pytest.raises(InputError, match="not valid TOML"):
        load_profile(path)
    (tmp_path / "partial.toml").write_text("[contour]\nknot_spacing_s = 0.2\n")
    with pytest.raises(InputError, match="missing key"):
        load_profile(tmp_path / "partial.toml")


def test_a_profile_file_extends_a_file_beside_it_and_a_folder_hides_no_preset(
    tmp_path, monkeypatch
):
    presets = tmp_path / "presets"
    presets.mkdir()
    (presets / "base.toml").write_text('extends = "neutral"\n[head]\nmax_nod_deg = 1.5\n')
    (presets / "mine.toml").write_text('extends = "base.toml"\n[head]\nmin_rise_s = 0.2\n')
    elsewhere = tmp_path / "elsewhere"
    (elsewhere / "expressive").mkdir(parents=True)  # a folder named like a preset
    monkeypatch.chdir(elsewhere)
    mine = load_profile(str(presets / "mine.toml"))
    assert (mine.head.max_nod_deg, mine.head.min_rise_s) == (1.5, 0.2)
    assert load_profile("expressive").name == "expressive"
    (presets / "loop.toml").write_text('extends = "loop.toml"\n')
    with pytest.raises(InputError, match="extends itself"):
        load_profile(str(presets / "loop.toml"))
