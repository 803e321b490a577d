"""Free-surface detection and normals (numerics §4, Marrone et al. 2010).

lambda_i is the smallest eigenvalue of M_i = sum_j r_ji (x) grad_i W_ij V_j (same phase + ghosts);
lambda <= 0.2 is free surface, lambda > 0.75 interior, in between the scan test decides.
Scan test (Marrone 2010): i is free surface unless a neighbour j lies in the cone above it,
  |r_ji| >= sqrt(2) h and |r_j - T| < h,  or  |r_ji| < sqrt(2) h and |n.r_jT| + |tau.r_jT| < h,
with T = r_i + h n_i; in 3D |tau.r_jT| is the length of r_jT's part normal to n. (docs/numerics.md
§4 says why: Marrone's paper uses r_jT in the second test, as here: with r_ji any close neighbour
in any direction would veto the free surface.)
"""

import taichi as ti

from taichi_sph.scheme.neighbours import CellGrid
from taichi_sph.scheme.particles import FLUID, OTHER_PHASE, Particles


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
        vec = ti.types.vector(particles.dim, particles.real)
        self.ScanState = ti.types.struct(fs=ti.i32, phase=ti.i32, n=vec, tau=vec)

    @ti.func
    def scan_pair(self, j, r_ji, d2, acc: ti.template()):
        """Marrone's cone test for one neighbour of the own phase or a ghost (numerics §4)."""
        h = self.prm.h[None]
        if self.ps.pair_kind(acc.phase, j) != OTHER_PHASE:
            r_jt = r_ji - h * acc.n  # from the target point r_i + h n
            d = ti.sqrt(d2)
            n = acc.n
            if d >= ti.sqrt(2.0) * h:
                if r_jt.norm() < h:
                    acc.fs = 0
            elif ti.static(self.ps.dim == 2):
                if ti.abs(n.dot(r_jt)) + ti.abs(acc.tau.dot(r_jt)) < h:
                    acc.fs = 0
            else:  # the same test about the axis n in 3D
                nt = n.dot(r_jt)
                if ti.abs(nt) + (r_jt - nt * n).norm() < h:
                    acc.fs = 0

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
                    n = self.ps.normal[i]
                    tau = ti.Vector.zero(self.ps.real, self.ps.dim)
                    tau[0], tau[1] = -n[1], n[0]
                    acc = self.ScanState(fs=1, phase=self.ps.phase[i], n=n, tau=tau)
                    self.grid.around(i, 4.0 * h * h, self.scan_pair, acc)
                    fs = acc.fs
                self.ps.fs[i] = fs
