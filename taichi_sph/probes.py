"""Probes: what a run measures, sampled at the start of a step (state at time t).

- pressure probes: Shepard interpolation of the fluid pressure, sum p_j W V_j / sum W V_j, at a
  point or averaged over the sample points of a sensor face (a segment), like a real transducer;
  a point with too little fluid in its support (sum W V < DRY_LIMIT) reads 0 (dry sensor);
- velocity probes: Shepard interpolation of the water velocity at points (NaN where dry);
- wave gauges: free-surface elevation above still water (see WaveGauges);
- body forces: F_x, F_y per unit width on wall bodies marked `force: true` (see BodyForces);
- green water: water volume per unit width in a box (above a deck), and region counts of fluid
  and free-surface particles (voids in the water under a deck);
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
from .particles import ESCAPED, FLUID, MAX_BODIES, WATER, Particles

DRY_LIMIT = 0.1


def sample_points(probe: dict) -> np.ndarray:
    if probe["position"] is not None:
        return np.asarray([probe["position"]], float)
    a, b = (np.asarray(p, float) for p in probe["segment"])
    s = (np.arange(probe["samples"]) + 0.5) / probe["samples"]
    return a + np.outer(s, b - a)


@ti.data_oriented
class PointSampler:
    """Shepard sums at fixed points, one kernel for every point probe of a run:
    S = sum_j W V_j, and sum_j W V_j p_j, sum_j W V_j u_j over fluid particles (water only where
    `water_only`). Pressure probes, velocity probes and wave gauges read slices of it."""

    def __init__(self, particles: Particles, grid: CellGrid, params, points: np.ndarray,
                 water_only: np.ndarray):
        self.ps, self.grid, self.prm = particles, grid, params
        self.count = len(points)
        n = max(1, self.count)
        dim = particles.dim
        self.points = ti.Vector.field(dim, ti.f64, n)
        self.water_only = ti.field(ti.i32, n)
        self.sums = ti.Vector.field(dim + 2, particles.real, n)  # S, S p, S u
        if self.count:
            self.points.from_numpy(np.asarray(points, float))
            self.water_only.from_numpy(np.asarray(water_only, np.int32))

    @ti.kernel
    def _sample(self):
        h, a_d = self.prm.h[None], self.prm.a_d[None]
        for q in range(self.count):
            x = self.points[q]
            acc = ti.Vector.zero(self.ps.real, self.ps.dim + 2)
            cq = self.grid.cell_coords(x)
            for ro in range(self.grid.n_outer):
                for ri in ti.static(range(self.grid.n_inner)):
                    lo, hi = self.grid.row_span(cq, ro, ri)
                    for k in range(lo, hi):
                        j = self.grid.ids[k]
                        if self.ps.kind[j] == FLUID and (self.water_only[q] == 0
                                                         or self.ps.phase[j] == WATER):
                            d = ti.cast((self.ps.pos[j] - x).norm(), self.ps.real)
                            if d < 2.0 * h:
                                wv = K.w(d, h, a_d) * self.ps.mass[j] / self.ps.rho[j]
                                acc[0] += wv
                                acc[1] += wv * self.ps.p[j]
                                for a in ti.static(range(self.ps.dim)):
                                    acc[2 + a] += wv * self.ps.vel[j][a]
            self.sums[q] = acc

    def sample(self) -> np.ndarray:
        """(count, dim + 2) array: S, sum W V p, sum W V u."""
        if not self.count:
            return np.zeros((0, self.ps.dim + 2))
        self._sample()
        return self.sums.to_numpy()[: self.count].astype(float)


class PressureProbes:
    """Pressure at points or averaged over sensor faces; a dry point reads 0."""

    def __init__(self, probes: list[dict]):
        self.names = [p["name"] for p in probes]
        pts = [sample_points(p) for p in probes]
        self.points = np.concatenate(pts) if pts else np.zeros((0, 2))
        self.owner = np.concatenate([np.full(len(q), k) for k, q in enumerate(pts)]) if pts else []
        self.water_only = np.zeros(len(self.points), np.int32)

    def values(self, sums: np.ndarray) -> list[float]:
        s = sums[:, 0]
        p = np.where(s >= DRY_LIMIT, sums[:, 1] / np.maximum(s, 1e-300), 0.0)
        return list(np.bincount(self.owner, weights=p) / np.bincount(self.owner))


class VelocityProbes:
    """Water velocity at points (NaN where no water is in the kernel support)."""

    def __init__(self, probes: list[dict], dim: int):
        self.names = [f"{p['name']}_{c}" for p in probes for c in "uvw"[:dim]]
        self.points = np.asarray([p["position"] for p in probes], float).reshape(-1, dim)
        self.water_only = np.ones(len(self.points), np.int32)

    def values(self, sums: np.ndarray) -> list[float]:
        s = sums[:, :1]
        u = np.where(s >= DRY_LIMIT, sums[:, 2:] / np.maximum(s, 1e-300), np.nan)
        return list(u.ravel())


class WaveGauges:
    """Free-surface elevation above still water at x: the water column is traced up from the bed
    along a vertical line of points dx/4 apart; the surface is the first level where the kernel
    sum S = sum W V drops below 1/2 (S = 1/2 exactly on a flat free surface). Droplets and
    splashes above the first dry level are never seen."""

    def __init__(self, gauges: list[dict], dx: float, still: float, depth: float, dim: int,
                 mid_span: float = 0.0):
        self.names = [g["name"] for g in gauges]
        self.still, self.dz = still, 0.25 * dx
        cols, self.slices = [], []
        n0 = 0
        for g in gauges:
            top = g["top"] if g["top"] is not None else still + depth
            z = np.arange(g["bottom"] + 0.5 * dx, top, self.dz)
            pts = np.zeros((len(z), dim))
            pts[:, 0], pts[:, dim - 1] = g["x"], z
            if dim == 3:
                pts[:, 1] = mid_span if g["y"] is None else g["y"]
            cols.append(pts)
            self.slices.append(slice(n0, n0 + len(z)))
            n0 += len(z)
        self.points = np.concatenate(cols) if cols else np.zeros((0, dim))
        self.z = self.points[:, dim - 1] if len(self.points) else np.zeros(0)
        self.water_only = np.ones(len(self.points), np.int32)

    def values(self, sums: np.ndarray) -> list[float]:
        out = []
        for sl in self.slices:
            s, z = sums[sl, 0], self.z[sl]
            dry = np.nonzero(s < 0.5)[0]
            if len(dry) == 0:
                out.append(z[-1] - self.still)  # column full to the top searched
            elif dry[0] == 0:
                out.append(float(z[0] - 0.5 * self.dz - self.still))  # dry bed
            else:
                k = dry[0]  # linear crossing of S = 1/2 between the last wet and first dry level
                z_s = z[k - 1] + (s[k - 1] - 0.5) / (s[k - 1] - s[k]) * (z[k] - z[k - 1])
                out.append(float(z_s - self.still))
        return out


def fluid_mid_span(cfg: dict) -> float:
    """3D: the middle of the fluid blocks' extent along y (0 in 2D)."""
    dim = cfg["case"]["dim"]
    if dim != 3 or not cfg["fluid"]:
        return 0.0
    lo = min(b["box"][1] for b in cfg["fluid"])
    hi = max(b["box"][1 + dim] for b in cfg["fluid"])
    return 0.5 * (lo + hi)


