"""The focused group's gauges from fully nonlinear potential flow (HOS), against linear theory
and, optionally, SPH runs of the same record.

Issue 3 asks for the SPH crest at WG1 within 0.05 s of linear theory; at full amplitude SPH
comes 0.09-0.10 s early. This script asks what inviscid, fully nonlinear (non-breaking) wave
physics gives for the same paddle record, independently of SPH: `validation.hos` propagates the
linear wave field of the record, taken at a start time t0 over a long periodic line (the part
not yet generated lies behind the paddle, x < 0, as the waves the record will send), to the
gauges. Order 1 is linear theory (a check of the set-up: it must reproduce
`wavemaker.linear_elevation`); orders 3-5 add the nonlinear interactions. The start time is a
modelling choice (before t0 the waves evolve linearly, after it also behind the paddle), so it is
varied. Writes focused_hos.md/.json and a plot.

    python validation/focused_hos.py [--case configs/focused_h065.yaml] [--scale 1.0]
        [--t0 0,4] [--orders 1,3,4] [--runs RUN_DIR ...] [--out DIR]
"""
import argparse
import json
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from benchmarks.focused_wave_study import T_CHAR, crests  # noqa: E402
from taichi_sph import wavemaker as wm  # noqa: E402
from taichi_sph.config import load_case  # noqa: E402
from validation.hos import HOS  # noqa: E402
from validation.references import load_probe_csv  # noqa: E402

F_MAX = 2.5  # Hz: the record's content above this is noise


def linear_field(t_rec, x_p, depth: float, g: float, t0: float, x):
    """Linear eta(x, t0) and surface potential phi_s(x, t0) of a paddle record (far field, as
    wavemaker.linear_elevation): each Fourier component of the stroke is a progressive wave
    eta = Re[A exp(i(w t - k x))], A = i (H/S)(kh) X, with phi_s = Re[(i g / w) A exp(...)]."""
    dt = t_rec[1] - t_rec[0]
    n = 3 * len(t_rec)  # zero padding: the record does not repeat inside the window
    spec = np.fft.rfft(np.asarray(x_p, float) - x_p[0], n)
    omega = 2 * np.pi * np.fft.rfftfreq(n, dt)
    sel = (omega > 0) & (omega < 2 * np.pi * F_MAX)
    omega, spec = omega[sel], spec[sel]
    k = wm.wavenumber(omega, depth, g)
    amp = 2.0 / n * 1j * wm.piston_transfer(k * depth) * spec
    eta = np.zeros_like(x)
    phi = np.zeros_like(x)
    for lo in range(0, len(omega), 256):  # chunks keep the (x, omega) arrays small
        s = slice(lo, lo + 256)
        e = amp[s] * np.exp(1j * (omega[s] * t0 - np.outer(x, k[s])))
        eta += np.real(e.sum(1))
        phi += np.real((e * (1j * g / omega[s])).sum(1))
    return eta, phi


def case_signal(case: Path, scale: float = 1.0):
    """(config, depth, g, paddle signal) of a focused case; scale != 1 synthesises its group at
    that times its linear crest (as benchmarks/focused_wave_study.py's `case:aS`)."""
    cfg = load_case(case)
    depth = cfg["case"]["reference_depth"]
    g = abs(cfg["physics"]["gravity"][-1])
    wmc = dict(cfg["wavemaker"])
    if scale != 1.0:
        wmc = {**wmc, "source": "focused",
               "focused": {**wmc["focused"], "crest": wmc["focused"]["crest"] * scale}}
    return cfg, depth, g, wm.from_config(wmc, depth, g, case.parent)


def hos_gauges(sig, depth: float, g: float, gauges: dict, t0: float, end_time: float,
               order: int = 4, length: float = 100.0, points: int = 2048, dt: float = 0.01,
               k_cut: float = 20.0, nu: float = 0.0):
    """HOS elevation at the gauges {name: x}: (times, {name: eta}), the record's linear field at
    t0 on a periodic line from -0.7 length to 0.3 length (70 % of it behind the paddle); the
    damping nu acts in x > 0 only."""
    t_rec = np.arange(0.0, end_time + 20.0, 0.01)
    x_p = sig.state(t_rec)[0]
    tank = HOS(length, points, depth, order=order, g=g, k_cut=k_cut, nu=nu)
    x0 = -0.7 * length
    tank.damped = (tank.x + x0 > 0).astype(float)  # a viscous flume starts at the paddle
    eta0, phi0 = linear_field(t_rec, x_p, depth, g, t0, tank.x + x0)
    t, p = tank.run(eta0, phi0, t0, end_time, dt, [x - x0 for x in gauges.values()])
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
    ap.add_argument("--scale", type=float, default=1.0,
                    help="synthesise the case's focused group at this times its amplitude")
    ap.add_argument("--t0", default="0,4,8", help="HOS start times [s]")
    ap.add_argument("--orders", default="1,4")
    ap.add_argument("--end-time", type=float, default=18.5)
    ap.add_argument("--length", type=float, default=100.0, help="periodic line [m]")
    ap.add_argument("--points", type=int, default=2048)
    ap.add_argument("--dt", type=float, default=0.01)
    ap.add_argument("--k-cut", type=float, default=20.0,
                    help="shortest wave kept [rad/m] (the record's 1 Hz is k = 4.1)")
    ap.add_argument("--nu", type=float, default=0.0,
                    help="viscous damping [m^2/s], e.g. an SPH run's alpha h c0 / 8")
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
    result = {"case": case.name, "scale": args.scale, "depth": depth, "nu": args.nu,
              "line": [args.length, args.points], "dt": args.dt, "k_cut": args.k_cut,
              "gauges": {}}
    series = {}
    for name, xg in gauges.items():
        lin = wm.linear_elevation(t_rec, x_p, xg, depth, g)
        tl, al = crests(t_rec, lin)
        k = int(np.argmax(al))
        result["gauges"][name] = {"x": xg, "linear": [float(al[k]), float(tl[k])]}
        series[("linear", name)] = (t_rec, lin)

    for t0 in [float(v) for v in args.t0.split(",")]:
        for order in [int(v) for v in args.orders.split(",")]:
            tag = f"HOS M={order}, t0={t0:g} s" + (f", nu={args.nu:g}" if args.nu else "")
            try:
                t, p = hos_gauges(sig, depth, g, gauges, t0, args.end_time, order, args.length,
                                  args.points, args.dt, args.k_cut, args.nu)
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
                    print(f"{tag} {name}: {c[0]:.4f} m @ {c[1]:.3f} s"
                          f" ({c[1] - row['linear'][1]:+.3f} s against linear)")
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
    rows = ["| gauge | linear crest [m] @ t [s] | model | crest [m] @ t [s] | height vs linear |"
            " timing vs linear [s] |", "|---|---|---|---|---|---|"]
    for name, r in result["gauges"].items():
        al, tl = r["linear"]
        for tag in tags:
            c = r.get(tag)
            if tag not in r:
                continue
            cell = (f"{c[0]:.4f} @ {c[1]:.3f} | {100 * (c[0] / al - 1):+.1f} % |"
                    f" {c[1] - tl:+.3f}" if c else "- | - | -")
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
    fig.suptitle(f"{result['case']} (amplitude x {result['scale']:g}): linear theory, "
                 "fully nonlinear potential flow (HOS) and SPH")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    sys.exit(main())
