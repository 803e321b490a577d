"""The main job's deck figures and its late-load check, from a run directory.

python -m validation.main_job_report RUN [--out DIR] [--compare OTHER_RUN ...]

Writes DIR/figures.json (taichi_sph.tools.deck_figures.analyse of every run, plus the check
below) and DIR/loads.png (F_x, F_y, FP1, BP1 against time, 20 ms moving average, every run
overlaid). The check (issue 24, "isolated particles never make loads"): the largest |value| of
each sensor and force over the slam (impact to impact + 0.5 s) against that after it (from
impact + 0.5 s to the end), raw and filtered, and the fastest water particle after the slam.
"""

import argparse
import json
from pathlib import Path

import numpy as np

from taichi_sph.output.rundir import moving_average, read_csv
from taichi_sph.tools.deck_figures import FILTER_S, analyse

SLAM_S = 0.5  # s after the impact that count as the slam


def late_loads(run: Path, t_imp: float) -> dict:
    """max |x| during the slam and after it, per probe column (raw and filtered)."""
    out = {}
    for name, cols in (("forces", ("platform_Fx", "platform_Fy")), ("pressure", None)):
        t = read_csv(run / f"probes/{name}.csv")
        cols = cols or [c for c in t if c != "time"]
        slam = (t["time"] >= t_imp) & (t["time"] <= t_imp + SLAM_S)
        late = t["time"] > t_imp + SLAM_S
        for c in cols:
            for tag, x in (("raw", t[c]), ("filtered", moving_average(t["time"], t[c], FILTER_S))):
                a = np.abs(np.nan_to_num(x))
                s, lt = float(a[slam].max()), float(a[late].max()) if late.any() else 0.0
                out[f"{c} {tag}: slam / after"] = [round(s, 1), round(lt, 1), lt <= s]
    d = read_csv(run / "probes/diagnostics.csv")
    late = d["time"] > t_imp + SLAM_S
    slam = (d["time"] >= t_imp) & (d["time"] <= t_imp + SLAM_S)
    out["water max speed: slam / after [m/s]"] = [
        round(float(np.nanmax(d["max_speed"][slam])), 2),
        round(float(np.nanmax(d["max_speed"][late])), 2) if late.any() else 0.0,
    ]
    if "air_max_speed" in d:
        out["air max speed after the slam [m/s]"] = (
            round(float(np.nanmax(d["air_max_speed"][late])), 2) if late.any() else 0.0
        )
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run", type=Path)
    ap.add_argument("--compare", type=Path, nargs="*", default=[])
    ap.add_argument("--out", type=Path, default=Path("validation/out/main_job"))
    a = ap.parse_args(argv)
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    a.out.mkdir(parents=True, exist_ok=True)
    figures = {}
    fig, axes = plt.subplots(4, 1, figsize=(9, 10), sharex=True)
    for run in [a.run, *a.compare]:
        f = analyse(run)
        f.update(late_loads(run, f["impact [s]"]))
        figures[str(run)] = f
        forces = read_csv(run / "probes/forces.csv")
        press = read_csv(run / "probes/pressure.csv")
        for ax, (t, col) in zip(
            axes,
            [(forces, "platform_Fx"), (forces, "platform_Fy"), (press, "FP1"), (press, "BP1")],
        ):
            ax.plot(t["time"], moving_average(t["time"], t[col], FILTER_S), lw=0.8, label=run.name)
            ax.set_ylabel(col)
    for ax in axes:
        ax.axvline(figures[str(a.run)]["impact [s]"], color="k", lw=0.5, ls=":")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    axes[-1].set_xlabel("t [s]")
    axes[0].set_xlim(18.0, None)
    fig.tight_layout()
    fig.savefig(a.out / "loads.png", dpi=110)
    (a.out / "figures.json").write_text(json.dumps(figures, indent=1, default=str) + "\n")
    for run, f in figures.items():
        print(run)
        for k, v in f.items():
            print(f"  {k}: {v}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
