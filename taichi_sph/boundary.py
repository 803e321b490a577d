"""Fixed ghost particles (NUMERICS 8, Adami et al. 2012 with Shepard extrapolation).

Walls are layers of ghost particles. Each wall body moves rigidly with its prescribed
displacement d(t); ghosts take the body's velocity (used in the continuity equation: free slip)
and their pressure is extrapolated from the fluid with the body-acceleration correction.
"""

import numpy as np
import taichi as ti

from . import eos
from . import kernel as K
from .neighbours import CellGrid
from .particles import FLUID, MAX_BODIES, WALL, WATER, Particles


@ti.data_oriented
class GhostBoundary:
    def __init__(self, particles: Particles, grid: CellGrid, motions: list, params):
        if len(motions) > MAX_BODIES:
            raise ValueError(f"at most {MAX_BODIES} wall bodies")
        self.ps, self.grid, self.motions, self.prm = particles, grid, motions, params
        self.moving = any(not m.is_fixed for m in motions)
        self._placed = False

    def set_time(self, t: float) -> None:
        """Place every body at time t: displacement, velocity and acceleration per body."""
        if not self.motions or (self._placed and not self.moving):
            return  # fixed walls: placed once, no host-to-device copy per stage
        self._placed = True
        dim = self.ps.dim
        disp = np.zeros((MAX_BODIES, dim))
        vel = np.zeros((MAX_BODIES, dim))
        acc = np.zeros((MAX_BODIES, dim))
        for b, m in enumerate(self.motions):
            disp[b], vel[b], acc[b] = m.state(t)
        self.ps.body_disp.from_numpy(disp)
        self.ps.body_vel.from_numpy(vel.astype(self.ps.np_real))
        self.ps.body_acc.from_numpy(acc.astype(self.ps.np_real))
        self._move_ghosts()

    @ti.kernel
    def _move_ghosts(self):
        for i in range(self.ps.n[None]):
            if self.ps.kind[i] == WALL:
                b = self.ps.body[i]
                self.ps.pos[i] = self.ps.pos_init[i] + self.ps.body_disp[b]
                self.ps.vel[i] = self.ps.body_vel[b]

    @ti.kernel
    def extrapolate_pressure(self):
        """p_w = [sum_f p_f W_wf + (g - a_w) . sum_f rho_f r_wf W_wf] / sum_f W_wf  (NUMERICS 8),
        bounded below by min(0, sum_f p_f W_wf / sum_f W_wf)."""
        h, a_d, g = self.prm.h[None], self.prm.a_d[None], self.prm.gravity[None]
        two_h2 = 4.0 * h * h
        for w in range(self.ps.n[None]):
            if self.ps.kind[w] == WALL:
                xw = self.ps.pos[w]
                cw = self.grid.cell_coords(xw)
                sw = 0.0
                sp = 0.0
                srho = ti.Vector.zero(self.ps.real, self.ps.dim)
                # dry ghosts (no fluid in the surrounding cells: most of a 3D flume's side walls)
                # skip the neighbour loop; they get p = 0 as the loop would give them
                n_outer = self.grid.n_outer if self.grid.fluid_nearby(cw) else 0
                for ro in range(n_outer):
                    for ri in ti.static(range(self.grid.n_inner)):
                        lo, hi = self.grid.row_span(cw, ro, ri)
                        for k in range(lo, hi):
                            f = self.grid.ids[k]
                            if self.ps.kind[f] == FLUID:
                                r_wf = ti.cast(xw - self.ps.pos[f], self.ps.real)
                                d2 = r_wf.dot(r_wf)
                                if d2 < two_h2:
                                    wgt = K.w(ti.sqrt(d2), h, a_d)
                                    sw += wgt
                                    sp += self.ps.p[f] * wgt
                                    srho += self.ps.rho[f] * r_wf * wgt
                pw = 0.0
                if sw > 0.0:
                    pw = (sp + (g - self.ps.body_acc[self.ps.body[w]]).dot(srho)) / sw
                    # the body-force term alone never pulls a ghost into tension (ghosts above a
                    # free surface would suck the fluid up the wall); fluid in tension still
                    # gives tension on the wall (suction under a deck)
                    pw = ti.max(pw, ti.min(0.0, sp / sw))
                self.ps.p[w] = pw
                # the density water sees there (inverse EOS, NUMERICS 8), once per stage rather
                # than once per fluid neighbour
                self.ps.rho[w] = eos.density(pw, self.ps.rho0[WATER], self.ps.B[WATER],
                                             self.ps.gamma[WATER])
