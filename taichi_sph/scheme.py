"""The delta+ SPH right-hand side (paper eq. 1-4, 11; NUMERICS 2-3), one ti.func per term.

Per RK stage: `equation_of_state` (all fluid), `renormalisation_pass` (L_i, <grad rho>^L,
lambda, normals), then, after the free-surface scan, `right_hand_side` (continuity with density
diffusion, momentum with the TIC pressure gradient, gravity and artificial viscosity; on the last
stage also the shifting sum). Pairs of different phases skip both diffusive terms; wall ghosts are
seen by a fluid particle through the density its own phase's inverse EOS gives their pressure.
"""

import taichi as ti

from . import eos
from . import kernel as K
from .damping import DampingRegions
from .free_surface import smallest_eigenvalue, unit_normal
from .neighbours import CellGrid
from .particles import FLUID, WATER, Particles
from .shifting import shifting_weight, shifting_limit


@ti.func
def continuity(rho_i, u_ji, grad_w, v_j):
    """-rho_i (u_j - u_i) . grad_i W_ij V_j  (eq. 1, first term)."""
    return -rho_i * u_ji.dot(grad_w) * v_j


@ti.func
def density_diffusion(rho_ji, grad_rho_i, grad_rho_j, r_ji, r2, grad_w, v_j):
    """D_ij . grad_i W_ij V_j with D_ij = 2[(rho_j - rho_i) - 1/2(<grad rho>_i + <grad rho>_j).r_ji]
    r_ji/|r_ji|^2  (eq. 2)."""
    d_scalar = 2.0 * (rho_ji - 0.5 * (grad_rho_i + grad_rho_j).dot(r_ji)) / r2
    return d_scalar * r_ji.dot(grad_w) * v_j


@ti.func
def artificial_viscosity(u_ji, r_ji, r2, grad_w, v_j):
    """pi_ij grad_i W_ij V_j, pi_ij = (u_j - u_i).r_ji/|r_ji|^2  (eq. 3)."""
    return u_ji.dot(r_ji) / r2 * grad_w * v_j


@ti.func
def tic_pressure_gradient(p_i, sum_pj_gw, sum_gw, use_difference):
    """<grad p>^TIC (eq. 11) from sum_j p_j grad W V_j and sum_j grad W V_j:
    sum (p_j - p_i) when p_i < 0 and i is not in S_F (use_difference), else sum (p_j + p_i)."""
    res = sum_pj_gw + p_i * sum_gw
    if use_difference:
        res = sum_pj_gw - p_i * sum_gw
    return res


