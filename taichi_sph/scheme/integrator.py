"""Classical four-stage Runge-Kutta on (rho, u, r*) (numerics §7) and the time-step rule (eq. 10).

k1 = f(y0), k2 = f(y0 + dt/2 k1), k3 = f(y0 + dt/2 k2), k4 = f(y0 + dt k3)
y1 = y0 + dt/6 (k1 + 2 k2 + 2 k3 + k4)
"""

import math

import taichi as ti

from taichi_sph.scheme.particles import FLUID, Particles

STAGE_TIME = (0.0, 0.5, 0.5, 1.0)  # stage time offsets in units of dt


def time_step(limits: dict, h: float, acc_max: float) -> float:
    """dt = the smallest of the case's fixed limits (CFL h / c, eq. 10, and the viscous
    0.125 h^2/nu; Case.dt_limits) and the body-force limit 0.25 sqrt(h/|a|_max), |a|_max the
    larger of the last step's largest acceleration and that of the state being advanced (its
    first stage; numerics §7, Solver.finish_step)."""
    dt = min(limits.values())
    if acc_max > 0.0 and math.isfinite(acc_max):
        dt = min(dt, 0.25 * math.sqrt(h / acc_max))
    return dt


@ti.data_oriented
class RK4:
    def __init__(self, particles: Particles):
        self.ps = particles

    @ti.kernel
    def begin(self):
        """Store y0 and clear the accumulators."""
        for i in range(self.ps.n[None]):
            if self.ps.kind[i] == FLUID:
                self.ps.pos_step[i] = self.ps.pos[i]
                self.ps.vel_step[i] = self.ps.vel[i]
                self.ps.rho_step[i] = self.ps.rho[i]
                self.ps.acc_pos[i] = ti.Vector.zero(self.ps.pos_real, self.ps.dim)
                self.ps.acc_vel[i] = ti.Vector.zero(self.ps.real, self.ps.dim)
                self.ps.acc_rho[i] = 0.0

    @ti.kernel
    def stage(self, s: ti.i32, dt: ti.f64):
        """Accumulate k_s and set the state for stage s+1 (or the final state after s = 3)."""
        w = 1.0
        if s == 1 or s == 2:
            w = 2.0
        frac = 0.5
        if s == 2:
            frac = 1.0
        P = self.ps.pos_real  # positions' precision (numerics §7)
        R = self.ps.real  # the fields' precision: f32 fields take dt in f32, no f64 per particle
        dt_r = ti.cast(dt, R)
        for i in range(self.ps.n[None]):
            if self.ps.kind[i] == FLUID:
                self.ps.acc_pos[i] += ti.cast(w, P) * ti.cast(self.ps.vel[i], P)
                self.ps.acc_vel[i] += w * self.ps.dvel[i]
                self.ps.acc_rho[i] += w * self.ps.drho[i]
                if s < 3:
                    self.ps.pos[i] = self.ps.pos_step[i] + ti.cast(frac * dt, P) * ti.cast(
                        self.ps.vel[i], P
                    )
                    self.ps.vel[i] = self.ps.vel_step[i] + ti.cast(frac, R) * dt_r * self.ps.dvel[i]
                    self.ps.rho[i] = self.ps.rho_step[i] + ti.cast(frac, R) * dt_r * self.ps.drho[i]
                else:
                    self.ps.pos[i] = self.ps.pos_step[i] + ti.cast(dt / 6.0, P) * self.ps.acc_pos[i]
                    self.ps.vel[i] = self.ps.vel_step[i] + dt_r / 6.0 * self.ps.acc_vel[i]
                    self.ps.rho[i] = self.ps.rho_step[i] + dt_r / 6.0 * self.ps.acc_rho[i]
