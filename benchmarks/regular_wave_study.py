"""Regular-wave resolution study (paper 4.1, Figs. 2-4).

Runs configs/regular_h050.yaml (H = 0.5 m, T = 1.5 s, wave height 0.1 m asked for at WG1) at
the given H/dx and compares the gauges and velocity probes with linear piston theory for the
case's stroke:
- wave height at each gauge: harmonic fit at the paddle frequency over five periods that start
  when the ramped wave train has arrived (ramp + x / c_g); in the case's 20.5 m flume a
  reflection from the absorber's entry (14.85 m) is back at WG1 from 16.3 s, after its
  7.9-15.4 s window (WG3's 10.9-18.4 s window is reached from 13.3 s: flagged in the table);
- period: mean interval of zero up-crossings in the same window;
- phase: lag of the fitted harmonic behind the linear prediction of the same paddle record
  (taichi_sph.wavemaker.linear_elevation), in seconds;
- horizontal velocity amplitude at V1 / V2 against linear theory at 0.2 m below still water;
- whether each window ends before the train's front, reflected at the absorber's entry, can be
  back at the gauge ((2 x_absorber - x) / c_g; the table flags windows it falls inside);
- reflection coefficient of the absorber from the R1/R2 gauge pair (Goda & Suzuki 1976) over the
  last two periods of the run, when the reflection from the whole absorber has come back.
Writes regular_wave_study.png (elevations and velocities against linear theory), .json and .md.

    python -m benchmarks.regular_wave_study [--resolutions 25,50] [--out DIR] [--skip-run]
        [--alpha A] [--absorber-nu NU] [--end-time T]

--alpha A runs with scheme.alpha = A (the absorber keeps its own): alpha = 0 takes the artificial
viscosity out of the flume, so what is left of the height deficit is not viscous.
--absorber-nu NU gives the absorber a kinematic viscosity [m^2/s] instead of alpha = 0.6
(absorbers[0].nu; 0.066 m^2/s is what alpha = 0.6 is at H/dx = 25), so its absorption does not
fall as the resolution rises. --end-time shortens the runs (18.5 s is needed for WG3 and the
reflection; 15.6 s covers WG1 and V1). --set passes further overrides and --tag names the runs,
e.g. plain piston theory (the height asked for at the paddle; the table's decay estimate then
has no stroke gain in it) in the 17.7 m flume of the first studies, where the
absorber's reflection is back at WG1 from 12.3 s:

    python -m benchmarks.regular_wave_study --resolutions 50 --tag _plain17.7 \
        --set wavemaker.regular.target_x=null --set "fluid.0.box=[0.0, 0.0, 17.7, 0.5]" \
        --set "walls.0.box=[-0.3, 0.0, 17.7, 0.9]" --set "absorbers.0.box=[12.05, -0.2, 17.7, 1.2]"
"""

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np

from taichi_sph.flume import paddle as wm
from taichi_sph.setup.config import load_case
from validation.references import load_probe_csv, run_viscosity, run_wall_s
from validation.runs import simulate

ROOT = Path(__file__).resolve().parents[1]

CASE = ROOT / "configs" / "regular_h050.yaml"
PERIODS = 5


def harmonic(t, y, omega):
    """Complex amplitude Z of y ~ Re[Z exp(i omega t)] + c by least squares."""
    a = np.column_stack([np.cos(omega * t), -np.sin(omega * t), np.ones_like(t)])
    c, *_ = np.linalg.lstsq(a, y, rcond=None)
    return c[0] + 1j * c[1]


def mean_period(t, y):
    s = np.sign(y - y.mean())
    k = np.nonzero((s[:-1] < 0) & (s[1:] >= 0))[0]
    tc = t[k] - y[k] * (t[k + 1] - t[k]) / (y[k + 1] - y[k])  # linear crossing times
    return float(np.diff(tc).mean()) if len(tc) > 1 else float("nan")


def reflection_back(x: float, x_absorber: float, cg: float) -> float:
    """Time the front of a train started at t = 0, reflected at the absorber's entry x_absorber,
    can be back at x (travelling at c_g)."""
    return (2.0 * x_absorber - x) / cg


