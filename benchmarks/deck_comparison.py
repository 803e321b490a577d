"""Platform-deck comparison (paper 5-6, numerics §10): runs deck cases and tabulates
the headline figures next to the paper's.

    python -m benchmarks.deck_comparison [--cases h065,h065:notic,h070,h070_hb07785,h070_hb07985]
        [--resolution 25] [--out runs/deck_comparison] [--skip-run] [--branch-at 15]
        [--precursor h065=RUN_DIR --start-at 16]

A case name with ':notic' runs with --set scheme.tic=false (the classic delta-SPH); with
--branch-at T it shares the TIC-on run up to T (a run checkpoints its end) and switches TIC off
there. With --precursor CASE=RUN_DIR a case (and its variants) starts from the water of a
flume-only run of the same depth and resolution at --start-at (simulate --start-from: the
flume's 16 s are not run again). Pressures and forces pass through a transducer filter (moving
average, --filter, default 20 ms). For
every run, around the slam (from when F_y rises through --impact-load, default 100 N/m: a 2 cm
head over the 0.5 m deck; of several such rises, the one nearest --slam-near, default 18.7 s, when
the focused crest passes the deck front by the records' tuning; and the second after it):
WG3 crest; BP1 maximum (the impact pulse, first 0.3 s), minimum after it (suction), |min|/max
and the time BP1 stays below -100 Pa; F_y
maximum, the time it changes sign from lift to suction, its minimum; F_x maximum; green-water
maximum V_G; the water particles in the 0.1 m under the deck 0.3-0.8 s after the impact (water
that stays attached vs detaches) and the free-surface particles among them (voids). Writes
deck_comparison.md/.json and plots (sensors, forces, green water, BP1 TIC on vs off) through
the viewer.
"""

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np

from validation.references import load_probe_csv, run_wall_s
from viewer.plot import moving_average as transducer  # 20 ms: a sensor's response

ROOT = Path(__file__).resolve().parents[1]

PAPER = {  # numerics §10 (paper's experiments and multiphase simulations)
    "h065": {"WG3 crest [m]": 0.19, "BP1 min [Pa]": -1600.0, "|BP1 min|/max": "> 1/3"},
    # clearance 0.0485 m; the lift lasts ~0.22 s: sign change 18.92 s after the ~18.7 s plunge
    "h070": {
        "Fy sign change [s]": 18.92,
        "Fy sign change - impact [s]": 0.22,
        "V_G max [m3/m]": 0.022,
    },
    "h070_hb07785": {"Fx max [N/m]": 900.0, "V_G max [m3/m]": 0.017},
    "h070_hb07985": {"V_G max [m3/m]": 0.014},
}


QUIET_S = 0.5  # s below the impact load that separate two impacts


