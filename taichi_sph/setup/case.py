"""Case builder: from the validated config to host arrays of particles, wall bodies and constants.

Plain numpy (set-up only). Fluid blocks and walls sit on one lattice of spacing dx: a fluid
particle's centre is dx/2 from the face of the wall next to it and the first ghost layer is dx/2
behind that face, so the wall face lies exactly on the box edges given in the case.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy.spatial import cKDTree

from taichi_sph.flume import motion, paddle
from taichi_sph.flume.damping import kinematic_viscosity, region_alpha
from taichi_sph.scheme import eos
from taichi_sph.scheme.particles import FLUID, WALL, WATER
from taichi_sph.setup.air import AirRegion, air_region
from taichi_sph.setup.config import ConfigError
from taichi_sph.setup.walls import build_ghosts, lattice, split_box

PHASES = ("water", "air")


@dataclass
class Phase:
    """Constants of one phase's Tait EOS (numerics §2)."""

    rho0: float  # [kg/m^3]
    gamma: float  # [-]
    c0: float  # [m/s]

    @property
    def B(self) -> float:  # noqa: N802 - the paper's symbol
        """Stiffness c0^2 rho0 / gamma [Pa], as the kernels' EOS takes it."""
        return self.c0**2 * self.rho0 / self.gamma


@dataclass
class Scheme:
    """The scheme's coefficients, resolved (numerics §2-7): what the kernels are given."""

    delta: float
    alpha: float
    tic: bool
    shifting: bool  # `auto` resolved: on with TIC
    cfl: float
    shift_prefactor: float  # shift_coefficient CFL Ma h^2 [m^2] (numerics §5)
    shift_R: float  # noqa: N815 - the paper's symbol
    shift_n: int
    shift_cap: float  # [m]
    lambda_surface: float
    lambda_interior: float
    lambda_splash: float
    wall_wet_fraction: float
    isolated_fraction: float
    eos_floor: float
    shift_at_walls: str
    interface_pressure: str = "sum"  # numerics §13
    interface_dissipation: float = 0.0  # numerics §13
    surface_tension: str = "release"  # numerics §8
    wall_crossing: str = "return"  # numerics §8
    isolated_pairs: str = "auto"  # numerics §8; resolved by Case.lone_pairs
    surface_band: str = "s_f"  # numerics §8


@dataclass
class Wall:
    """One wall body: its name, prescribed motion, whether its force is logged, and its box."""

    name: str
    motion: object
    force: bool
    paddle: bool  # driven by the wave maker
    kind: str = "tank"  # tank | rectangle | polyline
    lo: np.ndarray | None = None  # the box at rest (tank: its inner box; polyline: None)
    hi: np.ndarray | None = None


