"""Every tunable number, loaded from a TOML preset or file and checked against its allowed range.

The values themselves live only in ``profiles/*.toml`` (``neutral.toml`` holds the paper's
numbers, each commented with its section); this module holds the schema: each key's type and
allowed range. Other presets name ``extends = "neutral"`` and change a few keys.
"""

from __future__ import annotations

import dataclasses
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

from paraface.errors import InputError

AUTO = "auto"


def _num(lo: float, hi: float, *, auto: bool = False) -> Any:
    """A numeric key allowed in ``lo..hi`` (and the word ``"auto"`` where ``auto`` is set)."""
    return field(metadata={"range": (lo, hi), "auto": auto})


@dataclass(frozen=True)
class PitchParams:
    """Paper 3.1: f0 every 10 ms; the speaker's own range from a first, wide pass."""

    search_floor_hz: float = _num(20.0, 400.0)
    search_ceiling_hz: float = _num(100.0, 1500.0)
    floor_quantile: float = _num(0.0, 0.5)
    floor_factor: float = _num(0.3, 1.0)
    ceiling_quantile: float = _num(0.5, 1.0)
    ceiling_factor: float = _num(1.0, 3.0)
    range_sample_s: float = _num(0.0, 600.0)
    range_excerpt_s: float = _num(0.5, 60.0)
    octave_jump_max_s: float = _num(0.0, 0.2)
    octave_jump_min_st: float = _num(6.0, 18.0)
    octave_context_s: float = _num(0.05, 0.5)
    edge_max_step_st: float = _num(0.5, 12.0)
    chunk_s: float = _num(10.0, 3600.0)
    chunk_pad_s: float = _num(0.0, 30.0)


@dataclass(frozen=True)
class ContourParams:
    """Paper 3.1: least-squares cubic B-spline over voiced frames; extrema and prominence."""

    knot_spacing_s: float = _num(0.05, 1.0)
    max_gap_s: float = _num(0.02, 2.0)
    min_segment_s: float = _num(0.03, 1.0)
    prominence_threshold_st: float | str = _num(0.1, 24.0, auto=True)
    prominence_spread_factor: float = _num(0.0, 5.0)
    prominence_min_st: float = _num(0.1, 24.0)
    prominence_max_st: float = _num(0.1, 24.0)
    blip_half_window_s: float = _num(0.0, 0.1)
    blip_min_st: float = _num(0.0, 12.0)
    edge_unheard_s: float = _num(0.0, 0.5)


@dataclass(frozen=True)
class LoudnessParams:
    """Paper 3.5: windowed power, its B-spline, an interpolating curve through its maxima."""

    window_s: float = _num(0.005, 0.1)
    knot_spacing_s: float = _num(0.02, 1.0)
    dynamic_range_db: float = _num(6.0, 90.0)
    peak_min_above_floor_db: float = _num(0.0, 60.0)


@dataclass(frozen=True)
class PauseParams:
    """Paper 3.2 and 3.3: silent pauses from energy, filled pauses after Goto et al. (1999)."""

    min_silence_s: float = _num(0.03, 5.0)
    min_speech_s: float = _num(0.0, 0.5)
    threshold_fraction: float = _num(0.01, 0.9)
    threshold_min_above_floor_db: float = _num(0.0, 40.0)
    min_speech_range_db: float = _num(0.0, 60.0)
    digital_silence_dbfs: float = _num(-200.0, -30.0)
    filled_min_s: float = _num(0.05, 3.0)
    filled_max_f0_slope_st_per_s: float = _num(0.0, 100.0)
    filled_max_f0_range_st: float = _num(0.0, 12.0)
    filled_max_spectral_change_db: float = _num(0.0, 30.0)
    filled_stability_window_s: float = _num(0.02, 0.5)
    breaths: float = _num(0.0, 1.0)
    breath_min_below_speech_db: float = _num(0.0, 60.0)
    breath_max_low_share_db: float = _num(-40.0, 0.0)
    breath_max_high_share_db: float = _num(-40.0, 0.0)
    breath_min_s: float = _num(0.03, 5.0)


