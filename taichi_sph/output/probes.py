"""Probes: what a run measures, sampled at the start of a step (state at time t; numerics §10).

Every family of probes/<name>.csv implements one protocol (`ProbeFamily`): its `name`, its
`columns` and their `units`, its `schedule` and `sample(t)`. `probe_families(solver, case)` builds
the list a run samples; a new family is a class here, a builder line there and its config keys.

- pressure probes: Shepard interpolation of the fluid pressure, sum p_j W V_j / sum W V_j, at a
  point or averaged over the sample points of a sensor face (a segment), like a real transducer;
  a point is wet where sum W V reaches `probes.wet_fraction` of a wetted face's sum (1/2), a
  dry point reads 0, and probes/wet.csv gives each sensor's wet fraction of its points;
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

from taichi_sph.scheme import kernel as K
from taichi_sph.scheme.equations import got_into_wall, in_surface_band, walls_do_not_pull
from taichi_sph.scheme.neighbours import CellGrid
from taichi_sph.scheme.particles import (
    AIR,
    ESCAPED,
    FLUID,
    MAX_BODIES,
    OTHER_PHASE,
    SAME_PHASE,
    WALL,
    WATER,
    Particles,
)
from taichi_sph.setup.case import sample_points, through_walls

WETTED_FACE_SUM = 0.5  # sum_j W V_j at a point on a flat, fully wetted face


class ProbeFamily:
    """The probe protocol. `schedule` is "probe" (output.probe_interval) or "diagnostics"
    (output.diagnostics_interval)."""

    name: str = ""
    schedule: str = "probe"
    columns: list = []
    units: list = []

    def sample(self, t: float) -> list:
        raise NotImplementedError


class _Cached:
    """One kernel launch per sample time, shared by the families that read slices of it."""

    def __init__(self, compute):
        self._compute, self._t, self._value = compute, None, None

    def at(self, t):
        if self._t is None or t != self._t:
            self._t, self._value = t, self._compute()
        return self._value


@ti.data_oriented
class PointSampler:
    """Shepard sums at fixed points, one kernel for every point probe of a run:
    S = sum_j W V_j, and sum_j W V_j p_j, sum_j W V_j u_j over fluid particles (water only where
    `water_only`). Pressure probes, velocity probes and wave gauges read slices of it."""

    def __init__(
        self,
        particles: Particles,
        grid: CellGrid,
        params,
        points: np.ndarray,
        water_only: np.ndarray,
    ):
        self.ps, self.grid, self.prm = particles, grid, params
        self.count = len(points)
        n = max(1, self.count)
        dim = particles.dim
        self.points = ti.Vector.field(dim, ti.f64, n)
        self.water_only = ti.field(ti.i32, n)
        self.sums = ti.Vector.field(dim + 2, particles.real, n)  # S, S p, S u
        self.PointSums = ti.types.struct(
            s=ti.types.vector(dim + 2, particles.real), water_only=ti.i32
        )
        if self.count:
            self.points.from_numpy(np.asarray(points, float))
            self.water_only.from_numpy(np.asarray(water_only, np.int32))

    @ti.func
    def sample_pair(self, j, r_jq, d2, acc: ti.template()):
        """A fluid particle's W V_j, W V_j p_j and W V_j u_j at the point (numerics §10)."""
        if self.ps.kind[j] == FLUID and (acc.water_only == 0 or self.ps.phase[j] == WATER):
            wv = (
                K.w(ti.sqrt(d2), self.prm.h[None], self.prm.a_d[None])
                * self.ps.mass[j]
                / self.ps.rho[j]
            )
            acc.s[0] += wv
            acc.s[1] += wv * self.ps.p[j]
            for a in ti.static(range(self.ps.dim)):
                acc.s[2 + a] += wv * self.ps.vel[j][a]

    @ti.kernel
    def _sample(self):
        h = self.prm.h[None]
        for q in range(self.count):
            acc = self.PointSums(
                s=ti.Vector.zero(self.ps.real, self.ps.dim + 2), water_only=self.water_only[q]
            )
            self.grid.around_point(self.points[q], 4.0 * h * h, self.sample_pair, acc)
            self.sums[q] = acc.s

    def sample(self) -> np.ndarray:
        """(count, dim + 2) array: S, sum W V p, sum W V u."""
        if not self.count:
            return np.zeros((0, self.ps.dim + 2))
        self._sample()
        return self.sums.to_numpy()[: self.count].astype(float)