@dataclass
class Case:
    """Everything a run needs, derived once from the validated config: the time loop, the
    probes and the output read this, never the config."""

    name: str
    dim: int
    end_time: float  # [s]
    reference_depth: float  # [m]
    dx: float  # [m]
    h: float  # [m]
    arrays: dict  # host particle arrays (persistent fields)
    phases: list  # [water, air]: Phase
    gravity: np.ndarray  # [m/s^2]
    u_ref: float  # [m/s]
    c_max: float  # largest sound speed of the phases present [m/s]
    mach: float  # u_ref / c_w, of the shifting prefactor (numerics §5)
    viscosity: float  # nu of the scheme's alpha in water [m^2/s] (numerics §2)
    scheme: Scheme
    absorbers: list  # damping regions, alpha resolved from nu (numerics §6)
    alpha_max: float  # largest alpha anywhere (the viscous time-step limit)
    walls: list  # Wall per body, in body order
    probes: dict  # the validated probe specs (numerics §10)
    still_water_level: float  # [m] the gauges' zero
    mid_span: float  # [m] 3D: the middle of the fluid's y extent (gauges' default y)
    output: dict  # intervals [s]
    runtime: dict  # precision, capacity_factor, escaped, reorder_every
    domain_lo: np.ndarray
    domain_hi: np.ndarray
    counts: dict = field(default_factory=dict)
    c_interface: float | None = None  # c_{g-w} when water and air are both present [m/s]
    air: AirRegion | None = None  # where and when air is seeded (numerics §13)

    @property
    def shift_prefactor(self) -> float:
        """The shifting prefactor per step [m^2] (numerics §5, §13): CFL Ma h^2 is U h dt at
        the water's acoustic step; with air the step is c_w / c_air shorter, and so is each
        shift (a shift per step would diffuse the particles 14 times faster per second)."""
        c_dt = max(self.c_max, self.c_interface or 0.0)
        return self.scheme.shift_prefactor * self.phases[WATER].c0 / c_dt

    @property
    def lone_pairs(self) -> str:
        """scheme.isolated_pairs resolved for the phases now in the flow: auto = both with
        water and air, own in single phase (numerics §8)."""
        rule = self.scheme.isolated_pairs
        if rule == "auto":
            rule = "both" if self.c_interface is not None else "own"
        return rule

    def set_phases_present(self, present) -> None:
        """c_max and c_{g-w} of the phases now in the flow (the air arrives at
        air.start_time)."""
        present = sorted(set(int(k) for k in present))
        self.c_max = max(self.phases[k].c0 for k in present)
        self.c_interface = interface_sound_speed(self.phases) if len(present) > 1 else None

    @property
    def dt_limits(self) -> dict:
        """Time-step limits that do not change during a run [s] (numerics §7, paper eq. 10):
        acoustic CFL h / c_max, with both phases also CFL h / c_{g-w}, and viscous
        0.125 h^2 / nu_max."""
        nu_max = kinematic_viscosity(self.alpha_max, self.h, self.c_max, self.dim)
        out = {"acoustic": self.scheme.cfl * self.h / self.c_max}
        if self.c_interface is not None:
            out["interface"] = self.scheme.cfl * self.h / self.c_interface
        if nu_max > 0.0:
            out["viscous"] = 0.125 * self.h * self.h / nu_max
        return out

    @property
    def body_names(self) -> list:
        return [w.name for w in self.walls]

    @property
    def motions(self) -> list:
        return [w.motion for w in self.walls]


def _initial_pressure(block, pts, rho0, g_abs, dim, dx):
    kind = block["pressure"]
    if kind == "zero":
        return np.zeros(len(pts))
    if kind == "hydrostatic":
        top = block["box"][2 * dim - 1] if block["surface"] is None else block["surface"]
        return block["surface_pressure"] + rho0 * g_abs * np.maximum(top - pts[:, dim - 1], 0.0)
    lo, hi = split_box(block["box"], dim)  # rotating_square
    side = hi[0] - lo[0]
    omega = block["angular_velocity"]
    return rotating_square_pressure(pts[:, 0] - lo[0], pts[:, 1] - lo[1], side, omega, rho0)


def rotating_square_pressure(xs, ys, side, omega, rho, terms: int = 60):
    """Series solution of lap p = 2 rho omega^2, p = 0 on the edges (numerics §11); xs, ys from
    the square's lower-left corner."""
    p = np.zeros_like(np.asarray(xs, float))
    for m in range(1, 2 * terms, 2):
        sx = np.sin(m * math.pi * xs / side)
        for n in range(1, 2 * terms, 2):
            k2 = (m * math.pi / side) ** 2 + (n * math.pi / side) ** 2
            p += -32.0 * omega**2 / (m * n * math.pi**2 * k2) * sx * np.sin(n * math.pi * ys / side)
    return rho * p


def interface_sound_speed(phases: list) -> float:
    """c_{g-w} = c_w sqrt(gamma_g rho0_w / (gamma_w rho0_g)) (paper eq. 10)."""
    w, g = phases[WATER], phases[1]
    return w.c0 * math.sqrt(g.gamma * w.rho0 / (w.gamma * g.rho0))