def analyse(run: Path, cfg: dict) -> dict:
    reg = cfg["wavemaker"]["regular"]
    depth, H, T, ramp = cfg["case"]["reference_depth"], reg["height"], reg["period"], reg["ramp"]
    omega = 2 * math.pi / T
    k = float(wm.wavenumber(omega, depth))
    cg = float(wm.group_velocity(omega, depth))
    nu = run_viscosity(run, cfg)
    sig = wm.RegularSignal(H, T, depth, ramp, reg["second_order"], target_x=reg["target_x"], nu=nu)
    gauges = load_probe_csv(run / "probes/gauges.csv")
    vel = load_probe_csv(run / "probes/velocity.csv")
    t = gauges["time"]
    t_lin = np.arange(0.0, t[-1] + 10.0, 0.005)
    x_lin = sig.state(t_lin)[0]
    res = {"gauges": {}, "velocity": {}}
    x_abs = min((a["box"][0] for a in cfg["absorbers"]), default=math.inf)
    for g in cfg["probes"]["gauges"]:
        name, x = g["name"], g["x"]
        t0 = ramp + x / cg
        t_back = reflection_back(x, x_abs, cg)
        sel = (t >= t0) & (t <= t0 + PERIODS * T)
        if sel.sum() < 20 or t[sel][-1] < t0 + PERIODS * T - 0.1:
            continue
        z = harmonic(t[sel], gauges[name][sel], omega)
        lin = np.interp(t[sel], t_lin, wm.linear_elevation(t_lin, x_lin, x, depth))
        z_lin = harmonic(t[sel], lin, omega)
        lag = -np.angle(z / z_lin) / omega
        res["gauges"][name] = {
            "x": x,
            "window": [t0, t0 + PERIODS * T],
            "reflection_back_s": t_back,
            "reflection_free": bool(t0 + PERIODS * T <= t_back),
            "height": 2 * abs(z),
            "height_error": 2 * abs(z) / H - 1,
            "period": mean_period(t[sel], gauges[name][sel]),
            "period_error": mean_period(t[sel], gauges[name][sel]) / T - 1,
            "phase_lag_s": float(lag),
            "viscous_estimate": sig.gain * float(wm.viscous_decay(omega, depth, nu, x)) - 1,
        }
    for v in cfg["probes"]["velocity"]:
        name, (x, y) = v["name"], v["position"]
        t0 = ramp + x / cg
        tv = vel["time"]
        sel = (tv >= t0) & (tv <= t0 + PERIODS * T)
        if tv[sel].size < 20 or tv[sel][-1] < t0 + PERIODS * T - 0.1:
            continue
        amp = abs(harmonic(tv[sel], vel[f"{name}_u"][sel], omega))
        lin = wm.linear_velocity_amplitude(H, T, depth, y - depth)
        res["velocity"][name] = {"u_amplitude": amp, "linear": lin, "error": amp / lin - 1}
    g = res["gauges"]
    if "WG1" in g and "WG3" in g:
        res["wg3_over_wg1"] = g["WG3"]["height"] / g["WG1"]["height"]
    if "R1" in gauges and "R2" in gauges:  # Goda & Suzuki: Z_j = I e^{-ikx_j} + R e^{ikx_j}
        x1, x2 = (
            next(q["x"] for q in cfg["probes"]["gauges"] if q["name"] == n) for n in ("R1", "R2")
        )
        sel = t >= t[-1] - 2 * T
        z1, z2 = (harmonic(t[sel], gauges[n][sel], omega) for n in ("R1", "R2"))
        det = 2j * math.sin(k * (x2 - x1))
        inc = (z1 * np.exp(1j * k * x2) - z2 * np.exp(1j * k * x1)) / det
        ref = (z2 * np.exp(-1j * k * x1) - z1 * np.exp(-1j * k * x2)) / det
        # the ramped train's full height must have gone to the absorber and come back
        back = ramp + reflection_back(min(x1, x2), x_abs, cg)
        res["reflection"] = {
            "window": [float(t[sel][0]), float(t[-1])],
            "incident_height": 2 * abs(inc),
            "reflected_height": 2 * abs(ref),
            "coefficient": abs(ref) / abs(inc),
            "full_reflection_back_s": back,
            "valid": bool(t[sel][0] >= back),
        }
    res["target"] = {"height": H, "period": T, "depth": depth, "kh": k * depth}
    return res