@dataclass(frozen=True)
class PhoneParams:
    """Phone boundaries for phone-level synchronisation (paper 3.1 and 3.3)."""

    recognizer_language_weight: float = _num(0.1, 30.0)
    recognizer_phone_insertion_penalty: float = _num(1e-6, 10.0)
    recognizer_beam: float = _num(1e-300, 1e-3)
    recognizer_phone_beam: float = _num(1e-300, 1e-3)
    recognizer_max_hmms_per_frame: float = _num(100, 100000)
    recognizer_top_gaussians: float = _num(1, 64)
    chunk_pad_s: float = _num(0.0, 1.0)
    chunk_min_s: float = _num(1.0, 600.0)
    spectral_min_segment_s: float = _num(0.01, 0.5)
    spectral_peak_threshold: float = _num(0.0, 10.0)
    burst_max_high_share_db: float = _num(-40.0, 0.0)
    word_closure_min_expected: float = _num(0.0, 1.0)


@dataclass(frozen=True)
class HeadParams:
    """Paper 3.1: the head is raised at prominent maxima and rotated back at prominent minima."""

    max_nod_deg: float = _num(0.0, 20.0)
    min_prominence_st: float = _num(0.0, 24.0)
    full_scale_st: float = _num(0.5, 24.0)
    min_fraction: float = _num(0.0, 1.0)
    min_rise_s: float = _num(0.02, 1.0)
    max_rise_s: float = _num(0.05, 2.0)
    max_hold_s: float = _num(0.0, 5.0)
    return_s: float = _num(0.05, 3.0)
    snap_window_s: float = _num(0.0, 0.5)
    select_mid_st: float = _num(0.0, 24.0)
    select_width_st: float = _num(0.0, 12.0)
    overshoot: float = _num(0.0, 0.5)


@dataclass(frozen=True)
class TurnParams:
    """Paper 3.1: slight random turns (yaw) and tilts (roll) so the head is never monotonous."""

    rate_per_min: float = _num(0.0, 60.0)
    tilt_fraction: float = _num(0.0, 1.0)
    max_yaw_deg: float = _num(0.0, 30.0)
    max_roll_deg: float = _num(0.0, 20.0)
    min_fraction: float = _num(0.0, 1.0)
    rise_s: float = _num(0.1, 5.0)
    min_hold_s: float = _num(0.0, 10.0)
    max_hold_s: float = _num(0.0, 10.0)
    fall_s: float = _num(0.1, 5.0)
    rate_counts_turns: float = _num(0.0, 1.0)


@dataclass(frozen=True)
class BrowParams:
    """Paper 3.1: brows raised with the pitch accents; only the left one scaled (Cave et al.)."""

    left_max: float = _num(0.0, 1.0)
    min_prominence_st: float = _num(0.0, 24.0)
    left_min_fraction: float = _num(0.0, 1.0)
    right: float = _num(0.0, 1.0)
    full_scale_st: float = _num(0.5, 24.0)
    min_rise_s: float = _num(0.02, 1.0)
    max_rise_s: float = _num(0.05, 3.0)
    max_hold_s: float = _num(0.0, 5.0)
    return_s: float = _num(0.05, 3.0)
    select_mid_st: float = _num(0.0, 24.0)
    select_width_st: float = _num(0.0, 12.0)


@dataclass(frozen=True)
class ThinkingParams:
    """Paper 3.2: thinking and word search in long silent pauses and in filled pauses."""

    min_pause_s: float = _num(0.1, 30.0)
    up_probability: float = _num(0.0, 1.0)
    up_pitch_deg: float = _num(0.0, 40.0)
    down_pitch_deg: float = _num(0.0, 40.0)
    max_yaw_deg: float = _num(0.0, 40.0)
    up_brow_raise: float = _num(0.0, 1.0)
    down_frown: float = _num(0.0, 1.0)
    brow_onset_s: float = _num(0.02, 2.0)
    max_look_s: float = _num(0.5, 3600.0)
    down_squint: float = _num(0.0, 1.0)
    down_press: float = _num(0.0, 1.0)


@dataclass(frozen=True)
class BlinkParams:
    """Paper 3.3: blinks at pause starts and involuntary ones; phases after Pelachaud et al."""

    close_s: float = _num(0.02, 0.5)
    closed_s: float = _num(0.0, 0.5)
    open_s: float = _num(0.02, 0.5)
    max_interval_s: float = _num(1.0, 60.0)
    involuntary_min_interval_s: float = _num(0.3, 60.0)
    min_gap_s: float = _num(0.1, 5.0)
    snap_window_s: float = _num(0.0, 0.2)
    max_phase_change: float = _num(0.0, 1.0)
    duration_spread: float = _num(0.0, 1.0)
    partial_probability: float = _num(0.0, 1.0)
    partial_min_closure: float = _num(0.1, 1.0)
    speaking_interval_s: float = _num(0.0, 60.0)
    listening_interval_s: float = _num(0.0, 60.0)
    thinking_interval_s: float = _num(0.0, 60.0)
    interval_shape: float = _num(1.0, 50.0)


