"""Crests of an elevation record eta(t): the one crest finder of the project (gauge records,
linear and HOS references, the paddle correction). Local maxima are refined by the parabola
through the sample and its two neighbours."""

from __future__ import annotations

import numpy as np


def _refine(a, b, c):
    """(offset in samples, height) of the vertex of the parabola through (-1, a), (0, b), (1, c)."""
    den = a - 2 * b + c
    off = np.where(den != 0, 0.5 * (a - c) / np.where(den != 0, den, 1.0), 0.0)
    return off, b - 0.25 * (a - c) * off


def crests(t, eta, floor: float = 0.02):
    """(times, heights) of the local maxima of eta above `floor` (NaN reads as dry)."""
    e = np.nan_to_num(np.asarray(eta, float), nan=-1.0)
    k = np.nonzero((e[1:-1] > e[:-2]) & (e[1:-1] >= e[2:]) & (e[1:-1] > floor))[0] + 1
    off, height = _refine(e[k - 1], e[k], e[k + 1])
    return t[k] + off * (t[1] - t[0]), height


def largest_crest(t, eta) -> tuple[float, float]:
    """(height, time) of the record's maximum, refined unless it is an end sample."""
    k = int(np.argmax(eta))
    if 0 < k < len(eta) - 1:
        off, height = _refine(eta[k - 1], eta[k], eta[k + 1])
        return float(height), float(t[k] + off * (t[1] - t[0]))
    return float(eta[k]), float(t[k])
