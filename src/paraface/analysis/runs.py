"""Stretches of consecutive True frames, the unit pauses, segments and jumps are made of."""

from __future__ import annotations

import itertools

import numpy as np


def true_runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """``(start, stop)`` index pairs, ``stop`` exclusive, of each run of True in ``mask``.

    >>> true_runs(np.array([0, 1, 1, 0, 1], dtype=bool))
    [(1, 3), (4, 5)]
    """
    padded = np.concatenate(([False], np.asarray(mask, dtype=bool), [False]))
    edges = np.flatnonzero(padded[1:] != padded[:-1])
    return [(int(a), int(b)) for a, b in zip(edges[::2], edges[1::2], strict=True)]


def equal_runs(values: np.ndarray) -> list[tuple[int, int]]:
    """``(start, stop)`` index pairs, ``stop`` exclusive, of each run of equal values.

    >>> equal_runs(np.array([2, 2, 3, 3, 3, 5]))
    [(0, 2), (2, 5), (5, 6)]
    """
    values = np.asarray(values)
    if values.size == 0:
        return []
    cuts = np.flatnonzero(values[1:] != values[:-1]) + 1
    bounds = [0, *cuts.tolist(), values.size]
    return [(int(a), int(b)) for a, b in itertools.pairwise(bounds)]
