"""A recognised /p/ or /b/ checked against its release burst (Stevens & Blumstein 1978): a
labial release spreads its energy low, an alveolar one (/t/, /d/) puts most of it high. The
phone recogniser often hears /p/ for /t/ and /b/ for /d/, and a closure the lips never made
is the most visible lip-sync error there is; where the burst is an alveolar's, the phone
becomes its alveolar twin."""

from __future__ import annotations

from collections.abc import Callable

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
    a, b = burst_frames(phone, len(frames.power_db))
    return release_high_share_db(frames.power_db[a:b], lambda k: frames.mel_db[a + k])


def burst_frames(phone: Interval, frames: int) -> tuple[int, int]:
    """The frames a stop's release is looked for in: the phone's and just after it."""
    a = round(phone.start_s / FRAME_PERIOD_S)
    return a, min(round((phone.end_s + _AFTER_S) / FRAME_PERIOD_S) + 1, frames)


def release_high_share_db(
    power_db: np.ndarray, mel_db_at: Callable[[int], np.ndarray]
) -> float | None:
    """:func:`burst_high_share_db` over the power of a stop's frames (:func:`burst_frames`),
    ``mel_db_at(k)`` the log-mel spectrum of its ``k``-th: offline the recording's frames,
    live the newest ones heard."""
    if power_db.size < 3:
        return None
    quietest = int(np.argmin(power_db))
    rise = np.diff(power_db[quietest:])
    if rise.size == 0 or rise.max() <= 0.0:
        return None
    band = 10.0 ** (mel_db_at(quietest + 1 + int(np.argmax(rise))).astype(np.float64) / 10.0)
    return float(10.0 * np.log10(band[_HIGH_BANDS].sum() / band.sum()))


def checked_stop(phone: Interval, share_db: float | None, params: PhoneParams) -> Interval:
    """``phone`` as its alveolar twin where it is a /p/ or /b/ whose burst puts more than
    ``burst_max_high_share_db`` of its energy at or above 3.5 kHz (``share_db``)."""
    twin = ALVEOLAR_TWIN.get(phone.label)
    if twin is None or share_db is None or share_db <= params.burst_max_high_share_db:
        return phone
    return Interval(phone.start_s, phone.end_s, twin)


def checks_bursts(params: PhoneParams) -> bool:
    """Whether the profile checks recognised stops at all (the paper's preset does not)."""
    return params.burst_max_high_share_db < 0.0


def checked_stops(
    phones: tuple[Interval, ...], frames: Frames, params: PhoneParams
) -> tuple[Interval, ...]:
    """``phones`` with each recognised /p/ or /b/ whose burst is an alveolar's relabelled
    /t/ or /d/ (:func:`checked_stop`)."""
    if not checks_bursts(params):
        return phones
    return tuple(
        checked_stop(
            p, burst_high_share_db(frames, p) if p.label in ALVEOLAR_TWIN else None, params
        )
        for p in phones
    )