class PressureProbes(ProbeFamily):
    """Pressure at points or averaged over sensor faces [Pa]. A point is wet where its kernel
    sum S = sum W V_j reaches wet_fraction of a wetted face's (1/2); a dry point reads 0 (the
    air's gauge pressure), so a few stray particles do not become a sensor's reading."""

    name = "pressure"

    def __init__(self, probes: list[dict], wet_fraction: float):
        self.columns = [p["name"] for p in probes]
        self.units = ["Pa"] * len(self.columns)
        pts = [sample_points(p) for p in probes]
        self.points = np.concatenate(pts) if pts else np.zeros((0, 2))
        self.owner = np.concatenate([np.full(len(q), k) for k, q in enumerate(pts)]) if pts else []
        self.water_only = np.zeros(len(self.points), np.int32)
        self.wet_sum = wet_fraction * WETTED_FACE_SUM

    def _mean(self, v: np.ndarray) -> list[float]:
        return list(np.bincount(self.owner, weights=v) / np.bincount(self.owner))

    def values(self, sums: np.ndarray) -> list[float]:
        s = sums[:, 0]
        p = np.where(s >= self.wet_sum, sums[:, 1] / np.maximum(s, 1e-300), 0.0)
        return self._mean(p)


class WetFraction(PressureProbes):
    """Per pressure sensor, the fraction of its sample points that are wet [-] (1 for a
    wetted point probe or face, 0 dry): how much of a reading is water."""

    name = "wet"

    def __init__(self, probes: list[dict], wet_fraction: float):
        super().__init__(probes, wet_fraction)
        self.units = ["-"] * len(self.columns)

    def values(self, sums: np.ndarray) -> list[float]:
        return self._mean((sums[:, 0] >= self.wet_sum).astype(float))


class VelocityProbes(ProbeFamily):
    """Water velocity at points [m/s] (NaN where no water is in the kernel support)."""

    name = "velocity"

    def __init__(self, probes: list[dict], dim: int, wet_fraction: float):
        self.columns = [f"{p['name']}_{c}" for p in probes for c in "uvw"[:dim]]
        self.units = ["m/s"] * len(self.columns)
        self.points = np.asarray([p["position"] for p in probes], float).reshape(-1, dim)
        self.water_only = np.ones(len(self.points), np.int32)
        self.wet_sum = wet_fraction * WETTED_FACE_SUM

    def values(self, sums: np.ndarray) -> list[float]:
        s = sums[:, :1]
        u = np.where(s >= self.wet_sum, sums[:, 2:] / np.maximum(s, 1e-300), np.nan)
        return list(u.ravel())


class WaveGauges(ProbeFamily):
    """Free-surface elevation above still water at x [m]: the water column is traced up from the
    bed along a vertical line of points dx/4 apart; the surface is the first level where the
    kernel sum S = sum W V drops below 1/2 (S = 1/2 exactly on a flat free surface). Droplets
    and splashes above the first dry level are never seen."""

    name = "gauges"

    def __init__(
        self,
        gauges: list[dict],
        dx: float,
        still: float,
        depth: float,
        dim: int,
        mid_span: float = 0.0,
    ):
        self.columns = [g["name"] for g in gauges]
        self.units = ["m"] * len(self.columns)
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


class _PointSlice(ProbeFamily):
    """A point-probe family reading its slice of the run's one PointSampler launch."""

    def __init__(self, family, sums: _Cached, part: slice):
        self.family, self.sums, self.part = family, sums, part
        self.name, self.columns, self.units = family.name, family.columns, family.units

    def sample(self, t: float) -> list:
        return self.family.values(self.sums.at(t)[self.part])


