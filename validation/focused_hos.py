"""The focused group's gauges from fully nonlinear potential flow (HOS), against linear theory
and, optionally, SPH runs of the same record.

The flume's acceptance criterion asks for the SPH crest at WG1 within 0.05 s of linear theory;
at full amplitude SPH comes 0.10 s early. This script asks what fully nonlinear (non-breaking)
potential flow gives for the same paddle record, independently of SPH: `validation.hos` on a
long periodic line, the paddle at x = 0. Behind the paddle the record's linear wave field is
imposed at every step and released over `--relax` metres (a relaxation-zone wavemaker), so the
waves evolve nonlinearly from the paddle on, as in the flume; `--relax 0` instead starts the
linear field everywhere at t0 and lets it all evolve (a start-time bracket). Order 1 is linear
theory (a check of the set-up: it reproduces `wavemaker.linear_elevation`); orders 3-6 add the
nonlinear interactions; `--nu` adds SPH's artificial viscosity (alpha h c0 / 8). Writes
focused_hos.md/.json and a plot.

    python -m validation.focused_hos [--case configs/focused_h065.yaml] [--scale 1.0]
        [--orders 1,4] [--nu NU] [--relax 2 | --relax 0 --t0 0,4,8] [--runs RUN_DIR ...]
        [--out DIR]
"""

import argparse
import json
import sys
from pathlib import Path

import numpy as np

from taichi_sph.flume import paddle as wm
from taichi_sph.flume.crests import crests
from taichi_sph.setup.config import load_case
from validation.hos import HOS
from validation.references import T_CHAR, load_probe_csv

ROOT = Path(__file__).resolve().parents[1]

F_MAX = 2.5  # Hz: the record's content above this is noise


class LinearField:
    """Linear far-field waves of a paddle record (as wavemaker.linear_elevation): each Fourier
    component of the stroke is a progressive wave eta = Re[A exp(i(w t - k x))],
    A = i (H/S)(kh) X, with surface potential phi_s = Re[(i g / w) A exp(...)]."""

    def __init__(self, t_rec, x_p, depth: float, g: float):
        n, omega, k, waves = wm.stroke_waves(t_rec, x_p, depth, g)
        sel = (omega > 0) & (omega < 2 * np.pi * F_MAX)
        self.omega, self.k = omega[sel], k[sel]
        self.amp = 2.0 / n * waves[sel]  # the rfft's one-sided normalisation
        self.g = g

    def basis(self, x):
        """exp(-i k x) on the points x: reuse it for many times."""
        return np.exp(-1j * np.outer(x, self.k))

    def at(self, t: float, basis):
        """(eta, phi_s) at time t on the points of `basis`."""
        a = self.amp * np.exp(1j * self.omega * t)
        return np.real(basis @ a), np.real(basis @ (a * (1j * self.g / self.omega)))


def case_signal(case: Path, scale: float = 1.0):
    """(config, depth, g, paddle signal) of a focused case; scale != 1 synthesises its group at
    that times its linear crest (as benchmarks/focused_wave_study.py's `case:aS`)."""
    cfg = load_case(case)
    depth = cfg["case"]["reference_depth"]
    g = abs(cfg["physics"]["gravity"][-1])
    wmc = dict(cfg["wavemaker"])
    if scale != 1.0:
        wmc = {
            **wmc,
            "source": "focused",
            "focused": {**wmc["focused"], "crest": wmc["focused"]["crest"] * scale},
        }
    return cfg, depth, g, wm.from_config(wmc, depth, g, case.parent)


