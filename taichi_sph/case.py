"""Case builder: from the validated config to host arrays of particles, wall bodies and constants.

Plain numpy (set-up only). Fluid blocks and walls sit on one lattice of spacing dx: a fluid
particle's centre is dx/2 from the face of the wall next to it and the first ghost layer is dx/2
behind that face, so the wall face lies exactly on the box edges given in the case.
"""
from __future__ import annotations

import math
from pathlib import Path
from dataclasses import dataclass, field

import numpy as np
from scipy.spatial import cKDTree

from . import eos, motion, wavemaker
from .config import ConfigError
from .damping import kinematic_viscosity
from .particles import FLUID, WALL, WATER

PHASES = ("water", "air")


@dataclass
class Case:
    cfg: dict
    dim: int
    dx: float
    h: float
    arrays: dict
    body_names: list
    motions: list
    phases: list  # per-phase constants: rho0, gamma, c0
    u_ref: float
    c_max: float
    domain_lo: np.ndarray
    domain_hi: np.ndarray
    counts: dict = field(default_factory=dict)


def lattice(lo, hi, dx: float) -> np.ndarray:
    """Cell centres of the dx lattice filling the box [lo, hi)."""
    axes = [lo[a] + dx * (np.arange(max(1, int(round((hi[a] - lo[a]) / dx)))) + 0.5)
            for a in range(len(lo))]
    return np.stack([g.ravel() for g in np.meshgrid(*axes, indexing="ij")], axis=1)


def _split(box, dim):
    return np.asarray(box[:dim], float), np.asarray(box[dim:], float)


def tank_ghosts(box, layers: int, lid: bool, dx: float, dim: int) -> np.ndarray:
    """Ghost layers around the inner box: sides and bottom (and the top when lid)."""
    lo, hi = _split(box, dim)
    pad = layers * dx
    outer_hi = hi + pad
    if not lid:
        outer_hi[dim - 1] = hi[dim - 1]
    pts = lattice(lo - pad, outer_hi, dx)
    inside = np.all((pts > lo) & (pts < hi), axis=1)
    return pts[~inside]


def rectangle_ghosts(box, layers: int, dx: float, dim: int) -> np.ndarray:
    """A solid body: the lattice points of the box within `layers` of its faces."""
    lo, hi = _split(box, dim)
    pts = lattice(lo, hi, dx)
    depth = np.minimum(pts - lo, hi - pts).min(axis=1)
    return pts[depth < layers * dx]


def polyline_ghosts(points, side: str, layers: int, dx: float) -> np.ndarray:
    """Layers offset from a 2D polyline on one side; convex corners filled by arcs."""
    pts = np.asarray(points, float)
    sign = -1.0 if side == "right" else 1.0
    out = []
    normals = []
    for a, b in zip(pts[:-1], pts[1:]):
        t = b - a
        length = np.linalg.norm(t)
        t /= length
        nrm = sign * np.array([-t[1], t[0]])
        normals.append(nrm)
        m = max(1, int(round(length / dx)))
        s = (np.arange(m) + 0.5) / m * length
        for k in range(layers):
            out.append(a + np.outer(s, t) + (k + 0.5) * dx * nrm)
    for v, n0, n1 in zip(pts[1:-1], normals[:-1], normals[1:]):
        a0, a1 = math.atan2(n0[1], n0[0]), math.atan2(n1[1], n1[0])
        turn = (a1 - a0 + math.pi) % (2 * math.pi) - math.pi
        for k in range(layers):
            rad = (k + 0.5) * dx
            m = int(abs(turn) * rad / dx)
            for q in range(1, m + 1):
                ang = a0 + turn * q / (m + 1)
                out.append((v + rad * np.array([math.cos(ang), math.sin(ang)]))[None, :])
    allp = np.concatenate(out)
    # drop points that crowd one another at concave corners
    keep = np.ones(len(allp), bool)
    tree = cKDTree(allp)
    for i, j in sorted(tree.query_pairs(0.5 * dx)):
        if keep[i] and keep[j]:
            keep[j] = False
    return allp[keep]


def _initial_pressure(block, pts, rho0, g_abs, dim, dx):
    kind = block["pressure"]
    if kind == "zero":
        return np.zeros(len(pts))
    if kind == "hydrostatic":
        top = block["box"][2 * dim - 1] if block["surface"] is None else block["surface"]
        return rho0 * g_abs * np.maximum(top - pts[:, dim - 1], 0.0)
    lo, hi = _split(block["box"], dim)  # rotating_square
    side = hi[0] - lo[0]
    omega = block["angular_velocity"]
    return rotating_square_pressure(pts[:, 0] - lo[0], pts[:, 1] - lo[1], side, omega, rho0)