def point_families(particles, grid, params, case) -> list:
    """Pressure probes, velocity probes and wave gauges, sampled with one PointSampler call."""
    pr, dim = case.probes, case.dim
    wet = pr["wet_fraction"]
    fams = [
        PressureProbes(pr["pressure"], wet),
        WetFraction(pr["pressure"], wet),
        VelocityProbes(pr["velocity"], dim, wet),
        WaveGauges(
            pr["gauges"], case.dx, case.still_water_level, case.reference_depth, dim, case.mid_span
        ),
    ]
    fams = [f for f in fams if f.columns]
    if not fams:
        return []
    sampler = PointSampler(
        particles,
        grid,
        params,
        np.concatenate([f.points for f in fams]),
        np.concatenate([f.water_only for f in fams]),
    )
    sums, out, n0 = _Cached(sampler.sample), [], 0
    for f in fams:
        out.append(_PointSlice(f, sums, slice(n0, n0 + len(f.points))))
        n0 += len(f.points)
    return out


@ti.data_oriented
class BodyForces(ProbeFamily):
    """Force per unit width on each wall body, two ways (numerics §10):
    - F (`<body>_Fx`, ...): the pressure load, the pair sum the fluid and the body's ghosts
      exchange in the symmetric form, F_b = sum_{i fluid} sum_{j in b} V_i V_j (p_i + p_j) grad_i
      W_ij. In the continuum limit this is the integral of the wall pressure, int p n dS (free
      slip: no shear). This is the deck's load.
    - R (`<body>_Rx`, ...): minus the force the body's ghosts put on the fluid in the momentum
      equation. It differs from F only where TIC's difference form acts: for fluid in tension
      away from the free surface the fluid feels (p_j - p_i), not (p_i + p_j).
    Both use the scheme's mirror rule (a ghost mirrors fluid behind its plane) and take
    max(p, 0) of both pressures where the scheme does: an isolated particle's pairs, and the wall
    pairs of water in the free-surface band and of fluid that got into a wall (numerics §8)."""

    name = "forces"
    schedule = "probe"

    def __init__(
        self, particles: Particles, grid: CellGrid, params, bodies: list[int], names: list[str]
    ):
        self.ps, self.grid, self.prm = particles, grid, params
        self.bodies, self.names = bodies, names
        dim = particles.dim
        self.columns = [f"{n}_{q}{c}" for n in names for q in "FR" for c in "xyz"[:dim]]
        self.units = ["N/m" if dim == 2 else "N"] * len(self.columns)
        self.force = ti.Vector.field(particles.dim, ti.f64, MAX_BODIES)
        self.reaction = ti.Vector.field(particles.dim, ti.f64, MAX_BODIES)
        self.FluidState = ti.types.struct(
            v_i=particles.real, p_i=particles.real, phase=ti.i32, no_pull=ti.i32, difference=ti.i32
        )
        self.SurfaceScan = ti.types.struct(
            phase=ti.i32, in_sf=ti.i32, interface=ti.i32, in_wall=ti.i32
        )

    @ti.func
    def surface_pair(self, j, r_ji, d2, acc: ti.template()):
        """S_F as the right-hand side defines it: i or a same-phase neighbour on the surface;
        whether another phase is in the support (the interface: the sum form, numerics §13); and
        whether i got into a wall (a near ghost's plane is behind it, numerics §8)."""
        kind = self.ps.pair_kind(acc.phase, j)
        if self.ps.kind[j] == WALL and self.ps.behind(j, r_ji):
            if got_into_wall(d2, self.prm.dx[None]):
                acc.in_wall = 1
        if kind == SAME_PHASE and self.ps.fs[j] == 1:
            acc.in_sf = 1
        if kind == OTHER_PHASE:
            acc.interface = 1

    @ti.func
    def force_pair(self, j, r_ji, d2, acc: ti.template()):
        """V_i V_j (p_i + p_j) grad_i W_ij onto ghost j's body, and the fluid's own form of it."""
        if self.ps.kind[j] == WALL and d2 > 0.0:
            gw = K.grad_factor(ti.sqrt(d2), self.prm.h[None], self.prm.a_d[None]) * r_ji
            p_i = acc.p_i
            p_j, _ = self.ps.ghost_state(j, acc.phase)  # air loads the body too (numerics §13)
            if self.ps.behind(j, r_ji):  # the ghost mirrors i
                p_j = p_i
            if acc.no_pull == 1:
                p_i, p_j = ti.max(p_i, 0.0), ti.max(p_j, 0.0)
            vv = acc.v_i * self.ps.mass[j]
            f = vv * (p_i + p_j) * gw
            r = f
            if acc.difference == 1:
                r = vv * (p_j - p_i) * gw
            self.force[self.ps.body[j]] += ti.cast(f, ti.f64)
            self.reaction[self.ps.body[j]] += ti.cast(r, ti.f64)

    @ti.kernel
    def _compute(self):
        h = self.prm.h[None]
        for b in range(MAX_BODIES):
            self.force[b] = ti.Vector.zero(ti.f64, self.ps.dim)
            self.reaction[b] = ti.Vector.zero(ti.f64, self.ps.dim)
        for i in range(self.ps.n[None]):
            if self.ps.kind[i] == FLUID:
                p_i, fs_i = self.ps.p[i], self.ps.fs[i]
                scan = self.SurfaceScan(phase=self.ps.phase[i], in_sf=fs_i, interface=0, in_wall=0)
                self.grid.around(i, 4.0 * h * h, self.surface_pair, scan)
                isolated = self.ps.n_fluid_nb[i] < self.prm.isolated_count[None]
                near_surface = in_surface_band(self.prm.band_sf[None], fs_i, scan.in_sf)
                no_pull = isolated or walls_do_not_pull(near_surface, scan.phase, scan.in_wall)
                acc = self.FluidState(
                    v_i=self.ps.mass[i] / self.ps.rho[i],
                    p_i=p_i,
                    phase=self.ps.phase[i],
                    no_pull=ti.cast(no_pull, ti.i32),
                    difference=ti.cast(
                        self.prm.tic[None] == 1
                        and p_i < 0.0
                        and scan.in_sf == 0
                        and scan.interface == 0,
                        ti.i32,
                    ),
                )
                self.grid.around(i, 4.0 * h * h, self.force_pair, acc)

    def sample(self, t: float | None = None) -> list[float]:
        """F_x, F_y (, F_z), then R_x, R_y (, R_z) of each logged body, in order."""
        self._compute()
        f, r = self.force.to_numpy(), self.reaction.to_numpy()
        return [float(v) for b in self.bodies for v in np.concatenate([f[b], r[b]])]


