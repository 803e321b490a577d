"""Kernel, neighbour search, positions and the EOS: unit checks against exact answers."""

import numpy as np
import pytest
import taichi as ti

from conftest import ROOT
from taichi_sph.scheme import eos
from taichi_sph.scheme import kernel as K


def test_wendland_is_normalised_and_gradient_matches_derivative():
    h, dx = 0.02, 0.01
    g = np.arange(-10, 11) * dx
    X, Y = np.meshgrid(g, g)
    r = np.hypot(X, Y)
    assert abs(K.w_numpy(r, h, 2).sum() * dx * dx - 1.0) < 2e-3  # lattice sum, h = 2 dx
    # F = -W'(r)/r, checked against a central difference
    rs = np.linspace(0.1 * h, 1.9 * h, 7)
    dW = (K.w_numpy(rs + 1e-7, h, 2) - K.w_numpy(rs - 1e-7, h, 2)) / 2e-7
    a_d = K.normalisation(2, h)
    F = 5 * a_d * (1 - rs / (2 * h)) ** 3 / h**2
    np.testing.assert_allclose(F, -dW / rs, rtol=1e-6)


def test_tait_eos_round_trip():
    rho = np.array([990.0, 1000.0, 1010.0])
    p = eos.pressure_numpy(rho, 1000.0, 20.0, 7.0)
    np.testing.assert_allclose(eos.density_numpy(p, 1000.0, 20.0, 7.0), rho, rtol=1e-12)
    assert p[1] == 0.0 and p[0] < 0 < p[2]


@pytest.mark.parametrize(
    "dim, reach, positions",
    [(2, 1, "f64"), (2, 2, "f64"), (2, 3, "f64"), (3, 2, "f64"), (2, 2, "cell"), (3, 2, "cell")],
)
def test_cell_grid_finds_exactly_the_brute_force_pairs(taichi_backend, dim, reach, positions):
    """Cells 2h / reach wide (the solver uses reach 2) see every pair within 2h, and no other;
    with positions held as cell + offset (numerics §7) too."""
    from taichi_sph.scheme.neighbours import CellGrid, grid_frame
    from taichi_sph.scheme.particles import Particles

    rng = np.random.default_rng(1)
    n, h = 500, 0.05 if dim == 2 else 0.1
    pos = rng.uniform(0, 1, (n, dim))
    ps = Particles(dim, 600, ti.f64, positions, grid_frame([0] * dim, 2 * h, reach))
    ps.load(
        {
            "pos": pos,
            "vel": np.zeros((n, dim)),
            "rho": np.ones(n),
            "mass": np.ones(n),
            "kind": np.zeros(n, np.int32),
            "phase": np.zeros(n, np.int32),
            "body": -np.ones(n, np.int32),
            "pos_init": pos,
            "pid": np.arange(n, dtype=np.int32),
        }
    )
    grid = CellGrid(ps, [0] * dim, [1] * dim, 2 * h, reach)
    counts = ti.field(ti.i32, ps.capacity)

    Count = ti.types.struct(m=ti.i32)

    @ti.func
    def count_pair(j, r_ji, d2, acc: ti.template()):
        acc.m += 1

    @ti.kernel
    def count():
        for i in range(ps.n[None]):
            acc = Count(m=0)
            grid.around(i, 4 * h * h, count_pair, acc)
            counts[i] = acc.m

    assert grid.build() == -1
    grid.reorder()
    count()
    got = counts.to_numpy()[:n]
    p = ps.snapshot(("pos",))["pos"]
    d = np.linalg.norm(p[:, None] - p[None], axis=2)
    want = (d < 2 * h).sum(1) - 1
    np.testing.assert_array_equal(got, want)
    # reordering permutes, never loses or duplicates, particles
    assert sorted(ps.pid.to_numpy()[:n].tolist()) == list(range(n))
    np.testing.assert_allclose(np.sort(p[:, 0]), np.sort(pos[:, 0]))


@pytest.mark.parametrize("positions", ["f64", "cell", "f32"])
def test_positions_keep_small_displacements_far_from_the_origin(taichi_backend, positions):
    """numerics §7: at x = 20 m a plain f32 position cannot hold one RK stage's displacement;
    float64 and the cell form (integer cell, f32 offset) can."""
    from taichi_sph.scheme.integrator import RK4
    from taichi_sph.scheme.neighbours import grid_frame
    from taichi_sph.scheme.particles import Particles

    ps = Particles(2, 600, ti.f64, positions, grid_frame([0.0, 0.0], 0.04))
    n = 1
    x0 = np.array([[20.0, 1.0]])
    ps.load(
        {
            "pos": x0,
            "vel": np.array([[1e-3, 0.0]]),
            "rho": np.ones(n),
            "mass": np.ones(n),
            "kind": np.zeros(n, np.int32),
            "phase": np.zeros(n, np.int32),
            "body": -np.ones(n, np.int32),
            "pos_init": x0,
            "pid": np.zeros(n, np.int32),
        }
    )
    rk = RK4(ps)
    dt, steps = 1e-4, 200
    for _ in range(steps):
        rk.begin()
        for s in range(4):
            rk.stage(s, dt)
        ps.rebase()
    moved = ps.snapshot(("pos",))["pos"][0, 0] - 20.0
    if positions == "f32":
        assert moved == 0.0  # 1e-7 m per step is below half of float32's 1.9e-6 m at 20 m
    else:
        # f64: round-off; cell: the f32 offset within a 0.02 m cell resolves 2e-9 m
        tol = 1e-12 if positions == "f64" else 2e-3 * steps * dt * 1e-3
        assert abs(moved - steps * dt * 1e-3) < tol


