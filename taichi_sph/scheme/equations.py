"""The delta+ SPH right-hand side (paper eq. 1-4, 11; numerics §2-3), one ti.func per term.

Per RK stage: `equation_of_state` (all fluid), `renormalisation_pass` (L_i, <grad rho>^L,
lambda, normals), then, after the free-surface scan, `right_hand_side` (continuity with density
diffusion, momentum with the TIC pressure gradient, gravity and artificial viscosity; on the last
stage also the shifting sum). Pairs of different phases skip both diffusive terms; wall ghosts are
seen by a fluid particle through the density its own phase's inverse EOS gives their pressure.
"""

import taichi as ti

from taichi_sph.flume.damping import DampingRegions
from taichi_sph.scheme import eos
from taichi_sph.scheme import kernel as K
from taichi_sph.scheme.free_surface import smallest_eigenvalue, unit_normal
from taichi_sph.scheme.neighbours import CellGrid
from taichi_sph.scheme.particles import FLUID, GHOST, OTHER_PHASE, SAME_PHASE, WATER, Particles
from taichi_sph.scheme.shifting import shifting_limit, shifting_weight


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


@ti.func
def in_surface_band(band_sf, fs_i, in_sf):
    """Whether the free-surface rules act on i (numerics §8, scheme.surface_band): i in S_F
    (band_sf = 1, s_f) or i on the free surface (band_sf = 0, surface)."""
    return ti.select(band_sf == 1, in_sf, fs_i)


@ti.func
def got_into_wall(d2, dx):
    """Whether a ghost whose plane is behind i, d2 = |r_ij|^2 away, is a near one (i got into
    that wall, numerics §8) and not a thin body's far face: within 1.5 dx."""
    return d2 < (1.5 * dx) ** 2


@ti.func
def walls_do_not_pull(near_surface, phase, in_wall):
    """numerics §8: no wall pulls water in the free-surface band, nor fluid that got into a wall
    (within 1.5 dx behind a ghost's plane): their wall pairs take max(p, 0) of both pressures."""
    return (near_surface == 1 and phase == WATER) or in_wall == 1


@ti.func
def interface_pressure(p_i, rho_i, p_j, rho_j):
    """p_ij = (rho_j p_i + rho_i p_j) / (rho_i + rho_j), the density-weighted pair pressure of
    Hu & Adams (2006) for a pair of different phases (numerics §13): it is the light phase's
    pressure, so air does not feel the water's hydrostatic gradient through the kernel."""
    return (rho_j * p_i + rho_i * p_j) / (rho_i + rho_j)


@ti.func
def interface_acoustic_dissipation(z_i, z_j, u_ji, r_ji, d):
    """Z_i Z_j / (Z_i + Z_j) (u_i - u_j).(r_j - r_i)/|r|, Z = rho c: the pressure the linear
    acoustic Riemann solution adds between two media closing at that speed, negative when they
    part (numerics §13). It damps the air's motion against the water next to it."""
    return z_i * z_j / (z_i + z_j) * (-u_ji.dot(r_ji) / d)


