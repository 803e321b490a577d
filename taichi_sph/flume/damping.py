"""Damping regions (numerics §6): rectangles that raise alpha (and optionally delta).

One mechanism for the downstream wave absorber (length 2 lambda, alpha = 0.6, paper 2.3) and the
sponge layer under the deck. Inside a region a particle uses
    alpha_i = alpha + s (alpha_r - alpha),  delta_i = delta + s (delta_r - delta),
with s = 1, or, with a ramp, a smoothstep of the distance from the edge the ramp starts at over
`ramp_length` (a sudden jump of alpha reflects waves). Overlapping regions take the largest.
A region may give a kinematic viscosity `nu` [m^2/s] instead of alpha: the artificial viscosity
is nu = alpha h c0 / (2 (d + 2)) (numerics §2), so a fixed alpha damps half as much at twice the
resolution, while a fixed nu absorbs the same waves at every resolution.
"""

import numpy as np
import taichi as ti

RAMPS = {"none": (-1, 1.0), "+x": (0, 1.0), "-x": (0, -1.0), "+y": (1, 1.0), "-y": (1, -1.0)}


def kinematic_viscosity(alpha: float, h: float, c0: float, dim: int) -> float:
    """nu = alpha h c0 / (2 (d + 2)) of the artificial viscosity term (numerics §2)."""
    return alpha * h * c0 / (2.0 * (dim + 2))


def region_alpha(region: dict, dim: int, h: float, c0: float) -> float:
    """The region's alpha: its `alpha`, or the alpha that gives its `nu` (water's c0)."""
    if region.get("nu") is None:
        return region["alpha"]
    return region["nu"] / kinematic_viscosity(1.0, h, c0, dim)


@ti.data_oriented
class DampingRegions:
    def __init__(self, dim: int, real, regions: list[dict], alpha: float, delta: float):
        """regions: the case's absorbers with `alpha` resolved (Case.absorbers)."""
        self.dim, self.count = dim, len(regions)
        n = max(1, self.count)
        self.lo = ti.Vector.field(dim, ti.f64, n)
        self.hi = ti.Vector.field(dim, ti.f64, n)
        self.coef = ti.Vector.field(4, real, n)  # alpha_r, delta_r, ramp sign, ramp length
        self.axis = ti.field(ti.i32, n)
        if not self.count:
            return
        lo = np.array([r["box"][:dim] for r in regions], float)
        hi = np.array([r["box"][dim:] for r in regions], float)
        coef, axis = np.zeros((self.count, 4)), np.zeros(self.count, np.int32)
        for k, r in enumerate(regions):
            ax, sign = RAMPS[r["ramp"]]
            length = r["ramp_length"] or (hi[k, ax] - lo[k, ax] if ax >= 0 else 0.0)
            coef[k] = (r["alpha"], delta if r["delta"] is None else r["delta"], sign, length)
            axis[k] = ax
        self.lo.from_numpy(lo)
        self.hi.from_numpy(hi)
        self.coef.from_numpy(coef.astype(np.float64 if real == ti.f64 else np.float32))
        self.axis.from_numpy(axis)

    @ti.func
    def coefficients(self, x, alpha, delta):
        """(alpha_i, delta_i) at position x given the scheme's alpha and delta."""
        a_i, d_i = alpha, delta
        for k in ti.static(range(self.count)):
            lo, hi = self.lo[k], self.hi[k]
            inside = True
            for d in ti.static(range(self.dim)):
                if x[d] < lo[d] or x[d] > hi[d]:
                    inside = False
            if inside:
                c = self.coef[k]
                s = 1.0
                ax = self.axis[k]
                if ax >= 0 and c[3] > 0:
                    start = lo[ax] if c[2] > 0 else hi[ax]
                    q = ti.min(ti.abs(x[ax] - start) / c[3], 1.0)
                    s = q * q * (3.0 - 2.0 * q)
                a_i = ti.max(a_i, alpha + s * (c[0] - alpha))
                d_i = ti.max(d_i, delta + s * (c[1] - delta))
        return a_i, d_i