def hos_gauges(
    sig,
    depth: float,
    g: float,
    gauges: dict,
    t0: float,
    end_time: float,
    order: int = 4,
    length: float = 100.0,
    points: int = 2048,
    dt: float = 0.01,
    k_cut: float = 20.0,
    nu: float = 0.0,
    relax: float = 2.0,
):
    """HOS elevation at the gauges {name: x}: (times, {name: eta}) on a periodic line from
    -0.7 length to 0.3 length, the damping nu acting in x > 0 only.
    relax = 0: the record's linear field at t0 everywhere, 70 % of the line behind the paddle
    carrying the waves still to come, free to evolve nonlinearly from t0 on.
    relax = L > 0 [m]: behind the paddle the field is held to the linear one at every step,
    released smoothly over -L < x < 0, so nonlinear evolution starts at the paddle as in a flume
    (and waves leaving the line's far end are absorbed there)."""
    t_rec = np.arange(0.0, end_time + 20.0, 0.01)
    field = LinearField(t_rec, sig.state(t_rec)[0], depth, g)
    tank = HOS(length, points, depth, order=order, g=g, k_cut=k_cut, nu=nu)
    x0 = -0.7 * length
    x = tank.x + x0
    tank.damped = (x > 0).astype(float)  # a viscous flume starts at the paddle
    eta0, phi0 = field.at(t0, field.basis(x))
    after = None
    if relax > 0:
        zone = x < 0
        s = np.clip(-x[zone] / relax, 0.0, 1.0)
        weight = s * s * (3 - 2 * s)  # 1 far behind the paddle, 0 at it
        basis = field.basis(x[zone])

        def hold_behind_paddle(t, eta, phi):
            e, p = field.at(t, basis)
            eta, phi = eta.copy(), phi.copy()
            eta[zone] += weight * (e - eta[zone])
            phi[zone] += weight * (p - phi[zone])
            return eta, phi

        after = hold_behind_paddle

    t, p = tank.run(
        eta0, phi0, t0, end_time, dt, [xg - x0 for xg in gauges.values()], after_step=after
    )
    return t, dict(zip(gauges, p.values()))


def nearest_crest(t, eta, t_ref):
    tc, ac = crests(t, eta)
    if len(tc) == 0:
        return None
    m = int(np.argmin(np.abs(tc - t_ref)))
    return [float(ac[m]), float(tc[m])] if abs(tc[m] - t_ref) < 0.5 * T_CHAR else None


def largest_crest(t, eta):
    tc, ac = crests(t, eta)
    if len(tc) == 0:
        return None
    m = int(np.argmax(ac))
    return [float(ac[m]), float(tc[m])]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--case", default=str(ROOT / "configs" / "focused_h065.yaml"))
    ap.add_argument(
        "--scale",
        type=float,
        default=1.0,
        help="synthesise the case's focused group at this times its amplitude",
    )
    ap.add_argument("--t0", default="0", help="HOS start times [s]")
    ap.add_argument("--orders", default="1,4")
    ap.add_argument("--end-time", type=float, default=18.5)
    ap.add_argument("--length", type=float, default=100.0, help="periodic line [m]")
    ap.add_argument("--points", type=int, default=2048)
    ap.add_argument("--dt", type=float, default=0.01)
    ap.add_argument(
        "--k-cut",
        type=float,
        default=20.0,
        help="shortest wave kept [rad/m] (the record's 1 Hz is k = 4.1)",
    )
    ap.add_argument(
        "--nu",
        type=float,
        default=0.0,
        help="viscous damping [m^2/s], e.g. an SPH run's alpha h c0 / 8",
    )
    ap.add_argument(
        "--relax",
        type=float,
        default=2.0,
        help="> 0: hold the linear field behind the paddle, released over this "
        "length [m] (a wavemaker); 0: free linear start at t0",
    )
    ap.add_argument("--runs", nargs="*", default=[], help="SPH run directories to compare")
    ap.add_argument("--out", default=str(ROOT / "runs" / "focused_hos"))
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)

    case = Path(args.case)
    cfg, depth, g, sig = case_signal(case, args.scale)
    gauges = {q["name"]: q["x"] for q in cfg["probes"]["gauges"]}

    t_rec = np.arange(0.0, args.end_time + 20.0, 0.01)
    x_p = sig.state(t_rec)[0]
    result = {
        "case": case.name,
        "scale": args.scale,
        "depth": depth,
        "nu": args.nu,
        "relax": args.relax,
        "line": [args.length, args.points],
        "dt": args.dt,
        "k_cut": args.k_cut,
        "gauges": {},
    }
    series = {}
    for name, xg in gauges.items():
        lin = wm.linear_elevation(t_rec, x_p, xg, depth, g)
        tl, al = crests(t_rec, lin)
        k = int(np.argmax(al))
        result["gauges"][name] = {"x": xg, "linear": [float(al[k]), float(tl[k])]}
        series[("linear", name)] = (t_rec, lin)

    for t0 in [float(v) for v in args.t0.split(",")]:
        for order in [int(v) for v in args.orders.split(",")]:
            tag = (
                f"HOS M={order}, t0={t0:g} s"
                + (f", nu={args.nu:g}" if args.nu else "")
                + (f", relax {args.relax:g} m" if args.relax else "")
            )
            try:
                t, p = hos_gauges(
                    sig,
                    depth,
                    g,
                    gauges,
                    t0,
                    args.end_time,
                    order,
                    args.length,
                    args.points,
                    args.dt,
                    args.k_cut,
                    args.nu,
                    args.relax,
                )
            except FloatingPointError as e:
                print(f"{tag}: {e}")
                continue
            for name, eta in p.items():
                row = result["gauges"][name]
                series[(tag, name)] = (t, eta)
                c = nearest_crest(t, eta, row["linear"][1])
                row[tag] = c
                row[f"{tag}, largest"] = largest_crest(t, eta)
                if c:
                    print(
                        f"{tag} {name}: {c[0]:.4f} m @ {c[1]:.3f} s"
                        f" ({c[1] - row['linear'][1]:+.3f} s against linear)"
                    )
    for run in args.runs:
        d = load_probe_csv(Path(run) / "probes/gauges.csv")
        tag = f"SPH {Path(run).name}"
        for name, row in result["gauges"].items():
            if name in d:
                series[(tag, name)] = (d["time"], d[name])
                row[tag] = nearest_crest(d["time"], d[name], row["linear"][1])
                if d["time"][-1] > row["linear"][1] + 0.5 * T_CHAR:  # the group has passed
                    row[f"{tag}, largest"] = largest_crest(d["time"], d[name])

    (out / "focused_hos.json").write_text(json.dumps(result, indent=1))
    md = table(result)
    (out / "focused_hos.md").write_text(md + "\n")
    print(md)
    plot(result, series, out / "focused_hos.png", args.end_time)
    return 0