@dataclass(frozen=True)
class MoisteningParams:
    """Paper 3.3: the tongue wets the lips in the pauses nearest an average frequency."""

    mean_interval_s: float = _num(2.0, 3600.0)
    interval_jitter: float = _num(0.0, 0.9)
    min_pause_s: float = _num(0.1, 10.0)
    duration_s: float = _num(0.1, 5.0)
    thinking_slowdown: float = _num(1.0, 5.0)
    amplitude: float = _num(0.0, 1.0)
    delay_s: float = _num(0.0, 2.0)
    lick: float = _num(0.0, 1.0)


@dataclass(frozen=True)
class GazeParams:
    """Paper 3.4: restless eyes; saccade magnitudes and durations after Lee et al. (2002)."""

    magnitude_scale_deg: float = _num(0.5, 30.0)
    max_magnitude_deg: float = _num(1.0, 40.0)
    max_eccentricity_deg: float = _num(1.0, 40.0)
    centre_pull: float = _num(0.0, 20.0)
    mean_fixation_s: float = _num(0.1, 10.0)
    min_fixation_s: float = _num(0.02, 5.0)
    duration_base_s: float = _num(0.0, 0.2)
    duration_per_deg_s: float = _num(0.0, 0.02)
    listening_mean_fixation_s: float = _num(0.1, 10.0)
    listening_magnitude_scale_deg: float = _num(0.5, 30.0)
    avert_probability: float = _num(0.0, 1.0)
    avert_deg: float = _num(0.0, 30.0)
    avert_min_s: float = _num(0.1, 5.0)
    avert_max_s: float = _num(0.1, 10.0)


@dataclass(frozen=True)
class MotionParams:
    """Beyond the paper: the head moves all the time while one speaks (Hadar et al. 1983),
    with f0 and loudness (Yehia et al. 2002), and sways, breathes and settles when one
    listens. All sizes 0: the paper's head, which moves only for nods and turns."""

    sway_pitch_deg: float = _num(0.0, 20.0)
    sway_yaw_deg: float = _num(0.0, 20.0)
    sway_roll_deg: float = _num(0.0, 20.0)
    idle_fraction: float = _num(0.0, 1.0)
    loudness_weight: float = _num(0.0, 1.0)
    f0_pitch_deg_per_st: float = _num(0.0, 3.0)
    onset_deg: float = _num(0.0, 20.0)
    onset_s: float = _num(0.05, 2.0)
    onset_min_pause_s: float = _num(0.05, 10.0)
    natural_hz: float = _num(0.1, 5.0)
    damping: float = _num(0.1, 2.0)
    breathing_deg: float = _num(0.0, 5.0)
    breathing_hz: float = _num(0.05, 1.0)


@dataclass(frozen=True)
class DrawParams:
    """How the random parts are seeded: ``per_recording`` 1 combines the seed with the
    recording's content, so two lines of a batch do not share their eye darts; 0 uses the
    seed alone (the paper's preset, as paraface did before)."""

    per_recording: float = _num(0.0, 1.0)


@dataclass(frozen=True)
class LidParams:
    """Paper 3.4: the lids follow the gaze: down closes them a little, up opens them wider."""

    close_per_deg_down: float = _num(0.0, 0.2)
    wide_per_deg_up: float = _num(0.0, 0.2)


@dataclass(frozen=True)
class QuestionParams:
    """Extension (Cosnier, cited in 3.1): a terminal rise raises the head, gaze to the listener."""

    min_rise_st: float = _num(0.5, 24.0)
    window_s: float = _num(0.1, 2.0)
    min_pause_s: float = _num(0.05, 10.0)
    head_raise_deg: float = _num(0.0, 20.0)
    hold_s: float = _num(0.0, 5.0)
    return_s: float = _num(0.05, 3.0)


