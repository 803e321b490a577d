"""The air phase's region and its seeding on the lattice (numerics §13).

A run with `air.region` other than none is single phase up to `air.start_time`; then the air is
seeded at every lattice site of the region that lies in no wall and at least `air.clearance` dx
from water and wall ghosts, at the pressure of the water surface (0) plus the air's own
hydrostatics, and the run goes on with both phases. A window's air that leaves the box is
removed (scheme.air_window).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from taichi_sph.scheme import eos
from taichi_sph.scheme.particles import AIR, ESCAPED, FLUID
from taichi_sph.setup.config import ConfigError
from taichi_sph.setup.walls import lattice, split_box


@dataclass
class AirRegion:
    """Where and when the air is seeded."""

    lo: np.ndarray  # [m] the region's box
    hi: np.ndarray
    start_time: float  # [s]
    clearance: float  # [m] no air nearer than this to water or a ghost
    window: bool  # air leaving the box is removed
    level: float  # [m] the height where the seeded air's pressure is 0 (still water level)
    capacity: int  # lattice sites of the box outside every wall: the most air there can be

    def sites(self, dx: float, walls: list, t: float, through_walls) -> np.ndarray:
        """Lattice sites of the box in no wall at time t."""
        pts = lattice(self.lo, self.hi, dx)
        return pts[~through_walls(pts, walls, dx, t)]


def air_region(cfg: dict, walls: list, dx: float, domain, level: float, through_walls):
    """The case's AirRegion, or None in single phase. Checks the region against the domain
    and the walls (ConfigError naming the key)."""
    air, dim = cfg["air"], cfg["case"]["dim"]
    if air["region"] == "none":
        return None
    if air["region"] == "window":
        lo, hi = split_box(air["window"], dim)
        if np.any(lo < domain[0]) or np.any(hi > domain[1]):
            raise ConfigError(
                f"air.window = {air['window']}: outside the domain "
                f"{np.round(domain[0], 4).tolist()} - {np.round(domain[1], 4).tolist()}"
            )
    else:
        tank = next(w for w in walls if w.kind == "tank" and np.all(np.isfinite(w.hi)))
        lo, hi = tank.lo, tank.hi
    region = AirRegion(
        lo=np.asarray(lo, float),
        hi=np.asarray(hi, float),
        start_time=air["start_time"],
        clearance=air["clearance"] * dx,
        window=air["region"] == "window",
        level=level,
        capacity=0,
    )
    region.capacity = len(region.sites(dx, walls, 0.0, through_walls))
    if region.capacity == 0:
        raise ConfigError(f"air.{air['region']}: the region has no room for air outside the walls")
    return region


def seed(region: AirRegion, state: dict, case, t: float, through_walls) -> tuple[dict, int]:
    """`state` (persistent host arrays) with the air appended, and the number seeded."""
    dim, dx = case.dim, case.dx
    pts = region.sites(dx, case.walls, t, through_walls)
    kind, phase = state["kind"], state["phase"]
    air_now = (kind == FLUID) & (phase == AIR)
    # water and ghosts keep the clearance; escaped particles are not in the flow any more
    for keep_off, gap in (((kind != ESCAPED) & ~air_now, region.clearance), (air_now, 0.5 * dx)):
        if len(pts) and keep_off.any():
            dist, _ = cKDTree(state["pos"][keep_off]).query(pts)
            pts = pts[dist >= gap * (1.0 - 1e-6)]
    air = case.phases[AIR]
    g_abs = float(np.linalg.norm(case.gravity))
    p = -air.rho0 * g_abs * (pts[:, dim - 1] - region.level)  # 0 at the water's level
    rho = eos.density_numpy(p, air.rho0, air.c0, air.gamma)
    n = len(pts)
    new = {
        "pos": pts,
        "vel": np.zeros((n, dim)),
        "rho": rho,
        "mass": rho * dx**dim,
        "kind": np.full(n, FLUID, np.int32),
        "phase": np.full(n, AIR, np.int32),
        "body": np.full(n, -1, np.int32),
        "pos_init": pts.copy(),
        "pid": int(state["pid"].max()) + 1 + np.arange(n, dtype=np.int32),
        "wall_normal": np.zeros((n, dim)),
        "wall_depth": np.zeros(n),
        "wall_corner": np.zeros(n, np.int32),
    }
    out = {}
    for k, v in state.items():
        add = new[k].astype(v.dtype, copy=False)
        out[k] = np.concatenate([v, add]) if v.ndim == 1 else np.concatenate([v, add], axis=0)
    return out, n
