"""Warm start from a precursor run (simulate --start-from RUN --start-at T).

A deck case is its wave flume plus a platform: until the wave reaches the deck the two runs
compute the same water. So a deck run may start from a snapshot of the flume-only run (or of any
run with the same water, paddle and resolution) shortly before the first contact, with its own
walls, absorbers, probes and scheme: the clearance study then shares one flume run, and the
expensive part of a H/dx = 50 deck run (the 16 s the group needs to reach the deck) is done once.

What must match, so that the precursor's water is this case's water: case.dim, reference depth,
resolution, physics, fluid blocks and wave maker, and every precursor wall unchanged in this case
(new walls may be added; none may be removed or moved). No precursor fluid particle may lie
within dx/2 of a wall ghost of this case at the start time (a body placed into the water).

Plain numpy (set-up only): reads the precursor's run.json and its VTK snapshot index.
"""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
from scipy.spatial import cKDTree

from taichi_sph.scheme.particles import FLUID, WALL
from taichi_sph.setup.config import ConfigError

MATCH_SECTIONS = ("resolution", "physics", "fluid", "wavemaker")
MATCH_CASE_KEYS = ("dim", "reference_depth")


def snapshot_at(run_dir: Path, t: float) -> tuple[float, Path]:
    """The precursor's snapshot nearest to t (snapshots fall on the first step at or after
    their nominal times): (its time, its file)."""
    pvd = run_dir / "snapshots.pvd"
    if not pvd.exists():
        raise ConfigError(
            f"--start-from = {run_dir}: no snapshots.pvd there (a run directory is needed)"
        )
    entries = [
        (float(d.get("timestep")), run_dir / d.get("file"))
        for d in ET.parse(pvd).getroot().iter("DataSet")
    ]
    if not entries:
        raise ConfigError(f"--start-from = {run_dir}: its snapshots.pvd lists no snapshot")
    return min(entries, key=lambda e: abs(e[0] - t))


def differences(parent: dict, cfg: dict) -> list[str]:
    """Config keys that make the precursor's water not this case's water."""
    bad = [f"case.{k}" for k in MATCH_CASE_KEYS if parent["case"].get(k) != cfg["case"].get(k)]
    bad += [k for k in MATCH_SECTIONS if parent.get(k) != cfg.get(k)]
    mine = {json.dumps(w, sort_keys=True) for w in cfg["walls"]}
    for w in parent["walls"]:
        if json.dumps(w, sort_keys=True) not in mine:
            bad.append(f"walls[{w['name']}] (missing or changed here)")
    return bad


def read_fluid(path: Path, dim: int) -> dict:
    """Fluid rows of a snapshot: pos, vel, rho, phase, pid (float64 as written)."""
    import meshio

    m = meshio.read(path)
    d = m.point_data
    f = np.asarray(d["kind"]) == FLUID
    return {
        "pos": np.asarray(m.points, np.float64)[f, :dim],
        "vel": np.asarray(d["velocity"], np.float64)[f, :dim],
        "rho": np.asarray(d["density"], np.float64)[f],
        "phase": np.asarray(d["phase"]).astype(np.int32)[f],
        "pid": np.asarray(d["id"]).astype(np.int64)[f],
    }


def warm_start(case, cfg: dict, run_dir: Path, t: float) -> dict:
    """Put the precursor's water at its snapshot nearest to t into case.arrays (cfg: the
    case's validated config, compared with the precursor's).

    Fluid particle masses and ids are this case's own (same fluid blocks and resolution, so the
    same lattice); positions, velocities and densities are the precursor's. Returns what
    run.json records: {"run", "snapshot", "t"}."""
    run_dir = Path(run_dir)
    rj = run_dir / "run.json"
    if not rj.exists():
        raise ConfigError(f"--start-from = {run_dir}: no run.json there")
    parent = json.loads(rj.read_text())["config"]
    mine = {k: v for k, v in cfg.items() if not k.startswith("_")}
    bad = differences(parent, json.loads(json.dumps(mine, default=str)))
    if bad:
        raise ConfigError(
            f"--start-from = {run_dir}: its water is not this case's; these "
            f"differ: {', '.join(bad)} (they must match; walls may only be "
            f"added)"
        )
    t_snap, path = snapshot_at(run_dir, t)
    water = read_fluid(path, case.dim)
    a = case.arrays
    fluid_rows = np.nonzero(a["kind"] == FLUID)[0]
    nf = len(fluid_rows)
    if len(water["pid"]) != nf or not np.array_equal(np.sort(water["pid"]), a["pid"][fluid_rows]):
        raise ConfigError(
            f"--start-from = {run_dir}: its snapshot holds {len(water['pid'])} "
            f"fluid particles, this case {nf} (a wall of this case overlaps the "
            f"initial water?)"
        )
    ghosts = a["kind"] == WALL
    if ghosts.any():  # every wall where it is at t_snap
        gpos = a["pos_init"][ghosts].copy()
        body = a["body"][ghosts]
        for b, m in enumerate(case.motions):
            gpos[body == b] += np.asarray(m.state(t_snap)[0])[: case.dim]
        dist, _ = cKDTree(gpos).query(water["pos"])
        inside = dist < 0.5 * case.dx
        if inside.any():
            k = int(np.argmin(dist))
            raise ConfigError(
                f"--start-at = {t}: {int(inside.sum())} fluid particles of {path.name} "
                f"(t = {t_snap:.6g} s) lie within dx/2 of this case's walls, e.g. at "
                f"{np.array2string(water['pos'][k], precision=4)}: start earlier, before the "
                f"water reaches the new walls"
            )
    rows = fluid_rows[np.searchsorted(a["pid"][fluid_rows], water["pid"])]
    for name in ("pos", "vel", "rho", "phase"):
        a[name][rows] = water[name]
    return {"run": str(run_dir), "snapshot": path.name, "t": t_snap}
