"""Hydrostatic tank (configs/hydrostatic.yaml): p = rho0 g (H - y) after t sqrt(g/H) >= 20."""

import math

import meshio
import numpy as np
import pytest

from conftest import run_case
from validation.references import load_probe_csv

H, RHO, G = 0.5, 1000.0, 9.81


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    return run_case("hydrostatic", tmp_path_factory.mktemp("hydro"), args=["--resolution", "20"])


def last_snapshot(run):
    files = sorted((run / "snapshots").glob("*.vtu"))
    return meshio.read(files[-1])


def test_settled_long_enough(run):
    d = load_probe_csv(run / "probes/pressure.csv")
    assert d["time"][-1] * math.sqrt(G / H) >= 20.0


def test_interior_pressure_within_2_percent(run):
    m = last_snapshot(run)
    dx = H / 20
    x, p = m.points, m.point_data["pressure"]
    fl = m.point_data["kind"] == 0
    sel = fl & (x[:, 1] < H - 3 * dx)  # below the top three layers
    err = np.abs(p[sel] - RHO * G * (H - x[sel, 1])) / (RHO * G * H)
    assert err.max() < 0.02, f"max error {err.max():.4f} of rho g H"


def test_no_particle_inside_a_wall_and_density_drift_small(run):
    m = last_snapshot(run)
    fl = m.point_data["kind"] == 0
    x = m.points[fl]
    assert x[:, 0].min() > 0.0 and x[:, 0].max() < 1.0 and x[:, 1].min() > 0.0
    d = load_probe_csv(run / "probes/diagnostics.csv")
    drift = abs(d["mean_density"][-1] / d["mean_density"][0] - 1.0)
    assert drift < 1e-3
    assert abs(d["volume"][-1] / d["volume"][0] - 1.0) < 1e-3


def test_bottom_pressure_does_not_drift(run):
    """Renormalised density diffusion: the bottom pressure stays put once settled."""
    d = load_probe_csv(run / "probes/pressure.csv")
    T = d["time"] * math.sqrt(G / H)
    early = d["bottom"][(T > 2) & (T < 4)].mean()
    late = d["bottom"][T > 18].mean()
    assert abs(late / early - 1.0) < 0.01, (early, late)
    # A probe on the wall face averages the fluid on one side only (Shepard): it reads the
    # hydrostatic pressure about one dx inside the fluid.
    dx = H / 20
    assert abs(late - RHO * G * (H - dx)) / (RHO * G * H) < 0.02, late


def test_gauge_reads_the_still_water_level_and_the_water_is_at_rest(run):
    """Wave gauge: elevation above still water stays within dx/10 (the column compresses by
    rho g H / (2 B) ~ 0.02 % of H, a small fraction of that). The velocity probe sees the slow
    residual circulation of a settled SPH tank: measured 3 mm/s = 0.14 % of sqrt(g H) at
    H/dx = 20, bounded here at 0.2 %."""
    g = load_probe_csv(run / "probes/gauges.csv")
    assert np.abs(g["G"]).max() < 0.1 * H / 20
    v = load_probe_csv(run / "probes/velocity.csv")
    late = v["time"] > 0.5 * v["time"][-1]
    assert np.abs(v["V_u"][late]).max() < 2e-3 * math.sqrt(G * H)
    assert np.abs(v["V_v"][late]).max() < 2e-3 * math.sqrt(G * H)
