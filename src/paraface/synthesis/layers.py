"""Layering: how the behaviours on one channel combine, and which wins.

0. Visemes (``coarticulate``) give the mouth channels their base by dominance blending.
1. ``track`` and ``move`` behaviours form the base, one after the other (nods; the gaze
   position of the saccades).
2. ``add`` pulses combine by the strongest in each direction, so two raises of one brow do
   not stack beyond the larger; opposite directions sum.
3. ``override`` pulses pull the channel to their target, lowest priority first (a thinking
   gaze, then a question's gaze to the listener, win over the saccades).
4. The lids follow the final vertical gaze (paper 3.4), then the lid overrides apply: a
   blink adds to the lids' closure and wins over it.
``curve`` behaviours (the head's continuous motion) add to the base of step 1, and so do
``expression`` behaviours (an emotion: its weight curve times its targets), except on the
channels that would part the lips or open the jaw, where an expression yields to the P, B
and M closures of lip sync; what it still drops the jaw by on a closure's eased edge, the
lips close over by the closure's share. Activations are clipped to 0..1.
"""

from __future__ import annotations

import numpy as np

from paraface.behavior.model import WEIGHT, Behavior, Schedule
from paraface.channels import ANGLES, CHANNELS, LIDS
from paraface.profile import Profile
from paraface.synthesis.coarticulation import coarticulate
from paraface.synthesis.shapes import pulse, sequence


def compose(schedule: Schedule, times: np.ndarray, profile: Profile) -> dict[str, np.ndarray]:
    visemes = [b for b in schedule if b.layer == "coarticulate"]
    mouth, lips_held = coarticulate(visemes, times, profile.lipsync)
    open_lips = None if lips_held is None else 1.0 - lips_held
    by_channel: dict[str, list[Behavior]] = {}
    for b in schedule:
        if b.layer != "coarticulate":
            for channel in b.targets:
                by_channel.setdefault(channel, []).append(b)
    envelopes = {id(b): pulse(b, times) for b in schedule if b.layer in ("add", "override")}
    lids = profile.lids
    curves, at_rest = {}, set()  # at rest: no behaviour and no blend (a live frame: most)
    for channel in CHANNELS:
        if channel in LIDS:
            continue
        own = by_channel.get(channel, [])
        if not own:
            if channel in mouth:  # the blend alone (most mouth shapes)
                curves[channel] = mouth[channel]
            else:
                curves[channel] = np.zeros(len(times))
                at_rest.add(channel)
            continue
        base = _base(own, channel, times, envelopes, open_lips)
        if channel in mouth:
            base = base + mouth[channel]
        curves[channel] = _overrides(base, own, channel, envelopes)
    down = np.maximum(-curves["eye_pitch"], 0.0) * lids.close_per_deg_down
    up = np.maximum(curves["eye_pitch"], 0.0) * lids.wide_per_deg_up
    for channel in sorted(LIDS):
        own = by_channel.get(channel, [])
        follow = down if channel.startswith("lid_close") else up
        base = _base(own, channel, times, envelopes, open_lips) + follow
        curves[channel] = _overrides(base, own, channel, envelopes)
    if lips_held is not None:
        dropping = [b for b in by_channel.get("jaw_open", []) if b.layer == "expression"]
        if dropping:
            # mouthClose is how far the lips meet as the jaw opens: where a closure holds
            # them by w, they close over the emotion's jaw drop by w as over the speech
            # jaw, so the emotion parts them by (1 - w)^2 of its drop, not (1 - w)
            dropped = _base(dropping, "jaw_open", times, envelopes, open_lips)
            curves["mouthClose"] = curves["mouthClose"] + dropped * lips_held
    return {
        c: curves[c] if c in ANGLES or c in at_rest else np.clip(curves[c], 0.0, 1.0)
        for c in CHANNELS
    }


Envelopes = dict[int, tuple[slice, np.ndarray]]
LIP_PARTING = frozenset(
    {"jaw_open", "mouthUpperUpLeft", "mouthUpperUpRight", "mouthLowerDownLeft",
     "mouthLowerDownRight", "mouthFunnel", "mouthShrugUpper"}
)  # fmt: skip


def _base(
    behaviors: list[Behavior],
    channel: str,
    times: np.ndarray,
    envelopes: Envelopes,
    open_lips: np.ndarray | None,
) -> np.ndarray:
    steps = [b for b in behaviors if b.layer in ("track", "move")]
    base = sequence(steps, channel, times) if steps else np.zeros(len(times))
    for b in behaviors:
        if b.curve is None or b.layer not in ("curve", "expression"):
            continue
        span = slice(*np.searchsorted(times, [b.start_s, b.end_s], side="left"))
        span = slice(span.start, span.stop + 1)  # the end frame too
        at = times[span]
        if b.layer == "curve":
            shown = b.targets[channel] * b.curve.at(channel, at)
        else:
            shown = b.targets[channel] * b.curve.at(WEIGHT, at)
            if channel in LIP_PARTING and open_lips is not None:
                shown = shown * open_lips[span]
        base[span] = base[span] + shown
    pulses = [b for b in behaviors if b.layer == "add"]
    if not pulses:
        return base
    rise, fall = np.zeros(len(times)), np.zeros(len(times))
    for b in pulses:
        span, envelope = envelopes[id(b)]
        value = b.targets[channel] * envelope
        rise[span] = np.maximum(rise[span], value)
        fall[span] = np.minimum(fall[span], value)
    return base + rise + fall


def _overrides(
    value: np.ndarray, behaviors: list[Behavior], channel: str, envelopes: Envelopes
) -> np.ndarray:
    overrides = sorted((b for b in behaviors if b.layer == "override"), key=lambda b: b.priority)
    if not overrides:
        return value
    value = value.copy()
    for b in overrides:
        span, envelope = envelopes[id(b)]
        value[span] += (b.targets[channel] - value[span]) * envelope
    return value