@ti.data_oriented
class DeltaPlusScheme:
    def __init__(self, particles: Particles, grid: CellGrid, params, damping: DampingRegions):
        self.ps, self.grid, self.prm, self.damping = particles, grid, params, damping
        self.acc_max = ti.field(particles.real, shape=())

    @ti.func
    def neighbour_density_volume(self, j, phase_i):
        """rho_j and V_j as seen by a particle of phase_i. A ghost's density comes from the
        inverse EOS of phase_i; its volume is its lattice cell (kept in `mass`): a ghost is a piece
        of wall, and a pressure-dependent volume would make deep walls look thinner than the fluid
        and shifting would drift particles into them."""
        rho_j = self.ps.rho[j]  # a ghost holds water's density (boundary.extrapolate_pressure)
        v_j = self.ps.mass[j]
        if self.ps.kind[j] == FLUID:
            v_j = self.ps.mass[j] / rho_j
        elif phase_i != WATER:
            rho_j = eos.density(self.ps.p[j], self.ps.rho0[phase_i], self.ps.B[phase_i],
                                self.ps.gamma[phase_i])
        return rho_j, v_j

    @ti.kernel
    def equation_of_state(self):
        for i in range(self.ps.n[None]):
            if self.ps.kind[i] == FLUID:
                k = self.ps.phase[i]
                self.ps.p[i] = eos.pressure(self.ps.rho[i], self.ps.rho0[k], self.ps.B[k], self.ps.gamma[k])

    @ti.kernel
    def renormalisation_pass(self):
        """L_i = M_i^-1, <grad rho>^L_i = L_i sum (rho_j - rho_i) grad W V_j (NUMERICS 2),
        lambda_i = min eig M_i and n_i = -L_i sum grad W V_j / |.| (NUMERICS 4)."""
        h, a_d = self.prm.h[None], self.prm.a_d[None]
        for i in range(self.ps.n[None]):
            if self.ps.kind[i] == FLUID:
                xi, rho_i, ph = self.ps.pos[i], self.ps.rho[i], self.ps.phase[i]
                m = ti.Matrix.zero(self.ps.real, self.ps.dim, self.ps.dim)
                sum_gw = ti.Vector.zero(self.ps.real, self.ps.dim)
                sum_drho = ti.Vector.zero(self.ps.real, self.ps.dim)
                n_fluid = 0
                ci = self.grid.cell_coords(xi)
                for ro in range(self.grid.n_outer):
                    for ri in ti.static(range(self.grid.n_inner)):
                        lo, hi = self.grid.row_span(ci, ro, ri)
                        for k in range(lo, hi):
                            j = self.grid.ids[k]
                            if j != i and (self.ps.kind[j] != FLUID or self.ps.phase[j] == ph):
                                r_ji = ti.cast(self.ps.pos[j] - xi, self.ps.real)
                                d2 = r_ji.dot(r_ji)
                                if d2 < 4.0 * h * h:
                                    rho_j, v_j = self.neighbour_density_volume(j, ph)
                                    gw = K.grad_factor(ti.sqrt(d2), h, a_d) * r_ji * v_j
                                    m += r_ji.outer_product(gw)
                                    sum_gw += gw
                                    sum_drho += (rho_j - rho_i) * gw
                                    if self.ps.kind[j] == FLUID:
                                        n_fluid += 1
                lam = smallest_eigenvalue(m)
                # renormalise only where M is well conditioned: in films and drops
                # (lambda <= lambda_surface) M^-1 amplifies noise into <grad rho> and the normals
                l_mat = ti.Matrix.identity(self.ps.real, self.ps.dim)
                if lam > self.prm.lambda_surface[None]:
                    l_mat = m.inverse()
                self.ps.L[i] = l_mat
                self.ps.grad_rho[i] = l_mat @ sum_drho
                self.ps.lam[i] = lam
                self.ps.normal[i] = unit_normal(-(l_mat @ sum_gw))
                self.ps.n_fluid_nb[i] = n_fluid

    @ti.kernel
    def right_hand_side(self, with_shift: ti.i32):
        """d rho/dt and du/dt (eq. 1); with_shift also fills `shift` (eq. 1, last line)."""
        h, a_d, g = self.prm.h[None], self.prm.a_d[None], self.prm.gravity[None]
        delta, alpha, tic = self.prm.delta[None], self.prm.alpha[None], self.prm.tic[None]
        self.acc_max[None] = 0.0
        for i in range(self.ps.n[None]):
            if self.ps.kind[i] == FLUID:
                xi, ui, rho_i, p_i, ph = self.ps.pos[i], self.ps.vel[i], self.ps.rho[i], self.ps.p[i], self.ps.phase[i]
                c0, rho0 = self.ps.c0[ph], self.ps.rho0[ph]
                grad_rho_i = self.ps.grad_rho[i]
                drho_cont = 0.0
                drho_diff = 0.0
                sum_pgw = ti.Vector.zero(self.ps.real, self.ps.dim)
                sum_gw = ti.Vector.zero(self.ps.real, self.ps.dim)
                visc = ti.Vector.zero(self.ps.real, self.ps.dim)
                shift_sum = ti.Vector.zero(self.ps.real, self.ps.dim)
                in_sf = self.ps.fs[i]
                wall_dir = ti.Vector.zero(self.ps.real, self.ps.dim)
                ci = self.grid.cell_coords(xi)
                for ro in range(self.grid.n_outer):
                    for ri in ti.static(range(self.grid.n_inner)):
                        lo, hi = self.grid.row_span(ci, ro, ri)
                        for k in range(lo, hi):
                            j = self.grid.ids[k]
                            if j == i:
                                continue
                            r_ji = ti.cast(self.ps.pos[j] - xi, self.ps.real)
                            d2 = r_ji.dot(r_ji)
                            if d2 >= 4.0 * h * h:
                                continue
                            rho_j, v_j = self.neighbour_density_volume(j, ph)
                            d = ti.sqrt(d2)
                            gw = K.grad_factor(d, h, a_d) * r_ji
                            u_ji = self.ps.vel[j] - ui
                            ghost = self.ps.kind[j] != FLUID
                            same = ghost or self.ps.phase[j] == ph
                            if ghost:
                                wall_dir += gw * v_j
                            drho_cont += continuity(rho_i, u_ji, gw, v_j)
                            sum_pgw += self.ps.p[j] * gw * v_j
                            sum_gw += gw * v_j
                            if same:
                                grad_rho_j = grad_rho_i  # ghosts take <grad rho>_i (NUMERICS 8)
                                if not ghost:
                                    grad_rho_j = self.ps.grad_rho[j]
                                    visc += artificial_viscosity(u_ji, r_ji, d2, gw, v_j)
                                    if self.ps.fs[j] == 1:
                                        in_sf = 1
                                drho_diff += density_diffusion(rho_j - rho_i, grad_rho_i, grad_rho_j,
                                                               r_ji, d2, gw, v_j)
                                if with_shift:
                                    shift_sum += shifting_weight(K.w(d, h, a_d), self.prm) * gw * v_j
                alpha_i, delta_i = self.damping.coefficients(xi, alpha, delta)  # NUMERICS 6
                use_difference = tic == 1 and p_i < 0.0 and in_sf == 0
                grad_p = tic_pressure_gradient(p_i, sum_pgw, sum_gw, use_difference)
                acc = g - grad_p / rho_i + alpha_i * h * c0 * rho0 / rho_i * visc
                self.ps.drho[i] = drho_cont + delta_i * h * c0 * drho_diff
                self.ps.dvel[i] = acc
                ti.atomic_max(self.acc_max[None], acc.norm())
                if with_shift:
                    self.ps.shift[i] = shifting_limit(-self.prm.shift_prefactor[None] * shift_sum,
                                                      in_sf, unit_normal(wall_dir), self.ps.normal[i],
                                                      self.ps.lam[i], self.ps.fs[i], self.prm)
