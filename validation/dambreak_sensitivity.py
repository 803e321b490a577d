"""How the dam-break wall pressure at P1 depends on the scheme's settings (the open P1 gap).

Runs configs/dambreak_buchner.yaml at H/dx = 40 to t sqrt(g/H) = 3.2 once per variant (two at a
time, one thread each, ~1 min per pair on 2 cores) with three extra probes on the right wall:
the point y = 0.115 m (0.19 H), a 9 mm sensor (0.151-0.160 m, as in an early TrixiParticles
setup) and the corner point y = 0.03 m. Writes a table of the mean p/(rho g H) over
t sqrt(g/H) = 2.7-3.0 (the first-impact plateau) and 3.0-3.4, the deepest fluid position past the
right wall's equilibrium layer, and P1 measured the way TrixiParticles' reference runs measure it
(trixi_probe), for a like-for-like comparison with their published P1.

python -m validation.dambreak_sensitivity [--out validation/out/dambreak_sensitivity]
                                          [--table validation/results/dambreak_sensitivity_h40.md]
                                          [--resolutions 80,120] [--skip-run] [--rerun]
"""

import argparse
import json
import subprocess
import sys
from pathlib import Path

import numpy as np

from validation import references as R
from validation.runs import simulate_cmd

ROOT = Path(__file__).resolve().parents[1]

H, RHO_G_H = 0.6, 1000.0 * 9.81 * 0.6
WALL_X = 3.2196
EXTRA_PROBES = """probes:
  pressure:
    - {name: P1, segment: [[3.2196, 0.07], [3.2196, 0.16]], samples: 9}
    - {name: P2, segment: [[3.2196, 0.494], [3.2196, 0.584]], samples: 9}
    - {name: y0115, position: [3.2196, 0.115]}
    - {name: sensor9mm, segment: [[3.2196, 0.151], [3.2196, 0.160]], samples: 3}
    - {name: y003, position: [3.2196, 0.03]}
"""
# name, what it changes, --set overrides, extra case text
VARIANTS = [
    ("default", "the shipped case (delta+-SPH: TIC and shifting on)", [], ""),
    ("classic", "classic delta-SPH (TIC and shifting off)", ["scheme.tic=false"], ""),
    ("c0x2", "sound speed doubled (c0 = 40 sqrt(gH))", ["physics.u_ref=9.704"], ""),
    (
        "linear_eos",
        "linear equation of state (gamma = 1, as TrixiParticles)",
        ["physics.water.gamma=1.0"],
        "",
    ),
    ("alpha0", "no artificial viscosity", ["scheme.alpha=0.0"], ""),
    ("delta0", "no density diffusion", ["scheme.delta=0.0"], ""),
    ("cfl05", "CFL 0.5 instead of 1.25", ["scheme.cfl=0.5"], ""),
    ("h15", "smoothing length 1.5 dx instead of 2 dx", ["resolution.smoothing_ratio=1.5"], ""),
]


def run_variant(
    out: Path, name: str, sets: list[str], extra: str, resolution: float = 40
) -> subprocess.Popen:
    case = out / f"{name}.yaml"
    case.write_text(
        f"extends: {ROOT / 'configs/dambreak_buchner.yaml'}\n"
        "case: {end_time: 0.8}\n"
        "output: {snapshot_interval: 0.02, checkpoint_interval: 0.0}\n" + EXTRA_PROBES + extra
    )
    cmd = simulate_cmd(case, out / name, f"{resolution:g}", "--set", "runtime.threads=1")
    for s in sets:
        cmd += ["--set", s]
    return subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)


def complete(run: Path) -> bool:
    info = run / "run.json"
    return info.exists() and json.loads(info.read_text()).get("status") == "complete"


def deepest_past_equilibrium(run: Path, dx: float) -> float:
    """Largest x of any fluid particle past the last lattice column inside the right wall
    (where the fluid's first layer sits at rest), in dx. The ghost lattice starts at x = 0: at
    H/dx = 40 that column is at 3.2175 m and the first ghost layer at 3.2325 m."""
    import meshio

    worst = -np.inf
    for f in sorted((run / "snapshots").glob("*.vtu")):
        m = meshio.read(f)
        fluid = m.point_data["kind"] == 0
        worst = max(worst, float(m.points[fluid, 0].max()))
    last_column = (np.floor(WALL_X / dx - 0.5) + 0.5) * dx
    return (worst - last_column) / dx


