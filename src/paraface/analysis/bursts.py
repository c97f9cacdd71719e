"""A recognised /p/ or /b/ checked against its release burst (Stevens & Blumstein 1978): a
labial release spreads its energy low, an alveolar one (/t/, /d/) puts most of it high. The
phone recogniser often hears /p/ for /t/ and /b/ for /d/, and a closure the lips never made
is the most visible lip-sync error there is; where the burst is an alveolar's, the phone
becomes its alveolar twin."""

from __future__ import annotations

import numpy as np

from paraface.analysis.frames import MEL_CENTRES_HZ, Frames
from paraface.analysis.model import FRAME_PERIOD_S, Interval
from paraface.profile import PhoneParams

ALVEOLAR_TWIN = {"P": "T", "B": "D"}
_HIGH_BANDS = MEL_CENTRES_HZ >= 3500.0  # an alveolar burst's energy; a labial's lies below
_AFTER_S = 0.03  # a release may come just after the phone the recogniser gave it


def burst_high_share_db(frames: Frames, phone: Interval) -> float | None:
    """The share of energy at or above 3.5 kHz in the frame where the release comes (the
    largest rise of power after the phone's quietest frame), or None where there is none."""
    a = round(phone.start_s / FRAME_PERIOD_S)
    b = min(round((phone.end_s + _AFTER_S) / FRAME_PERIOD_S) + 1, len(frames.power_db))
    if b - a < 3:
        return None
    power = frames.power_db[a:b]
    quietest = int(np.argmin(power))
    rise = np.diff(power[quietest:])
    if rise.size == 0 or rise.max() <= 0.0:
        return None
    release = a + quietest + 1 + int(np.argmax(rise))
    band = 10.0 ** (frames.mel_db[release].astype(np.float64) / 10.0)
    return float(10.0 * np.log10(band[_HIGH_BANDS].sum() / band.sum()))


def checked_stops(
    phones: tuple[Interval, ...], frames: Frames, params: PhoneParams
) -> tuple[Interval, ...]:
    """``phones`` with each recognised /p/ or /b/ whose burst puts more than
    ``burst_max_high_share_db`` of its energy at or above 3.5 kHz relabelled /t/ or /d/."""
    if params.burst_max_high_share_db >= 0.0:
        return phones
    out = []
    for phone in phones:
        twin = ALVEOLAR_TWIN.get(phone.label)
        if twin is not None:
            share = burst_high_share_db(frames, phone)
            if share is not None and share > params.burst_max_high_share_db:
                phone = Interval(phone.start_s, phone.end_s, twin)
        out.append(phone)
    return tuple(out)