def table(result: dict) -> str:
    tags = sorted({k for r in result["gauges"].values() for k in r if k not in ("x", "linear")})
    rows = [
        "| gauge | linear crest [m] @ t [s] | model | crest [m] @ t [s] | height vs linear |"
        " timing vs linear [s] |",
        "|---|---|---|---|---|---|",
    ]
    for name, r in result["gauges"].items():
        al, tl = r["linear"]
        for tag in tags:
            if tag not in r:
                continue
            c = r[tag]
            cell = (
                f"{c[0]:.4f} @ {c[1]:.3f} | {100 * (c[0] / al - 1):+.1f} % | {c[1] - tl:+.3f}"
                if c
                else "- | - | -"
            )
            rows.append(f"| {name} | {al:.4f} @ {tl:.3f} | {tag} | {cell} |")
    return "\n".join(rows)


def plot(result: dict, series: dict, path: Path, t_end: float) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = list(result["gauges"])
    fig, axes = plt.subplots(len(names), 1, figsize=(11, 2.4 * len(names)), sharex=True)
    for ax, name in zip(np.atleast_1d(axes), names):
        for (tag, gname), (t, e) in series.items():
            if gname == name and "M=1," not in tag:  # order 1 is the linear curve
                ax.plot(t, e, "k--" if tag == "linear" else "-", lw=1, label=tag)
        ax.set_ylabel(f"{name} (x = {result['gauges'][name]['x']} m)\neta [m]")
        ax.set_xlim(max(0.0, t_end - 8.0), t_end)
    np.atleast_1d(axes)[0].legend(loc="upper left", fontsize=7, ncol=3)
    np.atleast_1d(axes)[-1].set_xlabel("t [s]")
    fig.suptitle(
        f"{result['case']} (amplitude x {result['scale']:g}): linear theory, "
        "fully nonlinear potential flow (HOS) and SPH"
    )
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    sys.exit(main())
