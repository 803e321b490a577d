"""Probes: what a run measures, sampled at the start of a step (state at time t).

- pressure probes: Shepard interpolation of the fluid pressure, sum p_j W V_j / sum W V_j, at a
  point or averaged over the sample points of a sensor face (a segment), like a real transducer;
  a point with too little fluid in its support (sum W V < DRY_LIMIT) reads 0 (dry sensor);
- surge front: largest x + dx/2 of fluid particles in a band above the bottom that have at least
  `min_neighbours` fluid neighbours (isolated droplets are ignored);
- diagnostics (host side, at a coarser interval): volume, kinetic energy, momentum, angular
  velocity about the centroid (L_z / I, whole fluid, and inside `void_radius`: the core),
  free-surface counts and interior voids (free-surface particles inside `void_radius`).
"""

import numpy as np
import taichi as ti

from . import kernel as K
from .neighbours import CellGrid
from .particles import FLUID, Particles

DRY_LIMIT = 0.1


def sample_points(probe: dict) -> np.ndarray:
    if probe["position"] is not None:
        return np.asarray([probe["position"]], float)
    a, b = (np.asarray(p, float) for p in probe["segment"])
    s = (np.arange(probe["samples"]) + 0.5) / probe["samples"]
    return a + np.outer(s, b - a)


@ti.data_oriented
class PressureProbes:
    def __init__(self, particles: Particles, grid: CellGrid, params, probes: list[dict]):
        self.ps, self.grid, self.prm = particles, grid, params
        self.names = [p["name"] for p in probes]
        pts = [sample_points(p) for p in probes]
        self.owner = np.concatenate([np.full(len(q), k) for k, q in enumerate(pts)]) if pts else []
        self.count = len(self.owner)
        if self.count:
            self.points = ti.Vector.field(particles.dim, ti.f64, self.count)
            self.values = ti.field(particles.real, self.count)
            self.points.from_numpy(np.concatenate(pts))
            self._per_probe = np.bincount(self.owner)

    @ti.kernel
    def _sample(self):
        h, a_d = self.prm.h[None], self.prm.a_d[None]
        for q in range(self.count):
            x = self.points[q]
            sw = 0.0
            sp = 0.0
            cq = self.grid.cell_coords(x)
            for r in ti.static(range(self.grid.n_rows)):
                lo, hi = self.grid.row_span(cq, r)
                for k in range(lo, hi):
                    j = self.grid.ids[k]
                    if self.ps.kind[j] == FLUID:
                        d = ti.cast((self.ps.pos[j] - x).norm(), self.ps.real)
                        if d < 2.0 * h:
                            wv = K.w(d, h, a_d) * self.ps.mass[j] / self.ps.rho[j]
                            sw += wv
                            sp += wv * self.ps.p[j]
            val = 0.0
            if sw >= DRY_LIMIT:
                val = sp / sw
            self.values[q] = val

    def sample(self) -> list[float]:
        if not self.count:
            return []
        self._sample()
        vals = self.values.to_numpy()
        return list(np.bincount(self.owner, weights=vals) / self._per_probe)


@ti.data_oriented
class FrontProbes:
    def __init__(self, particles: Particles, dx: float, probes: list[dict]):
        self.ps, self.dx, self.probes = particles, dx, probes
        self.names = [p["name"] for p in probes]
        self.front = ti.field(ti.f64, shape=())

    @ti.kernel
    def _largest_x(self, bottom: ti.f64, band: ti.f64, min_nb: ti.i32):
        self.front[None] = -1e30
        for i in range(self.ps.n[None]):
            if self.ps.kind[i] == FLUID and self.ps.pos[i][self.ps.dim - 1] < bottom + band:
                if self.ps.n_fluid_nb[i] >= min_nb:
                    ti.atomic_max(self.front[None], self.ps.pos[i][0])

    def sample(self) -> list[float]:
        out = []
        for p in self.probes:
            band = 2.0 * self.dx if p["band"] is None else p["band"]
            self._largest_x(p["bottom"], band, p["min_neighbours"])
            x = float(self.front[None])
            out.append(x + 0.5 * self.dx - p["origin"] if x > -1e29 else float("nan"))
        return out


DIAGNOSTIC_COLUMNS = ("volume", "kinetic_energy", "momentum_x", "momentum_y", "angular_velocity",
                      "core_angular_velocity", "mean_density", "max_speed", "free_surface",
                      "interior_voids")


def diagnostics(state: dict, void_radius: float) -> list[float]:
    """Global measures of the fluid from host copies of the particle fields."""
    fl = state["kind"] == FLUID
    x, u, m, rho = state["pos"][fl], state["vel"][fl], state["mass"][fl], state["rho"][fl]
    fs = state["fs"][fl] == 1
    centre = (m[:, None] * x).sum(0) / m.sum()
    rel = x - centre
    lz = (m * (rel[:, 0] * u[:, 1] - rel[:, 1] * u[:, 0])).sum()
    inertia = (m * (rel[:, 0] ** 2 + rel[:, 1] ** 2)).sum()
    voids, core_omega = 0, 0.0
    if void_radius > 0:
        dist = np.linalg.norm(rel, axis=1)
        core = dist < void_radius
        voids = int(np.count_nonzero(fs & core))
        r2 = (rel[core] ** 2).sum(1)
        cross = rel[core, 0] * u[core, 1] - rel[core, 1] * u[core, 0]
        core_omega = float((m[core] * cross).sum() / (m[core] * r2).sum()) if core.any() else 0.0
    speed = np.linalg.norm(u, axis=1)
    return [float((m / rho).sum()), float(0.5 * (m * speed ** 2).sum()),
            float((m * u[:, 0]).sum()), float((m * u[:, 1]).sum()),
            float(lz / inertia) if inertia > 0 else 0.0, core_omega, float(rho.mean()),
            float(speed.max()), int(fs.sum()), voids]