def rotating_square_pressure(xs, ys, side, omega, rho, terms: int = 60):
    """Series solution of lap p = 2 rho omega^2, p = 0 on the edges (NUMERICS 11); xs, ys from
    the square's lower-left corner."""
    p = np.zeros_like(np.asarray(xs, float))
    for m in range(1, 2 * terms, 2):
        sx = np.sin(m * math.pi * xs / side)
        for n in range(1, 2 * terms, 2):
            k2 = (m * math.pi / side) ** 2 + (n * math.pi / side) ** 2
            p += -32.0 * omega ** 2 / (m * n * math.pi ** 2 * k2) * sx * np.sin(n * math.pi * ys / side)
    return rho * p


def sound_speed(cfg: dict) -> tuple[float, float]:
    """(u_ref, c_w): c_w = mach_factor max(u_ref, sqrt(p_max/rho0)) unless given (eq. 9)."""
    ph = cfg["physics"]
    g_abs = float(np.linalg.norm(ph["gravity"]))
    u_ref = ph["u_ref"]
    if u_ref is None:
        if g_abs == 0.0:
            raise ConfigError("physics.u_ref = None: required when gravity is zero (it sets the"
                              " sound speed and the shifting Mach number)")
        u_ref = math.sqrt(g_abs * cfg["case"]["reference_depth"])
    c_w = ph["water"]["c0"]
    if c_w is None:
        c_w = ph["mach_factor"] * max(u_ref, math.sqrt(ph["p_max"] / ph["water"]["rho0"]))
    return u_ref, c_w


def scheme_viscosity(cfg: dict) -> float:
    """Kinematic viscosity [m^2/s] of the scheme's artificial viscosity in water (NUMERICS 2)."""
    dx = cfg["case"]["reference_depth"] / cfg["resolution"]["h_over_dx"]
    h = cfg["resolution"]["smoothing_ratio"] * dx
    return kinematic_viscosity(cfg["scheme"]["alpha"], h, sound_speed(cfg)[1], cfg["case"]["dim"])


def paddle_signal(cfg: dict, g_abs: float, source: str | None = None):
    """The case's wave-maker signal (None without one); record errors become ConfigErrors.
    `source` overrides wavemaker.source (the wavemaker CLI); only without it, i.e. for a run,
    must a file record cover case.end_time."""
    wm = cfg["wavemaker"]
    if (source or wm["source"]) == "none":
        return None
    case_dir = Path(cfg.get("_source", "case.yaml")).parent
    try:
        sig = wavemaker.from_config(wm, cfg["case"]["reference_depth"], g_abs, case_dir, source,
                                    scheme_viscosity(cfg))
        if isinstance(sig, wavemaker.FileSignal) and source is None:
            sig.require(cfg["case"]["end_time"])
    except wavemaker.WaveMakerError as exc:
        key, value = ("file", wm["file"]) if wm["source"] == "file" else ("source", wm["source"])
        raise ConfigError(f"wavemaker.{key} = {value!r}: {exc}") from None
    return sig


