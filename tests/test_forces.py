"""Body forces and water-region sums: constructed particle sets with known answers, and a
submerged block in still water (buoyancy) run through the solver."""

from pathlib import Path

import numpy as np
import pytest
import taichi as ti

from taichi_sph.simulate import main
from validation.references import load_probe_csv

RHO, G = 1000.0, 9.81


def store(taichi_backend, fluid, ghosts, p_fluid, p_ghost, dx, bodies=None):
    from taichi_sph.scheme.neighbours import CellGrid
    from taichi_sph.scheme.parameters import SchemeParams
    from taichi_sph.scheme.particles import Particles

    pos = np.concatenate([fluid, ghosts])
    nf, n = len(fluid), len(fluid) + len(ghosts)
    ps = Particles(2, n, ti.f64)
    ps.load(
        {
            "pos": pos,
            "vel": np.zeros((n, 2)),
            "rho": np.full(n, RHO),
            "mass": np.r_[np.full(nf, RHO * dx * dx), np.full(len(ghosts), dx * dx)],
            "kind": np.r_[np.zeros(nf), np.ones(len(ghosts))].astype(np.int32),
            "phase": np.zeros(n, np.int32),
            "body": np.r_[-np.ones(nf), np.zeros(len(ghosts)) if bodies is None else bodies].astype(
                np.int32
            ),
            "pos_init": pos,
            "pid": np.arange(n, dtype=np.int32),
        }
    )
    p = np.zeros(ps.capacity)
    p[:n] = np.r_[p_fluid, p_ghost]
    ps.p.from_numpy(p)
    prm = SchemeParams(2, ti.f64)
    prm.set(
        dim=2,
        dx=dx,
        h=2 * dx,
        gravity=[0.0, -G],
        delta=0.1,
        alpha=0.02,
        tic=True,
        shift_prefactor=0.0,
        shift_R=0.2,
        shift_n=4,
        shift_cap=0.0,
        lambda_surface=0.2,
        lambda_interior=0.75,
        lambda_splash=0.4,
    )
    grid = CellGrid(ps, pos.min(0) - 0.5, pos.max(0) + 0.5, 4 * dx)
    grid.build()
    return ps, grid, prm


def lattice(x0, x1, y0, y1, dx):
    xs = np.arange(x0 + 0.5 * dx, x1, dx)
    ys = np.arange(y0 + 0.5 * dx, y1, dx)
    X, Y = np.meshgrid(xs, ys)
    return np.column_stack([X.ravel(), Y.ravel()])


def test_uniform_pressure_on_a_flat_wall_gives_p_times_length(taichi_backend):
    """F = -p0 L n: sum_i sum_j V_i V_j 2 p0 grad W = 2 p0 (S(inf) - S(wall)) = -p0 per metre."""
    from taichi_sph.output.probes import BodyForces

    dx, p0 = 0.01, 2500.0
    fluid = lattice(-0.2, 1.2, 0.0, 0.3, dx)
    wall = lattice(0.0, 1.0, -0.04, 0.0, dx)  # 1 m of wall, 4 layers
    # the fluid beyond the wall ends sees no ghosts there: count only the middle 0.6 m's share by
    # measuring two wall lengths and differencing (edge effects cancel)
    out = []
    for length in (1.0, 0.6):
        w = wall[wall[:, 0] < length]
        ps, grid, prm = store(
            taichi_backend, fluid, w, np.full(len(fluid), p0), np.full(len(w), p0), dx
        )
        f = BodyForces(ps, grid, prm, [0], ["wall"])
        out.append(f.sample())
    fy = (out[0][1] - out[1][1]) / 0.4
    assert abs(fy / -p0 - 1) < 0.01, fy
    assert abs(out[0][0]) < 1e-6 * p0  # symmetric: no tangential force


def test_water_region_sums(taichi_backend):
    from taichi_sph.output.probes import RegionSums

    dx = 0.02
    fluid = lattice(0.0, 1.0, 0.0, 0.5, dx)
    ps, grid, prm = store(taichi_backend, fluid, np.zeros((0, 2)), np.zeros(len(fluid)), [], dx)
    fs = np.zeros(ps.capacity, np.int32)
    fs[: len(fluid)] = fluid[:, 1] > 0.5 - dx  # the top row is free surface
    ps.fs.from_numpy(fs)
    sums = RegionSums(ps, [[0.2, 0.3, 0.6, 0.6], [2.0, 0.0, 3.0, 1.0]]).sample()
    # box 1 holds x in (0.2, 0.6), y in (0.3, 0.5): 20 x 10 particles of dx^2, top row surface
    np.testing.assert_allclose(sums[0], [0.4 * 0.2, 200, 20], rtol=1e-9)
    np.testing.assert_allclose(sums[1], [0, 0, 0])


@pytest.fixture(scope="module")
def buoyancy(tmp_path_factory):
    out = tmp_path_factory.mktemp("buoy")
    assert (
        main([str(Path(__file__).parent / "cases" / "buoyancy.yaml"), "--out", str(out), "--quiet"])
        == 0
    )
    d = load_probe_csv(out / "probes/forces.csv")
    late = d["time"] > 0.3  # after the start-up acoustic transient
    return {k: v[late].mean() for k, v in d.items()}


def test_submerged_block_feels_its_buoyancy_within_2_percent(buoyancy):
    weight = RHO * G * 0.30 * 0.12
    assert abs(buoyancy["block_Fy"] / weight - 1) < 0.02, buoyancy["block_Fy"] / weight
    assert abs(buoyancy["block_Fx"]) < 0.01 * weight


def test_tank_carries_the_hydrostatic_pressure_integral(buoyancy):
    """Bottom: int rho g H dx = rho g H L (water plus the block's reaction); walls cancel."""
    bottom = RHO * G * 0.6 * 1.2
    assert abs(buoyancy["tank_Fy"] / -bottom - 1) < 0.02, buoyancy["tank_Fy"] / -bottom
    assert abs(buoyancy["tank_Fx"]) < 0.01 * RHO * G * 0.6**2 / 2
