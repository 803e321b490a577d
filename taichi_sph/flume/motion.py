"""Prescribed rigid motions of wall bodies: displacement, velocity and acceleration at time t.

Plain numpy. Any object with `state(t) -> (d, v, a)` and `is_fixed` can drive a body; the wave
maker's paddle motions implement the same interface.
"""

from __future__ import annotations

import math

import numpy as np


class Fixed:
    is_fixed = True

    def __init__(self, dim: int):
        self._zero = np.zeros(dim)
        self.extent = self._zero  # largest |displacement| per axis

    def state(self, t: float):
        return self._zero, self._zero, self._zero


class Sine:
    """d(t) = r(t) A sin(2 pi t / T + phi) - A sin(phi), with a smooth C2 ramp r over `ramp` s
    (so the body starts at rest at d = 0)."""

    is_fixed = False

    def __init__(self, amplitude, period: float, phase: float = 0.0, ramp: float = 0.0):
        self.A = np.asarray(amplitude, dtype=float)
        self.w = 2.0 * math.pi / period
        self.phi = phase
        self.ramp = ramp
        self.extent = 2.0 * np.abs(self.A)

    def _ramp(self, t: float):
        if self.ramp <= 0.0 or t >= self.ramp:
            return 1.0, 0.0, 0.0
        if t <= 0.0:
            return 0.0, 0.0, 0.0
        s = t / self.ramp  # quintic smoothstep: r, r', r'' continuous at both ends
        r = s**3 * (10 - 15 * s + 6 * s * s)
        dr = 30 * s * s * (1 - s) ** 2 / self.ramp
        ddr = 60 * s * (1 - s) * (1 - 2 * s) / self.ramp**2
        return r, dr, ddr

    def state(self, t: float):
        r, dr, ddr = self._ramp(t)
        arg = self.w * t + self.phi
        s, c = math.sin(arg), math.cos(arg)
        f, df, ddf = s, self.w * c, -(self.w**2) * s
        d = self.A * (r * f - (0.0 if self.ramp > 0 else math.sin(self.phi)))
        v = self.A * (dr * f + r * df)
        a = self.A * (ddr * f + 2 * dr * df + r * ddf)
        return d, v, a


class Paddle:
    """A piston driven along x by a wave-maker signal (taichi_sph.wavemaker)."""

    is_fixed = False

    def __init__(self, signal, dim: int, end_time: float):
        self.signal = signal
        self.extent = np.zeros(dim)
        # a record's whole stroke, so that the domain (and the grid) is the same for every end
        # time and a branch or resume to another end time stays bit-identical
        self.extent[0] = signal.stroke(end_time if math.isinf(signal.t_end) else signal.t_end)
        self._e = np.eye(dim)[0]

    def state(self, t: float):
        x, u, a = self.signal.state(t)
        return x * self._e, u * self._e, a * self._e


def from_config(block: dict, dim: int, paddle=None, end_time: float = 0.0):
    """Motion of one wall body; `paddle` is the case's wave-maker signal (type wavemaker)."""
    kind = block["type"]
    if kind == "fixed":
        return Fixed(dim)
    if kind == "sine":
        return Sine(block["amplitude"], block["period"], block["phase"], block["ramp"])
    if kind == "wavemaker":
        return Paddle(paddle, dim, end_time)
    raise ValueError(f"unknown motion type {kind!r}")
