"""Fixed ghost particles (numerics §8, Adami et al. 2012 with Shepard extrapolation).

Walls are layers of ghost particles. Each wall body moves rigidly with its prescribed
displacement d(t); ghosts take the body's velocity (used in the continuity equation: free slip)
and their pressure is extrapolated from the fluid with the body-acceleration correction. A ghost
reads only the fluid on its own face's side (wall_normal, setup.walls), and it holds tension only
where that face is wetted (numerics §8). With air present every ghost holds two states, one per
phase, each extrapolated from its own phase only (numerics §13): water next to a wall never feels
the air's pressure through the wall, nor air the water's. Faces are impermeable: fluid that has
got behind its nearest ghost's plane is put back on the face (`return_crossed_fluid`).
"""

import numpy as np
import taichi as ti

from taichi_sph.scheme import eos
from taichi_sph.scheme import kernel as K
from taichi_sph.scheme.neighbours import CellGrid
from taichi_sph.scheme.particles import AIR, FLUID, MAX_BODIES, N_PHASES, WALL, WATER, Particles


@ti.data_oriented
class GhostBoundary:
    def __init__(self, particles: Particles, grid: CellGrid, motions: list, params):
        if len(motions) > MAX_BODIES:
            raise ValueError(f"at most {MAX_BODIES} wall bodies")
        self.ps, self.grid, self.motions, self.prm = particles, grid, motions, params
        self.moving = any(not m.is_fixed for m in motions)
        per_phase = ti.types.vector(N_PHASES, particles.real)
        self.ShepardSums = ti.types.struct(
            sw=per_phase,
            sp=per_phase,
            srho=ti.types.matrix(N_PHASES, particles.dim, particles.real),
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
                self.ps.set_position(i, self.ps.pos_init[i] + self.ps.body_disp[b])
                self.ps.vel[i] = self.ps.body_vel[b]

    @ti.func
    def extrapolation_pair(self, f, r_fw, d2, acc: ti.template()):
        """One neighbour's share of the Shepard sums: fluid on the ghost's face side only, and
        the walls' kernel weight on that side (s_walls, the wet test; numerics §8)."""
        side = r_fw.dot(acc.n_w)
        on_side = acc.any_side == 1 or side > 0.0
        wgt = K.w(ti.sqrt(d2), self.prm.h[None], self.prm.a_d[None])
        if self.ps.kind[f] == FLUID and on_side:
            k = self.ps.phase[f]
            acc.sw[k] += wgt
            acc.sp[k] += self.ps.p[f] * wgt
            for a in ti.static(range(self.ps.dim)):
                acc.srho[k, a] += self.ps.rho[f] * (-r_fw[a]) * wgt  # r_wf = r_w - r_f
        if self.ps.kind[f] == WALL:
            if ti.abs(side) < 1e-6 * self.prm.dx[None]:
                acc.s_walls += 0.5 * wgt  # the ghost's own layer: on the plane
            elif side > 0.0:
                acc.s_walls += wgt

    @ti.func
    def phase_state(self, acc: ti.template(), k, g_rel, wet_sum):
        """(p_w, rho_w) of phase k from its Shepard sums; p_w >= 0 where k does not wet the face."""
        pw = 0.0
        if acc.sw[k] > 0.0:
            srho = ti.Vector([acc.srho[k, a] for a in ti.static(range(self.ps.dim))])
            pw = (acc.sp[k] + g_rel.dot(srho)) / acc.sw[k]
            # a face that is not wetted meets a free surface (a contact line): tension
            # there would suck water up the wall; a wetted face keeps it (suction)
            if acc.any_side == 0 and acc.sw[k] < wet_sum:
                pw = ti.max(pw, 0.0)
        # the density phase k sees there (inverse EOS, numerics §8), once per stage rather
        # than once per fluid neighbour
        rho = eos.density(
            pw, self.ps.rho0[k], self.ps.B[k], self.ps.gamma[k], self.prm.eos_floor[None]
        )
        return pw, rho

    @ti.kernel
    def extrapolate_pressure(self):
        """p_w = [sum_f p_f W_wf + (g - a_w) . sum_f rho_f r_wf W_wf] / sum_f W_wf over the fluid
        of one phase on the face side (numerics §8, §13). The face is wetted where that phase
        fills at least wall_wet_fraction of what the walls leave open of that half of the
        support, sum_f W_wf >= wall_wet_fraction (S_half - sum_walls W_wj); elsewhere p_w >= 0."""
        h, g = self.prm.h[None], self.prm.gravity[None]
        wet, s_half = self.prm.wall_wet_fraction[None], self.prm.half_support_sum[None]
        for w in range(self.ps.n[None]):
            if self.ps.kind[w] == WALL:
                n_w = self.ps.wall_normal[w]
                acc = self.ShepardSums(
                    sw=ti.Vector.zero(self.ps.real, N_PHASES),
                    sp=ti.Vector.zero(self.ps.real, N_PHASES),
                    srho=ti.Matrix.zero(self.ps.real, N_PHASES, self.ps.dim),
                    s_walls=0.5 * K.w(0.0, h, self.prm.a_d[None]),  # itself, on the plane
                    n_w=n_w,
                    any_side=ti.cast(n_w.norm_sqr() == 0.0, ti.i32),
                )
                # dry ghosts (no fluid in the surrounding cells: most of a 3D flume's side walls)
                # skip the neighbour loop; they get p = 0 as the loop would give them
                if self.grid.fluid_nearby(self.grid.cell_of(self.ps.anchor_of(w), self.ps.pos[w])):
                    self.grid.around(w, 4.0 * h * h, self.extrapolation_pair, acc)
                g_rel = g - self.ps.body_acc[self.ps.body[w]]
                wet_sum = wet * (s_half - acc.s_walls)
                self.ps.p[w], self.ps.rho[w] = self.phase_state(acc, WATER, g_rel, wet_sum)
                self.ps.p_air[w], self.ps.rho_air[w] = self.phase_state(acc, AIR, g_rel, wet_sum)

    @ti.kernel
    def return_crossed_fluid(self) -> ti.i32:
        """Water more than dx/2 behind its nearest ghost's face (behind that ghost's row, where
        the ghosts mirror it and no pressure pushes it out), and air behind the face at all
        (its gauge pressure is near 0, so the ghosts barely push it), is put back on the face
        and loses its velocity into the wall, relative to the wall (numerics §8). At a convex
        corner ghost the plane is not a face: air is returned only from behind the ghost's
        own plane there. Returns the count."""
        half = 0.5 * self.prm.dx[None]
        count = 0
        for i in range(self.ps.n[None]):
            j = self.ps.nearest_ghost[i]
            if self.ps.kind[i] == FLUID and j >= 0:
                n_w = self.ps.wall_normal[j]
                # signed distance from the face, > 0 on the fluid side
                s = self.ps.separation(i, j).dot(n_w) - self.ps.wall_depth[j]
                margin = half
                if self.ps.phase[i] != WATER:
                    margin = self.ps.wall_depth[j] if self.ps.wall_corner[j] == 1 else 0.0
                if s < -margin and n_w.norm_sqr() > 0.0:
                    self.ps.pos[i] -= ti.cast(s * n_w, self.ps.pos_real)
                    u_n = (self.ps.vel[i] - self.ps.vel[j]).dot(self.ps.wall_normal[j])
                    if u_n < 0.0:
                        self.ps.vel[i] -= u_n * self.ps.wall_normal[j]
                    count += 1
        return count
