"""delta+ particle shifting (paper eq. 1, last line; numerics §5).

  dr_i = -CFL Ma h^2 sum_j [2 + 2R (W_ij/W(dx))^n] grad_i W_ij V_j
The sum is taken in the last RK stage's right-hand-side pass over the same phase and the ghosts
(as in the paper's eq. 1); the shift is applied once after the RK4 update, field values are not
corrected. Limits (shifting_limit):
- in S_F the normal component is removed; splash particles (lambda < lambda_splash on the free
  surface) are not shifted; |dr| is capped at shift_cap (absolute, set from dx);
- next to a wall (n_w: the unit vector of sum over ghosts of grad W V, into the wall) the
  wall-normal part is removed (scheme.shift_at_walls = tangential, the default): the ghosts'
  share of the sum would push particles off the wall, and a shift must never go into it;
  `away` keeps the push off the wall and removes only a shift into it. Measured: the
  hydrostatic tank's bottom pressure drifts -0.42 % (tangential) vs -0.61 % (away) over
  t sqrt(g/H) = 20, a box in tension 1.7 % vs 4.7 % over 0.67 s;
- contact lines: S_F particles with ghosts in their support are not shifted (ghosts above the
  water make the surface look like a concave corner and the tangential remainder creeps
  particles up the wall, seen in the hydrostatic tank).
"""

import taichi as ti

from taichi_sph.scheme.particles import FLUID, Particles


@ti.func
def shifting_weight(w_ij, prm: ti.template()):
    """2 + 2R (W_ij / W(dx))^n."""
    return 2.0 + 2.0 * prm.shift_R[None] * ti.pow(w_ij / prm.w_dx[None], prm.shift_n[None])


@ti.func
def shifting_limit(dr, in_sf, light_at_interface, n_wall, n, lam, fs, prm: ti.template()):
    """Free-surface correction (I - n n) dr in S_F, no shift for splashes, at contact lines
    (S_F particles with wall ghosts in their support) nor for air with water in its support,
    then the cap."""
    res = dr
    if in_sf == 1:
        res = dr - dr.dot(n) * n
    near_wall = n_wall.norm() > 0.0
    if near_wall and (prm.shift_away[None] == 0 or res.dot(n_wall) > 0.0):
        res = res - res.dot(n_wall) * n_wall  # tangential: no normal part; away: none inward
    if (
        (fs == 1 and lam < prm.lambda_splash[None])
        or (in_sf == 1 and near_wall)
        or light_at_interface
    ):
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
                self.ps.pos[i] += ti.cast(self.ps.shift[i], self.ps.pos_real)