def build(cfg: dict) -> Case:
    dim = cfg["case"]["dim"]
    dx = cfg["case"]["reference_depth"] / cfg["resolution"]["h_over_dx"]
    h = cfg["resolution"]["smoothing_ratio"] * dx
    vol = dx ** dim
    u_ref, c_w = sound_speed(cfg)
    phys = cfg["physics"]
    phases = [dict(rho0=phys["water"]["rho0"], gamma=phys["water"]["gamma"], c0=c_w),
              dict(rho0=phys["air"]["rho0"], gamma=phys["air"]["gamma"], c0=phys["air"]["c0"])]
    g = np.asarray(phys["gravity"], float)
    g_abs = float(np.linalg.norm(g))

    paddle = paddle_signal(cfg, g_abs)

    # walls
    ghost_pts, ghost_body, names, motions, solids = [], [], [], [], []
    for b, w in enumerate(cfg["walls"]):
        if w["type"] == "tank":
            pts = tank_ghosts(w["box"], w["layers"], w["lid"], dx, dim)
        elif w["type"] == "rectangle":
            pts = rectangle_ghosts(w["box"], w["layers"], dx, dim)
            solids.append(_split(w["box"], dim))
        else:
            if dim != 2:
                raise ConfigError(f"walls[{b}].type = 'polyline': only available in 2D")
            pts = polyline_ghosts(w["points"], w["side"], w["layers"], dx)
        ghost_pts.append(pts)
        ghost_body.append(np.full(len(pts), b))
        names.append(w["name"])
        motions.append(motion.from_config(w["motion"], dim, paddle, cfg["case"]["end_time"]))
    ghosts = np.concatenate(ghost_pts) if ghost_pts else np.zeros((0, dim))
    bodies = np.concatenate(ghost_body) if ghost_body else np.zeros(0, int)

    # fluid
    f_pos, f_vel, f_rho, f_phase = [], [], [], []
    for f, blk in enumerate(cfg["fluid"]):
        if blk["pressure"] == "rotating_square" and dim != 2:
            raise ConfigError(f"fluid[{f}].pressure = 'rotating_square': only available in 2D")
        lo, hi = _split(blk["box"], dim)
        pts = lattice(lo, hi, dx)
        for slo, shi in solids:  # no fluid inside solid bodies
            pts = pts[~np.all((pts > slo) & (pts < shi), axis=1)]
        if len(ghosts):  # nor on top of any ghost
            dist, _ = cKDTree(ghosts).query(pts)
            pts = pts[dist > 0.5 * dx]
        k = PHASES.index(blk["phase"])
        rho0 = phases[k]["rho0"]
        p0 = _initial_pressure(blk, pts, rho0, g_abs, dim, dx)
        vel = np.tile(np.asarray(blk["velocity"], float), (len(pts), 1))
        omega = blk["angular_velocity"]
        if omega:
            centre = 0.5 * (lo + hi)
            rel = pts - centre
            vel[:, 0] += -omega * rel[:, -1]  # rotation in the plane of x and the vertical
            vel[:, -1] += omega * rel[:, 0]
        f_pos.append(pts)
        f_vel.append(vel)
        f_rho.append(eos.density_numpy(p0, rho0, phases[k]["c0"], phases[k]["gamma"]))
        f_phase.append(np.full(len(pts), k))
    fpos = np.concatenate(f_pos)
    nf, ng = len(fpos), len(ghosts)
    if nf == 0:
        raise ConfigError("fluid = []: the fluid blocks hold no particle at this resolution")
    frho = np.concatenate(f_rho)
    arrays = {
        "pos": np.concatenate([fpos, ghosts]),
        "vel": np.concatenate([np.concatenate(f_vel), np.zeros((ng, dim))]),
        "rho": np.concatenate([frho, np.full(ng, phases[WATER]["rho0"])]),
        "mass": np.concatenate([frho * vol, np.full(ng, vol)]),
        "kind": np.concatenate([np.full(nf, FLUID), np.full(ng, WALL)]).astype(np.int32),
        "phase": np.concatenate([np.concatenate(f_phase), np.zeros(ng, int)]).astype(np.int32),
        "body": np.concatenate([np.full(nf, -1), bodies]).astype(np.int32),
    }
    arrays["pos_init"] = arrays["pos"].copy()
    arrays["pid"] = np.arange(nf + ng, dtype=np.int32)

    # the region particles must stay in
    if cfg["runtime"]["domain"] is not None:
        lo, hi = _split(cfg["runtime"]["domain"], dim)
        outside = ~np.all((arrays["pos"] > lo) & (arrays["pos"] < hi), axis=1)
        if outside.any():
            raise ConfigError(f"runtime.domain = {cfg['runtime']['domain']}: {outside.sum()} "
                              "particles (fluid or walls) start outside it")
    else:
        allp = arrays["pos"]
        lo, hi = allp.min(axis=0), allp.max(axis=0)
        span = hi - lo
        lo = lo - 0.1 * span - 2 * h
        hi = hi + 0.1 * span + 2 * h
        hi[dim - 1] += span[dim - 1]  # room for splashes above the walls
        for m in motions:  # room for the stroke of moving walls
            lo, hi = lo - m.extent, hi + m.extent
    c_max = max(phases[k]["c0"] for k in np.unique(arrays["phase"][:nf]))
    return Case(cfg=cfg, dim=dim, dx=dx, h=h, arrays=arrays, body_names=names, motions=motions,
                phases=phases, u_ref=u_ref, c_max=c_max, domain_lo=lo, domain_hi=hi,
                counts={"fluid": nf, "ghost": ng, "total": nf + ng})