def sound_speed(cfg: dict) -> tuple[float, float]:
    """(u_ref, c_w): c_w = mach_factor max(u_ref, sqrt(p_max/rho0)) unless given (eq. 9)."""
    ph = cfg["physics"]
    g_abs = float(np.linalg.norm(ph["gravity"]))
    u_ref = ph["u_ref"]
    if u_ref is None:
        if g_abs == 0.0:
            raise ConfigError(
                "physics.u_ref = None: required when gravity is zero (it sets the"
                " sound speed and the shifting Mach number)"
            )
        u_ref = math.sqrt(g_abs * cfg["case"]["reference_depth"])
    c_w = ph["water"]["c0"]
    if c_w is None:
        c_w = ph["mach_factor"] * max(u_ref, math.sqrt(ph["p_max"] / ph["water"]["rho0"]))
    return u_ref, c_w


def spacing(cfg: dict) -> tuple[float, float]:
    """(dx, h) [m]: dx = case.reference_depth / resolution.h_over_dx, h = smoothing_ratio dx
    (numerics §1)."""
    dx = cfg["case"]["reference_depth"] / cfg["resolution"]["h_over_dx"]
    return dx, cfg["resolution"]["smoothing_ratio"] * dx


def scheme_viscosity(cfg: dict) -> float:
    """Kinematic viscosity [m^2/s] of the scheme's artificial viscosity in water (numerics §2)."""
    return kinematic_viscosity(
        cfg["scheme"]["alpha"], spacing(cfg)[1], sound_speed(cfg)[1], cfg["case"]["dim"]
    )


def paddle_signal(cfg: dict, g_abs: float, source: str | None = None):
    """The case's wave-maker signal (None without one); record errors become ConfigErrors.
    `source` overrides wavemaker.source (the wavemaker CLI); only without it, i.e. for a run,
    must a file record cover case.end_time."""
    wm = cfg["wavemaker"]
    if (source or wm["source"]) == "none":
        return None
    case_dir = Path(cfg.get("_source", "case.yaml")).parent
    try:
        sig = paddle.from_config(
            wm, cfg["case"]["reference_depth"], g_abs, case_dir, source, scheme_viscosity(cfg)
        )
        if isinstance(sig, paddle.FileSignal) and source is None:
            sig.require(cfg["case"]["end_time"])
    except paddle.WaveMakerError as exc:
        key, value = ("file", wm["file"]) if wm["source"] == "file" else ("source", wm["source"])
        raise ConfigError(f"wavemaker.{key} = {value!r}: {exc}") from None
    return sig


def _walls(cfg: dict, dx: float, h: float, dim: int, signal):
    """The walls, and the ghosts of every wall with their body and face normal (setup.walls,
    numerics §8)."""
    walls = []
    for w in cfg["walls"]:
        box = _wall_box(w, dim)
        walls.append(
            Wall(
                w["name"],
                motion.from_config(w["motion"], dim, signal, cfg["case"]["end_time"]),
                w["force"],
                w["motion"]["type"] == "wavemaker",
                w["type"],
                *box,
            )
        )
    if any(w["type"] == "polyline" for w in cfg["walls"]) and dim != 2:
        b = next(k for k, w in enumerate(cfg["walls"]) if w["type"] == "polyline")
        raise ConfigError(f"walls[{b}].type = 'polyline': only available in 2D")
    ghosts = build_ghosts(cfg, dx, dim, [w.motion.is_fixed for w in walls])
    return ghosts, walls


def _fluid_block(
    f: int,
    blk: dict,
    dx: float,
    dim: int,
    phases: list,
    g_abs: float,
    ghosts: np.ndarray,
    solids: list,
):
    """Positions, velocities, densities and phase of one fluid block's particles."""
    if blk["pressure"] == "rotating_square" and dim != 2:
        raise ConfigError(f"fluid[{f}].pressure = 'rotating_square': only available in 2D")
    lo, hi = split_box(blk["box"], dim)
    pts = lattice(lo, hi, dx)
    for slo, shi in solids:  # no fluid inside solid bodies
        pts = pts[~np.all((pts > slo) & (pts < shi), axis=1)]
    if len(ghosts):  # nor on top of any ghost (dx/2 from one counts: a body off the lattice)
        # bounded: a point farther than dx from every ghost reads inf (far faster at 10^6)
        dist, _ = cKDTree(ghosts).query(pts, distance_upper_bound=dx)
        pts = pts[dist > 0.5 * dx * (1.0 + 1e-6)]
    k = PHASES.index(blk["phase"])
    ph = phases[k]
    p0 = _initial_pressure(blk, pts, ph.rho0, g_abs, dim, dx)
    vel = np.tile(np.asarray(blk["velocity"], float), (len(pts), 1))
    omega = blk["angular_velocity"]
    if omega:
        rel = pts - 0.5 * (lo + hi)
        vel[:, 0] += -omega * rel[:, -1]  # rotation in the plane of x and the vertical
        vel[:, -1] += omega * rel[:, 0]
    rho = eos.density_numpy(p0, ph.rho0, ph.c0, ph.gamma)
    return pts, vel, rho, np.full(len(pts), k)


