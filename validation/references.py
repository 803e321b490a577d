"""Published reference data and the comparisons the validation tests and scripts make."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from taichi_sph.output.rundir import run_wall_s  # noqa: F401  (the reports' import)

DATA = Path(__file__).parent / "data"

T_CHAR = 1.563  # s, the paper's characteristic period (its 4.2): a group's crests are ~T apart


def load(name: str) -> dict[str, np.ndarray]:
    """A reference CSV of validation/data (comment lines '#', one header row)."""
    return load_probe_csv(DATA / name)


def load_probe_csv(path) -> dict[str, np.ndarray]:
    """A CSV with '#' comments and one header row (e.g. a run's probes/<family>.csv) as
    {column: array} (taichi_sph.output.rundir.read_csv)."""
    from taichi_sph.output.rundir import read_csv

    return read_csv(Path(path))


def run_viscosity(run_dir, cfg: dict) -> float:
    """nu = alpha h c0 / (2 (d + 2)) [m^2/s] of a run's artificial viscosity (numerics §2), from
    its run.json (h, c0) and its case (alpha, dim)."""
    import json

    from taichi_sph.flume.damping import kinematic_viscosity

    info = json.loads((Path(run_dir) / "run.json").read_text())
    return kinematic_viscosity(cfg["scheme"]["alpha"], info["h"], info["c0"], cfg["case"]["dim"])


def window_mean(t, y, t0: float, t1: float) -> float:
    sel = (t >= t0) & (t <= t1)
    return float(np.mean(y[sel]))


def smooth(t, y, width: float = 0.1):
    """Centred moving average over `width` (in t's units): the sensor's and the digitised
    curve's bandwidth, so single-sample spikes of a weakly compressible solver do not count."""
    dt = float(np.median(np.diff(t)))
    k = max(1, int(round(width / dt)))
    return np.convolve(y, np.ones(k) / k, mode="same")


# P2 window means in t sqrt(g/H): its rise as the run-up water comes back down the wall (held to
# the experiment by a test), then the experiment's fall after its peak (reported)
P2_RISE_WINDOWS = ((4.5, 5.0), (5.0, 5.5))
P2_WINDOWS = P2_RISE_WINDOWS + ((5.5, 6.0),)


def _peak(t, y, t0: float, t1: float) -> tuple[float, float]:
    """(max of y, its time) over t0 < t < t1."""
    k = np.argmax(np.where((t > t0) & (t < t1), y, -np.inf))
    return float(y[k]), float(t[k])


def dambreak_metrics(run_dir, H: float = 0.6, g: float = 9.81, rho: float = 1000.0) -> dict:
    """Buchner dam-break figures, simulated and experimental, in t sqrt(g/H), p/(rho g H)."""
    d = load_probe_csv(Path(run_dir) / "probes/pressure.csv")
    T = d["time"] * np.sqrt(g / H)  # the P2 peak is taken before the breaker's re-entry (T = 6)
    p1, p2 = d["P1"] / (rho * g * H), d["P2"] / (rho * g * H)
    e1, e2 = load("buchner2002_P1.csv"), load("buchner2002_P2.csv")

    def arrival(t, p, level=0.1):
        return float(t[np.argmax(p > level)])

    out = {
        "arrival_sim": arrival(T, p1),
        "arrival_exp": arrival(e1["time"], e1["P1"]),
        "plateau_sim": window_mean(T, p1, 2.7, 3.0),
        "plateau_exp": window_mean(e1["time"], e1["P1"], 2.7, 3.0),
        "late_sim": window_mean(T, p1, 3.5, 5.0),
        "late_exp": window_mean(e1["time"], e1["P1"], 3.5, 5.0),
        "p2_peak_exp": float(e2["P2"].max()),
        "p2_peak_T_exp": float(e2["time"][np.argmax(e2["P2"])]),
    }
    out["p2_peak_sim"], out["p2_peak_T_sim"] = _peak(T, smooth(T, p2), 4.0, 6.0)
    for t0, t1 in P2_WINDOWS:
        out[f"p2_{t0}_{t1}_sim"] = window_mean(T, p2, t0, t1)
        out[f"p2_{t0}_{t1}_exp"] = time_mean(e2["time"], e2["P2"], t0, t1)
    if ((T > 5.3) & (T < 6.8)).any():
        out["second_peak_sim"], out["second_peak_T_sim"] = _peak(T, p1, 5.3, 6.8)
    return out


# De Courcy et al. (2024)'s wall sensors (probe name: centre height [mm]) and the windows over
# which the dam-break wall pressure is compared with their converged (H/dx = 400) delta-SPH.
DECOURCY_SENSORS = {"DC30": 30, "DC60": 60, "DC160": 160}
WALL_PROFILE_WINDOWS = ((2.7, 3.0), (3.0, 3.4), (3.5, 5.0), (5.0, 5.7))


def time_mean(t, y, t0: float, t1: float, n: int = 400) -> float:
    """Time-weighted mean over [t0, t1] of samples at uneven times (a digitised curve)."""
    o = np.argsort(t, kind="stable")
    return float(np.mean(np.interp(np.linspace(t0, t1, n), t[o], y[o])))


def run_scales(rd) -> tuple[float, float, float]:
    """(H, rho, g) of a run (a viewer.rundir.RunDir) from its config: case.reference_depth, the
    water's rho0 and |gravity|."""
    cfg = rd.info["config"]
    return (
        cfg["case"]["reference_depth"],
        cfg["physics"]["water"]["rho0"],
        float(np.linalg.norm(cfg["physics"]["gravity"])),
    )


def dambreak_wall_profile(run_dir) -> list[dict]:
    """The dam-break run's pressure at the 30, 60 and 160 mm sensors of De Courcy et al. (2024)
    against their converged delta-SPH, as means over WALL_PROFILE_WINDOWS in p/(rho g H): a
    solver-to-solver check of the pressure along the wall, which the experiment's one sensor
    (P1) cannot give."""
    from taichi_sph.output.rundir import RunDir

    rd = RunDir(run_dir)
    H, rho, g = run_scales(rd)
    d = rd.probes("pressure")
    T = d["time"] * np.sqrt(g / H)
    rows = []
    for name, mm in DECOURCY_SENSORS.items():
        ref = load(f"decourcy2024_wall_{mm}mm.csv")  # column named as the probe
        p = d[name] / (rho * g * H)
        for t0, t1 in WALL_PROFILE_WINDOWS:
            sim, dc = window_mean(T, p, t0, t1), time_mean(ref["time"], ref[name], t0, t1)
            rows.append(
                {
                    "sensor": name,
                    "y_mm": mm,
                    "window": (t0, t1),
                    "sim": sim,
                    "ref": dc,
                    "error": sim - dc,
                }
            )
    return rows


def surge_front_error(run_dir, a: float, g: float = 9.81, t_range=(1.0, 2.5)) -> dict:
    """Relative error of the front x/a against Martin & Moyce over T in t_range."""
    d = load_probe_csv(Path(run_dir) / "probes/front.csv")
    T, Z = d["time"] * np.sqrt(g / a), d["front"] / a
    ref = load("martin_moyce1952_square.csv")
    sel = (ref["T"] >= t_range[0]) & (ref["T"] <= t_range[1])
    z_sim = np.interp(ref["T"][sel], T, Z)
    rel = (z_sim - ref["Z"][sel]) / ref["Z"][sel]
    return {
        "T": ref["T"][sel],
        "Z_exp": ref["Z"][sel],
        "Z_sim": z_sim,
        "max_rel_error": float(np.abs(rel).max()),
        "mean_rel_error": float(rel.mean()),
        "speed_sim": surge_front_speed(T, Z),
        "speed_exp": surge_front_speed(ref["T"], ref["Z"]),
    }


def surge_front_speed(T, Z, t_range=(1.1, 2.4)) -> float:
    """dZ/dT of a front record (least-squares line over t_range): the front's speed in
    sqrt(g a), which no choice of the experiment's time origin changes."""
    sel = (T >= t_range[0]) & (T <= t_range[1])
    return float(np.polyfit(T[sel], Z[sel], 1)[0])


def impinging_jet_pressure(y, jet_width: float) -> np.ndarray:
    """Wall pressure p / (rho U^2 / 2) at distance y from the stagnation point of a 2D jet of
    width B = `jet_width` and speed U meeting a flat wall head-on (steady, inviscid, weightless).

    Free-streamline (hodograph) solution: along the wall the speed is q = s U and
    y = (2B / pi) (artanh s + arctan s), so p = (rho U^2 / 2)(1 - s^2); its integral over both
    sides, rho U^2 B, is the jet's momentum flux. A jet of half width b on a free-slip floor is
    its upper half (B = 2 b)."""
    from scipy.optimize import brentq

    def sech2(yy: float) -> float:  # 1 - s^2 with s = tanh(t): exact far up the wall too
        if yy <= 0.0:
            return 1.0
        k = np.pi * yy / (2 * jet_width)  # t + arctan(tanh t) = k, so k - pi/4 < t <= k
        t = brentq(lambda t: t + np.arctan(np.tanh(t)) - k, max(0.0, k - 1.0), k)
        return 1.0 / np.cosh(t) ** 2

    return np.array([sech2(float(v)) for v in np.atleast_1d(y)])


def jet_impact_errors(run_dir, t_window=(0.6, 1.4)) -> dict:
    """The jet_impact case against impinging_jet_pressure: mean wall pressure per probe over
    t_window (steady impingement) and the wall's F_x against the momentum flux rho U^2 b."""
    from taichi_sph.output.rundir import RunDir

    rd = RunDir(run_dir)
    cfg = rd.info["config"]
    slug = cfg["fluid"][0]
    _, y0, _, y1 = slug["box"]
    b, u, rho = y1 - y0, abs(slug["velocity"][0]), cfg["physics"]["water"]["rho0"]
    q = 0.5 * rho * u * u
    p = rd.probes("pressure")
    sel = (p["time"] > t_window[0]) & (p["time"] < t_window[1])
    probes = {pr["name"]: pr["position"][1] - y0 for pr in cfg["probes"]["pressure"]}
    sim = {n: float(p[n][sel].mean() / q) for n in probes}
    theory = {n: float(impinging_jet_pressure(yy, 2 * b)[0]) for n, yy in probes.items()}
    f = rd.probes("forces")
    fsel = (f["time"] > t_window[0]) & (f["time"] < t_window[1])
    fx = float(next(f[c][fsel].mean() for c in f if c.endswith("_Fx")))
    return {
        "y_over_b": {n: yy / b for n, yy in probes.items()},
        "sim": sim,
        "theory": theory,
        "max_abs_error": max(abs(sim[n] - theory[n]) for n in probes),
        "fx": fx,
        "fx_theory": rho * u * u * b,
        "fx_rel_error": fx / (rho * u * u * b) - 1,
    }


def dambreak_quasi_steady_p1(run_dir, probe: str = "P1", upstream=(0.09, 0.18)) -> list[dict]:
    """For each snapshot of a dam-break run: the depth d and mean u of the water arriving at the
    wall of the sensor `probe` (a segment probe on it; `upstream` m from the wall's face) and the
    pressure they would give the sensor as a steady jet (impinging_jet_pressure with B = 2 d,
    averaged over the sensor, plus the hydrostatic part), next to the run's reading averaged over
    +-0.025 s; pressures in rho g H (H = case.reference_depth). `p1_arrived` is the steady-jet
    value of the water that is at the wall at t: the band's value at t - x_b / u, x_b the band's
    mean distance from the wall (interpolated between snapshots)."""
    from taichi_sph.output.rundir import RunDir

    rd = RunDir(run_dir)
    cfg, dx = rd.info["config"], rd.dx()
    (wall_x, y0), (_, y1) = next(
        q["segment"] for q in cfg["probes"]["pressure"] if q["name"] == probe
    )
    H, rho, g = run_scales(rd)
    face = (np.floor(wall_x / dx - 0.5) + 1.0) * dx  # midway between fluid and ghost lattice
    p = rd.probes("pressure")
    ys = np.linspace(y0, y1, 9)
    rows = []
    for t, path in rd.snapshots():
        snap = rd.read(path)
        fl = snap["kind"] == 0
        (x, y), u = snap["points"][fl].T, snap["velocity"][fl, 0]
        band = (x > face - upstream[1]) & (x < face - upstream[0]) & (y < 0.5 * H)
        if not band.any():
            continue
        d, U = float(y[band].max() + dx / 2), float(u[band].mean())
        qs = 0.5 * rho * U * U * impinging_jet_pressure(ys, 2 * d).mean()
        qs += rho * g * np.clip(d - ys, 0.0, None).mean()
        sel = np.abs(p["time"] - t) < 0.025
        rows.append(
            {
                "t": t,
                "T": t * np.sqrt(g / H),
                "depth": d,
                "u": U,
                "p1_quasi_steady": float(qs / (rho * g * H)),
                "p1_sim": float(p[probe][sel].mean() / (rho * g * H)),
            }
        )
    if rows:
        ts = np.array([r["t"] for r in rows])
        qs = np.array([r["p1_quasi_steady"] for r in rows])
        for r in rows:
            back = r["t"] - 0.5 * (upstream[0] + upstream[1]) / max(r["u"], 1e-9)
            r["p1_arrived"] = float(np.interp(back, ts, qs)) if back >= ts[0] else float("nan")
    return rows