def analyse(
    run: Path, window: float = 0.02, impact_load: float = 100.0, slam_near: float | None = None
) -> dict:
    g = load_probe_csv(run / "probes/gauges.csv")
    p = load_probe_csv(run / "probes/pressure.csv")
    f = load_probe_csv(run / "probes/forces.csv")
    v = load_probe_csv(run / "probes/green_water.csv")
    r = load_probe_csv(run / "probes/regions.csv")
    out = {
        "WG3 crest [m]": float(g["WG3"].max()),
        "WG3 crest time [s]": float(g["time"][np.argmax(g["WG3"])]),
    }
    tf = f["time"]
    fy = transducer(tf, f["platform_Fy"], window)
    fx = transducer(tf, f["platform_Fx"], window)
    # the slam: F_y rising through `impact_load` after QUIET_S at or below it (so the slam's own
    # oscillations and spikes start no new impact); of several such rises (a wave of the group's
    # front may touch the deck first: at H/dx = 50 with TIC ~1.4 s earlier with > 100 N/m) the one
    # nearest `slam_near` when given, else the first
    above = fy > impact_load
    quiet = max(1, int(round(QUIET_S / np.median(np.diff(tf)))))
    recent = np.convolve(above.astype(int), np.ones(quiet, int), mode="full")[: len(fy)]
    before = np.concatenate([[0], recent[:-1]])  # samples above the load in the QUIET_S before i
    rises = np.nonzero(above & (before == 0))[0]
    out["first touch [s]"] = float(tf[rises[0]]) if len(rises) else float("nan")
    if len(rises) and slam_near is not None:
        rises = rises[[int(np.argmin(np.abs(tf[rises] - slam_near)))]]
    t_imp = float(tf[rises[0]]) if len(rises) else float("nan")
    out["impact [s]"] = t_imp
    sel = (tf >= t_imp) & (tf <= t_imp + 1.0)  # impact and suction stage of the slam
    lift = (tf >= t_imp) & (tf <= t_imp + 0.3)
    k = int(np.argmax(np.where(lift, fy, -np.inf)))
    out["Fy max (lift) [N/m]"] = float(fy[k])
    # lift -> suction: the first time after the lift peak that F_y stays negative for 50 ms
    hold = max(1, int(round(0.05 / np.median(np.diff(tf)))))
    neg = (fy < 0).astype(int)
    run_neg = np.convolve(neg, np.ones(hold, int), mode="full")[hold - 1 :]  # window from i on
    cand = np.nonzero(sel & (tf > tf[k]) & (run_neg >= hold))[0]
    out["Fy sign change [s]"] = float(tf[cand[0]]) if len(cand) else float("nan")
    # our synthesised paddle record sets the absolute time; the lift's duration does not
    # depend on it
    out["Fy sign change - impact [s]"] = out["Fy sign change [s]"] - t_imp
    later = sel & (tf > tf[k])
    out["Fy min (suction) [N/m]"] = float(fy[later].min()) if later.any() else float("nan")
    tp = p["time"]
    bp1 = transducer(tp, p["BP1"], window)
    ps = (tp >= t_imp - 0.05) & (tp <= t_imp + 1.0)
    pulse = (tp >= t_imp - 0.05) & (tp <= t_imp + 0.3)  # the impact pulse, as for the lift
    kb = int(np.argmax(np.where(pulse, bp1, -np.inf)))
    out["BP1 max [Pa]"] = float(bp1[kb])
    after = ps & (tp > tp[kb])
    out["BP1 min [Pa]"] = float(bp1[after].min()) if after.any() else float("nan")
    out["|BP1 min|/max"] = abs(out["BP1 min [Pa]"]) / max(out["BP1 max [Pa]"], 1e-9)
    # the suction stage: time BP1 spends below -100 Pa in the second after the impact
    dt = float(np.median(np.diff(tp)))
    suction = (bp1 < -100.0) & after
    out["BP1 < -100 Pa for [s]"] = float(suction.sum() * dt)
    out["BP1 mean while < -100 Pa [Pa]"] = float(bp1[suction].mean()) if suction.any() else 0.0
    out["Fx max [N/m]"] = float(fx.max())
    out["V_G max [m3/m]"] = float(v["V_G"].max())
    tr = r["time"]
    stage = (tr >= t_imp + 0.3) & (tr <= t_imp + 0.8)
    out["water under deck, +0.3..0.8 s [particles]"] = (
        float(r["under_deck_particles"][stage].mean()) if stage.any() else float("nan")
    )
    out["free-surface particles under deck (max)"] = (
        int(r["under_deck_surface"][stage].max()) if stage.any() else 0
    )
    out.update(impact_figures(p, t_imp))
    diag = run / "probes/diagnostics.csv"
    d = load_probe_csv(diag) if diag.is_file() else {}
    if "air_particles" in d and np.nanmax(d["air_particles"]) > 0:
        out["air particles (max)"] = int(np.nanmax(d["air_particles"]))
        out["air removed (end)"] = int(d["air_removed"][-1])
    info = json.loads((run / "run.json").read_text())
    out["wall time [s]"] = run_wall_s(info.get("summary", {}))
    start = info.get("started_from")
    out["from [s]"] = start["t"] if start else 0.0  # a warm start: the flume run's time before
    out["particles"] = info.get("particles", {}).get("total")
    return out


