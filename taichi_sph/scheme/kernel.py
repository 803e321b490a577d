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


def _support_lattice(dim: int, dx: float, h: float):
    """Offsets of the dx lattice points around a particle out to its support 2h (and a little
    beyond: W vanishes there)."""
    import numpy as np

    k = np.arange(-int(2 * h / dx) - 1, int(2 * h / dx) + 2) * dx
    return np.stack(np.meshgrid(*[k] * dim, indexing="ij"), -1).reshape(-1, dim)


def half_support_sum(dim: int, dx: float, h: float) -> float:
    """sum_j W(r_j) over the dx lattice points on one side of a lattice plane through the
    origin, those on the plane (the origin too) at half weight: a fully filled half of a
    support (numerics §8, the ghosts' wet test)."""
    import numpy as np

    pts = _support_lattice(dim, dx, h)
    wgt = w_numpy(np.linalg.norm(pts, axis=1), h, dim)
    z = pts[:, -1]
    return float(wgt[z > 1e-9 * dx].sum() + 0.5 * wgt[np.abs(z) <= 1e-9 * dx].sum())


def support_count(dim: int, dx: float, h: float) -> int:
    """Neighbours of a particle with a full support on the dx lattice (the origin excluded)."""
    import numpy as np

    r = np.linalg.norm(_support_lattice(dim, dx, h), axis=1)
    return int(np.count_nonzero((r > 0) & (r < 2 * h - 1e-9 * dx)))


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