def test_damping_region_ramps_alpha_and_delta_and_leaves_the_rest_alone(taichi_backend):
    """numerics §6: alpha rises from the scheme's 0.02 to 0.6 over the ramp, smoothly; delta too
    when the region sets it; outside the region both are the scheme's."""
    from taichi_sph.flume.damping import DampingRegions

    regions = [
        {
            "box": [10.0, -1.0, 16.0, 2.0],
            "alpha": 0.6,
            "delta": None,
            "ramp": "+x",
            "ramp_length": 2.0,
        },
        {
            "box": [0.0, 0.0, 1.0, 0.1],
            "alpha": 0.3,
            "delta": 0.5,
            "ramp": "none",
            "ramp_length": 0.0,
        },
    ]
    damp = DampingRegions(2, ti.f64, regions, 0.02, 0.1)
    xs = np.array(
        [[5.0, 0.5], [10.0, 0.5], [11.0, 0.5], [12.0, 0.5], [15.0, 0.5], [0.5, 0.05], [0.5, 0.2]]
    )
    pts = ti.Vector.field(2, ti.f64, len(xs))
    out = ti.Vector.field(2, ti.f64, len(xs))
    pts.from_numpy(xs)
    n = len(xs)

    @ti.kernel
    def probe():
        for q in range(n):
            a, d = damp.coefficients(pts[q], 0.02, 0.1)
            out[q] = ti.Vector([a, d])

    probe()
    a, d = out.to_numpy().T
    np.testing.assert_allclose(a, [0.02, 0.02, 0.02 + 0.5 * 0.58, 0.6, 0.6, 0.3, 0.02], atol=1e-12)
    np.testing.assert_allclose(d, [0.1, 0.1, 0.1, 0.1, 0.1, 0.5, 0.1], atol=1e-12)


def test_absorber_given_as_a_viscosity_keeps_nu_at_every_resolution():
    """nu = alpha h c0 / (2 (d + 2)): a region with `nu` gets the alpha that gives it, so halving
    h doubles alpha, while a region with `alpha` keeps it (and its nu halves)."""
    from taichi_sph.flume.damping import region_alpha

    by_nu = {"alpha": 0.6, "nu": 0.05}
    by_alpha = {"alpha": 0.6, "nu": None}
    c0 = 22.15
    for h in (0.04, 0.02, 0.01):
        a = region_alpha(by_nu, 2, h, c0)
        assert abs(a * h * c0 / 8.0 - 0.05) < 1e-15
        assert region_alpha(by_alpha, 2, h, c0) == 0.6
    assert abs(region_alpha(by_nu, 3, 0.02, c0) * 0.02 * c0 / 10.0 - 0.05) < 1e-15


@pytest.mark.parametrize("positions", ["cell", "f32"])
def test_a_slow_drift_at_the_far_end_of_a_flume_moves_with_cell_positions(tmp_path, positions):
    """numerics §7, the flume precision check: a patch drifting at 2 mm/s 20 m from the
    origin at H/dx = 200 (tests/cases/drifting_patch.yaml) moves by u t with the cell form
    (f64 on this run moved 9.9752e-5 m against u t = 9.9760e-5 m: the patch's own spreading);
    with plain f32 positions it does not move at all."""
    from taichi_sph.output.writers import load_checkpoint
    from taichi_sph.simulate import main

    out = tmp_path / positions
    args = [str(ROOT / "tests/cases/drifting_patch.yaml"), "--out", str(out), "--quiet"]
    assert main(args + ["--set", f"runtime.positions={positions}"]) == 0
    end, meta = load_checkpoint(out / "checkpoints")
    first = sorted((out / "checkpoints").glob("ckpt_*.npz"))[0]  # halfway
    with np.load(first) as data:
        mid = {k: data[k] for k in ("pos", "pid")}
    steps_mid = int(first.stem.split("_")[1])
    dt = meta["t"] / meta["steps"]  # constant: the CFL limit
    ia, ib = np.argsort(mid["pid"]), np.argsort(end["pid"])
    moved = (end["pos"][ib, 0] - mid["pos"][ia, 0]).mean()
    expected = 0.002 * dt * (meta["steps"] - steps_mid)
    if positions == "f32":
        assert abs(moved) < 0.1 * expected
    else:
        assert abs(moved / expected - 1) < 1e-3