def plot(results: dict, runs: dict, cfg: dict, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    reg = cfg["wavemaker"]["regular"]
    depth = cfg["case"]["reference_depth"]
    sig = wm.RegularSignal(reg["height"], reg["period"], depth, reg["ramp"], reg["second_order"])
    names = [g["name"] for g in cfg["probes"]["gauges"] if g["name"].startswith("WG")]
    fig, axes = plt.subplots(len(names) + 2, 1, figsize=(11, 2.3 * (len(names) + 2)), sharex=True)
    t_lin = np.arange(0.0, cfg["case"]["end_time"] + 10.0, 0.005)
    x_lin = sig.state(t_lin)[0]
    for ax, name in zip(axes, names):
        x = next(g["x"] for g in cfg["probes"]["gauges"] if g["name"] == name)
        lin = wm.linear_elevation(t_lin, x_lin, x, depth)
        ax.plot(t_lin, lin, "k--", lw=1, label="linear theory")
        for res, run in runs.items():
            d = load_probe_csv(run / "probes/gauges.csv")
            ax.plot(d["time"], d[name], lw=1, label=f"SPH H/dx = {res}")
        ax.set_ylabel(f"{name} eta [m]")
        ax.set_xlim(0, cfg["case"]["end_time"])
    for ax, v in zip(axes[len(names) :], cfg["probes"]["velocity"]):
        amp = wm.linear_velocity_amplitude(
            reg["height"], reg["period"], depth, v["position"][1] - depth
        )
        ax.axhline(amp, color="k", ls=":", lw=1, label="linear amplitude")
        ax.axhline(-amp, color="k", ls=":", lw=1)
        for res, run in runs.items():
            d = load_probe_csv(run / "probes/velocity.csv")
            ax.plot(d["time"], d[f"{v['name']}_u"], lw=1, label=f"u, H/dx = {res}")
            ax.plot(d["time"], d[f"{v['name']}_v"], lw=0.8, alpha=0.6, label=f"v, H/dx = {res}")
        ax.set_ylabel(f"{v['name']} [m/s]")
    axes[0].legend(loc="upper left", fontsize=7, ncol=4)
    axes[-1].legend(loc="upper left", fontsize=7, ncol=4)
    axes[-1].set_xlabel("t [s]")
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def table(results: dict) -> str:
    rows = [
        "| H/dx | gauge | height [m] | error | artificial-viscosity decay estimate |"
        " period [s] | error | phase lag [s] | window [s] (reflection back at) |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for res, r in results.items():
        for name, g in r["gauges"].items():
            back = g.get("reflection_back_s", math.inf)
            flag = "" if g.get("reflection_free", True) else ", inside"
            rows.append(
                f"| {res} | {name} | {g['height']:.4f} | {100 * g['height_error']:+.1f} % |"
                f" {100 * g['viscous_estimate']:+.1f} % |"
                f" {g['period']:.4f} | {100 * g['period_error']:+.2f} % |"
                f" {g['phase_lag_s']:+.3f} |"
                f" {g['window'][0]:.1f}-{g['window'][1]:.1f} ({back:.1f}{flag}) |"
            )
    rows += [
        "",
        "| H/dx | WG3/WG1 | V1 u amplitude (linear) | V2 u amplitude (linear) |"
        " reflection coefficient |",
        "|---|---|---|---|---|",
    ]
    for res, r in results.items():
        v = r["velocity"]
        cell = [
            f"{v[n]['u_amplitude']:.4f} ({v[n]['linear']:.4f}, {100 * v[n]['error']:+.1f} %)"
            if n in v
            else "-"
            for n in ("V1", "V2")
        ]
        refl = r.get("reflection", {})
        if "coefficient" not in refl:
            refl_cell = "-"
        elif refl.get("valid", True):
            refl_cell = f"{refl['coefficient']:.3f}"
        else:
            refl_cell = (
                f"not measured: back at R1 from {refl['full_reflection_back_s']:.1f} s, "
                f"after the last two periods' start ({refl['window'][0]:.1f} s)"
            )
        ratio = f"{r['wg3_over_wg1']:.3f}" if "wg3_over_wg1" in r else "-"
        rows.append(f"| {res} | {ratio} | {cell[0]} | {cell[1]} | {refl_cell} |")
    rows += [
        "",
        "Acceptance (stated for H/dx = 50): WG1 height within 5 %, WG3/WG1 >= 0.93,"
        " period within 1 % (every gauge), V1 u amplitude within 10 %.",
    ]
    for res, r in results.items():
        checks = acceptance(r)
        rows.append(
            f"- H/dx = {res}: "
            + ", ".join(
                f"{k} {'not measured' if v is None else 'passes' if v else 'fails'}"
                for k, v in checks.items()
            )
        )
    return "\n".join(rows)


def acceptance(r: dict) -> dict:
    g, v = r["gauges"], r["velocity"]
    """Pass (True), fail (False) or not measured in the run (None) for each criterion."""
    ratio = r.get("wg3_over_wg1")
    return {
        "WG1 height": abs(g["WG1"]["height_error"]) <= 0.05 if "WG1" in g else None,
        "WG3/WG1": None if ratio is None else ratio >= 0.93,
        "period": all(abs(q["period_error"]) <= 0.01 for q in g.values()) if g else None,
        "V1 amplitude": abs(v["V1"]["error"]) <= 0.10 if "V1" in v else None,
    }


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--resolutions", default="25,50")
    ap.add_argument("--out", default=str(ROOT / "runs" / "regular_wave_study"))
    ap.add_argument("--arch", default="cpu")
    ap.add_argument("--skip-run", action="store_true", help="analyse existing runs only")
    ap.add_argument("--alpha", type=float, help="scheme.alpha for the runs (default: the case's)")
    ap.add_argument("--absorber-nu", type=float, help="absorbers[0].nu for the runs [m^2/s]")
    ap.add_argument("--end-time", type=float, help="case.end_time for the runs [s]")
    ap.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="more overrides for the runs (e.g. a longer flume)",
    )
    ap.add_argument("--tag", help="suffix of the run folders and tables (default from the options)")
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    sets, tag = [], ""
    if args.alpha is not None:
        sets.append(f"scheme.alpha={args.alpha!r}")
        tag += f"_alpha{args.alpha:g}"
    if args.absorber_nu is not None:
        sets.append(f"absorbers.0.nu={args.absorber_nu!r}")
        tag += f"_nu{args.absorber_nu:g}"
    sets += args.set
    if args.tag is not None:
        tag = args.tag
    cfg = load_case(CASE, sets)
    runs, results = {}, {}
    for res in [r.strip() for r in args.resolutions.split(",") if r.strip()]:
        run = out / f"h{res}{tag}"
        if not args.skip_run:
            extra = [a for s_ in sets for a in ("--set", s_)]
            if args.end_time is not None:
                extra += ["--end-time", str(args.end_time)]
            simulate(CASE, run, res, *extra, arch=args.arch)
        if not (run / "probes/gauges.csv").is_file():
            print(f"H/dx = {res}: no run in {run}", file=sys.stderr)
            continue
        runs[res] = run
        results[res] = analyse(run, cfg)
        info = json.loads((run / "run.json").read_text()) if (run / "run.json").is_file() else {}
        results[res]["wall_s"] = run_wall_s(info.get("summary", {}))
        results[res]["steps"] = info.get("summary", {}).get("steps")
        results[res]["particles"] = info.get("particles")
    if not results:
        return 1
    stem = f"regular_wave_study{tag}"
    plot(results, runs, cfg, out / f"{stem}.png")
    (out / f"{stem}.json").write_text(json.dumps(results, indent=1, default=float))
    md = table(results)
    if sets:
        md = f"Runs with {', '.join(sets)}\n\n" + md
    (out / f"{stem}.md").write_text(md + "\n")
    print(md)
    print(f"wrote {out / (stem + '.png')}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
