"""``<stem>.animation.json`` in the ``paraface.animation/1`` schema (docs/formats.md)."""

from __future__ import annotations

from typing import Any

import numpy as np
import orjson

from paraface.analysis.serialize import rounded, rounded_array
from paraface.behavior.model import Schedule
from paraface.synthesis.model import Animation

FORMAT = "paraface.animation/1"


def behaviors_to_dicts(schedule: Schedule) -> list[dict[str, Any]]:
    """Every behaviour as a dict; the numbers of all of them rounded in one vectorised pass
    (an hour holds tens of thousands of visemes). A viseme lists only its non-zero targets."""
    targets = [
        [(c, v) for c, v in b.targets.items() if v != 0.0 or b.kind != "viseme"] for b in schedule
    ]
    times = np.array(
        [(b.start_s, b.stroke_s, b.relax_s, b.end_s, b.amplitude, b.gain) for b in schedule],
        dtype=float,
    ).reshape(-1, 6)
    values = iter(rounded_array(np.array([v for pairs in targets for _, v in pairs]), 4))
    out = []
    for b, row, pairs in zip(schedule, rounded_array(times, 4), targets, strict=True):
        out.append(
            {
                "kind": b.kind,
                "start_s": row[0],
                "stroke_s": row[1],
                "relax_s": row[2],
                "end_s": row[3],
                "amplitude": row[4],
                "cause": b.cause,
                "channels": {c: next(values) for c, _ in pairs},
                "layer": b.layer,
                "priority": b.priority,
                "loudness_gain": row[5],
            }
        )
    return out


def animation_to_dict(
    animation: Animation, schedule: Schedule, *, seed: int, profile: str
) -> dict[str, Any]:
    return {
        "format": FORMAT,
        "fps": int(animation.fps) if float(animation.fps).is_integer() else animation.fps,
        "duration_s": rounded(animation.duration_s, 6),
        "seed": seed,
        "profile": profile,
        "units": animation.units,
        # arrays go to orjson as they are: converting to lists first costs more than writing
        "channels": {c: np.round(v, 4) + 0.0 for c, v in animation.channels.items()},
        "behaviors": behaviors_to_dicts(schedule),
    }


def animation_to_json(animation: Animation, schedule: Schedule, *, seed: int, profile: str) -> str:
    data = animation_to_dict(animation, schedule, seed=seed, profile=profile)
    return orjson.dumps(data, option=orjson.OPT_SERIALIZE_NUMPY).decode("utf-8") + "\n"
