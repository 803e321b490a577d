"""Where the regular wave loses height: generation or propagation (paper 4.1).

Runs the regular wave of configs/regular_h050.yaml (H = 0.5 m, T = 1.5 s, 0.1 m) in a flume of
its own (20 m by default, the 5 m absorber at its end, a one-period ramp, the plain piston-theory
stroke) with gauges from 0.5 m to 5 m behind the paddle, and tabulates the steady wave height at
each gauge: the harmonic fit at the paddle frequency per period, averaged over the periods after
the front's (the first period of a ramped train overshoots) that end before a reflection from
the absorber's entry edge could be back (at c_g). Next to it, the decay the artificial viscosity
alone predicts (nu = alpha h c0 / 8, a ~ exp(-2 nu k^2 x / c_g)). Near the paddle the height
tests the generation (linear piston theory, evanescent modes gone beyond ~h); its fall along the
flume, less the viscous estimate, is what the rest of the scheme dissipates.

    python -m benchmarks.wave_decay_study [--resolution 25] [--alpha A] [--length 20]
        [--end-time 12] [--set KEY=VALUE ...] [--tag NAME] [--out DIR] [--skip-run]

Each run is out/<tag> (default tag: h<res>_alpha<A>); the table is out/<tag>.md and .json.
At H/dx = 25 a run takes ~9 min on 2 cores (20 m, 12 s), at 50 about an hour.
"""

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np

from benchmarks.regular_wave_study import harmonic, reflection_back
from taichi_sph.flume import paddle as wm
from taichi_sph.setup.config import load_case
from validation.references import load_probe_csv, run_viscosity
from validation.runs import simulate

ROOT = Path(__file__).resolve().parents[1]

CASE = ROOT / "configs" / "regular_h050.yaml"
GAUGES = (0.5, 1.0, 1.5, 2.0, 3.0, 4.0, 5.0)


def flume(length: float, end_time: float) -> list[str]:
    """The case's flume cut (or stretched) to `length` m, its 5 m absorber (2 m ramp) at the
    end, a one-period ramp, plain piston theory (the height asked for at the paddle, not at
    WG1 as in the case) and gauges GAUGES behind the paddle."""
    return [
        f"case.end_time={end_time!r}",
        "wavemaker.regular.ramp=1.5",
        "wavemaker.regular.target_x=null",
        f"fluid.0.box=[0.0, 0.0, {length!r}, 0.5]",
        f"walls.0.box=[-0.3, 0.0, {length!r}, 0.9]",
        f"absorbers.0.box=[{length - 5.0!r}, -0.2, {length!r}, 1.2]",
        "probes.gauges=[" + ", ".join(f"{{name: G{x:g}, x: {x}}}" for x in GAUGES) + "]",
        "probes.velocity=[]",
        "output.snapshot_interval=5.0",
    ]


def analyse(run: Path, cfg: dict, length: float) -> dict:
    reg = cfg["wavemaker"]["regular"]
    depth, H, T, ramp = cfg["case"]["reference_depth"], reg["height"], reg["period"], reg["ramp"]
    omega = 2 * math.pi / T
    cg = float(wm.group_velocity(omega, depth))
    info = json.loads((run / "run.json").read_text())
    nu = run_viscosity(run, cfg)

    def height(a):  # twice the amplitude of the harmonic fit over the period from a
        sel = (t >= a) & (t < a + T)
        return 2.0 * abs(harmonic(t[sel], d[g["name"]][sel], omega))

    d = load_probe_csv(run / "probes/gauges.csv")
    t = d["time"]
    rows = []
    for g in cfg["probes"]["gauges"]:
        x = g["x"]
        t_end = min(t[-1], reflection_back(x, length - 5.0, cg))  # absorber: last 5 m
        starts = np.arange(ramp + x / cg + T, t_end - T + 1e-9, T)  # after the front's period
        heights = [height(a) for a in starts]
        if not heights:
            continue
        rows.append(
            {
                "name": g["name"],
                "x": x,
                "height": float(np.mean(heights)),
                "periods": len(heights),
                "error": float(np.mean(heights)) / H - 1,
                "viscous_estimate": float(wm.viscous_decay(omega, depth, nu, x)) - 1,
            }
        )
    return {
        "nu": nu,
        "alpha": cfg["scheme"]["alpha"],
        "dx": info["dx"],
        "gauges": rows,
        "wall_s": info.get("summary", {}).get("run_wall_s"),
    }


def table(res: dict, title: str) -> str:
    out = [
        title,
        "",
        f"artificial viscosity nu = {res['nu']:.3g} m^2/s (alpha = {res['alpha']:g})",
        "",
        "| gauge | x [m] | steady height [m] | error | viscous estimate | periods |",
        "|---|---|---|---|---|---|",
    ]
    for g in res["gauges"]:
        out.append(
            f"| {g['name']} | {g['x']:g} | {g['height']:.4f} | {100 * g['error']:+.1f} % |"
            f" {100 * g['viscous_estimate']:+.1f} % | {g['periods']} |"
        )
    if len(res["gauges"]) > 1:
        a, b = res["gauges"][0], res["gauges"][-1]
        fall = b["height"] / a["height"] - 1
        visc = (1 + b["viscous_estimate"]) / (1 + a["viscous_estimate"]) - 1
        out += [
            "",
            f"from {a['x']:g} m to {b['x']:g} m: {100 * fall:+.1f} % "
            f"(viscous estimate {100 * visc:+.1f} %, the rest {100 * (fall - visc):+.1f} %)",
        ]
    return "\n".join(out)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--resolution", default="25")
    ap.add_argument(
        "--length",
        type=float,
        default=20.0,
        help="flume length [m]; the absorber takes its last 5 m (default 20: no"
        " reflection reaches the gauges before 12 s)",
    )
    ap.add_argument("--end-time", type=float, default=12.0, help="[s]")
    ap.add_argument("--alpha", type=float, help="scheme.alpha (default: the case's)")
    ap.add_argument("--set", action="append", default=[], help="more KEY=VALUE overrides")
    ap.add_argument("--tag", help="run and table name (default h<res>_alpha<A>)")
    ap.add_argument("--out", default=str(ROOT / "runs" / "wave_decay_study"))
    ap.add_argument("--arch", default="cpu")
    ap.add_argument("--skip-run", action="store_true", help="analyse an existing run only")
    args = ap.parse_args(argv)
    sets = flume(args.length, args.end_time)
    sets += [f"scheme.alpha={args.alpha!r}"] if args.alpha is not None else []
    sets += args.set
    cfg = load_case(CASE, sets)
    tag = args.tag or f"h{args.resolution}_alpha{cfg['scheme']['alpha']:g}"
    out = Path(args.out)
    run = out / tag
    if not args.skip_run:
        extra = [a for s_ in sets for a in ("--set", s_)]
        simulate(CASE, run, args.resolution, *extra, arch=args.arch)
    if not (run / "probes/gauges.csv").is_file():
        print(f"no run in {run}", file=sys.stderr)
        return 1
    res = analyse(run, cfg, args.length)
    md = table(
        res,
        f"Regular wave in a {args.length:g} m flume, H/dx = {args.resolution}, run {tag}"
        + (f" ({', '.join(args.set)})" if args.set else ""),
    )
    out.mkdir(parents=True, exist_ok=True)
    (out / f"{tag}.json").write_text(json.dumps(res, indent=1))
    (out / f"{tag}.md").write_text(md + "\n")
    print(md)
    return 0


if __name__ == "__main__":
    sys.exit(main())