class PointProbes:
    """Every point-probe family of a case, sampled with one PointSampler call."""

    def __init__(self, particles: Particles, grid: CellGrid, params, cfg: dict, dx: float):
        pr, dim = cfg["probes"], cfg["case"]["dim"]
        depth = cfg["case"]["reference_depth"]
        still = pr["still_water_level"] if pr["still_water_level"] is not None else depth
        fams = {"pressure": PressureProbes(pr["pressure"]),
                "velocity": VelocityProbes(pr["velocity"], dim),
                "gauges": WaveGauges(pr["gauges"], dx, still, depth, dim, fluid_mid_span(cfg))}
        self.families = {k: f for k, f in fams.items() if f.names}
        pts = [f.points for f in self.families.values()]
        points = np.concatenate(pts) if pts else np.zeros((0, dim))
        mask = np.concatenate([f.water_only for f in self.families.values()]) if pts else []
        self.slices, n0 = {}, 0
        for k, f in self.families.items():
            self.slices[k] = slice(n0, n0 + len(f.points))
            n0 += len(f.points)
        self.sampler = PointSampler(particles, grid, params, points, mask)

    def columns(self) -> dict:
        return {k: f.names for k, f in self.families.items()}

    def sample(self) -> dict:
        sums = self.sampler.sample()
        return {k: f.values(sums[self.slices[k]]) for k, f in self.families.items()}


