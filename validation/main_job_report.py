"""The main job's deck figures and its late-load check, from a run directory.

python -m validation.main_job_report RUN [--out DIR] [--compare OTHER_RUN ...] [--impact-load N]

Writes DIR/figures.json (taichi_sph.tools.deck_figures.analyse of every run, plus the check
below), DIR/loads.png (F_x, F_y and the four deck sensors against time, 20 ms moving average,
every run overlaid) and DIR/slam_raw.png (FP1 and F_x unfiltered from 0.1 s before to 0.3 s
after the first run's slam: the bursts that decide a slam's maxima). The check (issue 24,
"isolated particles never make loads"):
the largest |value| of each sensor and force over the slam (impact to impact + 0.5 s) against
that after it (from impact + 0.5 s to the end), and over the issue's impact stage
(18.3-19.5 s) against after 19.5 s; raw and filtered, with the fastest water and air particle
in each. With --compare, FP1's ringing (RMS above 50 Hz over 0.1 s after contact) is also given
with every run's FP1 taken at the probe times of the run probed most coarsely, so that runs
probed at different rates compare in the same band. Beside the issue's maxima (20 ms means),
each run's F_x, F_y and FP1 over the slam with bursts shorter than BURST_S / 2 removed first (a
running median over BURST_S): the slam's smooth load, which repeats where single bursts of the
air's noise do not (docs/validation.md, "The deck with air at H/Δx = 50").
"""

import argparse
import json
from pathlib import Path

import numpy as np

from taichi_sph.output.rundir import moving_average, read_csv
from taichi_sph.tools.deck_figures import (
    FILTER_S,
    IMPACT_LOAD,
    RINGING,
    analyse,
    impact_figures,
)

SLAM_S = 0.5  # s after the impact that count as the slam
BURST_S = 0.009  # s: a running median over it removes bursts under half of it
RAW_WINDOW = (-0.1, 0.3)  # s about the slam shown unfiltered in slam_raw.png
# issue 24's own windows for the main job: the impact stage, then the late stage after it
IMPACT_STAGE, LATE_FROM = (18.3, 19.5), 19.5


def late_loads(run: Path, slam: tuple[float, float], after: float, tag: str) -> dict:
    """max |x| over the `slam` window and after `after`, per probe column (raw and filtered),
    and the fastest water (and air) particle in each."""
    out = {}
    for name, cols in (("forces", ("platform_Fx", "platform_Fy")), ("pressure", None)):
        t = read_csv(run / f"probes/{name}.csv")
        cols = cols or [c for c in t if c != "time"]
        during = (t["time"] >= slam[0]) & (t["time"] <= slam[1])
        late = t["time"] > after
        for c in cols:
            for kind, x in (("raw", t[c]), ("filtered", moving_average(t["time"], t[c], FILTER_S))):
                a = np.abs(np.nan_to_num(x))
                s, lt = float(a[during].max()), float(a[late].max()) if late.any() else 0.0
                out[f"{c} {kind}, {tag}"] = [round(s, 1), round(lt, 1), lt <= s]
    d = read_csv(run / "probes/diagnostics.csv")
    late = d["time"] > after
    during = (d["time"] >= slam[0]) & (d["time"] <= slam[1])
    for col, phase in (("max_speed", "water"), ("air_max_speed", "air")):
        if col in d:
            out[f"{phase} max speed [m/s], {tag}"] = [
                round(float(np.nanmax(d[col][during])), 2),
                round(float(np.nanmax(d[col][late])), 2) if late.any() else 0.0,
            ]
    return out


def burst_free_max(t: np.ndarray, x: np.ndarray, window: tuple[float, float]) -> float:
    """max over `window` of x's FILTER_S moving average after a running median over BURST_S
    (an odd number of probe samples, at least 3): bursts shorter than BURST_S / 2 are gone.
    Probed more coarsely than BURST_S / 3, the 3-sample median removes single-sample bursts;
    the figure's key keeps BURST_S / 2 so that runs' tables line up."""
    from scipy.signal import medfilt

    n = max(3, int(round(BURST_S / np.median(np.diff(t)))) | 1)
    sel = (t >= window[0]) & (t <= window[1])
    return float(moving_average(t, medfilt(np.nan_to_num(x), n), FILTER_S)[sel].max())


def burst_free_loads(f: dict, p: dict, slam: tuple[float, float]) -> dict:
    """F_x, F_y and FP1 maxima over `slam` without bursts (burst_free_max), from a run's
    forces and pressure tables."""
    return {
        f"{name} max, bursts < {1e3 * BURST_S / 2:.2g} ms removed [{unit}]": burst_free_max(
            t["time"], t[col], slam
        )
        for name, unit, t, col in (
            ("Fx", "N/m", f, "platform_Fx"),
            ("Fy", "N/m", f, "platform_Fy"),
            ("FP1", "Pa", p, "FP1"),
        )
    }