@ti.data_oriented
class RegionSums:
    """Per region (box): water volume sum m/rho (green water V_G, numerics §10), fluid-particle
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
                x = self.ps.position(i)
                for q in range(self.count):
                    inside = True
                    for a in ti.static(range(self.ps.dim)):
                        if x[a] < self.lo[q][a] or x[a] > self.hi[q][a]:
                            inside = False
                    if inside:
                        self.sums[q] += ti.Vector(
                            [
                                ti.cast(self.ps.mass[i] / self.ps.rho[i], ti.f64),
                                1.0,
                                ti.cast(self.ps.fs[i], ti.f64),
                            ]
                        )

    def sample(self) -> np.ndarray:
        if not self.count:
            return np.zeros((0, 3))
        self._compute()
        return self.sums.to_numpy()[: self.count]


@ti.data_oriented
class FrontProbes(ProbeFamily):
    """Surge front [m]: the largest x + dx/2 of fluid particles in a band above the bed with at
    least `min_neighbours` fluid neighbours, from `origin`."""

    name = "front"

    def __init__(self, particles: Particles, dx: float, probes: list[dict]):
        self.ps, self.dx, self.probes = particles, dx, probes
        self.columns = [p["name"] for p in probes]
        self.units = ["m"] * len(self.columns)
        self.front = ti.field(ti.f64, shape=())

    @ti.kernel
    def _largest_x(self, bottom: ti.f64, band: ti.f64, min_nb: ti.i32):
        self.front[None] = -1e30
        for i in range(self.ps.n[None]):
            x = self.ps.position(i)
            if self.ps.kind[i] == FLUID and x[self.ps.dim - 1] < bottom + band:
                if self.ps.n_fluid_nb[i] >= min_nb:
                    ti.atomic_max(self.front[None], x[0])

    def sample(self, t: float | None = None) -> list[float]:
        out = []
        for p in self.probes:
            band = 2.0 * self.dx if p["band"] is None else p["band"]
            self._largest_x(p["bottom"], band, p["min_neighbours"])
            x = float(self.front[None])
            out.append(x + 0.5 * self.dx - p["origin"] if x > -1e29 else float("nan"))
        return out


def diagnostic_columns(dim: int) -> list[str]:
    """Columns of probes/diagnostics.csv; momentum per axis, rotation in the vertical plane."""
    return (
        ["volume", "kinetic_energy"]
        + [f"momentum_{c}" for c in "xyz"[:dim]]
        + [
            "angular_velocity",
            "core_angular_velocity",
            "mean_density",
            "max_speed",
            "free_surface",
            "interior_voids",
            "escaped",
            "in_walls",
            "wall_returns",
            "air_particles",
            "air_mass",
            "air_removed",
            "air_max_speed",
        ]
    )


def diagnostic_units(dim: int) -> list[str]:
    """Units of diagnostic_columns (per unit width in 2D)."""
    w = "/m" if dim == 2 else ""
    return (
        [f"m^3{w}", f"J{w}"]
        + [f"kg m/s{w}"] * dim
        + ["1/s", "1/s", "kg/m^3", "m/s", "-", "-", "-", "-", "-"]
        + ["-", f"kg{w}", "-", "m/s"]
    )


def _angular_velocity(m, rel, u) -> float:
    """Rigid-body rate sum m (r x u) / sum m r^2 in the plane of x and the vertical (last) axis
    (counter-clockwise positive seen with x right and up up)."""
    cross = rel[:, 0] * u[:, -1] - rel[:, -1] * u[:, 0]
    inertia = (m * (rel[:, 0] ** 2 + rel[:, -1] ** 2)).sum()
    return float((m * cross).sum() / inertia) if inertia > 0 else 0.0


def air_diagnostics(state: dict) -> list[float]:
    """Air particles in the flow, their mass, those removed (left the window or the domain),
    their largest speed (numerics §13)."""
    air = state["phase"] == AIR
    live = air & (state["kind"] == FLUID)
    speed = np.linalg.norm(state["vel"][live], axis=1)
    return [
        int(live.sum()),
        float(state["mass"][live].sum()),
        int(np.count_nonzero(air & (state["kind"] == ESCAPED))),
        float(speed.max()) if live.any() else 0.0,
    ]


def diagnostics(state: dict, void_radius: float) -> list[float]:
    """Global measures of the water from host copies of the particle fields."""
    water = state["phase"] == WATER
    fl = (state["kind"] == FLUID) & water
    dim = state["pos"].shape[1]
    if not fl.any():  # every particle has left the domain (runtime.escaped = remove)
        escaped = int(np.count_nonzero((state["kind"] == ESCAPED) & water))
        return [0.0, 0.0] + [0.0] * dim + [0.0, 0.0, float("nan"), 0.0, 0, 0, escaped]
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
    return (
        [float((m / rho).sum()), float(0.5 * (m * speed**2).sum())]
        + [float(mom) for mom in (m[:, None] * u).sum(0)]
        + [
            _angular_velocity(m, rel, u),
            core_omega,
            float(rho.mean()),
            float(speed.max()),
            int(fs.sum()),
            voids,
            int(np.count_nonzero((state["kind"] == ESCAPED) & water)),
        ]
    )


class _RegionFamily(ProbeFamily):
    """Green water (V_G per box) or region sums (volume, particles, free surface per box),
    reading their rows of the run's one RegionSums launch."""

    def __init__(self, name: str, regions: list[dict], sums: _Cached, rows: slice, dim: int):
        self.name, self.sums, self.rows = name, sums, rows
        vol = "m^3/m" if dim == 2 else "m^3"
        if name == "green_water":
            self.columns = [r["name"] for r in regions]
            self.units = [vol] * len(regions)
        else:
            self.columns = [
                f"{r['name']}_{c}" for r in regions for c in ("volume", "particles", "surface")
            ]
            self.units = [vol, "-", "-"] * len(regions)

    def sample(self, t: float) -> list:
        block = self.sums.at(t)[self.rows]
        if self.name == "green_water":
            return list(block[:, 0])
        return [float(v) for v in block.ravel()]