@ti.data_oriented
class BodyForces:
    """Force per unit width on each wall body: the pressure momentum the fluid exchanges with the
    body's ghosts, F_b = sum_{i fluid} sum_{j in b} V_i V_j (p_i + p_j) grad_i W_ij, i.e. minus
    the symmetric (momentum-conserving) pair force the ghosts put on the fluid. In the continuum
    limit this is the integral of the wall pressure, int p n dS (free slip: no shear)."""

    def __init__(self, particles: Particles, grid: CellGrid, params, bodies: list[int],
                 names: list[str]):
        self.ps, self.grid, self.prm = particles, grid, params
        self.bodies, self.names = bodies, names
        self.force = ti.Vector.field(particles.dim, ti.f64, MAX_BODIES)

    @ti.kernel
    def _compute(self):
        h, a_d = self.prm.h[None], self.prm.a_d[None]
        for b in range(MAX_BODIES):
            self.force[b] = ti.Vector.zero(ti.f64, self.ps.dim)
        for i in range(self.ps.n[None]):
            if self.ps.kind[i] == FLUID:
                xi = self.ps.pos[i]
                v_i = self.ps.mass[i] / self.ps.rho[i]
                ci = self.grid.cell_coords(xi)
                for ro in range(self.grid.n_outer):
                    for ri in ti.static(range(self.grid.n_inner)):
                        lo, hi = self.grid.row_span(ci, ro, ri)
                        for k in range(lo, hi):
                            j = self.grid.ids[k]
                            if self.ps.kind[j] != FLUID:
                                r_ji = ti.cast(self.ps.pos[j] - xi, self.ps.real)
                                d = r_ji.norm()
                                if 0.0 < d < 2.0 * h:
                                    gw = K.grad_factor(d, h, a_d) * r_ji
                                    f = v_i * self.ps.mass[j] * (self.ps.p[i] + self.ps.p[j]) * gw
                                    self.force[self.ps.body[j]] += ti.cast(f, ti.f64)

    def sample(self) -> list[float]:
        """F_x, F_y (, F_z) of each logged body, in order."""
        self._compute()
        f = self.force.to_numpy()
        return [float(v) for b in self.bodies for v in f[b]]


@ti.data_oriented
class RegionSums:
    """Per region (box): water volume sum m/rho (green water V_G, NUMERICS 10), fluid-particle
    count and free-surface count (voids inside water that should be attached to a wall)."""

    def __init__(self, particles: Particles, boxes: list[list[float]]):
        self.ps = particles
        self.count = len(boxes)
        n = max(1, self.count)
        dim = particles.dim
        self.lo = ti.Vector.field(dim, ti.f64, n)
        self.hi = ti.Vector.field(dim, ti.f64, n)
        self.sums = ti.Vector.field(3, ti.f64, n)
        if self.count:
            b = np.asarray(boxes, float)
            self.lo.from_numpy(b[:, :dim])
            self.hi.from_numpy(b[:, dim:])

    @ti.kernel
    def _compute(self):
        for q in range(self.count):
            self.sums[q] = ti.Vector.zero(ti.f64, 3)
        for i in range(self.ps.n[None]):
            if self.ps.kind[i] == FLUID and self.ps.phase[i] == WATER:
                x = self.ps.pos[i]
                for q in range(self.count):
                    inside = True
                    for a in ti.static(range(self.ps.dim)):
                        if x[a] < self.lo[q][a] or x[a] > self.hi[q][a]:
                            inside = False
                    if inside:
                        self.sums[q] += ti.Vector([ti.cast(self.ps.mass[i] / self.ps.rho[i],
                                                           ti.f64), 1.0,
                                                   ti.cast(self.ps.fs[i], ti.f64)])

    def sample(self) -> np.ndarray:
        if not self.count:
            return np.zeros((0, 3))
        self._compute()
        return self.sums.to_numpy()[: self.count]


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


def diagnostic_columns(dim: int) -> list[str]:
    """Columns of probes/diagnostics.csv; momentum per axis, rotation in the vertical plane."""
    return (["volume", "kinetic_energy"] + [f"momentum_{c}" for c in "xyz"[:dim]]
            + ["angular_velocity", "core_angular_velocity", "mean_density", "max_speed",
               "free_surface", "interior_voids", "escaped"])


def _angular_velocity(m, rel, u) -> float:
    """Rigid-body rate sum m (r x u) / sum m r^2 in the plane of x and the vertical (last) axis
    (counter-clockwise positive seen with x right and up up)."""
    cross = rel[:, 0] * u[:, -1] - rel[:, -1] * u[:, 0]
    inertia = (m * (rel[:, 0] ** 2 + rel[:, -1] ** 2)).sum()
    return float((m * cross).sum() / inertia) if inertia > 0 else 0.0


def diagnostics(state: dict, void_radius: float) -> list[float]:
    """Global measures of the fluid from host copies of the particle fields."""
    fl = state["kind"] == FLUID
    x, u, m, rho = state["pos"][fl], state["vel"][fl], state["mass"][fl], state["rho"][fl]
    fs = state["fs"][fl] == 1
    centre = (m[:, None] * x).sum(0) / m.sum()
    rel = x - centre
    voids, core_omega = 0, 0.0
    if void_radius > 0:
        core = np.linalg.norm(rel, axis=1) < void_radius
        voids = int(np.count_nonzero(fs & core))
        core_omega = _angular_velocity(m[core], rel[core], u[core]) if core.any() else 0.0
    speed = np.linalg.norm(u, axis=1)
    return ([float((m / rho).sum()), float(0.5 * (m * speed ** 2).sum())]
            + [float(mom) for mom in (m[:, None] * u).sum(0)]
            + [_angular_velocity(m, rel, u), core_omega, float(rho.mean()),
               float(speed.max()), int(fs.sum()), voids,
               int(np.count_nonzero(state["kind"] == ESCAPED))])