def phase_mixing(run: Path) -> dict:
    """Issue 24's mixing metric over the two-phase snapshots: water inside the air is a water
    particle with more air than water among its fluid neighbours within the support (2h) and
    fewer water neighbours than the isolated limit (a quarter of a full support's); as a
    fraction of all water particles, the largest over the snapshots. And each phase's
    particle balance (particle masses never change: the mass is the count): water escaped,
    air seeded = in the window + removed."""
    import meshio
    from scipy.spatial import cKDTree

    from taichi_sph.output.rundir import RunDir

    rd = RunDir(run)
    h, dx = rd.info["h"], rd.info["dx"]
    full = np.pi * (2 * h) ** 2 / dx**2  # a full 2D support's neighbours
    worst, at, majority = 0.0, None, 0
    for t, path in rd.snapshots():
        m = meshio.read(path)
        fluid = np.asarray(m.point_data["kind"]) == 0
        x = m.points[fluid, :2]
        air = np.asarray(m.point_data["phase"])[fluid] == 1
        if not air.any():
            continue
        xw = x[~air]
        n_a = cKDTree(x[air]).query_ball_point(xw, 2 * h, return_length=True)
        n_w = cKDTree(xw).query_ball_point(xw, 2 * h, return_length=True) - 1  # not itself
        majority = max(majority, int((n_a > n_w).sum()))
        inside = (n_a > n_w) & (n_w < 0.25 * full)
        frac = float(inside.sum() / len(xw))
        if frac >= worst:
            worst, at = frac, t
    d = read_csv(run / "probes/diagnostics.csv")
    return {
        "water inside the air, largest fraction of the water": worst,
        "... at [s]": at,
        "water with more air than water neighbours, most in a snapshot": majority,
        "water escaped (end)": int(d["escaped"][-1]),
        "air in the window + removed (end)": int(d["air_particles"][-1] + d["air_removed"][-1]),
    }


def ringing_at(run: Path, t_imp: float, times: np.ndarray) -> float:
    """FP1's RMS above 50 Hz over 0.1 s after contact, with FP1 and BP1 linearly interpolated
    at `times` [s] (another run's probe times) from 0.2 s before the impact on
    (`deck_figures.impact_figures` on them)."""
    p = read_csv(run / "probes/pressure.csv")
    t = times[(times >= t_imp - 0.2) & (times <= p["time"][-1])]
    q = {"time": t, **{c: np.interp(t, p["time"], p[c]) for c in ("FP1", "BP1")}}
    return impact_figures(q, t_imp).get(RINGING, float("nan"))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run", type=Path)
    ap.add_argument("--compare", type=Path, nargs="*", default=[])
    ap.add_argument("--out", type=Path, default=Path("validation/out/main_job"))
    ap.add_argument(
        "--impact-load", type=float, default=IMPACT_LOAD, help="N/m: F_y through it is the slam"
    )
    a = ap.parse_args(argv)
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    a.out.mkdir(parents=True, exist_ok=True)
    figures, t_end = {}, 0.0
    fig, axes = plt.subplots(6, 1, figsize=(9, 14), sharex=True)
    raw_fig, raw_axes = plt.subplots(2, 1, figsize=(9, 6), sharex=True)  # slam_raw.png
    for run in [a.run, *a.compare]:
        forces = read_csv(run / "probes/forces.csv")
        press = read_csv(run / "probes/pressure.csv")
        t_end = max(t_end, float(forces["time"][-1]))
        f = analyse(run, impact_load=a.impact_load)
        t_imp = f["impact [s]"]
        f.update(late_loads(run, (t_imp, t_imp + SLAM_S), t_imp + SLAM_S, "slam / after"))
        f.update(burst_free_loads(forces, press, (t_imp - 0.1, t_imp + SLAM_S)))
        f.update(late_loads(run, IMPACT_STAGE, LATE_FROM, "18.3-19.5 s / after 19.5 s"))
        f.update(phase_mixing(run))
        figures[str(run)] = f
        raw_axes[0].plot(press["time"], press["FP1"], lw=0.6, label=run.name)
        raw_axes[1].plot(forces["time"], forces["platform_Fx"], lw=0.6, label=run.name)
        for ax, (t, col) in zip(
            axes,
            [(forces, "platform_Fx"), (forces, "platform_Fy")]
            + [(press, c) for c in ("FP1", "FP2", "BP1", "BP2")],
        ):
            ax.plot(t["time"], moving_average(t["time"], t[col], FILTER_S), lw=0.8, label=run.name)
            ax.set_ylabel(col)
    for ax in axes:
        ax.axvline(figures[str(a.run)]["impact [s]"], color="k", lw=0.5, ls=":")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    axes[-1].set_xlabel("t [s]")
    axes[0].set_xlim(18.0, t_end)
    fig.tight_layout()
    fig.savefig(a.out / "loads.png", dpi=110)
    for ax, label in zip(raw_axes, ("FP1 raw [Pa]", "F_x raw [N/m]")):
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    raw_axes[0].legend(fontsize=8)
    raw_axes[-1].set_xlabel("t [s]")
    t_imp = figures[str(a.run)]["impact [s]"]
    raw_axes[0].set_xlim(t_imp + RAW_WINDOW[0], t_imp + RAW_WINDOW[1])
    raw_fig.tight_layout()
    raw_fig.savefig(a.out / "slam_raw.png", dpi=110)
    if a.compare:  # every run at the probe times of the one probed most coarsely
        coarse = max(figures, key=lambda r: figures[r]["probe interval at the slam [s]"])
        times = read_csv(Path(coarse) / "probes/pressure.csv")["time"]
        dt = figures[coarse]["probe interval at the slam [s]"]
        for run, f in figures.items():
            f[f"FP1 RMS > 50 Hz, 0.1 s, every {1e3 * dt:.2g} ms [Pa]"] = ringing_at(
                Path(run), f["impact [s]"], times
            )
    (a.out / "figures.json").write_text(json.dumps(figures, indent=1, default=str) + "\n")
    for run, f in figures.items():
        print(run)
        for k, v in f.items():
            print(f"  {k}: {v}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
