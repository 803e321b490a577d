"""Paddle-record correction from a measured wave gauge: iterative amplitude and phase correction.

A paddle record designed by linear theory does not make the designed group in a numerical flume:
its viscosity damps the short components on their way (~exp(-2 nu k^2 x / c_g)) and amplitude
dispersion moves the focus. Laboratories calibrate the same way (e.g. Chaplin 1996; Fernandez
et al. 2014): run the record, measure the elevation at a gauge, and correct each frequency of the
record by the ratio of the target to the measured spectrum in the group's band,

    X_new(f) = X(f) T(f) / M(f),       f_min <= f <= f_max,

with T and M the Fourier transforms of the target and the measured elevation over one time
window that holds the group (from the first waves' arrival to before reflections or the run's
end). The same window on both makes a record that already fits a fixed point.
For a linear flume one step is exact; how far a nonlinear one is from that decides whether
iterating converges (for the freak-wave group at H/dx = 25 it does not:
validation/results/paddle_calibration_h070_h25.md). The gain |T/M| is
capped (`max_gain`) where the measured spectrum is weak, and the change is tapered like the
design record (start-up and stop ramps), so the paddle still starts and ends at rest.

The target is the case's `wavemaker.focused` group at the gauge by linear theory (the design:
for the freak-wave cases a linear WG3 crest whose second-order crest is 0.19 m). The measured
signal's bound harmonics inside the band are treated as linear: they are small beside the
first-order group and the design already counts the second-order crest.

    python -m taichi_sph.tools.paddle_correction configs/focused_h070.yaml --run runs/focused_h070 \
        --gauge WG3 --window 2 20 --out runs/focused_h070_paddle_it1.csv
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

from taichi_sph.flume import paddle as wavemaker
from taichi_sph.flume.crests import largest_crest
from taichi_sph.output.rundir import read_csv


def tukey(t, t0: float, t1: float, taper: float):
    """1 on [t0 + taper, t1 - taper], a cosine taper to 0 at t0 and t1, 0 outside."""
    t = np.asarray(t, float)
    w = np.ones_like(t)
    up, down = (t - t0) / taper, (t1 - t) / taper
    w = np.where(up < 1, 0.5 - 0.5 * np.cos(np.pi * np.clip(up, 0, 1)), w)
    w = np.where(down < 1, w * (0.5 - 0.5 * np.cos(np.pi * np.clip(down, 0, 1))), w)
    return w


def correct(
    t,
    x_p,
    eta_measured,
    eta_target,
    window: tuple[float, float],
    band: tuple[float, float],
    max_gain: float = 2.5,
    taper: float = 1.0,
    ramp_up: float = 1.5,
    stop: float | None = None,
    ramp_down: float = 2.0,
):
    """Corrected paddle record on the uniform times t (x_p, eta_* sampled on t).

    Returns (x_new, info): info has the band's frequencies, gains |T/M| and phase shifts."""
    t, x_p = np.asarray(t, float), np.asarray(x_p, float)
    dt = t[1] - t[0]
    n = 2 * len(t)  # zero padding: phase shifts move content in time without wrapping
    w = tukey(t, window[0], window[1], taper)
    M = np.fft.rfft(w * eta_measured, n)
    T = np.fft.rfft(w * eta_target, n)  # the same window: a record that already fits is kept
    X = np.fft.rfft(x_p, n)
    f = np.fft.rfftfreq(n, dt)
    in_band = (f >= band[0]) & (f <= band[1]) & (np.abs(T) > 1e-3 * np.abs(T).max())
    ratio = np.ones_like(X)
    ratio[in_band] = T[in_band] / np.where(np.abs(M[in_band]) > 0, M[in_band], 1e-300)
    gain = np.abs(ratio)
    capped = np.clip(gain, 1.0 / max_gain, max_gain)
    ratio = np.where(gain > 0, ratio * capped / np.maximum(gain, 1e-300), 1.0)
    x_new = np.fft.irfft(X * ratio, n)[: len(t)]
    r, _, _ = wavemaker.ramp_window(t, ramp_up, stop, ramp_down)
    x_new = x_p + r * (x_new - x_p)  # the change tapered: the paddle still starts and stops at rest
    info = {"f": f[in_band], "gain": gain[in_band], "phase": np.angle(ratio[in_band])}
    return x_new, info


def read_gauge(run: Path, gauge: str):
    """(t, eta) of one gauge column of a run's probes/gauges.csv."""
    path = run / "probes" / "gauges.csv"
    if not path.is_file():
        raise wavemaker.WaveMakerError(f"--run {run}: no probes/gauges.csv")
    data = read_csv(path)
    if gauge not in data:
        raise wavemaker.WaveMakerError(f"--gauge {gauge!r}: {path} has {', '.join(list(data)[1:])}")
    return data["time"], data[gauge]


def _run_and_record(run: Path, record: Path | None):
    """The run's resolved config and the paddle record that drove it (or `record`)."""
    meta_path = run / "run.json"
    if not meta_path.is_file():
        raise wavemaker.WaveMakerError(f"--run {run}: no run.json")
    meta = json.loads(meta_path.read_text())
    rcfg = meta["config"]
    if record is None:
        if rcfg["wavemaker"]["source"] != "file":
            raise wavemaker.WaveMakerError(
                f"--run {run}: its paddle was not driven by a file (give --record)"
            )
        record = Path(rcfg["wavemaker"]["file"])
        if not record.is_absolute():
            record = Path(meta["case_file"]).parent / record
    return rcfg, record


