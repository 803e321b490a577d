"""Freak-wave (focused group) study of the numerical flume (paper 4.2, Fig. 6).

Runs configs/focused_hXXX.yaml (no platform) at the given H/dx and compares the gauges with
linear theory of the same paddle record (taichi_sph.wavemaker.linear_elevation):
- the largest linear crest at each gauge (height above still water, time) and the SPH crest
  nearest to it in time (within half the characteristic period): height error, timing error;
- the largest SPH crest and its time (the paper's "WG3 crest ~ 0.19 m");
- the same linear prediction damped by the artificial viscosity alone (nu = alpha h c0 / 8 in
  2D, each component a ~ exp(-2 nu k^2 x / c_g)): what linear waves would lose to the scheme's
  dissipation at this resolution, so the rest of the difference is nonlinearity.
Crest times are refined by a parabola through the three samples around each maximum.
A case written `focused_h065:a0.5` runs the same group synthesised at half its amplitude
(wavemaker.source = focused, crest x 0.5): nearly linear waves, which show how much of the
difference at full amplitude is nonlinear physics rather than the scheme.
Writes focused_wave_study.md/.json and one plot per case (gauges against both predictions).

    python -m benchmarks.focused_wave_study [--cases focused_h065,focused_h065:a0.5]
        [--resolutions 25,50]
        [--end-time 18.5] [--out runs/focused_wave_study] [--skip-run]
"""

import argparse
import json
import sys
from pathlib import Path

import numpy as np

from taichi_sph.flume import paddle as wm
from taichi_sph.flume.crests import crests
from taichi_sph.setup.config import load_case
from validation.references import T_CHAR, load_probe_csv, run_viscosity, run_wall_s
from validation.runs import simulate

ROOT = Path(__file__).resolve().parents[1]

CREST_TOL, TIME_TOL = 0.10, 0.05  # acceptance at WG1: 10 % crest, 0.05 s timing


def run_signal(run: Path):
    """The run's own resolved case (overrides included) and its paddle signal."""
    info = json.loads((run / "run.json").read_text())
    cfg = info["config"]
    depth = cfg["case"]["reference_depth"]
    g = abs(cfg["physics"]["gravity"][-1])
    case_dir = (ROOT / info["case_file"]).parent
    return cfg, depth, g, wm.from_config(cfg["wavemaker"], depth, g, case_dir)


def analyse(run: Path) -> dict:
    cfg, depth, g, sig = run_signal(run)
    gauges = load_probe_csv(run / "probes/gauges.csv")
    t = gauges["time"]
    t_lin = np.arange(0.0, t[-1] + 20.0, 0.005)
    x_lin = sig.state(t_lin)[0]
    nu = run_viscosity(run, cfg)
    out = {"nu_equivalent": nu, "end_time": float(t[-1]), "gauges": {}}
    for gcfg in cfg["probes"]["gauges"]:
        name, x = gcfg["name"], gcfg["x"]
        if name not in gauges:
            continue
        lin = wm.linear_elevation(t_lin, x_lin, x, depth, g)
        visc = wm.linear_elevation(t_lin, x_lin, x, depth, g, nu=nu)
        tl, al = crests(t_lin, lin)
        if len(tl) == 0:
            continue
        k = int(np.argmax(al))
        if tl[k] > t[-1] - 0.25 * T_CHAR:  # the run stopped before the group passed here
            out["gauges"][name] = {
                "x": x,
                "linear": [float(al[k]), float(tl[k])],
                "beyond_run": True,
            }
            continue
        tv, av = crests(t_lin, visc)
        kv = int(np.argmin(np.abs(tv - tl[k])))
        ts, as_ = crests(t, gauges[name])
        row = {
            "x": x,
            "linear": [float(al[k]), float(tl[k])],
            "linear_viscous": [float(av[kv]), float(tv[kv])],
        }
        if len(ts):
            m = int(np.argmin(np.abs(ts - tl[k])))
            if abs(ts[m] - tl[k]) < 0.5 * T_CHAR:
                row["sph_at_linear_crest"] = [float(as_[m]), float(ts[m])]
                row["crest_error"] = float(as_[m] / al[k] - 1)
                row["timing_error_s"] = float(ts[m] - tl[k])
            j = int(np.argmax(as_))
            row["sph_largest"] = [float(as_[j]), float(ts[j])]
        out["gauges"][name] = row
    w1 = out["gauges"].get("WG1", {})
    if "crest_error" in w1:
        out["wg1_pass"] = bool(
            abs(w1["crest_error"]) <= CREST_TOL and abs(w1["timing_error_s"]) <= TIME_TOL
        )
    return out


