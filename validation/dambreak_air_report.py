"""Two-phase dam break against Buchner (2002) and the single-phase run, side by side.

python -m validation.dambreak_air_report [--resolution 40] [--out validation/out] [--skip-run]

Runs configs/dambreak_buchner.yaml and configs/dambreak_buchner_air.yaml at one resolution
(unless --skip-run), and writes dambreak_air_<res>.md/.json (the metrics of
validation.references.dambreak_metrics for both runs) and dambreak_air_<res>.png (P1, P2 against
the experiment) to --out.
"""

import json
import sys
from pathlib import Path

import numpy as np

from validation import references as R
from validation.runs import report_parser, simulate

ROOT = Path(__file__).resolve().parents[1]
CASES = {"single phase": "dambreak_buchner", "water and air": "dambreak_buchner_air"}
ROWS = [  # (label, metric key, experiment key)
    ("P1 arrival t√(g/H)", "arrival_sim", "arrival_exp"),
    ("P1 plateau 2.7–3.0", "plateau_sim", "plateau_exp"),
    ("P1 mean 3.5–5.0", "late_sim", "late_exp"),
    ("P2 peak (smoothed)", "p2_peak_sim", "p2_peak_exp"),
    ("P2 peak time", "p2_peak_T_sim", "p2_peak_T_exp"),
]


def main(argv=None) -> int:
    a = report_parser(__doc__.splitlines()[0], 40).parse_args(argv)
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from taichi_sph.output.rundir import RunDir

    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    tag = f"{a.resolution:g}"
    runs = {label: out / f"{case}_{tag}" for label, case in CASES.items()}
    for label, case in CASES.items():
        if not a.skip_run:
            simulate(ROOT / f"configs/{case}.yaml", runs[label], tag, arch=a.arch)
    metrics, walls = {}, {}
    fig, axs = plt.subplots(1, 2, figsize=(12, 4))
    for label, run in runs.items():
        rd = RunDir(run)
        H, rho, g = R.run_scales(rd)
        metrics[label] = R.dambreak_metrics(run, H=H, g=g, rho=rho)
        walls[label] = R.run_wall_s(json.loads((run / "run.json").read_text()).get("summary", {}))
        d = rd.probes("pressure")
        T = d["time"] * np.sqrt(g / H)
        for ax, name in zip(axs, ("P1", "P2")):
            ax.plot(T, R.smooth(T, d[name] / (rho * g * H), 0.02), lw=0.8, label=label)
    for ax, name in zip(axs, ("P1", "P2")):
        e = R.load(f"buchner2002_{name}.csv")
        ax.plot(e["time"], e[name], "k.", ms=3, label="Buchner (2002)")
        ax.set(xlabel="t √(g/H)", ylabel="p / (ρ g H)", title=f"{name}, H/Δx = {tag}", xlim=(2, 7))
        ax.legend()
    fig.tight_layout()
    fig.savefig(out / f"dambreak_air_{tag}.png", dpi=110)
    labels = list(runs)
    lines = [
        f"| figure (H/Δx = {tag}) | " + " | ".join(labels) + " | Buchner (2002) |",
        "|---|" + "---|" * (len(labels) + 1),
    ]
    first = metrics[labels[0]]
    for text, key, ref in ROWS:
        cells = " | ".join(f"{metrics[k][key]:.3f}" for k in labels)
        lines.append(f"| {text} | {cells} | {first[ref]:.3f} |")
    wall = " | ".join("-" if walls[k] is None else f"{walls[k]:.0f}" for k in labels)  # stopped
    lines.append(f"| wall time [s] | {wall} | |")
    (out / f"dambreak_air_{tag}.md").write_text("\n".join(lines) + "\n")
    (out / f"dambreak_air_{tag}.json").write_text(json.dumps(metrics, indent=1) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
