"""Fixed ghost particles (numerics §8, Adami et al. 2012 with Shepard extrapolation).

Walls are layers of ghost particles. Each wall body moves rigidly with its prescribed
displacement d(t); ghosts take the body's velocity (used in the continuity equation: free slip)
and their pressure is extrapolated from the fluid with the body-acceleration correction.
"""

import numpy as np
import taichi as ti

from taichi_sph.scheme import eos
from taichi_sph.scheme import kernel as K
from taichi_sph.scheme.neighbours import CellGrid
from taichi_sph.scheme.particles import FLUID, MAX_BODIES, WALL, WATER, Particles


@ti.data_oriented
class GhostBoundary:
    def __init__(self, particles: Particles, grid: CellGrid, motions: list, params):
        if len(motions) > MAX_BODIES:
            raise ValueError(f"at most {MAX_BODIES} wall bodies")
        self.ps, self.grid, self.motions, self.prm = particles, grid, motions, params
        self.moving = any(not m.is_fixed for m in motions)
        self.ShepardSums = ti.types.struct(
            sw=particles.real,
            sp=particles.real,
            srho=ti.types.vector(particles.dim, particles.real),
        )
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

    @ti.func
    def extrapolation_pair(self, f, r_fw, d2, acc: ti.template()):
        """One fluid neighbour's share of the Shepard sums (numerics §8)."""
        if self.ps.kind[f] == FLUID:
            wgt = K.w(ti.sqrt(d2), self.prm.h[None], self.prm.a_d[None])
            acc.sw += wgt
            acc.sp += self.ps.p[f] * wgt
            acc.srho += self.ps.rho[f] * (-r_fw) * wgt  # r_wf = r_w - r_f

    @ti.kernel
    def extrapolate_pressure(self):
        """p_w = [sum_f p_f W_wf + (g - a_w) . sum_f rho_f r_wf W_wf] / sum_f W_wf  (numerics §8),
        bounded below by min(0, sum_f p_f W_wf / sum_f W_wf)."""
        h, g = self.prm.h[None], self.prm.gravity[None]
        for w in range(self.ps.n[None]):
            if self.ps.kind[w] == WALL:
                xw = self.ps.pos[w]
                acc = self.ShepardSums(
                    sw=0.0, sp=0.0, srho=ti.Vector.zero(self.ps.real, self.ps.dim)
                )
                # dry ghosts (no fluid in the surrounding cells: most of a 3D flume's side walls)
                # skip the neighbour loop; they get p = 0 as the loop would give them
                if self.grid.fluid_nearby(self.grid.cell_coords(xw)):
                    self.grid.for_each_neighbour(w, xw, 4.0 * h * h, self.extrapolation_pair, acc)
                pw = 0.0
                if acc.sw > 0.0:
                    pw = (acc.sp + (g - self.ps.body_acc[self.ps.body[w]]).dot(acc.srho)) / acc.sw
                    # the body-force term alone never pulls a ghost into tension (ghosts above a
                    # free surface would suck the fluid up the wall); fluid in tension still
                    # gives tension on the wall (suction under a deck)
                    pw = ti.max(pw, ti.min(0.0, acc.sp / acc.sw))
                self.ps.p[w] = pw
                # the density water sees there (inverse EOS, numerics §8), once per stage rather
                # than once per fluid neighbour
                self.ps.rho[w] = eos.density(
                    pw, self.ps.rho0[WATER], self.ps.B[WATER], self.ps.gamma[WATER]
                )
