"""What each figure is compared with: the human figures of docs/evaluate.md for behaviour, bounds
for the constructed truth, and the band a value must fall in for the verdict "within".

Where the literature gives a single figure (Cavé's 71 % and 38 %) the band is that figure
plus or minus 15 percentage points: a tolerance chosen here, stated in the report.
"""

from __future__ import annotations

from dataclasses import dataclass

INF = float("inf")


@dataclass(frozen=True)
class Reference:
    text: str
    low: float | None = None  # the band of the verdict; None: no target, no verdict
    high: float | None = None
    style: str = "share"  # how values print: share (percent), rate, deg, stat, r

    def verdict(self, value: float) -> str:
        if self.low is None or self.high is None:
            return "—"
        if value != value:  # NaN: too little material
            return "n/a"
        return "within" if self.low <= value <= self.high else "outside"


BEHAVIOUR: dict[str, Reference] = {
    "blink_rate": Reference(
        "≈26 in conversation; 10.5–32.5 across studies (Bentivoglio et al. 1997)",
        10.5,
        32.5,
        "rate",
    ),
    "blink_cv": Reference("irregular, not periodic (taken here as CV ≥ 0.3)", 0.3, INF, "stat"),
    "saccade_ks": Reference("0 = the model exactly", style="stat"),
    "saccade_ks_p": Reference("≥ 0.01: the model is not rejected at 1 %", 0.01, 1.0, "stat"),
    "saccade_under_15": Reference("≈90 % (Eyes Alive; the model: 88.6 %)"),
    "brow_on_rise": Reference("71 % (Cavé et al. 1996), ± 15 points", 0.56, 0.86),
    "brow_log_f0_r": Reference("positive: brows rise with the pitch (paper 3.1)", 0.0, 1.0, "r"),
    "head_range_pitch": Reference("—", style="deg"),
    "head_range_yaw": Reference("—", style="deg"),
    "head_range_roll": Reference("—", style="deg"),
    "head_speed_median": Reference("—", style="deg"),
    "head_speed_p95": Reference("—", style="deg"),
    "brow_in_pauses": Reference(
        "38 % of brow movements in pauses or listening (Cavé et al. 1996), ± 15 points",
        0.23,
        0.53,
    ),
    "head_in_pauses": Reference("—"),
    "head_sd_pitch": Reference(
        "2.4–5.3° in real speakers; 2–8° per axis (Yehia et al. 2002, Busso et al. 2007)",
        2.0,
        8.0,
        "deg",
    ),
    "head_sd_yaw": Reference(
        "3.4–7.1° in captures of real speakers; 2–8° per axis", 2.0, 8.0, "deg"
    ),
    "head_sd_roll": Reference(
        "2.5–8.2° in captures of real speakers; 2–8° per axis", 2.0, 8.0, "deg"
    ),
    "speaking_speed_median": Reference(
        "13–25 °/s in captures of real speakers (target 8–25)", 8.0, 25.0, "deg"
    ),
    "speaking_speed_p95": Reference("34–114 °/s in captures of real speakers", 34.0, 114.0, "deg"),
    "head_still": Reference(
        "almost continuous motion while speaking (Hadar et al. 1983): under 15 %", 0.0, 0.15
    ),
    "nods_per_min": Reference("— (only the most prominent accents, paper 3.1)", style="rate"),
    "brows_per_min": Reference("6–16 in real speakers (target 6–20)", 6.0, 20.0, "rate"),
    "peaks_near_accent": Reference(
        "at chance in real speakers (0.13–0.48 against 0.22–0.48): at most 0.2 above it"
    ),
    "peaks_chance": Reference("— (the share of speaking time within 0.2 s of an accent)"),
    "blink_rate_speaking": Reference(
        "≈26 in conversation (Bentivoglio et al. 1997; target 15–30)", 15.0, 30.0, "rate"
    ),
    "blink_duration_cv": Reference("blinks vary in length: CV ≥ 0.1 (chosen)", 0.1, INF, "stat"),
    "blink_closure_sd": Reference(
        "partial blinks among full ones: s.d. > 0.05 (chosen)", 0.05, INF, "stat"
    ),
    "gaze_on_listener": Reference(
        "speakers look at listeners about 40 % of the time (Argyle & Cook 1976): 25–75 %",
        0.25,
        0.75,
    ),
    "time_in_pauses": Reference("— (for context: the movement shares above are of this time)"),
}

CONSTRUCTED: dict[str, Reference] = {
    "gross_pitch_error": Reference(
        "≤ 2 %; trackers with a speaker range reach 0.1–0.4 % on clean speech", 0.0, 0.02
    ),
    "voicing_error": Reference("≤ 8 % (the bound of the test suite)", 0.0, 0.08),
    "accent_precision": Reference("≥ 90 % (chosen)", 0.9, 1.0),
    "accent_recall": Reference("≥ 90 % (chosen)", 0.9, 1.0),
    "silent_pause_precision": Reference("≥ 90 % (chosen)", 0.9, 1.0),
    "silent_pause_recall": Reference("≥ 90 % (chosen)", 0.9, 1.0),
    "filled_pause_precision": Reference(
        "≥ 91.5 % (Goto, Itou & Hayamizu 1999, spontaneous Japanese)", 0.915, 1.0
    ),
    "filled_pause_recall": Reference("≥ 84.9 % (Goto, Itou & Hayamizu 1999)", 0.849, 1.0),
    "phone_boundaries": Reference(
        "80–93 % within 20 ms for trained aligners on TIMIT (against hand labels)", 0.8, 1.0
    ),
}


def show(value: float, style: str) -> str:
    """A value as the report prints it."""
    if value != value:
        return "n/a"
    if style == "share":
        return f"{100.0 * value:.1f} %"
    if style == "rate":
        return f"{value:.1f}"
    if style == "deg":
        return f"{value:.2f}"
    return f"{value:.3f}"
