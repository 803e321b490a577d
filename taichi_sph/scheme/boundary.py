"""Fixed ghost particles (numerics §8, Adami et al. 2012 with Shepard extrapolation).

Walls are layers of ghost particles. Each wall body moves rigidly with its prescribed
displacement d(t); ghosts take the body's velocity (used in the continuity equation: free slip)
and their pressure is extrapolated from the fluid with the body-acceleration correction. A ghost
reads only the fluid on its own face's side (wall_normal, setup.walls), and it holds tension only
where that face is wetted (numerics §8).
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
            s_walls=particles.real,
            n_w=ti.types.vector(particles.dim, particles.real),
            any_side=ti.i32,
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
        """One neighbour's share of the Shepard sums: fluid on the ghost's face side only, and
        the walls' kernel weight on that side (s_walls, the wet test; numerics §8)."""
        side = r_fw.dot(acc.n_w)
        on_side = acc.any_side == 1 or side > 0.0
        wgt = K.w(ti.sqrt(d2), self.prm.h[None], self.prm.a_d[None])
        if self.ps.kind[f] == FLUID and on_side:
            acc.sw += wgt
            acc.sp += self.ps.p[f] * wgt
            acc.srho += self.ps.rho[f] * (-r_fw) * wgt  # r_wf = r_w - r_f
        if self.ps.kind[f] == WALL:
            if ti.abs(side) < 1e-6 * self.prm.dx[None]:
                acc.s_walls += 0.5 * wgt  # the ghost's own layer: on the plane
            elif side > 0.0:
                acc.s_walls += wgt

    @ti.kernel
    def extrapolate_pressure(self):
        """p_w = [sum_f p_f W_wf + (g - a_w) . sum_f rho_f r_wf W_wf] / sum_f W_wf over the fluid
        on the face side (numerics §8). The face is wetted where the fluid fills at least
        wall_wet_fraction of what the walls leave open of that half of the support,
        sum_f W_wf >= wall_wet_fraction (S_half - sum_walls W_wj); elsewhere p_w >= 0."""
        h, g = self.prm.h[None], self.prm.gravity[None]
        wet, s_half = self.prm.wall_wet_fraction[None], self.prm.half_support_sum[None]
        for w in range(self.ps.n[None]):
            if self.ps.kind[w] == WALL:
                xw = self.ps.pos[w]
                n_w = self.ps.wall_normal[w]
                acc = self.ShepardSums(
                    sw=0.0,
                    sp=0.0,
                    srho=ti.Vector.zero(self.ps.real, self.ps.dim),
                    s_walls=0.5 * K.w(0.0, h, self.prm.a_d[None]),  # itself, on the plane
                    n_w=n_w,
                    any_side=ti.cast(n_w.norm_sqr() == 0.0, ti.i32),
                )
                # dry ghosts (no fluid in the surrounding cells: most of a 3D flume's side walls)
                # skip the neighbour loop; they get p = 0 as the loop would give them
                if self.grid.fluid_nearby(self.grid.cell_coords(xw)):
                    self.grid.for_each_neighbour(w, xw, 4.0 * h * h, self.extrapolation_pair, acc)
                pw = 0.0
                if acc.sw > 0.0:
                    pw = (acc.sp + (g - self.ps.body_acc[self.ps.body[w]]).dot(acc.srho)) / acc.sw
                    # a face that is not wetted meets a free surface (a contact line): tension
                    # there would suck water up the wall; a wetted face keeps it (suction)
                    if acc.any_side == 0 and acc.sw < wet * (s_half - acc.s_walls):
                        pw = ti.max(pw, 0.0)
                self.ps.p[w] = pw
                # the density water sees there (inverse EOS, numerics §8), once per stage rather
                # than once per fluid neighbour
                self.ps.rho[w] = eos.density(
                    pw,
                    self.ps.rho0[WATER],
                    self.ps.B[WATER],
                    self.ps.gamma[WATER],
                    self.prm.eos_floor[None],
                )