def _particle_arrays(cfg, dx, dim, phases, g_abs, walls) -> dict:
    """Host arrays of every particle, fluid first, then ghosts (the persistent fields)."""
    ghosts, bodies, normals, depths, corners, solids = walls
    blocks = [
        _fluid_block(f, blk, dx, dim, phases, g_abs, ghosts, solids)
        for f, blk in enumerate(cfg["fluid"])
    ]
    fpos, fvel, frho, fphase = (np.concatenate([b[k] for b in blocks]) for k in range(4))
    nf, ng = len(fpos), len(ghosts)
    if nf == 0:
        raise ConfigError("fluid = []: the fluid blocks hold no particle at this resolution")
    vol = dx**dim
    arrays = {
        "pos": np.concatenate([fpos, ghosts]),
        "vel": np.concatenate([fvel, np.zeros((ng, dim))]),
        "rho": np.concatenate([frho, np.full(ng, phases[WATER].rho0)]),
        "mass": np.concatenate([frho * vol, np.full(ng, vol)]),
        "kind": np.concatenate([np.full(nf, FLUID), np.full(ng, WALL)]).astype(np.int32),
        "phase": np.concatenate([fphase, np.zeros(ng, int)]).astype(np.int32),
        "body": np.concatenate([np.full(nf, -1), bodies]).astype(np.int32),
        "wall_normal": np.concatenate([np.zeros((nf, dim)), normals]),
        "wall_depth": np.concatenate([np.zeros(nf), depths]),
        "wall_corner": np.concatenate([np.zeros(nf, np.int32), corners]),
    }
    arrays["pos_init"] = arrays["pos"].copy()
    arrays["pid"] = np.arange(nf + ng, dtype=np.int32)
    return arrays


def _domain(cfg: dict, arrays: dict, h: float, walls: list, dim: int):
    """The box particles must stay in: runtime.domain, or the particles' bounding box widened
    for splashes and the stroke of moving walls."""
    if cfg["runtime"]["domain"] is not None:
        lo, hi = split_box(cfg["runtime"]["domain"], dim)
        outside = ~np.all((arrays["pos"] > lo) & (arrays["pos"] < hi), axis=1)
        if outside.any():
            raise ConfigError(
                f"runtime.domain = {cfg['runtime']['domain']}: {outside.sum()} "
                "particles (fluid or walls) start outside it"
            )
        return lo, hi
    lo, hi = arrays["pos"].min(axis=0), arrays["pos"].max(axis=0)
    span = hi - lo
    lo = lo - 0.1 * span - 2 * h
    hi = hi + 0.1 * span + 2 * h
    hi[dim - 1] += span[dim - 1]  # room for splashes above the walls
    for w in walls:  # room for the stroke of moving walls, in whole kernel supports (2 h)
        room = np.ceil(np.asarray(w.motion.extent) / (2 * h)) * (2 * h)
        lo, hi = lo - room, hi + room
    return lo, hi


def shifting_on(scheme: dict) -> bool:
    """scheme.shifting, `auto` resolved: on with TIC (delta+-SPH), off without (numerics §5)."""
    return bool(scheme["tic"] if scheme["shifting"] == "auto" else scheme["shifting"])