@ti.data_oriented
class DeltaPlusScheme:
    def __init__(self, particles: Particles, grid: CellGrid, params, damping: DampingRegions):
        self.ps, self.grid, self.prm, self.damping = particles, grid, params, damping
        self.acc_max = ti.field(particles.real, shape=())
        real, dim = particles.real, particles.dim
        vec, mat = ti.types.vector(dim, real), ti.types.matrix(dim, dim, real)
        # what each pass accumulates over a particle's neighbours, with the particle's own state
        self.RenormalisationSums = ti.types.struct(
            m=mat, sum_gw=vec, sum_drho=vec, n_fluid=ti.i32, rho_i=real, phase=ti.i32
        )
        self.RightHandSideSums = ti.types.struct(
            phase=ti.i32,
            rho_i=real,
            p_i=real,
            u_i=vec,
            grad_rho_i=vec,
            with_shift=ti.i32,
            in_sf=ti.i32,
            interface=ti.i32,
            drho_cont=real,
            drho_diff=real,
            sum_pgw=vec,
            sum_gw=vec,
            tension_pgw=vec,
            wall_tension=vec,
            in_wall=ti.i32,
            isolated=ti.i32,
            visc=vec,
            shift_sum=vec,
            wall_dir=vec,
            held=ti.i32,
            near_d2=real,
            near_j=ti.i32,
            lone_pgw=vec,
            lone_gw=vec,
            other_pw=real,
            other_w=real,
        )

    @ti.func
    def neighbour_density_volume(self, j, phase_i):
        """rho_j and V_j as seen by a particle of phase_i. A ghost's density is its phase_i
        state's (boundary.extrapolate_pressure: the inverse EOS of phase_i); its volume is its
        lattice cell (kept in `mass`): a ghost is a piece of wall, and a pressure-dependent volume
        would make deep walls look thinner than the fluid and shifting would drift particles
        into them."""
        rho_j = self.ps.rho[j]
        v_j = self.ps.mass[j]
        if self.ps.kind[j] == FLUID:
            v_j = self.ps.mass[j] / rho_j
        else:
            _, rho_j = self.ps.ghost_state(j, phase_i)
        return rho_j, v_j

    @ti.kernel
    def equation_of_state(self):
        for i in range(self.ps.n[None]):
            if self.ps.kind[i] == FLUID:
                k = self.ps.phase[i]
                self.ps.p[i] = eos.pressure(
                    self.ps.rho[i], self.ps.rho0[k], self.ps.B[k], self.ps.gamma[k]
                )

    @ti.kernel
    def release_surface_tension(self):
        """rho_i = max(rho_i, rho0) for water at a free surface after the step (numerics §8): on
        the surface itself, and in S_F unless a wetted wall holds it in tension (suction); not at
        the interface with air, whose pressure the water must follow. With isolated_pairs: both,
        also an isolated particle of either phase: a droplet, or stray air (numerics §13)."""
        for i in range(self.ps.n[None]):
            if self.ps.kind[i] == FLUID and self.ps.tension_free[i] == 1:
                k = self.ps.phase[i]
                rho_min = self.ps.rho0[k]
                if self.ps.tension_floor[i] < 0.0:
                    floor = self.ps.tension_floor[i]
                    rho_min = eos.density(
                        floor, self.ps.rho0[k], self.ps.B[k], self.ps.gamma[k],
                        self.prm.eos_floor[None],
                    )  # fmt: skip
                self.ps.rho[i] = ti.max(self.ps.rho[i], rho_min)

    @ti.func
    def renormalisation_pair(self, j, r_ji, d2, acc: ti.template()):
        """M_i, sum grad W V_j and sum (rho_j - rho_i) grad W V_j over the own phase and ghosts
        (numerics §2, §4)."""
        kind = self.ps.pair_kind(acc.phase, j)
        if kind != OTHER_PHASE:
            rho_j, v_j = self.neighbour_density_volume(j, acc.phase)
            if kind == GHOST and self.ps.behind(j, r_ji):
                rho_j = acc.rho_i  # the ghost mirrors the particle (numerics §8)
            gw = K.grad_factor(ti.sqrt(d2), self.prm.h[None], self.prm.a_d[None]) * r_ji * v_j
            acc.m += r_ji.outer_product(gw)
            acc.sum_gw += gw
            acc.sum_drho += (rho_j - acc.rho_i) * gw
            if kind == SAME_PHASE:
                acc.n_fluid += 1

    @ti.kernel
    def renormalisation_pass(self):
        """L_i = M_i^-1, <grad rho>^L_i = L_i sum (rho_j - rho_i) grad W V_j (numerics §2),
        lambda_i = min eig M_i and n_i = -L_i sum grad W V_j / |.| (numerics §4)."""
        h = self.prm.h[None]
        for i in range(self.ps.n[None]):
            if self.ps.kind[i] == FLUID:
                acc = self.RenormalisationSums(
                    m=ti.Matrix.zero(self.ps.real, self.ps.dim, self.ps.dim),
                    sum_gw=ti.Vector.zero(self.ps.real, self.ps.dim),
                    sum_drho=ti.Vector.zero(self.ps.real, self.ps.dim),
                    n_fluid=0,
                    rho_i=self.ps.rho[i],
                    phase=self.ps.phase[i],
                )
                self.grid.around(i, 4.0 * h * h, self.renormalisation_pair, acc)
                lam = smallest_eigenvalue(acc.m)
                # renormalise only where M is well conditioned: in films and drops
                # (lambda <= lambda_surface) M^-1 amplifies noise into <grad rho> and the normals
                l_mat = ti.Matrix.identity(self.ps.real, self.ps.dim)
                if lam > self.prm.lambda_surface[None]:
                    l_mat = acc.m.inverse()
                self.ps.L[i] = l_mat
                self.ps.grad_rho[i] = l_mat @ acc.sum_drho
                self.ps.lam[i] = lam
                self.ps.normal[i] = unit_normal(-(l_mat @ acc.sum_gw))
                self.ps.n_fluid_nb[i] = acc.n_fluid

    @ti.func
    def right_hand_side_pair(self, j, r_ji, d2, acc: ti.template()):
        """One neighbour's share of eq. 1: continuity and the pressure sums from every neighbour;
        density diffusion, shifting (and, fluid only, viscosity and S_F) within the own phase
        and with ghosts (numerics §2, §3, §5)."""
        h, a_d = self.prm.h[None], self.prm.a_d[None]
        kind = self.ps.pair_kind(acc.phase, j)
        rho_j, v_j = self.neighbour_density_volume(j, acc.phase)
        d = ti.sqrt(d2)
        gw = K.grad_factor(d, h, a_d) * r_ji
        u_ji = self.ps.vel[j] - acc.u_i
        p_j = self.ps.p[j]
        if kind == OTHER_PHASE:
            acc.interface = 1
            w = K.w(d, h, a_d)  # the other phase's pressure beside i (numerics §13)
            acc.other_pw += p_j * w
            acc.other_w += w
            if self.prm.interface_weighted[None] == 1:  # p_i + p_j -> 2 p_ij (numerics §13)
                p_j = 2.0 * interface_pressure(acc.p_i, acc.rho_i, p_j, rho_j) - acc.p_i
            k = self.prm.interface_dissipation[None]
            if k > 0.0 and d > 0.0:  # p_ij += k D_ij on both sides of the pair (numerics §13)
                z_i = acc.rho_i * self.ps.c0[acc.phase]
                z_j = rho_j * self.ps.c0[self.ps.phase[j]]
                p_j += 2.0 * k * interface_acoustic_dissipation(z_i, z_j, u_ji, r_ji, d)
        if kind == GHOST:
            p_j, _ = self.ps.ghost_state(j, acc.phase)
            acc.wall_dir += gw * v_j
            if d2 < acc.near_d2:
                acc.near_d2, acc.near_j = d2, j
            if self.ps.behind(j, r_ji):
                # the ghost's state is for the other side: it mirrors i (numerics §8)
                p_j, rho_j = acc.p_i, acc.rho_i
                if got_into_wall(d2, self.prm.dx[None]):
                    acc.in_wall = 1
        if kind != GHOST and self.ps.n_fluid_nb[j] < self.prm.isolated_count[None]:
            # j is isolated: the pair may take max(p, 0) on i's side too (numerics §8)
            acc.lone_pgw += ti.min(p_j, 0.0) * gw * v_j
            acc.lone_gw += gw * v_j
        acc.drho_cont += continuity(acc.rho_i, u_ji, gw, v_j)
        acc.sum_pgw += p_j * gw * v_j
        acc.tension_pgw += ti.min(p_j, 0.0) * gw * v_j
        acc.sum_gw += gw * v_j
        if kind == GHOST:
            acc.wall_tension += ti.min(p_j, 0.0) * gw * v_j
            if p_j < 0.0 and not self.ps.behind(j, r_ji):
                acc.held = 1

        if kind != OTHER_PHASE and d2 > 0.0:  # (coincident particles: no 1/r^2 terms)
            grad_rho_j = acc.grad_rho_i  # ghosts take <grad rho>_i (numerics §8)
            if kind == SAME_PHASE:
                grad_rho_j = self.ps.grad_rho[j]
                acc.visc += artificial_viscosity(u_ji, r_ji, d2, gw, v_j)
                if self.ps.fs[j] == 1:
                    acc.in_sf = 1
            acc.drho_diff += density_diffusion(
                rho_j - acc.rho_i, acc.grad_rho_i, grad_rho_j, r_ji, d2, gw, v_j
            )
            if acc.with_shift:
                acc.shift_sum += shifting_weight(K.w(d, h, a_d), self.prm) * gw * v_j

    @ti.kernel
    def right_hand_side(self, with_shift: ti.i32):
        """d rho/dt and du/dt (eq. 1); with_shift also fills `shift` (eq. 1, last line)."""
        h, g = self.prm.h[None], self.prm.gravity[None]
        delta, alpha, tic = self.prm.delta[None], self.prm.alpha[None], self.prm.tic[None]
        self.acc_max[None] = 0.0
        for i in range(self.ps.n[None]):
            if self.ps.kind[i] == FLUID:
                rho_i, p_i, ph = self.ps.rho[i], self.ps.p[i], self.ps.phase[i]
                c0, rho0 = self.ps.c0[ph], self.ps.rho0[ph]
                zero = ti.Vector.zero(self.ps.real, self.ps.dim)
                acc = self.RightHandSideSums(
                    phase=ph,
                    rho_i=rho_i,
                    p_i=p_i,
                    u_i=self.ps.vel[i],
                    grad_rho_i=self.ps.grad_rho[i],
                    with_shift=with_shift,
                    in_sf=self.ps.fs[i],
                    interface=0,
                    drho_cont=0.0,
                    drho_diff=0.0,
                    sum_pgw=zero,
                    sum_gw=zero,
                    tension_pgw=zero,
                    wall_tension=zero,
                    in_wall=0,
                    isolated=ti.cast(self.ps.n_fluid_nb[i] < self.prm.isolated_count[None], ti.i32),
                    visc=zero,
                    shift_sum=zero,
                    wall_dir=zero,
                    held=0,
                    near_d2=4.0 * h * h,
                    near_j=-1,
                    lone_pgw=zero,
                    lone_gw=zero,
                    other_pw=0.0,
                    other_w=0.0,
                )
                self.grid.around(i, 4.0 * h * h, self.right_hand_side_pair, acc)
                # numerics §6
                alpha_i, delta_i = self.damping.coefficients(self.ps.position(i), alpha, delta)
                # the sum form across the interface: it conserves momentum pair by pair
                # (numerics §13)
                use_difference = tic == 1 and p_i < 0.0 and acc.in_sf == 0 and acc.interface == 0
                grad_p = tic_pressure_gradient(p_i, acc.sum_pgw, acc.sum_gw, use_difference)
                near_surface = in_surface_band(self.prm.band_sf[None], self.ps.fs[i], acc.in_sf)
                # max(p, 0) pairs (numerics §8): nothing pulls a stray particle, and no wall
                # pulls water at the free surface or water that got into it
                if acc.isolated == 1:
                    grad_p -= acc.tension_pgw + ti.min(p_i, 0.0) * acc.sum_gw
                else:
                    # pairs with isolated neighbours, as theirs (scheme.isolated_pairs: both)
                    if self.prm.lone_pairs[None] == 1 and not use_difference:
                        grad_p -= acc.lone_pgw + ti.min(p_i, 0.0) * acc.lone_gw
                    if walls_do_not_pull(near_surface, ph, acc.in_wall):
                        grad_p -= acc.wall_tension + ti.min(p_i, 0.0) * acc.wall_dir
                accel = g - grad_p / rho_i + alpha_i * h * c0 * rho0 / rho_i * acc.visc
                # with isolated_pairs: both, a droplet holds no tension next to air either (§8),
                # nor does stray air left behind by the water (§13), whatever face it is on:
                # with no water beside it, a face's air state is its own tension mirrored
                stray_air = ph != WATER and acc.interface == 0
                lone = (
                    self.prm.lone_pairs[None] == 1
                    and acc.isolated == 1
                    and (acc.held == 0 or stray_air)
                )
                at_surface = ph == WATER and (
                    self.ps.fs[i] == 1 or (near_surface == 1 and acc.held == 0)
                )
                # water beside air holds no more tension than the air there (numerics §13,
                # scheme.surface_tension: interface); with release it keeps what it has
                beside_air = acc.interface == 1 and not lone
                floor = 0.0
                if beside_air and acc.other_w > 0.0:
                    floor = ti.min(acc.other_pw / acc.other_w, 0.0)
                self.ps.tension_floor[i] = floor
                self.ps.tension_free[i] = ti.cast(
                    lone
                    or (at_surface and (not beside_air or self.prm.release_interface[None] == 1)),
                    ti.i32,
                )
                self.ps.nearest_ghost[i] = acc.near_j  # the face it must not cross (§8)
                self.ps.drho[i] = acc.drho_cont + delta_i * h * c0 * acc.drho_diff
                self.ps.dvel[i] = accel
                ti.atomic_max(self.acc_max[None], accel.norm())
                if with_shift:
                    self.ps.shift[i] = shifting_limit(
                        -self.prm.shift_prefactor[None] * acc.shift_sum,
                        acc.in_sf,
                        acc.interface == 1 and ph != WATER,
                        unit_normal(acc.wall_dir),
                        self.ps.normal[i],
                        self.ps.lam[i],
                        self.ps.fs[i],
                        self.prm,
                    )
