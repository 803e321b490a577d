"""3D (case.dim = 3): the same scheme, walls and probes as in 2D, with z up.

The hydrostatic tank of configs/hydrostatic_3d.yaml at H/dx = 10 settles to rho0 g (H - z). The
tolerance (3 % of rho g H below the top three layers) is looser than the 2D test's 2 % at
H/dx = 20: at H/dx = 10 the 3D column reads 1.6 % high on average (2D at H/dx = 10: 0.4 %), see
README "3D". The square column of configs/dambreak_square.yaml, extruded into a free-slip channel
(tests/cases/dambreak_square_3d.yaml), must collapse as the 2D column does."""

import math

import numpy as np
import pytest

from conftest import ROOT, run_case
from taichi_sph.output.rundir import RunDir
from validation.references import load_probe_csv, surge_front_error

H, RHO, G, DX = 0.2, 1000.0, 9.81, 0.02


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    return run_case("hydrostatic_3d", tmp_path_factory.mktemp("hydro3d"))


def last_snapshot(run):
    import meshio

    return meshio.read(sorted((run / "snapshots").glob("*.vtu"))[-1])


def test_interior_pressure_is_hydrostatic(run):
    m = last_snapshot(run)
    x, p = m.points, m.point_data["pressure"]
    fl = m.point_data["kind"] == 0
    assert x.shape[1] == 3 and fl.sum() == 1000
    sel = fl & (x[:, 2] < H - 3 * DX)
    err = (p[sel] - RHO * G * (H - x[sel, 2])) / (RHO * G * H)
    assert np.abs(err).max() < 0.03, f"max error {np.abs(err).max():.4f} of rho g H"
    # no drift across the tank: the error is the same offset everywhere
    assert err.std() < 0.005


def test_water_stays_in_the_tank_and_conserves_volume(run):
    m = last_snapshot(run)
    x = m.points[m.point_data["kind"] == 0]
    assert np.all(x.min(axis=0) > 0.0) and x[:, 0].max() < 0.2 and x[:, 1].max() < 0.2
    d = load_probe_csv(run / "probes/diagnostics.csv")
    assert d["time"][-1] * math.sqrt(G / H) >= 20.0
    assert abs(d["mean_density"][-1] / d["mean_density"][0] - 1.0) < 1e-3
    assert abs(d["volume"][-1] / d["volume"][0] - 1.0) < 1e-3
    # still water: the momentum along each of the three axes stays at rounding level
    m_total = RHO * H**3
    for c in "xyz":
        assert np.abs(d[f"momentum_{c}"]).max() < 1e-3 * m_total * math.sqrt(G * H)


def test_probes_read_the_still_water(run):
    d = load_probe_csv(run / "probes/pressure.csv")
    T = d["time"] * math.sqrt(G / H)
    late = T > 18
    # Shepard average on the wall face: the hydrostatic pressure about one dx inside the fluid
    assert abs(d["bottom"][late].mean() - RHO * G * (H - DX)) / (RHO * G * H) < 0.04
    assert abs(d["bottom"][late].mean() / d["bottom"][(T > 2) & (T < 4)].mean() - 1.0) < 0.01
    g = load_probe_csv(run / "probes/gauges.csv")
    assert abs(g["G"][late].mean()) < 0.5 * DX


def test_free_surface_is_the_top_layer_up_to_the_walls(run):
    """Marrone's scan test about the axis n in 3D: the whole top layer of the still column is
    free surface, the particles touching the side walls included (a spherical test region around
    T = x + h n instead let the ghosts above the water veto 36 of the 100), and nothing below."""
    import meshio

    m = meshio.read(sorted((run / "snapshots").glob("*.vtu"))[0])
    fl = m.point_data["kind"] == 0
    z, fs = m.points[fl, 2], m.point_data["free_surface"][fl]
    top = z > H - DX
    assert top.sum() == 100 and fs[top].sum() == 100 and fs[~top].sum() == 0


def test_viewer_shows_the_mid_span_layer_from_the_side(run):
    rd = RunDir(run)
    snap = rd.read(rd.snapshots()[0][1])
    pts, fluid = snap["points"], snap["kind"] == 0
    assert pts.shape[1] == 2 and snap["velocity"].shape[1] == 2
    assert fluid.sum() == 100  # one layer of the 10 x 10 x 10 column
    assert pts[fluid, 1].max() == pytest.approx(H - 0.5 * DX)  # second axis is z


@pytest.fixture(scope="module")
def square(tmp_path_factory):
    from taichi_sph.simulate import main

    out3 = tmp_path_factory.mktemp("square3d")
    assert (
        main([str(ROOT / "tests/cases/dambreak_square_3d.yaml"), "--out", str(out3), "--quiet"])
        == 0
    )
    out2 = run_case(
        "dambreak_square",
        tmp_path_factory.mktemp("square2d"),
        "probes.front.0.min_neighbours=0",
        args=["--resolution", "20", "--end-time", "0.515"],
    )
    return out3, out2


@pytest.mark.slow  # 80 s on 2 cores; the default suite checks 3D on the hydrostatic tank
def test_channel_collapse_reproduces_the_two_dimensional_front(square):
    """Free-slip side walls: the 3D leading edge runs with the 2D one (measured: within 1.1 %
    over t sqrt(g/a) = 1-2.5) and, like it, ahead of Martin & Moyce."""
    out3, out2 = square
    lead3 = load_probe_csv(out3 / "probes/front.csv")
    lead2 = load_probe_csv(out2 / "probes/front.csv")
    T = lead2["time"] * math.sqrt(G / 0.4)
    sel = (T >= 1.0) & (T <= 2.5)
    z3 = np.interp(lead2["time"][sel], lead3["time"], lead3["lead"])
    rel = np.abs(z3 / lead2["front"][sel] - 1.0)
    assert rel.max() < 0.03, f"3D leading edge {rel.max():.3f} off the 2D one"
    front = surge_front_error(out3, a=0.4)
    assert 0.0 < front["mean_rel_error"] and front["max_rel_error"] < 0.15, front
