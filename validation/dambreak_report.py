"""Dam-break validation report: runs the Buchner and square-column cases at a resolution and
writes plots (PNG) of simulated vs experimental P1/P2 and surge front, the pressure 30, 60 and
160 mm up the wall against De Courcy et al.'s (2024) converged delta-SPH, and tables of errors.

python -m validation.dambreak_report [--resolution 80] [--out validation/out] [--arch cpu]
"""

import json
import sys
from pathlib import Path

import numpy as np

from validation import references as R
from validation.runs import report_parser

ROOT = Path(__file__).resolve().parents[1]


def main(argv=None):
    a = report_parser(__doc__.splitlines()[0], 80).parse_args(argv)
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from taichi_sph.simulate import main as simulate

    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    tag = f"{a.resolution:g}"
    runs = {}
    for case in ("dambreak_buchner", "dambreak_square"):
        runs[case] = out / f"{case}_{tag}"
        if not a.skip_run:
            rc = simulate(
                [
                    str(ROOT / f"configs/{case}.yaml"),
                    "--resolution",
                    tag,
                    "--out",
                    str(runs[case]),
                    "--arch",
                    a.arch,
                    "--quiet",
                    "--overwrite",  # the report reruns into its own run directories
                ]
            )
            if rc != 0:
                return rc
    from taichi_sph.output.rundir import RunDir

    buchner, square = RunDir(runs["dambreak_buchner"]), RunDir(runs["dambreak_square"])
    H, rho, g = R.run_scales(buchner)
    a_sq, _, g_sq = R.run_scales(square)
    p_ref = rho * g * H
    m = R.dambreak_metrics(runs["dambreak_buchner"], H=H, g=g, rho=rho)
    f = R.surge_front_error(runs["dambreak_square"], a=a_sq, g=g_sq)
    d = buchner.probes("pressure")
    T = d["time"] * np.sqrt(g / H)
    fig, axs = plt.subplots(1, 3, figsize=(15, 4))
    for ax, name in zip(axs[:2], ("P1", "P2")):
        e = R.load(f"buchner2002_{name}.csv")
        ax.plot(T, d[name] / p_ref, lw=0.8, label=f"δ⁺-SPH H/Δx = {tag}")
        ax.plot(e["time"], e[name], "k.", ms=3, label="Buchner (2002)")
        ax.set_xlabel("t √(g/H)")
        ax.set_ylabel("p / (ρ g H)")
        ax.set_title(name)
        ax.set_xlim(2, 7)
        ax.legend()
    ref = R.load("martin_moyce1952_square.csv")
    fr = square.probes("front")
    axs[2].plot(fr["time"] * np.sqrt(g_sq / a_sq), fr["front"] / a_sq, label=f"δ⁺-SPH H/Δx = {tag}")
    axs[2].plot(ref["T"], ref["Z"], "k.", label="Martin & Moyce (1952)")
    axs[2].set_xlabel("t √(g/a)")
    axs[2].set_ylabel("x / a")
    axs[2].legend()
    fig.tight_layout()
    fig.savefig(out / f"dambreak_{tag}.png", dpi=110)
    profile = R.dambreak_wall_profile(runs["dambreak_buchner"])
    fig, axs = plt.subplots(1, 3, figsize=(15, 4))
    for ax, (name, mm) in zip(axs, R.DECOURCY_SENSORS.items()):
        e = R.load(f"decourcy2024_wall_{mm}mm.csv")
        ax.plot(T, R.smooth(T, d[name] / p_ref, 0.02), lw=0.8, label=f"δ⁺-SPH H/Δx = {tag}")
        ax.plot(e["time"], e[name], "k.", ms=2, label="De Courcy et al. (2024), H/Δx = 400")
        ax.set_xlabel("t √(g/H)")
        ax.set_ylabel("p / (ρ g H)")
        ax.set_title(f"{name}: {mm} mm up the wall")
        ax.set_xlim(2, 6)
        ax.legend()
    fig.tight_layout()
    fig.savefig(out / f"dambreak_wall_profile_{tag}.png", dpi=110)
    table = {
        "resolution": a.resolution,
        **m,
        "front_max_rel_error": f["max_rel_error"],
        "front_mean_rel_error": f["mean_rel_error"],
        "front_speed_sim": f["speed_sim"],
        "front_speed_exp": f["speed_exp"],
        "wall_profile": profile,
    }
    (out / f"dambreak_{tag}.json").write_text(json.dumps(table, indent=2) + "\n")
    lines = [
        "| figure | simulated | experiment | tolerance |",
        "|---|---|---|---|",
        f"| P1 arrival t√(g/H) | {m['arrival_sim']:.3f} | {m['arrival_exp']:.3f} | ±0.15 |",
        f"| P1 plateau 2.7–3.0 | {m['plateau_sim']:.3f} | {m['plateau_exp']:.3f} | ±0.08 |",
        f"| P1 mean 3.5–5.0 | {m['late_sim']:.3f} | {m['late_exp']:.3f} | ±0.08 |",
        f"| P2 peak (smoothed) | {m['p2_peak_sim']:.3f} at {m['p2_peak_T_sim']:.2f} | "
        f"{m['p2_peak_exp']:.3f} at {m['p2_peak_T_exp']:.2f} | ±0.1 |",
        *[
            f"| P2 mean {t0}–{t1} | {m[f'p2_{t0}_{t1}_sim']:.3f} | "
            f"{m[f'p2_{t0}_{t1}_exp']:.3f} | "
            f"{'±0.05 (test at 40)' if (t0, t1) in R.P2_RISE_WINDOWS else 'report'} |"
            for t0, t1 in R.P2_WINDOWS
        ],
        f"| P1 second peak | {m.get('second_peak_sim', float('nan')):.3f} at "
        f"{m.get('second_peak_T_sim', float('nan')):.2f} | 0.88 at 5.83 | report |",
        f"| front max rel. error T∈[1,2.5] | {f['max_rel_error']:.3f} | | 0.10 |",
        f"| front speed dZ/dT, T 1.1–2.4 [√(ga)] | {f['speed_sim']:.3f} | "
        f"{f['speed_exp']:.3f} | report |",
        "",
        "Wall pressure against De Courcy et al. (2024), delta-SPH at H/dx = 400 "
        "(window means of p/(rho g H); tolerance of tests/test_dambreak.py: ±0.08):",
        "",
        "| sensor | window t√(g/H) | simulated | De Courcy | difference |",
        "|---|---|---|---|---|",
    ]
    lines += [
        f"| {r['sensor']} ({r['y_mm']} mm) | {r['window'][0]}–{r['window'][1]} | "
        f"{r['sim']:.3f} | {r['ref']:.3f} | {r['error']:+.3f} |"
        for r in profile
    ]
    (out / f"dambreak_{tag}.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