@dataclass(frozen=True)
class LipSyncParams:
    """Lip sync: phone targets blended by dominance functions (Cohen & Massaro 1993)."""

    jaw_scale: float = _num(0.0, 2.0)
    lip_scale: float = _num(0.0, 2.0)
    dominance_vowel: float = _num(0.0, 10.0)
    dominance_bilabial: float = _num(0.0, 10.0)
    dominance_labiodental: float = _num(0.0, 10.0)
    dominance_consonant: float = _num(0.0, 10.0)
    dominance_glottal: float = _num(0.0, 10.0)
    dominance_rest: float = _num(0.0, 10.0)
    rate_vowel_per_s: float = _num(1.0, 200.0)
    rate_consonant_per_s: float = _num(1.0, 200.0)
    rate_rest_per_s: float = _num(1.0, 200.0)
    anticipation: float = _num(0.1, 2.0)
    plateau_fraction: float = _num(0.0, 1.0)
    closure_margin_s: float = _num(0.0, 0.05)
    closure_ramp_s: float = _num(0.005, 0.1)
    max_closed_jaw: float = _num(0.0, 0.5)


@dataclass(frozen=True)
class EffortParams:
    """Beyond the paper: a loud, prominent accent tightens the face (AU4 + AU7)."""

    squint: float = _num(0.0, 1.0)
    brow_lower: float = _num(0.0, 1.0)
    min_prominence_st: float = _num(0.0, 24.0)
    max_below_loud_db: float = _num(0.0, 30.0)
    rise_s: float = _num(0.02, 1.0)
    hold_s: float = _num(0.0, 1.0)
    fall_s: float = _num(0.02, 2.0)


@dataclass(frozen=True)
class EmotionParams:
    """Beyond the paper: the emotion a user sets (``--emotion``) and the voice's arousal.
    ``onset_s`` is how long a change of emotion takes, ``shape_scale`` the prototypes' size
    at intensity 1; each emotion's ``_head``, ``_brows`` and ``_blinks`` factor scales the
    head's movements, the accent brow raises and the blink rate at full weight, and each
    ``arousal_`` gain how far the arousal of the voice (0 = the speaker's baseline) scales
    them (docs/emotion.md)."""

    onset_s: float = _num(0.0, 5.0)
    shape_scale: float = _num(0.0, 2.0)
    arousal_head: float = _num(0.0, 1.0)
    arousal_brows: float = _num(0.0, 1.0)
    arousal_blinks: float = _num(0.0, 1.0)
    happy_head: float = _num(0.2, 3.0)
    happy_brows: float = _num(0.2, 3.0)
    happy_blinks: float = _num(0.2, 3.0)
    sad_head: float = _num(0.2, 3.0)
    sad_brows: float = _num(0.2, 3.0)
    sad_blinks: float = _num(0.2, 3.0)
    angry_head: float = _num(0.2, 3.0)
    angry_brows: float = _num(0.2, 3.0)
    angry_blinks: float = _num(0.2, 3.0)
    surprised_head: float = _num(0.2, 3.0)
    surprised_brows: float = _num(0.2, 3.0)
    surprised_blinks: float = _num(0.2, 3.0)
    afraid_head: float = _num(0.2, 3.0)
    afraid_brows: float = _num(0.2, 3.0)
    afraid_blinks: float = _num(0.2, 3.0)
    disgusted_head: float = _num(0.2, 3.0)
    disgusted_brows: float = _num(0.2, 3.0)
    disgusted_blinks: float = _num(0.2, 3.0)


@dataclass(frozen=True)
class IntensityParams:
    """Paper 3.5: relative loudness scales each channel with its own weight (0 = not at all).

    ``pitch_expressions`` scales the weights of the pitch-related expressions (nods, brows).
    """

    pitch_expressions: float = _num(0.0, 1.0)
    head_pitch: float = _num(0.0, 1.0)
    head_yaw: float = _num(0.0, 1.0)
    head_roll: float = _num(0.0, 1.0)
    eye_yaw: float = _num(0.0, 1.0)
    eye_pitch: float = _num(0.0, 1.0)
    lid_close: float = _num(0.0, 1.0)
    lid_wide: float = _num(0.0, 1.0)
    brow_raise: float = _num(0.0, 1.0)
    brow_lower: float = _num(0.0, 1.0)
    tongue_out: float = _num(0.0, 1.0)
    jaw_open: float = _num(0.0, 1.0)
    mouth: float = _num(0.0, 1.0)
    expression: float = _num(0.0, 1.0)


