"""The deck's headline figures (taichi_sph.tools.deck_figures) on a constructed record with
known answers."""

import json
from pathlib import Path

import numpy as np

from taichi_sph.output.rundir import moving_average
from taichi_sph.tools.deck_figures import analyse


def write_csv(path: Path, t, **cols) -> None:
    lines = ["time," + ",".join(cols)]
    lines += [
        ",".join(f"{v:.9g}" for v in (ti, *(c[k] for c in cols.values()))) for k, ti in enumerate(t)
    ]
    path.write_text("\n".join(lines) + "\n")


def test_slam_is_the_first_load_above_the_threshold_not_an_early_touch_or_a_spike(tmp_path):
    t = np.round(np.arange(0.0, 3.0, 0.001), 6)
    bump = lambda t0, t1, a: np.where(
        (t >= t0) & (t < t1), a * np.sin(np.pi * (t - t0) / (t1 - t0)), 0.0
    )  # noqa: E731
    # a 40 N/m touch at 0.5 s, the slam (lift 300 N/m from 1.0 s, then 0.4 s of -200 N/m suction)
    # and a one-sample 3 kN/m spike in the suction stage
    fy = bump(0.5, 0.8, 40.0) + bump(1.0, 1.2, 300.0) - bump(1.2, 1.6, 200.0)
    fy[t == 1.5] = 3000.0
    bp1 = bump(1.0, 1.2, 1500.0) - bump(1.2, 1.6, 800.0)
    probes = tmp_path / "probes"
    probes.mkdir()
    write_csv(probes / "forces.csv", t, platform_Fx=bump(0.95, 1.15, 90.0), platform_Fy=fy)
    write_csv(probes / "pressure.csv", t, BP1=bp1)
    write_csv(probes / "gauges.csv", t, WG3=bump(0.2, 0.6, 0.15))
    write_csv(probes / "green_water.csv", t, V_G=bump(1.1, 1.5, 0.004))
    write_csv(
        probes / "regions.csv",
        t,
        under_deck_particles=np.full_like(t, 30.0),
        under_deck_surface=np.full_like(t, 2.0),
    )
    (tmp_path / "run.json").write_text(
        json.dumps({"summary": {"run_wall_s": 12.0}, "particles": {"total": 100}})
    )
    r = analyse(tmp_path, window=0.0, slam_near=None)
    assert abs(r["impact [s]"] - (1.0 + 0.2 * np.arcsin(100.0 / 300.0) / np.pi)) < 0.002
    assert abs(r["Fy max (lift) [N/m]"] - 300.0) < 1.0
    assert abs(r["Fy sign change [s]"] - 1.2) < 0.01
    assert abs(r["BP1 max [Pa]"] - 1500.0) < 5.0 and abs(r["BP1 min [Pa]"] + 800.0) < 5.0
    # below -100 Pa while 800 sin(pi s) > 100 over the 0.4 s suction stage
    expect = 0.4 * (1.0 - 2.0 * np.arcsin(100.0 / 800.0) / np.pi)
    assert abs(r["BP1 < -100 Pa for [s]"] - expect) < 0.005
    assert abs(r["Fx max [N/m]"] - 90.0) < 0.5 and abs(r["V_G max [m3/m]"] - 0.004) < 1e-5
    assert r["wall time [s]"] == 12.0