def trixi_probe(run: Path, dx: float) -> float:
    """P1 (0.07-0.16 m) as TrixiParticles' reference runs measure it, from the snapshots (0.02 s
    apart, their output interval): the mean over five points of a Shepard interpolation of the
    fluid pressure with a Gaussian kernel of twice their smoothing length 1.32 dx (support 3 h),
    negative values clipped; averaged over t sqrt(g/H) = 2.7-3.0."""
    import meshio

    h = 2.0 * 1.32 * dx
    ys = np.linspace(0.16, 0.07, 5)
    means = []
    for f in sorted((run / "snapshots").glob("*.vtu")):
        t = int(f.stem.split("_")[-1]) * 0.02 * np.sqrt(9.81 / H)
        if not 2.7 <= t <= 3.0:
            continue
        m = meshio.read(f)
        fluid = m.point_data["kind"] == 0
        pts, p = m.points[fluid, :2], m.point_data["pressure"][fluid]
        vals = []
        for y in ys:
            q = np.hypot(pts[:, 0] - WALL_X, pts[:, 1] - y) / h
            w = np.where(q < 3.0, np.exp(-q * q), 0.0)
            vals.append(max(0.0, float(w @ p / w.sum())) if w.sum() > 0 else 0.0)
        means.append(np.mean(vals) / RHO_G_H)
    return float(np.mean(means)) if means else float("nan")


def summarise(run: Path, resolution: float = 40) -> dict:
    d = R.load_probe_csv(run / "probes/pressure.csv")
    T = d["time"] * np.sqrt(9.81 / H)
    row = {}
    for k in ("P1", "y0115", "sensor9mm", "y003"):
        p = d[k] / RHO_G_H
        row[k] = (R.window_mean(T, p, 2.7, 3.0), R.window_mean(T, p, 3.0, 3.4))
    row["past"] = deepest_past_equilibrium(run, H / resolution)
    row["trixi"] = trixi_probe(run, H / resolution)
    return row


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default=str(ROOT / "validation/out/dambreak_sensitivity"))
    ap.add_argument("--table", default=str(ROOT / "validation/results/dambreak_sensitivity_h40.md"))
    ap.add_argument("--skip-run", action="store_true", help="only tabulate existing runs")
    ap.add_argument(
        "--rerun",
        action="store_true",
        help="run every case again (default: runs that finished are reused)",
    )
    ap.add_argument(
        "--resolutions",
        default="",
        help="also run the shipped case at these H/dx (e.g. 80,120) for a convergence table",
    )
    a = ap.parse_args(argv)
    finer = [float(r) for r in a.resolutions.split(",") if r]
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    if not a.skip_run:
        todo = [v for v in VARIANTS if a.rerun or not complete(out / v[0])]
        for k in range(0, len(todo), 2):
            jobs = [(v[0], run_variant(out, v[0], v[2], v[3])) for v in todo[k : k + 2]]
            for name, job in jobs:
                _, err = job.communicate()
                if job.returncode != 0:
                    print(f"{name} failed:\n{err}", file=sys.stderr)
                    return job.returncode
        for r in finer:  # one at a time on both threads
            if not a.rerun and complete(out / f"default_r{r:g}"):
                continue
            job = run_variant(out, f"default_r{r:g}", ["runtime.threads=0"], "", r)
            _, err = job.communicate()
            if job.returncode != 0:
                print(f"H/dx = {r:g} failed:\n{err}", file=sys.stderr)
                return job.returncode
    e = R.load("buchner2002_P1.csv")
    exp = (R.window_mean(e["time"], e["P1"], 2.7, 3.0), R.window_mean(e["time"], e["P1"], 3.0, 3.4))
    lines = [
        "Mean p/(rho g H) over t sqrt(g/H) = 2.7-3.0 / 3.0-3.4 at H/dx = 40. Experiment "
        f"(Buchner 2002, P1): {exp[0]:.3f} / {exp[1]:.3f}.",
        "",
        "| variant | P1 (0.07-0.16 m) | y = 0.115 m | 9 mm sensor 0.151-0.160 m | y = 0.03 m "
        "| deepest fluid past the wall's first layer [dx] | P1, TrixiParticles' probe |",
        "|---|---|---|---|---|---|---|",
    ]
    for name, what, _, _ in VARIANTS:
        r = summarise(out / name)
        cells = " | ".join(
            f"{r[k][0]:.3f} / {r[k][1]:.3f}" for k in ("P1", "y0115", "sensor9mm", "y003")
        )
        lines.append(f"| {name}: {what} | {cells} | {r['past']:.2f} | {r['trixi']:.3f} |")
    if finer:
        lines += [
            "",
            "The shipped case against resolution (same probes and windows):",
            "",
            "| H/dx | P1 (0.07-0.16 m) | y = 0.115 m | 9 mm sensor 0.151-0.160 m | y = 0.03 m "
            "| deepest fluid past the wall's first layer [dx] | P1, TrixiParticles' probe |",
            "|---|---|---|---|---|---|---|",
        ]
        for r in [40.0] + finer:
            run = out / ("default" if r == 40 else f"default_r{r:g}")
            row = summarise(run, r)
            cells = " | ".join(
                f"{row[k][0]:.3f} / {row[k][1]:.3f}" for k in ("P1", "y0115", "sensor9mm", "y003")
            )
            lines.append(f"| {r:g} | {cells} | {row['past']:.2f} | {row['trixi']:.3f} |")
    text = "\n".join(lines) + "\n"
    Path(a.table).write_text(text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