def _scheme(cfg: dict, h: float, dx: float, mach: float) -> Scheme:
    s = cfg["scheme"]
    shifting = shifting_on(s)
    return Scheme(
        delta=s["delta"],
        alpha=s["alpha"],
        tic=bool(s["tic"]),
        shifting=shifting,
        cfl=s["cfl"],
        shift_prefactor=s["shift_coefficient"] * s["cfl"] * mach * h**2,
        shift_R=s["shift_R"],
        shift_n=s["shift_n"],
        shift_cap=s["shift_cap"] * dx,
        lambda_surface=s["lambda_surface"],
        lambda_interior=s["lambda_interior"],
        lambda_splash=s["lambda_splash"],
        wall_wet_fraction=s["wall_wet_fraction"],
        isolated_fraction=s["isolated_fraction"],
        eos_floor=s["eos_floor"],
        shift_at_walls=s["shift_at_walls"],
        interface_pressure=s["interface_pressure"],
        interface_dissipation=s["interface_dissipation"],
        surface_tension=s["surface_tension"],
        wall_crossing=s["wall_crossing"],
        isolated_pairs=s["isolated_pairs"],
        surface_band=s["surface_band"],
    )


def fluid_mid_span(cfg: dict) -> float:
    """3D: the middle of the fluid blocks' extent along y (0 in 2D)."""
    dim = cfg["case"]["dim"]
    if dim != 3 or not cfg["fluid"]:
        return 0.0
    lo = min(b["box"][1] for b in cfg["fluid"])
    hi = max(b["box"][1 + dim] for b in cfg["fluid"])
    return 0.5 * (lo + hi)


def _inside(points, lo, hi, margin: float = 0.0):
    """Mask of points inside the box [lo, hi] shrunk by margin on every side."""
    return np.all((points > lo + margin) & (points < hi - margin), axis=1)


def check_resolution(cfg: dict, dx: float, h: float) -> None:
    """Walls and bodies must be at least the kernel support 2h thick, or water sees (and is
    pushed) through them: the message gives the smallest H/dx that resolves them."""
    dim, depth = cfg["case"]["dim"], cfg["case"]["reference_depth"]
    support = 2.0 * h
    for b, w in enumerate(cfg["walls"]):
        if w["layers"] * dx < support - 1e-12:
            _need = math.ceil(support / dx)
            raise ConfigError(
                f"walls[{b}].layers = {w['layers']}: ghost layers must span the "
                f"kernel support 2h = {_need} dx"
            )
        if w["type"] != "rectangle":
            continue
        lo, hi = split_box(w["box"], dim)
        thin = float(np.min(hi - lo))
        if thin < support - 1e-9:
            need = cfg["resolution"]["smoothing_ratio"] * 2.0 * depth / thin
            raise ConfigError(
                f"walls[{b}] ({w['name']}): {thin:.4g} m thick, less than the kernel support "
                f"2h = {support:.4g} m at H/dx = {cfg['resolution']['h_over_dx']:g}: water would "
                f"see through it; this case needs H/dx >= {math.ceil(need * 100) / 100:g}"
            )


def sample_points(probe: dict) -> np.ndarray:
    """A pressure probe's points: its position, or `samples` points along its segment."""
    if probe["position"] is not None:
        return np.asarray([probe["position"]], float)
    a, b = (np.asarray(p, float) for p in probe["segment"])
    s = (np.arange(probe["samples"]) + 0.5) / probe["samples"]
    return a + np.outer(s, b - a)


def _wall_box(w: dict, dim: int):
    """A wall's box (lo, hi); an open tank's box has no top (spray above it is no leak)."""
    if w["type"] == "polyline":
        return None, None
    lo, hi = split_box(w["box"], dim)
    if w["type"] == "tank" and not w["lid"]:
        hi = hi.copy()
        hi[dim - 1] = np.inf
    return lo, hi


