"""Trace a sensor burst through a run's snapshots: the hottest water particle in the sensor's
support at one instant, followed by id, beside the fastest air particle near the deck's front.

python -m validation.burst_trace RUN --at T [--sensor NAME] [--from T0]

RUN should carry snapshots at the probe rate (a --branch-from with output.snapshot_interval
0.001 over a few ms). Prints a markdown table: per snapshot, the water particle's position,
pressure and density, and the fastest air particle within 0.05 m of the deck's front face (its
position, velocity, pressure, and whether it is inside the deck's box). The sensor's face and
the deck (the wall with `force: true`) come from the run's own case (run.json). Before the
table, the support's census at T: water and air counts and pressures, and the water particle
with the lowest pressure with its offset from the face, density and neighbours by kind.
"""

import argparse
from pathlib import Path

import meshio
import numpy as np

from taichi_sph.output.rundir import RunDir


def census(x, pd, point, h, dx, t) -> None:
    """Print what a sensor reads at one snapshot: its kernel support (2h) by phase, and the
    water particle in it under the most tension with that particle's own neighbours."""
    kind, phase, p = (np.asarray(pd[k]) for k in ("kind", "phase", "pressure"))
    support = np.linalg.norm(x - np.asarray(point), axis=1) < 2 * h
    water, air = support & (kind == 0) & (phase == 0), support & (kind == 0) & (phase == 1)

    def span(sel):
        if not sel.any():
            return f"{sel.sum()}"
        return (
            f"{sel.sum()} at {p[sel].min():.0f} to {p[sel].max():.0f} Pa (mean {p[sel].mean():.0f})"
        )

    print(f"support at {t:.4f} s: water {span(water)}, air {span(air)}")
    if not water.any():
        print()
        return
    i = np.nonzero(water)[0][np.argmin(p[water])]
    own = np.linalg.norm(x - x[i], axis=1) < 2 * h
    ghosts = own & (kind == 1)
    nearest_ghost = np.nonzero(ghosts)[0][np.argmin(np.linalg.norm(x[ghosts] - x[i], axis=1))]
    off = (x[i] - np.asarray(point)) / dx
    print(
        f"lowest water: id {int(pd['id'][i])}, {off[0]:+.2f}, {off[1]:+.2f} dx from the "
        f"sensor, p {p[i]:.0f} Pa, rho {pd['density'][i]:.2f}, v {pd['velocity'][i][1]:.2f} "
        f"m/s; within 2h: {(own & (kind == 0) & (phase == 0)).sum()} water, "
        f"{(own & (kind == 0) & (phase == 1)).sum()} air, {ghosts.sum()} ghosts "
        f"(nearest ghost's water p {p[nearest_ghost]:.0f} Pa)\n"
    )


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run", type=Path)
    ap.add_argument("--at", type=float, required=True, help="s: the burst's snapshot")
    ap.add_argument("--sensor", default="FP1", help="a pressure probe of the run's case")
    ap.add_argument("--from", dest="t0", type=float, default=None, help="s: first snapshot")
    a = ap.parse_args(argv)
    rd = RunDir(a.run)
    h, cfg = rd.info["h"], rd.info["config"]
    sensor = next(q for q in cfg["probes"]["pressure"] if q["name"] == a.sensor)
    point = np.mean(sensor["segment"], axis=0) if sensor["segment"] else sensor["position"]
    deck = next(w["box"] for w in cfg["walls"] if w.get("force"))
    snaps = list(rd.snapshots())

    def load(path):
        m = meshio.read(path)
        return m.points[:, :2], m.point_data

    t_at, path = min(snaps, key=lambda s: abs(s[0] - a.at))
    x, pd = load(path)
    water = (np.asarray(pd["kind"]) == 0) & (np.asarray(pd["phase"]) == 0)
    near = water & (np.linalg.norm(x - np.asarray(point), axis=1) < 2 * h)
    census(x, pd, point, h, rd.dx(), t_at)
    hot = int(pd["id"][np.argmax(np.where(near, pd["pressure"], -np.inf))])
    print(f"hot water particle: id {hot}, the largest pressure in the support at {t_at:.4f} s\n")
    print(
        "| t [s] | water x, y [m] | water p [Pa] | water ρ [kg/m³] | fastest air x, y [m] "
        "| air u, v [m/s] | air p [Pa] | air inside the deck |"
    )
    print("|---|---|---|---|---|---|---|---|")
    t0 = a.t0 if a.t0 is not None else t_at - 0.005
    for t, path in snaps:
        if t < t0 - 1e-9 or t > t_at + 0.006:
            continue
        x, pd = load(path)
        k = np.nonzero(pd["id"] == hot)[0][0]
        air = (np.asarray(pd["kind"]) == 0) & (np.asarray(pd["phase"]) == 1)
        air &= np.abs(x[:, 0] - deck[0]) < 0.05
        row = (
            f"| {t:.4f} | {x[k, 0]:.4f}, {x[k, 1]:.4f} | {pd['pressure'][k]:.0f} "
            f"| {pd['density'][k]:.2f} |"
        )
        if air.any():
            j = np.nonzero(air)[0]
            j = j[np.argmax(np.linalg.norm(pd["velocity"][j, :2], axis=1))]
            u = pd["velocity"][j]
            x0, y0, x1, y1 = deck
            inside = x0 < x[j, 0] < x1 and y0 < x[j, 1] < y1
            row += (
                f" {x[j, 0]:.4f}, {x[j, 1]:.4f} | {u[0]:.1f}, {u[1]:.1f} "
                f"| {pd['pressure'][j]:.0f} | {'yes' if inside else 'no'} |"
            )
        else:
            row += " — | — | — | — |"
        print(row)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
