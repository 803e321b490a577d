"""Wendland C2 kernel (numerics §1): W(q) = a_d (1 - q/2)^4 (2q + 1), q = r/h, support 2h."""

import math

import taichi as ti


def normalisation(dim: int, h: float) -> float:
    """a_d: 7/(4 pi h^2) in 2D, 21/(16 pi h^3) in 3D."""
    return 7.0 / (4.0 * math.pi * h * h) if dim == 2 else 21.0 / (16.0 * math.pi * h**3)


def w_numpy(r, h: float, dim: int):
    """Host-side W(r) for set-up, probes' checks and tests."""
    import numpy as np

    q = np.minimum(np.asarray(r, dtype=float) / h, 2.0)
    return normalisation(dim, h) * (1.0 - 0.5 * q) ** 4 * (2.0 * q + 1.0)


@ti.func
def w(r, h, a_d):
    """W at distance r (numerics §1)."""
    q = r / h
    res = 0.0
    if q < 2.0:
        t = 1.0 - 0.5 * q
        res = a_d * t * t * t * t * (2.0 * q + 1.0)
    return res


@ti.func
def grad_factor(r, h, a_d):
    """F with grad_i W_ij = F r_ji (F >= 0: the gradient points from i toward j)."""
    q = r / h
    res = 0.0
    if q < 2.0:
        t = 1.0 - 0.5 * q
        res = 5.0 * a_d * t * t * t / (h * h)
    return res