def through_walls(points: np.ndarray, walls: list, dx: float, t: float = 0.0) -> np.ndarray:
    """Mask of fluid positions that no water may have: deeper than dx/2 in a wall, outside
    every tank (when there is one) or inside a solid body at time t."""
    bad = np.zeros(len(points), bool)
    tanks = [w for w in walls if w.kind == "tank"]
    if tanks:
        bad = ~np.any([_inside(points, w.lo, w.hi, -0.5 * dx) for w in tanks], axis=0)
    for w in walls:
        if w.kind == "rectangle":
            d = np.asarray(w.motion.state(t)[0])[: points.shape[1]]
            bad |= _inside(points, w.lo + d, w.hi + d, 0.5 * dx)
    return bad


def _gaps(walls: list):
    """(i, j, gap [m]) between each rectangle body and the tanks' inner faces and the other
    rectangles, along an axis where their extents overlap on the other axes."""
    rects = [(b, w) for b, w in enumerate(walls) if w.kind == "rectangle"]
    tanks = [(b, w) for b, w in enumerate(walls) if w.kind == "tank"]
    for b, r in rects:
        dim = len(r.lo)
        for t, w in tanks + [(c, o) for c, o in rects if c > b]:
            for a in range(dim):
                others = [k for k in range(dim) if k != a]
                if not all(r.lo[k] < w.hi[k] and r.hi[k] > w.lo[k] for k in others):
                    continue
                if w.kind == "tank":
                    yield b, t, float(r.lo[a] - w.lo[a])
                    if np.isfinite(w.hi[a]):
                        yield b, t, float(w.hi[a] - r.hi[a])
                else:
                    yield b, t, float(max(w.lo[a] - r.hi[a], r.lo[a] - w.hi[a]))


def check_gaps(cfg: dict, walls: list, dx: float) -> None:
    """A slot between two walls narrower than 2 dx cannot hold resolved water: it leaks."""
    depth = cfg["case"]["reference_depth"]
    for i, j, gap in _gaps(walls):
        if 1e-9 < gap < 2.0 * dx - 1e-9:
            raise ConfigError(
                f"walls[{i}] ({walls[i].name}) and walls[{j}] ({walls[j].name}) leave a"
                f" {gap:.4g} m gap, under 2 dx = {2 * dx:.4g} m at H/dx ="
                f" {cfg['resolution']['h_over_dx']:g}: water leaks through it; close it or use"
                f" H/dx >= {math.ceil(200 * depth / gap) / 100:g}"
            )


def _probe_points(cfg: dict, dim: int, depth: float) -> list:
    """(name in the config, points) of every point probe and gauge."""
    pr, out = cfg["probes"], []
    for i, p in enumerate(pr["pressure"]):
        out.append((f"probes.pressure[{i}] ({p['name']})", sample_points(p)))
    for i, p in enumerate(pr["velocity"]):
        out.append((f"probes.velocity[{i}] ({p['name']})", np.asarray([p["position"]], float)))
    for i, g in enumerate(pr["gauges"]):
        pt = np.zeros((1, dim))
        pt[0, 0], pt[0, dim - 1] = g["x"], g["bottom"]
        if dim == 3:
            pt[0, 1] = fluid_mid_span(cfg) if g["y"] is None else g["y"]
        out.append((f"probes.gauges[{i}] ({g['name']})", pt))
    return out


