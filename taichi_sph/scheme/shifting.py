"""delta+ particle shifting (paper eq. 1, last line; numerics §5).

  dr_i = -CFL Ma h^2 sum_j [2 + 2R (W_ij/W(dx))^n] grad_i W_ij V_j
The sum is taken in the last RK stage's right-hand-side pass (same phase + ghosts, so walls push
particles away); the shift is applied once after the RK4 update, field values are not corrected.
In S_F the normal component is removed, splash particles (lambda < lambda_splash on the free
surface) are not shifted, and |dr| is capped at shift_cap (absolute, set from dx).
Contact lines: where the free surface meets a wall, the ghosts above the water make the free
surface look like a concave corner, n tilts toward the wall and the tangential remainder of dr
creeps particles up the wall step after step (seen in the hydrostatic tank); so S_F particles
with wall ghosts in their support are not shifted.
Walls: next to a wall the component of dr along the wall direction n_w (the unit vector of
sum over ghosts of grad W V) is removed, so particles slide along walls but are never shifted
into or away from them; with full shifting there the hydrostatic bottom pressure drifted by 3 %
over t sqrt(g/H) = 20, with this rule by < 0.5 %.
"""

import taichi as ti

from taichi_sph.scheme.particles import FLUID, Particles


@ti.func
def shifting_weight(w_ij, prm: ti.template()):
    """2 + 2R (W_ij / W(dx))^n."""
    return 2.0 + 2.0 * prm.shift_R[None] * ti.pow(w_ij / prm.w_dx[None], prm.shift_n[None])


@ti.func
def shifting_limit(dr, in_sf, n_wall, n, lam, fs, prm: ti.template()):
    """Free-surface correction (I - n n) dr in S_F, no shift for splashes nor at contact lines
    (S_F particles with wall ghosts in their support), then the cap."""
    res = dr
    if in_sf == 1:
        res = dr - dr.dot(n) * n
    near_wall = n_wall.norm() > 0.0
    if near_wall:
        res = res - res.dot(n_wall) * n_wall
    if (fs == 1 and lam < prm.lambda_splash[None]) or (in_sf == 1 and near_wall):
        res = dr * 0.0
    norm = res.norm()
    cap = prm.shift_cap[None]
    if norm > cap:
        res *= cap / norm
    return res


@ti.data_oriented
class Shifting:
    def __init__(self, particles: Particles):
        self.ps = particles

    @ti.kernel
    def apply(self):
        """r_i = r*_i + dr_i."""
        for i in range(self.ps.n[None]):
            if self.ps.kind[i] == FLUID:
                self.ps.pos[i] += ti.cast(self.ps.shift[i], ti.f64)