@dataclass(frozen=True)
class StreamParams:
    """Live mode (``paraface stream``): how long decisions wait, and how often the
    incremental analysis runs. The latency budget is 150 ms, so the look-ahead is at most that."""

    lookahead_s: float = _num(0.02, 0.15)
    fps: float = _num(1.0, 120.0)
    pitch_window_s: float = _num(0.1, 2.0)
    pitch_every_s: float = _num(0.01, 0.1)
    settled_s: float = _num(0.0, 0.5)
    adapt_every_s: float = _num(0.01, 5.0)
    history_s: float = _num(1.0, 600.0)
    min_history_s: float = _num(0.0, 10.0)
    smooth_half_s: float = _num(0.0, 0.05)
    drop_fraction: float = _num(0.0, 1.0)
    accent_max_wait_s: float = _num(0.02, 0.25)
    select_max_wait_s: float = _num(0.02, 1.0)
    pause_told_s: float = _num(0.0, 1.0)
    end_quiet_s: float = _num(0.01, 0.15)
    loudness_hold_s: float = _num(0.01, 10.0)
    mouth_attack_s: float = _num(0.001, 0.5)
    mouth_release_s: float = _num(0.001, 0.5)
    dropout_after_s: float = _num(0.01, 1.0)
    phones_settle_s: float = _num(0.05, 1.0)
    phones_cut_quiet_s: float = _num(0.05, 2.0)
    lips_ahead_s: float = _num(0.0, 0.5)


@dataclass(frozen=True)
class Profile:
    name: str
    pitch: PitchParams
    contour: ContourParams
    loudness: LoudnessParams
    pauses: PauseParams
    phones: PhoneParams
    head: HeadParams
    turns: TurnParams
    brows: BrowParams
    thinking: ThinkingParams
    blinks: BlinkParams
    moistening: MoisteningParams
    gaze: GazeParams
    lids: LidParams
    motion: MotionParams
    draws: DrawParams
    question: QuestionParams
    lipsync: LipSyncParams
    effort: EffortParams
    emotion: EmotionParams
    intensity: IntensityParams
    stream: StreamParams


SECTIONS: dict[str, type] = {
    "pitch": PitchParams,
    "contour": ContourParams,
    "loudness": LoudnessParams,
    "pauses": PauseParams,
    "phones": PhoneParams,
    "head": HeadParams,
    "turns": TurnParams,
    "brows": BrowParams,
    "thinking": ThinkingParams,
    "blinks": BlinkParams,
    "moistening": MoisteningParams,
    "gaze": GazeParams,
    "lids": LidParams,
    "motion": MotionParams,
    "draws": DrawParams,
    "question": QuestionParams,
    "lipsync": LipSyncParams,
    "effort": EffortParams,
    "emotion": EmotionParams,
    "intensity": IntensityParams,
    "stream": StreamParams,
}


def preset_names() -> list[str]:
    folder = resources.files("paraface") / "profiles"
    return sorted(p.name[: -len(".toml")] for p in folder.iterdir() if p.name.endswith(".toml"))


def preset_text(name: str) -> str:
    if name not in preset_names():
        raise InputError(name, f"no such profile (presets: {', '.join(preset_names())})")
    return (resources.files("paraface") / "profiles" / f"{name}.toml").read_text("utf-8")


def load_profile(
    name_or_path: str | Path = "neutral", overrides: Mapping[str, Any] | None = None
) -> Profile:
    """Load a preset by name or a TOML file by path, apply ``section.key=value`` overrides.

    >>> load_profile("neutral", {"contour.knot_spacing_s": 0.25}).contour.knot_spacing_s
    0.25
    """
    source = str(name_or_path)
    values, name = _read_with_bases(source, seen=())
    if not Path(source).is_file():
        source = f"profile {source}"
    for dotted, raw in (overrides or {}).items():
        section, _, key = str(dotted).partition(".")
        if not section or not key:
            raise InputError(source, f"override {dotted!r} is not of the form section.key")
        if section not in SECTIONS:
            known = ", ".join(SECTIONS)
            raise InputError(source, f"unknown section {section!r} in {dotted!r} (known: {known})")
        values.setdefault(section, {})[key] = _parse_override(raw)
    return _build(values, name, source)