class PaddleMotion(ProbeFamily):
    """Displacement [m] and velocity [m/s] of each wave-maker body."""

    name = "paddle"

    def __init__(self, walls: list):
        self.paddles = [w for w in walls if w.paddle]
        self.columns = [f"{w.name}_{c}" for w in self.paddles for c in ("x", "u")]
        self.units = ["m", "m/s"] * len(self.paddles)

    def sample(self, t: float) -> list:
        return [v for w in self.paddles for v in w.motion.signal.state(t)[:2]]


class Diagnostics(ProbeFamily):
    """Global measures of the fluid (`diagnostics`), at output.diagnostics_interval, and the
    fluid particles that got through a wall (`in_walls`: inside a solid body by more than dx/2,
    or outside every tank), reported in the log when their number grows; `wall_returns`: how
    many times so far fluid was put back on a wall face (numerics §8)."""

    name = "diagnostics"
    schedule = "diagnostics"

    def __init__(self, solver, case, void_radius: float):
        self.solver, self.case, self.void_radius = solver, case, void_radius
        self.columns, self.units = diagnostic_columns(case.dim), diagnostic_units(case.dim)
        self.in_walls = 0

    def _through_walls(self, x: np.ndarray, t: float) -> np.ndarray:
        return through_walls(x, self.case.walls, self.case.dx, t)

    def sample(self, t: float) -> list:
        state = self.solver.state(("pos", "vel", "rho", "mass", "kind", "phase", "fs"))
        fluid = state["pos"][(state["kind"] == FLUID) & (state["phase"] == WATER)]
        bad = self._through_walls(fluid, t)
        n_bad = int(bad.sum())
        if n_bad > self.in_walls:
            at = np.array2string(fluid[bad][0], precision=4)
            self.solver.events.append(
                f"t = {t:.6g} s: {n_bad} fluid particle(s) got through a wall, e.g. at {at}"
                " (diagnostics.csv: in_walls)"
            )
        self.in_walls = n_bad
        returned = [n_bad, self.solver.returned]
        return diagnostics(state, self.void_radius) + returned + air_diagnostics(state)


def probe_families(solver, case) -> list:
    """Every probe family of the case, in the order its CSVs are written (numerics §10)."""
    ps, grid, prm, pr = solver.ps, solver.grid, solver.prm, case.probes
    fams = point_families(ps, grid, prm, case)
    if any(w.paddle for w in case.walls):
        fams.append(PaddleMotion(case.walls))
    if pr["front"]:
        fams.append(FrontProbes(ps, case.dx, pr["front"]))
    logged = [b for b, w in enumerate(case.walls) if w.force]
    if logged:
        fams.append(BodyForces(ps, grid, prm, logged, [case.walls[b].name for b in logged]))
    green, regions = pr["green_water"], pr["regions"]
    if green or regions:
        sums = _Cached(RegionSums(ps, [r["box"] for r in green + regions]).sample)
        if green:
            fams.append(_RegionFamily("green_water", green, sums, slice(0, len(green)), case.dim))
        if regions:
            fams.append(_RegionFamily("regions", regions, sums, slice(len(green), None), case.dim))
    fams.append(Diagnostics(solver, case, pr["void_radius"]))
    return fams
