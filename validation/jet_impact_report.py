"""Jet impact on a wall against free-streamline theory: runs configs/jet_impact.yaml at the given
particles-across-b and writes the wall-pressure profile (PNG) and a table of the errors (md).

python -m validation.jet_impact_report [--resolutions 10,20,40] [--out validation/out/jet_impact]
                                       [--table validation/results/jet_impact.md] [--skip-run]
"""

import argparse
import json
import sys
from pathlib import Path

import numpy as np

from validation.references import impinging_jet_pressure, jet_impact_errors, run_wall_s
from validation.runs import simulate

ROOT = Path(__file__).resolve().parents[1]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--resolutions", default="10,20,40")
    ap.add_argument("--out", default=str(ROOT / "validation/out/jet_impact"))
    ap.add_argument("--table", default=str(ROOT / "validation/results/jet_impact.md"))
    ap.add_argument("--arch", default="cpu")
    ap.add_argument("--skip-run", action="store_true", help="tabulate existing runs only")
    a = ap.parse_args(argv)
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    rows, results = [], {}
    for res in [r.strip() for r in a.resolutions.split(",") if r.strip()]:
        run = out / f"b{res}"
        if not a.skip_run:
            simulate(ROOT / "configs/jet_impact.yaml", run, res, arch=a.arch)
        e = jet_impact_errors(run)
        info = json.loads((run / "run.json").read_text())
        e["particles"], e["wall_s"] = info["particles"]["total"], run_wall_s(info["summary"])
        results[res] = e
        cells = " | ".join(f"{e['sim'][n]:.3f}" for n in e["sim"])
        rows.append(
            f"| {res} | {cells} | {e['max_abs_error']:.3f} | {e['fx']:.1f} "
            f"({100 * e['fx_rel_error']:+.1f} %) | {e['particles']:,} | {e['wall_s']:.0f} |"
        )
    first = next(iter(results.values()))
    names = list(first["sim"])
    head = (
        "| b/dx | "
        + " | ".join(f"y = {first['y_over_b'][n]:g} b" for n in names)
        + " | max error | F_x [N/m] | particles | wall [s] |"
    )
    theory = (
        "| theory | "
        + " | ".join(f"{first['theory'][n]:.3f}" for n in names)
        + f" | | {first['fx_theory']:.1f} | | |"
    )
    table = "\n".join([head, "|" + "---|" * (len(names) + 5), theory, *rows])
    text = (
        "Mean wall pressure p / (rho U^2 / 2) over t = 0.6-1.4 s (steady impingement) and the "
        "wall's F_x, configs/jet_impact.yaml (U = 1 m/s, b = 0.1 m, c_w = 10 U), against the "
        "free-streamline solution (validation.references.impinging_jet_pressure) and the "
        "momentum flux rho U^2 b.\n\n" + table + "\n"
    )
    Path(a.table).write_text(text)
    (out / "jet_impact.json").write_text(json.dumps(results, indent=1))
    print(text)

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    yb = np.linspace(0.0, 3.5, 200)
    fig, ax = plt.subplots(figsize=(4.5, 4.5))
    ax.plot(impinging_jet_pressure(yb, 2.0), yb, "k-", label="free-streamline theory")
    for res, e in results.items():
        ax.plot(
            [e["sim"][n] for n in names],
            [e["y_over_b"][n] for n in names],
            "o",
            label=f"SPH, b/dx = {res}",
        )
    ax.set_xlabel("p / (rho U^2 / 2) on the wall")
    ax.set_ylabel("y / b")
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "jet_impact.png", dpi=120)
    print(f"wrote {out / 'jet_impact.png'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