def _names_a_profile_file(source: str) -> bool:
    """A TOML file's path, not a preset's name: a folder called ``expressive`` beside the
    user does not hide the preset."""
    return Path(source).suffix == ".toml" or Path(source).is_file() or "/" in source


def _read_with_bases(source: str, seen: tuple[str, ...]) -> tuple[dict[str, dict], str]:
    path = Path(source)
    a_file = _names_a_profile_file(source)
    key = str(path.resolve()) if a_file else source
    if key in seen:
        raise InputError(source, "profile extends itself")
    if a_file:
        if not path.is_file():
            raise InputError(source, "no such profile file")
        try:
            text, name = path.read_text("utf-8"), path.stem
        except UnicodeDecodeError as exc:
            raise InputError(source, f"not UTF-8 text (byte {exc.start})") from None
        except OSError as exc:
            raise InputError(source, f"cannot be read ({exc.strerror})") from None
    else:
        text, name = preset_text(source), source
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(source, f"not valid TOML ({exc})") from None
    base_name = data.pop("extends", None)
    values: dict[str, dict] = {}
    if base_name is not None:
        base = str(base_name)
        if a_file and _names_a_profile_file(base) and not Path(base).is_absolute():
            base = str(path.parent / base)  # a file's base file sits beside it
        values, _ = _read_with_bases(base, (*seen, key))
    for section, table in data.items():
        if section not in SECTIONS or not isinstance(table, dict):
            raise InputError(source, f"unknown section {section!r} (known: {', '.join(SECTIONS)})")
        values.setdefault(section, {}).update(table)
    return values, name


def _parse_override(raw: Any) -> Any:
    if not isinstance(raw, str):
        return raw
    try:
        return tomllib.loads(f"v = {raw}")["v"]
    except tomllib.TOMLDecodeError:
        return raw


def _build(values: dict[str, dict], name: str, source: str) -> Profile:
    sections = {}
    for section, cls in SECTIONS.items():
        table = values.get(section, {})
        known = {f.name: f for f in dataclasses.fields(cls)}
        for key in table:
            if key not in known:
                raise InputError(source, f"unknown key {section}.{key}")
        missing = [k for k in known if k not in table]
        if missing:
            raise InputError(source, f"missing key {section}.{missing[0]}")
        sections[section] = cls(
            **{k: _check(section, k, table[k], f.metadata, source) for k, f in known.items()}
        )
    profile = Profile(name=name, **sections)
    _check_relations(profile, source)
    return profile


# (smaller, larger, strictly): keys whose values must keep this order
RELATIONS = (
    ("pitch.search_floor_hz", "pitch.search_ceiling_hz", True),
    ("pitch.floor_quantile", "pitch.ceiling_quantile", True),
    ("contour.prominence_min_st", "contour.prominence_max_st", False),
    ("head.min_rise_s", "head.max_rise_s", False),
    ("brows.min_rise_s", "brows.max_rise_s", False),
    ("turns.min_hold_s", "turns.max_hold_s", False),
    ("blinks.involuntary_min_interval_s", "blinks.max_interval_s", False),
    ("gaze.min_fixation_s", "gaze.mean_fixation_s", False),
    ("gaze.min_fixation_s", "gaze.listening_mean_fixation_s", False),
    ("gaze.avert_min_s", "gaze.avert_max_s", False),
)


def _check_relations(profile: Profile, source: str) -> None:
    """Keys that bound one another: a minimum above its maximum is refused by name."""
    for small, large, strict in RELATIONS:
        a, b = (_value(profile, key) for key in (small, large))
        if (a >= b) if strict else (a > b):
            relation = "below" if strict else "at most"
            raise InputError(source, f"{small} = {a:g} must be {relation} {large} = {b:g}")


def _value(profile: Profile, dotted: str) -> float:
    section, key = dotted.split(".")
    return float(getattr(getattr(profile, section), key))


def _check(section: str, key: str, value: Any, meta: Mapping[str, Any], source: str) -> Any:
    lo, hi = meta["range"]
    allowed = f"a number in {lo:g}..{hi:g}" + (' or "auto"' if meta["auto"] else "")
    if meta["auto"] and value == AUTO:
        return value
    if isinstance(value, bool) or not isinstance(value, int | float) or not lo <= value <= hi:
        raise InputError(source, f"{section}.{key} = {value!r}: allowed is {allowed}")
    return float(value)
