"""SPH wave flume: a piston stroke from linear theory makes the wave height linear theory
predicts (numerics §9)."""

import math
from pathlib import Path

import numpy as np
import pytest

from conftest import F32_CELL, run_apart
from taichi_sph.flume import paddle as wm
from taichi_sph.simulate import main
from validation.references import load_probe_csv

CASE = Path(__file__).parent / "cases" / "piston_stroke.yaml"
H, T, DEPTH, X = 0.08, 1.2, 0.4, 1.2


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    out = tmp_path_factory.mktemp("piston")
    assert main([str(CASE), "--out", str(out), "--quiet"]) == 0
    return out


@pytest.fixture(scope="module")
def run_f32(tmp_path_factory):
    return run_apart(CASE, tmp_path_factory.mktemp("piston_f32"), *F32_CELL)


def window(t):
    t0 = 1.2 + X / float(wm.group_velocity(2 * math.pi / T, DEPTH))  # ramp + group travel
    return (t >= t0) & (t <= t0 + 2 * T)


def fit_amplitude(t, y):
    w = 2 * math.pi / T
    a = np.column_stack([np.cos(w * t), np.sin(w * t), np.ones_like(t)])
    c, *_ = np.linalg.lstsq(a, y, rcond=None)
    return math.hypot(c[0], c[1])


def height(run) -> float:
    g = load_probe_csv(run / "probes/gauges.csv")
    sel = window(g["time"])
    return 2 * fit_amplitude(g["time"][sel], g["G1"][sel])


def test_wave_height_within_10_percent_of_linear_piston_theory(run):
    assert abs(height(run) / H - 1) < 0.10, height(run)


# slow: a second piston flume run (117 s); the GPU form stays in the default suite through
# test_rotating_square, test_numerics and test_backends (docs/validation.md)
@pytest.mark.slow
def test_float32_with_cell_positions_gives_the_float64_wave_height(run, run_f32):
    """The GPU form (float32 fields, cell positions; numerics §7): the wave height at the gauge
    within 0.5 % of the float64 run's."""
    h64, h32 = height(run), height(run_f32)
    assert abs(h32 / h64 - 1) < 0.005, (h32, h64)


def test_orbital_velocity_within_10_percent_of_linear_theory(run):
    v = load_probe_csv(run / "probes/velocity.csv")
    sel = window(v["time"])
    amp = fit_amplitude(v["time"][sel], v["V1_u"][sel])
    lin = wm.linear_velocity_amplitude(H, T, DEPTH, 0.2 - DEPTH)
    assert abs(amp / lin - 1) < 0.10, (amp, lin)


def test_paddle_is_logged_and_no_fluid_gets_behind_it(run):
    p = load_probe_csv(run / "probes/paddle.csv")
    sig = wm.RegularSignal(H, T, DEPTH, ramp=1.2)
    assert np.abs(p["piston_x"] - sig.state(p["time"])[0]).max() < 1e-12
    import json

    import meshio

    last = sorted((run / "snapshots").glob("*.vtu"))[-1]
    m = meshio.read(last)
    fluid = m.point_data["kind"] == 0
    t_end = json.loads((run / "run.json").read_text())["summary"]["t_end"]
    x_p = sig.state(t_end)[0]
    # no fluid particle behind (or within a quarter spacing of) the piston face
    assert m.points[fluid, 0].min() > x_p + 0.25 * DEPTH / 20