def correct_from_run(
    cfg: dict,
    run: Path,
    gauge: str,
    window: tuple[float, float],
    record: Path | None = None,
    max_gain: float = 2.5,
):
    """Correct the paddle record that drove `run` towards cfg's focused design at `gauge`.

    Returns (t, x_new, report): the corrected record's samples and a dict with the measured
    and target crests (height [m], time [s]), the gain range and the record used."""
    rcfg, record = _run_and_record(Path(run), record)
    depth = rcfg["case"]["reference_depth"]
    g = float(np.linalg.norm(rcfg["physics"]["gravity"]))
    t, x_p = wavemaker.read_paddle_csv(record)
    if not np.allclose(np.diff(t), t[1] - t[0], rtol=1e-6):
        raise wavemaker.WaveMakerError(f"paddle record {record}: samples must be uniform")
    xg = {p["name"]: p["x"] for p in rcfg["probes"]["gauges"]}
    if gauge not in xg:
        raise wavemaker.WaveMakerError(f"--gauge {gauge!r}: the run's gauges are {', '.join(xg)}")
    tg, eta_g = read_gauge(Path(run), gauge)
    if not tg[0] <= window[0] < window[1] <= tg[-1] + 1e-9:
        raise wavemaker.WaveMakerError(
            f"--window {window[0]:g} {window[1]:g}: must lie within the"
            f" run's record {tg[0]:g}..{tg[-1]:g} s"
        )
    eta_m = np.interp(t, tg, eta_g, left=0.0, right=0.0)
    f = cfg["wavemaker"]["focused"]
    design = wavemaker.from_config(cfg["wavemaker"], depth, g, source="focused")
    eta_t = wavemaker.linear_elevation(t, design.state(t)[0], xg[gauge], depth, g)
    x_new, info = correct(
        t,
        x_p,
        eta_m,
        eta_t,
        window,
        (f["f_min"], f["f_max"]),
        max_gain,
        ramp_up=f["ramp_up"],
        stop=f["duration"],
        ramp_down=f["ramp_down"],
    )
    sel = (t >= window[0]) & (t <= window[1])
    target = largest_crest(t[sel], eta_t[sel])
    k_peak = float(wavemaker.wavenumber(2 * np.pi * f["f_peak"], depth, g))
    report = {
        "record": str(record),
        "run": str(run),
        "gauge": gauge,
        "window": list(window),
        "h_over_dx": rcfg["resolution"]["h_over_dx"],
        "measured_crest": largest_crest(t[sel], eta_m[sel]),
        "target_linear_crest": target,
        "target_second_order_crest": float(wavemaker.stokes_crest(target[0], k_peak, depth)),
        "gain": [float(info["gain"].min()), float(info["gain"].max())],
        "stroke": [float(np.abs(x_p).max()), float(np.abs(x_new).max())],
    }
    return t, x_new, report


def write(path, t, x_new, report: dict, case_name: str) -> None:
    """The corrected record as a paddle CSV whose header says where it came from."""
    (cm, tm), (ct, tt) = report["measured_crest"], report["target_linear_crest"]
    header = (
        f"paddle displacement x_p(t) for {case_name}, corrected by"
        f" python -m taichi_sph.tools.paddle_correction\nfrom record {Path(report['record']).name}"
        f" and a run at H/dx = {report['h_over_dx']} ({Path(report['run']).name}), gauge"
        f" {report['gauge']}, window {report['window'][0]:g}-{report['window'][1]:g} s:\n"
        f"that run's crest {cm:.4f} m @ {tm:.2f} s; linear target {ct:.4f} m @ {tt:.2f} s"
        f" (second order {report['target_second_order_crest']:.4f} m)\n"
        "columns: t [s], x [m] (piston home = 0)"
    )
    wavemaker.write_record(path, t, x_new, header)


def main(argv=None) -> int:
    from taichi_sph.setup.config import ConfigError, load_case

    ap = argparse.ArgumentParser(
        prog="python -m taichi_sph.tools.paddle_correction",
        description="Correct a paddle record from a run's wave gauge so"
        " that the gauge sees the case's designed focused group.",
    )
    ap.add_argument("case", help="case YAML whose wavemaker.focused block is the target")
    ap.add_argument("--run", required=True, help="run directory driven by --record")
    ap.add_argument("--record", help="paddle CSV the run used (default: the run's wavemaker.file)")
    ap.add_argument("--gauge", default="WG3", help="gauge to match (default WG3)")
    ap.add_argument(
        "--window",
        type=float,
        nargs=2,
        metavar=("T0", "T1"),
        required=True,
        help="time window [s] holding the group at the gauge (within the run)",
    )
    ap.add_argument("--max-gain", type=float, default=2.5, help="cap on |T/M| (default 2.5)")
    ap.add_argument("--out", required=True, help="corrected paddle CSV to write")
    args = ap.parse_args(argv)
    try:
        cfg = load_case(args.case)
        t, x_new, rep = correct_from_run(
            cfg,
            Path(args.run),
            args.gauge,
            tuple(args.window),
            Path(args.record) if args.record else None,
            args.max_gain,
        )
        write(args.out, t, x_new, rep, cfg["case"]["name"])
    except (ConfigError, wavemaker.WaveMakerError, OSError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    (cm, tm), (ct, tt) = rep["measured_crest"], rep["target_linear_crest"]
    print(
        f"{args.gauge}: measured crest {cm:.4f} m @ {tm:.2f} s, linear target {ct:.4f} m @"
        f" {tt:.2f} s (second order {rep['target_second_order_crest']:.4f} m);"
        f" gain {rep['gain'][0]:.2f}..{rep['gain'][1]:.2f}; max |x|"
        f" {rep['stroke'][0]:.4f} -> {rep['stroke'][1]:.4f} m; wrote {args.out}"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
