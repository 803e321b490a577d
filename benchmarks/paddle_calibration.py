"""Calibrate a freak-wave paddle record in the numerical flume at one resolution (issues 3, 5).

The synthesised records are designed by linear theory; at a coarse H/dx the scheme's viscosity
damps the group's short components and amplitude dispersion focuses it early, so the WG3 crest
falls short of the design (0.12 m at 16.2 s at H/dx = 25 against 0.19 m at 17.85 s). This
script does what a laboratory does with its paddle: run the flume-only case, measure the gauge,
correct the record (taichi_sph.tools.paddle_correction: T(f)/M(f) in the group's band), run again.

    python -m benchmarks.paddle_calibration --case focused_h070 --resolution 25 --iterations 2 \
        [--start-run RUN_DIR] [--out DIR]

Iteration 0 is the case's own record (or --start-run, a finished run of it). Iteration i runs
record_it<i>.csv, corrected from iteration i-1's run (--set wavemaker.file=...). Writes
calibration.md/.json and a plot of the gauge per iteration to --out. A record that converged
can be copied next to the case and named as its wavemaker.file.
Measured at H/dx = 25 for focused_h070: it does not converge there
(validation/results/paddle_calibration_h070_h25.md).
"""

import argparse
import json
import sys
from pathlib import Path

import numpy as np

from taichi_sph.flume import paddle as wm
from taichi_sph.setup.config import load_case
from taichi_sph.tools import paddle_correction as pc
from validation.references import load_probe_csv, run_wall_s
from validation.runs import simulate as run_case

ROOT = Path(__file__).resolve().parents[1]


def plot(iterations: list, target, path: Path, gauge: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(10, 3.6))
    ax.plot(*target, "k--", lw=1.2, label="design (linear)")
    for it in iterations:
        d = load_probe_csv(Path(it["run"]) / "probes/gauges.csv")
        ax.plot(d["time"], d[gauge], lw=1.0, label=f"iteration {it['iteration']}")
    ax.set_xlim(12, max(it["end_time"] for it in iterations))
    ax.set_xlabel("t [s]")
    ax.set_ylabel(f"{gauge} eta [m]")
    ax.legend(fontsize=8, loc="upper left")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--case", default="focused_h070", help="flume-only case in configs/")
    ap.add_argument("--resolution", default="25")
    ap.add_argument("--iterations", type=int, default=2, help="corrected runs after iteration 0")
    ap.add_argument("--gauge", default="WG3")
    ap.add_argument("--window", type=float, nargs=2, default=(2.0, 20.0), metavar=("T0", "T1"))
    ap.add_argument("--end-time", type=float, default=20.0, help="simulated time per run [s]")
    ap.add_argument("--max-gain", type=float, default=2.5)
    ap.add_argument("--start-run", help="a finished run of the case's own record (iteration 0)")
    ap.add_argument("--out", default=None, help="default runs/calibration_<case>_r<res>")
    ap.add_argument("--arch", default="cpu")
    args = ap.parse_args(argv)
    case = ROOT / "configs" / f"{args.case}.yaml"
    cfg = load_case(case)
    out = Path(args.out or ROOT / "runs" / f"calibration_{args.case}_r{args.resolution}")
    out.mkdir(parents=True, exist_ok=True)

    def simulate(run: Path, *extra: str) -> None:
        run_case(case, run, args.resolution, *extra, end_time=args.end_time, arch=args.arch)

    run = Path(args.start_run) if args.start_run else out / "it0"
    if not args.start_run:
        simulate(run)
    iterations = []
    for i in range(args.iterations + 1):
        t, x_new, rep = pc.correct_from_run(
            cfg, run, args.gauge, tuple(args.window), max_gain=args.max_gain
        )
        info = json.loads((run / "run.json").read_text())
        rep.update(
            iteration=i,
            wall_s=run_wall_s(info.get("summary", {})),
            end_time=float(load_probe_csv(run / "probes/gauges.csv")["time"][-1]),
        )
        iterations.append(rep)
        (cm, tm), (ct, tt) = rep["measured_crest"], rep["target_linear_crest"]
        print(
            f"iteration {i}: {args.gauge} crest {cm:.4f} m @ {tm:.2f} s (design {ct:.4f} m"
            f" linear, {rep['target_second_order_crest']:.4f} m second order, @ {tt:.2f} s)",
            flush=True,
        )
        if i == args.iterations:
            break
        pc.write(out / f"record_it{i + 1}.csv", t, x_new, rep, cfg["case"]["name"])
        run = out / f"it{i + 1}"
        simulate(
            run,
            "--set",
            "wavemaker.source=file",
            "--set",
            f"wavemaker.file={(out / f'record_it{i + 1}.csv').resolve()}",
        )
    depth, g = cfg["case"]["reference_depth"], float(np.linalg.norm(cfg["physics"]["gravity"]))
    design = wm.from_config(cfg["wavemaker"], depth, g, source="focused")
    tt = np.arange(0.0, args.end_time, 0.01)
    x_g = {g["name"]: g["x"] for g in cfg["probes"]["gauges"]}[args.gauge]
    target = (tt, wm.linear_elevation(tt, design.state(tt)[0], x_g, depth, g))
    plot(iterations, target, out / f"calibration_{args.gauge}.png", args.gauge)
    rows = [
        f"# Paddle calibration of {args.case} at H/dx = {args.resolution}, gauge {args.gauge}",
        "",
        "| iteration | record | crest [m] @ t [s] | design crest"
        " (linear / 2nd order) [m] @ t [s] | raw gain T/M of the next correction |"
        " max stroke [m] | wall [s] |",
        "|---|---|---|---|---|---|---|",
    ]
    for it in iterations:
        (cm, tm), (ct, tt_) = it["measured_crest"], it["target_linear_crest"]
        rows.append(
            f"| {it['iteration']} | {Path(it['record']).name} | {cm:.4f} @ {tm:.2f} |"
            f" {ct:.4f} / {it['target_second_order_crest']:.4f} @ {tt_:.2f} |"
            f" {it['gain'][0]:.2f}-{it['gain'][1]:.2f} | {it['stroke'][0]:.4f} |"
            f" {it['wall_s'] or 0:.0f} |"
        )
    md = "\n".join(rows) + "\n"
    (out / "calibration.md").write_text(md)
    (out / "calibration.json").write_text(json.dumps(iterations, indent=1))
    print(md)
    return 0


if __name__ == "__main__":
    sys.exit(main())