def check_placement(cfg: dict, arrays: dict, lo, hi, dx: float, walls: list) -> None:
    """Every probe inside the domain, the tank and no solid body; every region box and absorber
    overlapping the domain; every fluid particle inside a tank, when the case has one."""
    dim, depth = cfg["case"]["dim"], cfg["case"]["reference_depth"]
    tanks = [(b, w.lo, w.hi) for b, w in enumerate(walls) if w.kind == "tank"]
    solids = [(b, w.lo, w.hi) for b, w in enumerate(walls) if w.kind == "rectangle"]
    for name, pts in _probe_points(cfg, dim, depth):
        if not np.all(_inside(pts, lo, hi)):
            raise ConfigError(
                f"{name}: at {pts[0].tolist()}, outside the domain "
                f"{np.round(lo, 4).tolist()} - {np.round(hi, 4).tolist()}"
            )
        for b, tlo, thi in tanks:
            if not np.all(np.all((pts >= tlo) & (pts <= thi), axis=1)):
                raise ConfigError(f"{name}: at {pts[0].tolist()}, outside the tank walls[{b}]")
        for b, slo, shi in solids:
            if np.any(_inside(pts, slo, shi, 0.5 * dx)):
                raise ConfigError(f"{name}: at {pts[0].tolist()}, inside the solid walls[{b}]")
    boxes = [
        (f"probes.{fam}[{i}] ({r['name']})", r["box"])
        for fam in ("green_water", "regions")
        for i, r in enumerate(cfg["probes"][fam])
    ]
    boxes += [(f"absorbers[{i}]", r["box"]) for i, r in enumerate(cfg["absorbers"])]
    for name, box in boxes:
        blo, bhi = split_box(box, dim)
        if np.any(bhi <= lo) or np.any(blo >= hi):
            raise ConfigError(
                f"{name}: box {box} lies outside the domain "
                f"{np.round(lo, 4).tolist()} - {np.round(hi, 4).tolist()}"
            )
    fluid = arrays["pos"][arrays["kind"] == FLUID]
    outside = through_walls(fluid, walls, dx)  # (none is inside a body: those were not made)
    if outside.any():
        raise ConfigError(
            f"fluid: {int(outside.sum())} particles, e.g. at "
            f"{np.round(fluid[outside][0], 4).tolist()}, lie outside every tank"
        )


def build(cfg: dict) -> Case:
    """The case of a validated config (config.load_case)."""
    dim, depth = cfg["case"]["dim"], cfg["case"]["reference_depth"]
    dx, h = spacing(cfg)
    u_ref, c_w = sound_speed(cfg)
    phys = cfg["physics"]
    phases = [
        Phase(phys["water"]["rho0"], phys["water"]["gamma"], c_w),
        Phase(phys["air"]["rho0"], phys["air"]["gamma"], phys["air"]["c0"]),
    ]
    g = np.asarray(phys["gravity"], float)
    g_abs = float(np.linalg.norm(g))
    check_resolution(cfg, dx, h)
    ghosts, walls = _walls(cfg, dx, h, dim, paddle_signal(cfg, g_abs))
    arrays = _particle_arrays(cfg, dx, dim, phases, g_abs, ghosts)
    lo, hi = _domain(cfg, arrays, h, walls, dim)
    check_gaps(cfg, walls, dx)
    check_placement(cfg, arrays, lo, hi, dx, walls)
    nf = int(np.count_nonzero(arrays["kind"] == FLUID))
    present = np.unique(arrays["phase"][:nf])
    c_max = max(phases[k].c0 for k in present)
    pr = cfg["probes"]
    level = depth if pr["still_water_level"] is None else pr["still_water_level"]
    air = air_region(cfg, walls, dx, (lo, hi), level, through_walls)
    absorbers = [dict(r, alpha=region_alpha(r, dim, h, c_w)) for r in cfg["absorbers"]]
    scheme = _scheme(cfg, h, dx, u_ref / c_w)  # Ma = U_max / c_w (numerics §5), air or not
    return Case(
        name=cfg["case"]["name"],
        dim=dim,
        end_time=cfg["case"]["end_time"],
        reference_depth=depth,
        dx=dx,
        h=h,
        arrays=arrays,
        phases=phases,
        gravity=g,
        u_ref=u_ref,
        c_max=c_max,
        mach=u_ref / c_w,
        c_interface=interface_sound_speed(phases) if len(present) > 1 else None,
        viscosity=kinematic_viscosity(scheme.alpha, h, c_w, dim),
        scheme=scheme,
        absorbers=absorbers,
        alpha_max=max([scheme.alpha] + [r["alpha"] for r in absorbers]),
        walls=walls,
        probes=pr,
        still_water_level=level,
        mid_span=fluid_mid_span(cfg),
        output=dict(cfg["output"]),
        runtime=dict(cfg["runtime"]),
        domain_lo=lo,
        domain_hi=hi,
        counts={
            "fluid": nf,
            "ghost": len(ghosts[0]),
            "total": len(arrays["pos"]),
            "air_capacity": air.capacity if air is not None else 0,
        },
        air=air,
    )