def test_of_two_impacts_the_slam_is_the_one_nearest_the_focus_time(tmp_path):
    """An earlier wave of the group may load the deck above the threshold too."""
    t = np.round(np.arange(0.0, 3.0, 0.001), 6)
    bump = lambda t0, t1, a: np.where(
        (t >= t0) & (t < t1), a * np.sin(np.pi * (t - t0) / (t1 - t0)), 0.0
    )  # noqa: E731
    fy = (
        bump(0.5, 0.7, 200.0) - bump(0.7, 0.9, 50.0) + bump(2.0, 2.2, 300.0) - bump(2.2, 2.6, 150.0)
    )
    probes = tmp_path / "probes"
    probes.mkdir()
    write_csv(probes / "forces.csv", t, platform_Fx=bump(1.95, 2.15, 90.0), platform_Fy=fy)
    write_csv(probes / "pressure.csv", t, BP1=bump(2.0, 2.2, 1500.0) - bump(2.2, 2.6, 700.0))
    write_csv(probes / "gauges.csv", t, WG3=bump(0.2, 0.6, 0.15))
    write_csv(probes / "green_water.csv", t, V_G=np.zeros_like(t))
    write_csv(
        probes / "regions.csv",
        t,
        under_deck_particles=np.full_like(t, 30.0),
        under_deck_surface=np.full_like(t, 2.0),
    )
    (tmp_path / "run.json").write_text(json.dumps({"summary": {"run_wall_s": 1.0}}))
    first = 0.5 + 0.2 * np.arcsin(100.0 / 200.0) / np.pi
    slam = 2.0 + 0.2 * np.arcsin(100.0 / 300.0) / np.pi
    r = analyse(tmp_path, window=0.0, slam_near=None)
    assert abs(r["impact [s]"] - first) < 0.002 and abs(r["first touch [s]"] - first) < 0.002
    r = analyse(tmp_path, window=0.0, slam_near=2.3)
    assert abs(r["impact [s]"] - slam) < 0.002 and abs(r["first touch [s]"] - first) < 0.002
    assert abs(r["Fy max (lift) [N/m]"] - 300.0) < 1.0 and abs(r["BP1 min [Pa]"] + 700.0) < 5.0


def test_ringing_compares_runs_probed_at_different_rates_in_one_band(tmp_path):
    """validation.main_job_report.ringing_at: FP1 carrying a 70 Hz ringing of 100 Pa amplitude
    (RMS 70.7 Pa) on 1 kPa, probed every 1 ms in one run and every 5.1 ms in the other (19-20
    samples in the 0.1 s: a single-phase deck run's probe interval): at the common 5.1 ms both
    read the same RMS, near the ringing's own (before, 20 samples gave no figure)."""
    from validation.main_job_report import ringing_at

    rms, coarse = [], np.round(np.arange(0.0, 1.0, 0.0051), 6)
    for dt in (0.001, 0.0051):
        t = np.round(np.arange(0.0, 1.0, dt), 6)
        fp1 = 1000.0 + 100.0 * np.sin(2 * np.pi * 70.0 * t)
        run = tmp_path / f"dt{dt}"
        (run / "probes").mkdir(parents=True)
        write_csv(run / "probes/pressure.csv", t, FP1=fp1, BP1=np.zeros_like(t))
        rms.append(ringing_at(run, 0.5, coarse))
    assert abs(rms[0] - rms[1]) < 0.05 * rms[1], rms
    assert 55.0 < rms[1] < 80.0, rms


def test_burst_free_max_keeps_the_slam_and_drops_a_two_millisecond_burst():
    """validation.main_job_report.burst_free_max: a 400 N/m plateau of 0.2 s carrying one
    2 ms burst of 4 kN/m, probed every 1 ms. The issue's 20 ms mean reads the burst (~800 N/m);
    the burst-free maximum reads the plateau within 1 %, and a burst-free signal is unchanged."""
    from validation.main_job_report import burst_free_max

    t = np.round(np.arange(0.0, 1.0, 0.001), 6)
    smooth = np.where((t > 0.4) & (t < 0.6), 400.0, 0.0)
    burst = smooth + np.where((t >= 0.5) & (t < 0.502), 4000.0, 0.0)
    plain = moving_average(t, burst, 0.02).max()
    assert plain > 700.0, plain
    assert abs(burst_free_max(t, burst, (0.3, 0.7)) - 400.0) < 4.0
    assert abs(burst_free_max(t, smooth, (0.3, 0.7)) - 400.0) < 4.0
