"""Free-surface detection and normals (NUMERICS 4, Marrone et al. 2010).

lambda_i is the smallest eigenvalue of M_i = sum_j r_ji (x) grad_i W_ij V_j (same phase + ghosts);
lambda <= 0.2 is free surface, lambda > 0.75 interior, in between the scan test decides.
Scan test (Marrone 2010): i is free surface unless a neighbour j lies in the cone above it,
  |r_ji| >= sqrt(2) h and |r_j - T| < h,  or  |r_ji| < sqrt(2) h and |n.r_jT| + |tau.r_jT| < h,
with T = r_i + h n_i; in 3D |tau.r_jT| is the length of r_jT's part normal to n. (NUMERICS.md
writes r_ji in the second test; Marrone's paper uses r_jT, as here: with r_ji any close neighbour
in any direction would veto the free surface.)
"""

import taichi as ti

from .neighbours import CellGrid
from .particles import FLUID, Particles


@ti.func
def smallest_eigenvalue(m: ti.template()):
    """Smallest eigenvalue of the symmetric matrix M (closed form in 2D)."""
    res = 0.0
    if ti.static(m.n == 2):
        a, b, d = m[0, 0], 0.5 * (m[0, 1] + m[1, 0]), m[1, 1]
        res = 0.5 * (a + d) - ti.sqrt(0.25 * (a - d) * (a - d) + b * b)
    else:
        ev, _ = ti.sym_eig(0.5 * (m + m.transpose()))
        res = ti.min(ev[0], ev[1], ev[2])
    return res


@ti.func
def unit_normal(nu):
    """n = nu / |nu|, zero when nu vanishes (fully surrounded particle)."""
    norm = nu.norm()
    res = nu * 0.0
    if norm > 1e-12:
        res = nu / norm
    return res


@ti.data_oriented
class FreeSurface:
    def __init__(self, particles: Particles, grid: CellGrid, params):
        self.ps, self.grid, self.prm = particles, grid, params

    @ti.kernel
    def scan(self):
        """Set fs: 1 on the free surface, 0 inside (uses lam and normal of this stage)."""
        h = self.prm.h[None]
        lam_s, lam_i = self.prm.lambda_surface[None], self.prm.lambda_interior[None]
        for i in range(self.ps.n[None]):
            if self.ps.kind[i] == FLUID:
                lam = self.ps.lam[i]
                fs = 0
                if lam <= lam_s:
                    fs = 1
                elif lam <= lam_i:
                    fs = 1
                    n = self.ps.normal[i]
                    tau = ti.Vector.zero(self.ps.real, self.ps.dim)
                    tau[0], tau[1] = -n[1], n[0]
                    xi = self.ps.pos[i]
                    target = xi + ti.cast(h * n, ti.f64)
                    ci = self.grid.cell_coords(xi)
                    for ro in range(self.grid.n_outer):
                        for ri in ti.static(range(self.grid.n_inner)):
                            lo, hi = self.grid.row_span(ci, ro, ri)
                            for k in range(lo, hi):
                                j = self.grid.ids[k]
                                same = self.ps.kind[j] != FLUID or self.ps.phase[j] == self.ps.phase[i]
                                if j != i and same:
                                    r_ji = ti.cast(self.ps.pos[j] - xi, self.ps.real)
                                    r_jt = ti.cast(self.ps.pos[j] - target, self.ps.real)
                                    d = r_ji.norm()
                                    if d < 2.0 * h:
                                        if d >= ti.sqrt(2.0) * h:
                                            if r_jt.norm() < h:
                                                fs = 0
                                        elif ti.static(self.ps.dim == 2):
                                            if ti.abs(n.dot(r_jt)) + ti.abs(tau.dot(r_jt)) < h:
                                                fs = 0
                                        else:  # the same test about the axis n in 3D
                                            nt = n.dot(r_jt)
                                            if ti.abs(nt) + (r_jt - nt * n).norm() < h:
                                                fs = 0
                self.ps.fs[i] = fs