def plot(name: str, runs: dict, results: dict, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    cfg, depth, g, sig = run_signal(next(iter(runs.values())))
    t_end = max(r["end_time"] for r in results.values())
    t_lin = np.arange(0.0, t_end + 20.0, 0.005)
    x_lin = sig.state(t_lin)[0]
    names = [q["name"] for q in cfg["probes"]["gauges"]]
    fig, axes = plt.subplots(len(names), 1, figsize=(11, 2.4 * len(names)), sharex=True)
    for ax, q in zip(np.atleast_1d(axes), cfg["probes"]["gauges"]):
        if not any(q["name"] in results[r]["gauges"] for r in runs):
            continue
        ax.plot(
            t_lin,
            wm.linear_elevation(t_lin, x_lin, q["x"], depth, g),
            "k--",
            lw=1,
            label="linear theory",
        )
        for res, run in runs.items():
            nu = results[res]["nu_equivalent"]
            ax.plot(
                t_lin,
                wm.linear_elevation(t_lin, x_lin, q["x"], depth, g, nu=nu),
                ":",
                lw=1,
                label=f"linear, viscous decay of H/dx = {res}",
            )
            d = load_probe_csv(run / "probes/gauges.csv")
            if q["name"] in d:
                ax.plot(d["time"], d[q["name"]], lw=1.1, label=f"SPH H/dx = {res}")
        ax.set_ylabel(f"{q['name']} (x = {q['x']} m)\neta [m]")
        ax.set_xlim(max(0.0, t_end - 10.0), t_end)
    np.atleast_1d(axes)[0].legend(loc="upper left", fontsize=7, ncol=3)
    np.atleast_1d(axes)[-1].set_xlabel("t [s]")
    fig.suptitle(f"{name}: SPH gauges against linear theory of the paddle record")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def table(all_results: dict) -> str:
    rows = [
        "| case | H/dx | gauge | linear crest [m] @ t [s] | linear + viscous decay |"
        " SPH crest nearest [m] @ t [s] | crest error | timing error [s] |"
        " SPH largest crest [m] @ t [s] |",
        "|" + "---|" * 9,
    ]
    for case, results in all_results.items():
        for res, r in results.items():
            for name, q in r["gauges"].items():
                cell = lambda v: f"{v[0]:.4f} @ {v[1]:.2f}" if v else "-"  # noqa: E731
                if q.get("beyond_run"):
                    rows.append(
                        f"| {case} | {res} | {name} | {cell(q['linear'])} |"
                        f" after the run's end ({r['end_time']:.2f} s) | | | | |"
                    )
                    continue
                err = (
                    f"{100 * q['crest_error']:+.1f} % | {q['timing_error_s']:+.3f}"
                    if "crest_error" in q
                    else "- | -"
                )
                rows.append(
                    f"| {case} | {res} | {name} | {cell(q['linear'])} |"
                    f" {cell(q['linear_viscous'])} | {cell(q.get('sph_at_linear_crest'))} |"
                    f" {err} | {cell(q.get('sph_largest'))} |"
                )
    rows += [
        "",
        f"WG1 acceptance (H/dx = 50): crest within {100 * CREST_TOL:.0f} % and "
        f"timing within {TIME_TOL} s of the largest linear crest.",
    ]
    for case, results in all_results.items():
        for res, r in results.items():
            if "wg1_pass" in r:
                rows.append(
                    f"- {case}, H/dx = {res}: {'passes' if r['wg1_pass'] else 'fails'}"
                    f" (wall {r.get('wall_s') or float('nan'):.0f} s,"
                    f" {r.get('particles')} particles)"
                )
    return "\n".join(rows)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", default="focused_h065,focused_h065:a0.5")
    ap.add_argument("--resolutions", default="25,50")
    ap.add_argument("--end-time", default="18.5", help="simulated time per run [s]")
    ap.add_argument("--out", default=str(ROOT / "runs" / "focused_wave_study"))
    ap.add_argument("--arch", default="cpu")
    ap.add_argument("--skip-run", action="store_true", help="analyse existing runs only")
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    all_results = {}
    for name in [c.strip() for c in args.cases.split(",") if c.strip()]:
        base, _, scale = name.partition(":a")
        case = ROOT / "configs" / f"{base}.yaml"
        extra = []
        if scale:  # the same group synthesised at `scale` times its amplitude
            crest = load_case(case)["wavemaker"]["focused"]["crest"] * float(scale)
            extra = [
                "--set",
                "wavemaker.source=focused",
                "--set",
                f"wavemaker.focused.crest={crest}",
            ]
        runs, results = {}, {}
        for res in [r.strip() for r in args.resolutions.split(",") if r.strip()]:
            run = out / f"{name.replace(':', '_')}_h{res}"
            if not args.skip_run:
                simulate(case, run, res, *extra, end_time=args.end_time, arch=args.arch)
            if not (run / "probes/gauges.csv").is_file():
                print(f"{name} H/dx = {res}: no run in {run}", file=sys.stderr)
                continue
            runs[res] = run
            results[res] = analyse(run)
            info = json.loads((run / "run.json").read_text())
            results[res]["wall_s"] = run_wall_s(info.get("summary", {}))
            results[res]["particles"] = info.get("particles", {}).get("total")
        if results:
            all_results[name] = results
            plot(name, runs, results, out / f"{name}_gauges.png")
    if not all_results:
        return 1
    (out / "focused_wave_study.json").write_text(json.dumps(all_results, indent=1))
    md = table(all_results)
    (out / "focused_wave_study.md").write_text(md + "\n")
    print(md)
    return 0


if __name__ == "__main__":
    sys.exit(main())