def impact_figures(p: dict, t_imp: float, contact_pa: float = 200.0) -> dict:
    """The two-phase impact's figures of FP1 and BP1 from the raw probes (issue 24): FP1's two
    largest maxima within 60 ms of first contact (compression peak and re-impact; separated by
    at least 5 ms, each a peak standing 10 % of the larger above its surroundings), its RMS above
    50 Hz over the 0.1 s after contact (acoustic ringing), BP1's raw minimum after the impact
    (spikes a 20 ms filter hides)."""
    from scipy.signal import butter, find_peaks, sosfiltfilt

    near = p["time"] >= t_imp - 0.2  # a branched run samples faster from its branch on
    tp = p["time"][near]
    dt = float(np.median(np.diff(tp))) if len(tp) > 1 else float("nan")
    out = {"probe interval at the slam [s]": dt}
    if "FP1" not in p or "BP1" not in p or len(tp) < 20:
        return out
    fp1, bp1 = p["FP1"][near], p["BP1"][near]
    touch = np.nonzero((tp >= t_imp - 0.1) & (fp1 > contact_pa))[0]
    if not len(touch):
        return out
    t0 = float(tp[touch[0]])
    out["FP1 first contact [s]"] = t0
    win = (tp >= t0) & (tp <= t0 + 0.06)
    seg = fp1[win]
    peaks, _ = find_peaks(seg, distance=max(1, int(round(0.005 / dt))), prominence=0.1 * seg.max())
    top = sorted(peaks, key=lambda k: seg[k], reverse=True)[:2]
    out["FP1 peaks within 60 ms [Pa]"] = " / ".join(f"{seg[k]:.0f}" for k in sorted(top))
    out["FP1 peak times - contact [ms]"] = " / ".join(
        f"{1e3 * (tp[win][k] - t0):.0f}" for k in sorted(top)
    )
    out["FP1 two peaks > 50 %"] = len(top) == 2 and seg[top[1]] > 0.5 * seg[top[0]]
    ring = (tp >= t0) & (tp <= t0 + 0.1)
    if 0.5 / dt > 50.0 and ring.sum() > 20:  # Nyquist above 50 Hz
        sos = butter(4, 50.0, btype="highpass", fs=1.0 / dt, output="sos")
        hf = sosfiltfilt(sos, fp1)[ring]
        out["FP1 RMS > 50 Hz, 0.1 s [Pa]"] = float(np.sqrt(np.mean(hf**2)))
    after = tp > t_imp
    out["BP1 min raw [Pa]"] = float(bp1[after].min()) if after.any() else float("nan")
    return out


def plots(runs: dict, out: Path, window: float) -> None:
    from viewer.plot import main as plot

    names = list(runs)
    dirs = [str(runs[n]) for n in names]
    for fam, cols in (("pressure", "FP1,FP2,BP1,BP2"), ("forces", None), ("green_water", None)):
        args = dirs + [
            "--family",
            fam,
            "--labels",
            ",".join(names),
            "--out",
            str(out),
            "--xlim",
            "15.5,20",
        ]
        if cols:
            args += ["--columns", cols]
        plot(args + ["--filter", str(window)])
    pairs = [(n, n.split(":")[0]) for n in names if n.endswith(":notic")]
    for notic, tic in pairs:
        if tic in runs:
            plot(
                [
                    str(runs[tic]),
                    str(runs[notic]),
                    "--family",
                    "pressure",
                    "--columns",
                    "BP1",
                    "--xlim",
                    "15.5,20",
                    "--labels",
                    f"{tic} (TIC),{notic} (no TIC)",
                    "--filter",
                    str(window),
                    "--out",
                    str(out / f"tic_{tic}"),
                ]
            )


def run_side_by_side(cmds: list, jobs: int) -> None:
    """Run simulate commands, `jobs` at a time, each on its share of the CPU threads."""
    threads = max(1, (os.cpu_count() or 1) // max(1, jobs))
    if jobs > 1:
        cmds = [c + ["--set", f"runtime.threads={threads}"] for c in cmds]
    pending, active = list(cmds), []
    while pending or active:
        while pending and len(active) < max(1, jobs):
            active.append(subprocess.Popen(pending.pop(0), cwd=ROOT))
        done = active.pop(0)
        if done.wait() != 0:
            for p in active:
                p.wait()
            raise subprocess.CalledProcessError(done.returncode, done.args)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", default="h065,h065:notic,h070,h070_hb07785,h070_hb07985")
    ap.add_argument("--resolution", default="25")
    ap.add_argument("--arch", default="cpu")
    ap.add_argument("--end-time", help="override case.end_time")
    ap.add_argument("--out", default=str(ROOT / "runs" / "deck_comparison"))
    ap.add_argument("--skip-run", action="store_true")
    ap.add_argument(
        "--branch-at",
        type=float,
        metavar="T",
        help="run a case and its ':notic' variant together up to T [s] (before "
        "the first impact), then branch TIC off from there (simulate "
        "--branch-from): the same incoming wave, a quarter of the cost",
    )
    ap.add_argument(
        "--filter",
        type=float,
        default=0.02,
        help="transducer moving-average window [s] for pressures and forces",
    )
    ap.add_argument(
        "--impact-load",
        type=float,
        default=100.0,
        help="F_y [N/m] (filtered) that marks the slam; smaller touches are ignored",
    )
    ap.add_argument(
        "--precursor",
        action="append",
        default=[],
        metavar="CASE=RUN_DIR",
        help="start CASE (and CASE:notic) from this flume-only run's water "
        "(repeatable; e.g. h065=runs/focused_h065_r50)",
    )
    ap.add_argument(
        "--start-at",
        type=float,
        default=16.0,
        metavar="T",
        help="time [s] of the precursor state (before the group's first touch)",
    )
    ap.add_argument(
        "--slam-near",
        type=float,
        default=18.7,
        metavar="T",
        help="of several rises of F_y through --impact-load, the slam is the one "
        "nearest T [s] (18.7 s: the focused crest at the deck front)",
    )
    ap.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="case override for every run (repeatable), e.g. another focused group:"
        " wavemaker.source=focused --set wavemaker.focused.crest=0.2",
    )
    ap.add_argument(
        "--jobs",
        type=int,
        default=1,
        help="independent cases run side by side, the CPU threads shared among them",
    )
    args = ap.parse_args(argv)
    precursors = dict(p.split("=", 1) for p in args.precursor)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    names = [c.strip() for c in args.cases.split(",") if c.strip()]

    def run_dir(name: str) -> Path:
        case, _, variant = name.partition(":")
        return out / f"{case}{'_' + variant if variant else ''}_r{args.resolution}"

    def command(name: str, *extra: str) -> list:
        case, _, variant = name.partition(":")
        cmd = [
            sys.executable,
            "-m",
            "taichi_sph.simulate",
            "--overwrite",  # a study reruns into its own run directories
            str(ROOT / "configs" / f"{case}.yaml"),
            "--out",
            str(run_dir(name)),
            "--resolution",
            args.resolution,
            "--arch",
            args.arch,
            "--quiet",
        ]
        for kv in args.set:
            cmd += ["--set", kv]
        if variant == "notic":
            cmd += ["--set", "scheme.tic=false"]
        if args.end_time:
            cmd += ["--end-time", args.end_time]
        if case in precursors and not {"--resume", "--branch-from"} & set(extra):
            cmd += ["--start-from", precursors[case], "--start-at", str(args.start_at)]
        return cmd + list(extra)

    # ':notic' variants that branch from their TIC-on case (run together with it)
    branches = {f"{n}:notic" for n in names if args.branch_at is not None and f"{n}:notic" in names}
    alone = (
        []
        if args.skip_run
        else [n for n in names if n not in branches and f"{n}:notic" not in branches]
    )
    run_side_by_side([command(n) for n in alone], args.jobs)
    runs, results = {}, {}
    for name in names:
        run = run_dir(name)
        if not args.skip_run and f"{name}:notic" in branches:  # the shared part, then both
            for cmd in (
                command(name, "--end-time", str(args.branch_at)),
                command(f"{name}:notic", "--branch-from", str(run)),
                command(name, "--resume"),
            ):
                subprocess.run(cmd, check=True, cwd=ROOT)
        if not (run / "probes/forces.csv").is_file():
            print(f"{name}: no run in {run}", file=sys.stderr)
            continue
        runs[name] = run
        results[name] = analyse(run, args.filter, args.impact_load, args.slam_near)
    if not results:
        return 1
    keys = list(dict.fromkeys(k for r in results.values() for k in r))  # every run's figures
    rows = ["| figure | " + " | ".join(results) + " |", "|---|" + "---|" * len(results)]
    for k in keys:
        cells = []
        for n, r in results.items():
            val = r.get(k, "-")
            ref = PAPER.get(n.split(":")[0], {}).get(k) if ":" not in n else None
            txt = f"{val:.4g}" if isinstance(val, float) else str(val)
            cells.append(txt + (f" (paper {ref})" if ref is not None else ""))
        rows.append(f"| {k} | " + " | ".join(cells) + " |")
    md = (
        f"# Deck comparison at H/dx = {args.resolution} (single phase)\n\n" + "\n".join(rows) + "\n"
    )
    (out / "deck_comparison.md").write_text(md)
    (out / "deck_comparison.json").write_text(json.dumps(results, indent=1))
    print(md)
    plots(runs, out, args.filter)
    return 0


if __name__ == "__main__":
    sys.exit(main())
