"""Walls and the deck, term by term (numerics §8): each ghost reads its own face, walls that
touch are one watertight boundary, a wetted ceiling holds suction, and a wall neither holds
nor loads a few stray particles."""

import glob
from pathlib import Path

import meshio
import numpy as np
import pytest
import yaml

from taichi_sph.setup import case as C
from taichi_sph.setup import config
from validation.references import load_probe_csv

CASES = Path(__file__).parent / "cases"
RHO, G = 1000.0, 9.81
DX = 0.02  # the plate cases: H/dx = 20 on 0.4 m


def plate_case(plate, left=0.4, right=0.0, end=1.0):
    """A plate standing on the tank floor (H/dx = 20, dx = 0.02 m), water `left` m deep left
    of it and `right` m deep right of it."""
    fluid = [{"name": "left", "box": [0.0, 0.0, plate[0], left], "pressure": "hydrostatic"}]
    if right:
        fluid.append(
            {"name": "right", "box": [plate[2], 0.0, 1.2, right], "pressure": "hydrostatic"}
        )
    return {
        "case": {"name": "plate", "end_time": end, "reference_depth": 0.4},
        "resolution": {"h_over_dx": 20},
        "physics": {"gravity": [0.0, -G]},
        "fluid": fluid,
        "walls": [
            {"name": "tank", "type": "tank", "box": [0.0, 0.0, 1.2, 0.7]},
            {"name": "plate", "type": "rectangle", "box": list(plate), "force": True},
        ],
        "output": {"snapshot_interval": 0.25, "probe_interval": 0.01},
        "runtime": {"escaped": "remove"},
    }


def run_raw(raw: dict, tmp_path) -> Path:
    """Write a case mapping to YAML and run it in-process; the run directory."""
    from taichi_sph import api

    path = tmp_path / f"{raw['case']['name']}.yaml"
    path.write_text(yaml.safe_dump(raw))
    return api.run(path, tmp_path / "run").path


def ghosts_of(raw):
    cs = C.build(config.resolve(raw))
    a = cs.arrays
    g = a["kind"] == 1
    return a["pos"][g], a["wall_normal"][g], a["body"][g], a["wall_depth"][g]


def test_each_ghost_points_at_an_open_face_of_its_body():
    """A plate on the floor: no ghost points at the buried foot of the plate; the floor ghosts
    beside the foot point up; a plate 5 dx thick splits its ghosts between its two faces; each
    ghost's wall_depth is its distance to the face it points at."""
    x, n, b, d = ghosts_of(plate_case([0.43, 0.0, 0.53, 0.6], right=0.1))
    assert np.allclose(np.linalg.norm(n, axis=1), 1.0)
    foot = (b == 1) & (x[:, 1] > 0.0) & (x[:, 1] < 0.02)  # the plate's bottom row
    assert np.all(np.abs(n[foot, 0]) > 0.99), n[foot]  # sideways, to the water
    left = (b == 1) & (np.abs(x[:, 0] - 0.44) < 1e-9) & (x[:, 1] > 0.02) & (x[:, 1] < 0.5)
    right = (b == 1) & (np.abs(x[:, 0] - 0.52) < 1e-9) & (x[:, 1] > 0.02) & (x[:, 1] < 0.5)
    assert np.allclose(n[left], [-1.0, 0.0]) and np.allclose(n[right], [1.0, 0.0])
    assert np.allclose(d[left | right], 0.5 * DX)  # the first row: dx/2 behind the face
    floor = (b == 0) & (x[:, 1] < 0) & ((x[:, 0] < 0.35) | (x[:, 0] > 0.6)) & (x[:, 0] > 0.1)
    floor &= x[:, 0] < 1.1  # not the tank's corners
    assert np.allclose(n[floor], [0.0, 1.0])
    assert np.allclose(d[floor], -x[floor, 1])  # rows at dx/2, 3dx/2, ... under the floor
    # the floor ghosts under the plate's foot push on the plate: they carry its load
    under = (x[:, 1] < 0) & (x[:, 1] > -0.02) & (x[:, 0] > 0.44) & (x[:, 0] < 0.52)
    assert np.all(b[under] == 1), b[under]


def piston_case(end=2.0):
    """A piston on the tank floor that strokes 0.1 m (5 dx) back from its set-up place and as
    far forward (sine, 1 s), water 0.2 m deep in front of it (H/dx = 10, dx = 0.02 m)."""
    return {
        "case": {"name": "piston", "end_time": end, "reference_depth": 0.2},
        "resolution": {"h_over_dx": 10},
        "physics": {"gravity": [0.0, -G]},
        "fluid": [{"name": "water", "box": [0.0, 0.0, 1.0, 0.2], "pressure": "hydrostatic"}],
        "walls": [
            {"name": "tank", "type": "tank", "box": [-0.3, 0.0, 1.0, 0.5]},
            {
                "name": "piston",
                "type": "rectangle",
                "box": [-0.12, 0.0, 0.0, 0.5],
                "motion": {"type": "sine", "amplitude": [-0.1, 0.0], "period": 1.0},
            },
        ],
        "output": {"snapshot_interval": 0.05, "probe_interval": 0.01},
        "runtime": {"escaped": "remove"},
    }


def test_a_moving_piston_buries_none_of_the_floor_it_stands_on():
    """The floor under the piston's set-up place is floor once the piston strokes back: its
    ghosts point up at y = 0 (the main job's water sank through it at 9.5-10 s, where they had
    pointed sideways at the piston's front foot); the piston's own foot stays buried."""
    x, n, b, d = ghosts_of(piston_case())
    under = (b == 0) & (x[:, 1] < 0) & (x[:, 0] > -0.12) & (x[:, 0] < 0.0)
    assert under.sum() >= 6 * 3
    assert np.allclose(n[under], [0.0, 1.0]), n[under]
    assert np.allclose(d[under], -x[under, 1])
    front_foot = (b == 1) & (x[:, 1] < 0.02) & (x[:, 0] > -0.02)
    assert front_foot.any() and np.allclose(n[front_foot], [1.0, 0.0])


def test_water_in_front_of_a_stroking_piston_stays_above_the_floor(taichi_backend, tmp_path):
    """Three strokes of 5 dx back and forth: no water below the floor in any snapshot (before
    the fix: 217 particles), at most one particle inside a wall at a sample (measured 1; 4
    before), which the return rule puts back."""
    run = run_raw(piston_case(end=3.0), tmp_path)
    for path in sorted(glob.glob(str(run / "snapshots" / "*.vtu"))):
        m = meshio.read(path)
        x = m.points[np.asarray(m.point_data["kind"]) == 0]
        assert not np.any(x[:, 1] < 0.0), path
    assert load_probe_csv(run / "probes" / "diagnostics.csv")["in_walls"].max() <= 1


def _crossings(run):
    """Fluid particles below the floor, outside the tank or inside the plate, any snapshot."""
    worst = 0
    for path in sorted(glob.glob(str(run / "snapshots" / "*.vtu"))):
        m = meshio.read(path)
        x = m.points[np.asarray(m.point_data["kind"]) == 0][:, :2]
        out = (x[:, 1] < 0.0) | (x[:, 0] < 0.0) | (x[:, 0] > 1.2)
        worst = max(worst, int(out.sum()))
    return worst


@pytest.mark.parametrize(
    "plate, right",
    [
        ([0.43, 0.0, 0.55, 0.6], 0.0),  # water on one side only
        ([0.43, 0.0, 0.55, 0.6], 0.1),  # 6 dx, water on both sides
        ([0.43, 0.0, 0.53, 0.6], 0.1),  # 5 dx: thinner than two kernel supports
    ],
    ids=["one-side", "both-sides", "thin"],
)
def test_a_plate_on_the_floor_is_watertight_and_carries_its_load(
    taichi_backend, tmp_path, plate, right
):
    """The issue's plate on the tank floor, off the fluid lattice by dx/2: no particle crosses
    a wall at any time, and the plate's F_x is the hydrostatic difference
    rho g (h_l^2 - h_r^2) / 2 within 2 % (depths from the water's own volumes)."""
    run = run_raw(plate_case(plate, right=right), tmp_path)
    m0 = meshio.read(sorted(glob.glob(str(run / "snapshots" / "*.vtu")))[0])
    x0 = m0.points[np.asarray(m0.point_data["kind"]) == 0]
    h_l = np.count_nonzero(x0[:, 0] < plate[0]) * DX * DX / plate[0]
    h_r = np.count_nonzero(x0[:, 0] > plate[2]) * DX * DX / (1.2 - plate[2])
    assert _crossings(run) == 0
    diag = load_probe_csv(run / "probes" / "diagnostics.csv")
    assert diag["in_walls"].max() == 0
    f = load_probe_csv(run / "probes" / "forces.csv")
    fx = f["plate_Fx"][f["time"] > 0.6].mean()
    ref = RHO * G * (h_l**2 - h_r**2) / 2
    assert abs(fx / ref - 1) < 0.02, (fx, ref)


def lid_box(fluid: list, res: int = 20) -> dict:
    """A 0.4 m x 0.2 m tank closed by a lid body (a rectangle on the tank's walls)."""
    return {
        "case": {"name": "lid", "end_time": 1.0, "reference_depth": 0.2},
        "resolution": {"h_over_dx": res},
        "physics": {"gravity": [0.0, -G]},
        "fluid": fluid,
        "walls": [
            {"name": "tank", "type": "tank", "box": [0.0, 0.0, 0.4, 0.2]},
            {"name": "lid", "type": "rectangle", "box": [-0.05, 0.2, 0.45, 0.25], "force": True},
        ],
        "runtime": {"escaped": "remove"},
    }


def solver_with(raw: dict, tension: np.ndarray, p0: float):
    """The case's solver, the `tension` particles' pressure set to p0 (a hydrostatic field
    shifted by p0 when tension selects all water) and their masses to match (V = dx^2)."""
    from taichi_sph.output.probes import BodyForces
    from taichi_sph.runner.solver import Solver
    from taichi_sph.scheme import eos

    cs = C.build(config.resolve(raw))
    a, ph = cs.arrays, cs.phases[0]
    sel = tension(a)
    p = eos.pressure_numpy(a["rho"][sel], ph.rho0, ph.c0, ph.gamma) + p0
    a["rho"][sel] = eos.density_numpy(p, ph.rho0, ph.c0, ph.gamma)
    a["mass"][sel] = a["rho"][sel] * cs.dx**2
    s = Solver(cs)
    return s, BodyForces(s.ps, s.grid, s.prm, [1], ["lid"]), cs


def test_water_under_a_wetted_lid_keeps_its_suction(taichi_backend):
    """A closed box full of water at p = rho g (H - y) - 500 Pa: the lid carries the suction,
    F_y = -500 Pa x 0.4 m = -200 N/m, within 3 % for 0.5 s (before the ghost clamp was tied
    to the face's wetting, the lid's ghosts dropped the hydrostatic part of the extrapolation,
    the water let go of the lid and F_y went to +40 N/m)."""
    raw = lid_box([{"name": "water", "box": [0.0, 0.0, 0.4, 0.2], "pressure": "hydrostatic"}])
    s, forces, _ = solver_with(raw, lambda a: a["kind"] == 0, -500.0)
    fy = []
    while s.t < 0.5:
        s.begin_step()
        if s.steps % 20 == 0:
            fy.append(forces.sample()[1])
        s.finish_step()
    fy = np.asarray(fy)
    assert np.all(np.abs(fy / -200.0 - 1) < 0.03), fy


def test_a_few_particles_left_under_a_lid_fall_off_and_do_not_load_it(taichi_backend):
    """Three water particles in tension (-200 Pa) left under the lid above a shallow pool:
    the wall never pulls a free-surface particle, so they leave the lid within 0.1 s, the
    lid's force stays within 1.5 x their weight, and until they reach the pool they fall no
    faster than free fall allows (+30 %). Before, the wall copied their tension and held them
    there for good."""
    dx = 0.01
    raw = lid_box(
        [
            {"name": "pool", "box": [0.0, 0.0, 0.4, 0.05], "pressure": "hydrostatic"},
            {"name": "clump", "box": [0.2 - 1.5 * dx, 0.2 - dx, 0.2 + 1.5 * dx, 0.2]},
        ]
    )
    s, forces, cs = solver_with(raw, lambda a: (a["kind"] == 0) & (a["pos"][:, 1] > 0.1), -200.0)
    clump = np.nonzero((cs.arrays["kind"] == 0) & (cs.arrays["pos"][:, 1] > 0.1))[0]
    weight = cs.arrays["mass"][clump].sum() * G
    f_max, v_max, left_at = 0.0, 0.0, None
    while s.t < 0.25:
        s.begin_step()
        st = s.state(("pos", "vel", "pid"))
        k = np.isin(st["pid"], clump)
        f_max = max(f_max, abs(forces.sample()[1]))
        if st["pos"][k, 1].min() > 0.1:  # still falling, clear of the pool
            v_max = max(v_max, np.linalg.norm(st["vel"][k], axis=1).max())
        if left_at is None and st["pos"][k, 1].max() < 0.2 - 2.5 * dx:
            left_at = s.t
        s.finish_step()
    assert left_at is not None and left_at < 0.1, left_at
    assert f_max < 1.5 * weight, (f_max, weight)
    assert v_max < 1.3 * np.sqrt(2 * G * (0.195 - 0.1)), v_max


def lone_case(rule: str) -> dict:
    """A 10 x 10 block of water in tension and one particle 2 dx off its side (isolated: 10
    fluid neighbours, the limit is 11), no gravity, no walls within reach, TIC off (the sum
    form throughout, so every pair force is equal and opposite)."""
    dx = 0.01
    return {
        "case": {"name": "lone", "end_time": 1.0, "reference_depth": 0.1},
        "resolution": {"h_over_dx": 10},
        "physics": {"gravity": [0.0, 0.0], "u_ref": 1.0},
        "fluid": [
            {"name": "block", "box": [0.2, 0.2, 0.3, 0.3]},
            {"name": "lone", "box": [0.3 + 1.5 * dx, 0.245, 0.3 + 2.5 * dx, 0.255]},
        ],
        "walls": [{"name": "tank", "type": "tank", "box": [0.0, 0.0, 0.6, 0.5]}],
        "scheme": {"tic": False, "isolated_pairs": rule},
    }


@pytest.mark.parametrize("rule", ["own", "both", "auto"])
def test_pairs_with_an_isolated_particle_conserve_momentum_with_both(taichi_backend, rule):
    """numerics §8, scheme.isolated_pairs. With `both` a pair with an isolated particle takes
    max(p, 0) on both sides, so after one step at -1000 Pa the total momentum is conserved to
    round-off (measured 2e-17 kg m/s). With `own` only the lone particle's side is clamped: the
    block is pulled towards it (measured 2.9e-3 kg m/s). `auto` is `own` in single phase."""
    s, _, cs = solver_with(lone_case(rule), lambda a: a["kind"] == 0, -1000.0)
    s.begin_step()
    s.finish_step()
    st = s.state(("pos", "vel", "mass", "kind"))
    f = st["kind"] == 0
    n_fluid_nb = s.ps.n_fluid_nb.to_numpy()[: len(f)]
    lone = f & (st["pos"][:, 0] > 0.3)
    assert lone.sum() == 1 and n_fluid_nb[lone][0] < s.prm.isolated_count[None]
    momentum = np.abs((st["mass"][f, None] * st["vel"][f]).sum(0)).max()
    if cs.lone_pairs == "both":
        assert momentum < 1e-12, momentum
    else:
        assert momentum > 1e-3, momentum
    assert cs.lone_pairs == {"auto": "own"}.get(rule, rule)


def test_isolated_pairs_auto_is_both_once_air_is_in_the_flow():
    cs = C.build(config.resolve(lone_case("auto")))
    assert cs.lone_pairs == "own"
    cs.set_phases_present([0, 1])
    assert cs.lone_pairs == "both"
    cs.set_phases_present([0])
    assert cs.lone_pairs == "own"


def test_an_obstacle_on_the_flume_bed_under_a_passing_wave_is_watertight(taichi_backend, tmp_path):
    """tests/cases/bed_step.yaml: the piston flume with a 0.12 m step on the bed in the wave's
    path. No particle gets into the step or the floor at any time (diagnostics in_walls), and
    the step's vertical load averages the still-water weight on its top,
    rho g (0.4 - 0.12) 0.4 m, within 3 %."""
    from taichi_sph import api

    run = api.run(CASES / "bed_step.yaml", tmp_path / "run").path
    diag = load_probe_csv(run / "probes" / "diagnostics.csv")
    assert diag["in_walls"].max() == 0
    f = load_probe_csv(run / "probes" / "forces.csv")
    ref = -RHO * G * (0.4 - 0.12) * 0.4
    assert abs(f["step_Fy"].mean() / ref - 1) < 0.03, f["step_Fy"].mean() / ref


def test_a_thin_sheet_landing_on_a_deck_top_stays_out_of_the_deck(taichi_backend, tmp_path):
    """The green water of the main job at H/dx = 25 on the 0.12 m (4.3 dx) deck: a sheet two
    particles thick landing on the deck's top must stay out of it (no particle deeper than
    dx/2 inside the deck in 0.4 s)."""
    dx, top = 0.7 / 25, 0.8685
    plate = [0.3, top - 0.12, 0.8, top]
    raw = {
        "case": {"name": "sheet", "end_time": 0.4, "reference_depth": 0.7},
        "resolution": {"h_over_dx": 25},
        "physics": {"gravity": [0.0, -G], "u_ref": 2.62},
        "fluid": [
            {
                "name": "sheet",
                "box": [0.35, top + 0.5 * dx, 0.6, top + 2.5 * dx],
                "pressure": "zero",
                "velocity": [1.0, -0.5],
            }
        ],
        "walls": [
            {"name": "tank", "type": "tank", "box": [0.0, 0.0, 1.2, 1.2]},
            {"name": "deck", "type": "rectangle", "box": plate},
        ],
        "output": {"snapshot_interval": 0.05},
        "runtime": {"escaped": "remove"},
    }
    run = run_raw(raw, tmp_path)
    deepest = 0
    for f in sorted(glob.glob(str(run / "snapshots" / "snap_*.vtu"))):
        m = meshio.read(f)
        x, fl = m.points, m.point_data["kind"] == 0
        inside = fl & (x[:, 0] > plate[0] + 0.5 * dx) & (x[:, 0] < plate[2] - 0.5 * dx)
        inside &= (x[:, 1] < top - 0.5 * dx) & (x[:, 1] > plate[1])
        deepest = max(deepest, int(inside.sum()))
    assert deepest == 0, f"{deepest} particles deeper than dx/2 in the deck"


@pytest.mark.parametrize("crossing", ["keep", "return"])
def test_water_that_got_into_a_deck_is_put_back_on_its_face(taichi_backend, crossing):
    """Three water particles 0.6-1.1 dx inside a deck's top (what the clearance sweep showed
    at 19.2 s: green water sliding along inside the top face), moving at 1 m/s along it and
    0.3 m/s into it. Behind the first ghost row the ghosts mirror a particle and nothing
    pushes it out: with `keep` they are still inside after 0.1 s. With `return` (the default)
    each is back on the face after its first step, its velocity into the deck removed, and the
    wall's pressure keeps it out (never deeper than dx/4; measured 0.03 dx) without
    flinging it off (numerics §8)."""
    from taichi_sph.runner.solver import Solver

    dx, top = 0.7 / 25, 0.8685
    plate = [0.3, top - 0.12, 0.8, top]
    raw = {
        "case": {"name": "inside", "end_time": 0.1, "reference_depth": 0.7},
        "resolution": {"h_over_dx": 25},
        "physics": {"gravity": [0.0, -G], "u_ref": 2.62},
        "fluid": [{"name": "sheet", "box": [0.40, top, 0.40 + 3 * dx, top + dx]}],
        "walls": [
            {"name": "tank", "type": "tank", "box": [0.0, 0.0, 1.2, 1.2]},
            {"name": "deck", "type": "rectangle", "box": plate},
        ],
        "scheme": {"wall_crossing": crossing},
        "runtime": {"escaped": "remove"},
    }
    cs = C.build(config.resolve(raw))
    a = cs.arrays
    fl = np.nonzero(a["kind"] == 0)[0]
    assert len(fl) == 3
    a["pos"][fl, 1] = top - np.array([0.6, 0.85, 1.1]) * dx
    a["vel"][fl] = [1.0, -0.3]
    s = Solver(cs)
    depth, speed = [], 0.0
    while s.t < 0.1:
        s.step()
        st = s.state(("pos", "vel", "kind"))
        x = st["pos"][st["kind"] == 0]
        speed = max(speed, np.linalg.norm(st["vel"][st["kind"] == 0], axis=1).max())
        over = (x[:, 0] > plate[0]) & (x[:, 0] < plate[2])
        depth.append(np.max(np.where(over, top - x[:, 1], -np.inf)) / dx)
    depth = np.asarray(depth)
    if crossing == "keep":
        assert depth[-1] > 0.5, depth[-1]  # the mechanism: still inside the deck
    else:
        assert depth[0] <= 1e-9, depth[0]  # on the face after the first step
        assert depth.max() < 0.25, depth.max()
        assert speed < 1.5, speed  # started at 1.04 m/s
        assert s.returned >= 3


def air_beside_a_deck(crossing="return"):
    """Air filling a tank round a deck (dx = 0.01 m, no gravity; the deck's front face is
    x = 0.3, its lower front corner (0.3, 0.3)), and a little water on the floor."""
    raw = {
        "case": {"name": "air_at_deck", "end_time": 1.0, "reference_depth": 0.1},
        "resolution": {"h_over_dx": 10},
        "physics": {"gravity": [0.0, 0.0], "u_ref": 1.0},
        "fluid": [
            {"name": "water", "box": [0.0, 0.0, 0.8, 0.1]},
            {"name": "air", "box": [0.0, 0.1, 0.8, 0.6], "phase": "air"},
        ],
        "walls": [
            {"name": "tank", "type": "tank", "box": [0.0, 0.0, 0.8, 0.6]},
            {"name": "deck", "type": "rectangle", "box": [0.3, 0.3, 0.5, 0.4]},
        ],
        "scheme": {"wall_crossing": crossing},
    }
    return C.build(config.resolve(raw))


def place_air(cs, points, vel):
    """Move the air particles nearest to `points` there, with velocity `vel`."""
    a = cs.arrays
    air = list(np.nonzero((a["kind"] == 0) & (a["phase"] == 1))[0])
    pick = []
    for p in points:
        pick.append(air.pop(int(np.argmin(np.linalg.norm(a["pos"][air] - p, axis=1)))))
    a["pos"][pick] = points
    a["vel"][pick] = vel
    return a["pid"][pick]


@pytest.mark.parametrize("crossing", ["keep", "return"])
def test_air_that_got_into_a_deck_face_is_put_back_on_it(taichi_backend, crossing):
    """numerics §8: air between the face and the first ghost row. Three air particles 0.2, 0.3
    and 0.45 dx inside a deck's front face, running down it at 30 m/s and into it at 0.3 m/s:
    what the slam at H/dx = 50 showed just before FP1's 7.4 kPa burst (an air particle 0.2-0.45
    dx inside the face at 24-37 m/s, docs/validation.md). The air's gauge pressure is about 0,
    so the ghosts do not push it out: with `keep` the two deeper ones are still inside after 10
    steps (measured 0.43 and 0.47 dx). With
    `return` (the default) they are on the face after every step, moving out of it or along
    it. Before, `return` took only fluid deeper than dx/2, and these stayed inside."""
    from taichi_sph.runner.solver import Solver

    dx = 0.01
    cs = air_beside_a_deck(crossing)
    pts = np.array([[0.3 + f * dx, 0.36 + 0.01 * k] for k, f in enumerate((0.2, 0.3, 0.45))])
    pid = place_air(cs, pts, [0.3, -30.0])
    s = Solver(cs)
    for step in range(10):
        s.step()
        st = s.state(("pos", "vel", "pid"))
        mine = np.isin(st["pid"], pid)
        depth = (st["pos"][mine, 0] - 0.3) / dx
        if crossing == "keep":
            continue
        assert depth.max() <= 1e-9, (step, depth)
        if step == 0:
            assert s.returned >= 3
            assert st["vel"][mine, 0].max() <= 1e-9, st["vel"][mine]
    if crossing == "keep":
        assert np.sort(depth)[-2] > 0.3, depth  # the mechanism: still inside the face


def test_air_outside_a_convex_corner_is_never_moved_by_the_return(taichi_backend):
    """numerics §8: at a convex corner the nearest ghost's normal is the corner's mean direction
    and its plane cuts the fluid beside both faces. Air at rest beside the deck's front face
    within dx of its lower corner, and below the bottom face beside the corner, is outside the
    deck and is not moved: air is returned there only from behind the corner ghost's own
    plane (with the face rule, the plane test would pull 0.05 dx x 0.9 dx back by 0.36 dx)."""
    from taichi_sph.runner.solver import Solver

    dx = 0.01
    cs = air_beside_a_deck()
    pts = np.array(
        [
            [0.3 - 0.05 * dx, 0.3 + 0.9 * dx],
            [0.3 - 0.1 * dx, 0.3 + 0.6 * dx],
            [0.3 + 0.9 * dx, 0.3 - 0.05 * dx],
        ]
    )
    pid = place_air(cs, pts, [0.0, 0.0])
    corner = cs.arrays["wall_corner"] == 1
    near = np.linalg.norm(cs.arrays["pos"][corner] - [0.3 + dx / 2, 0.3 + dx / 2], axis=1)
    assert near.min() < 1e-9  # the deck's lower front ghost is a corner ghost
    s = Solver(cs)
    s.step()
    st = s.state(("pos", "pid"))
    order = [int(np.nonzero(st["pid"] == k)[0][0]) for k in pid]
    moved = np.linalg.norm(st["pos"][order] - pts, axis=1)
    assert s.returned == 0
    assert moved.max() < 0.02 * dx, moved / dx


@pytest.mark.parametrize("band", ["s_f", "surface"])
def test_a_layer_thinner_than_the_kernel_hangs_under_a_lid_only_with_the_surface_band(
    taichi_backend, band
):
    """numerics §8, scheme.surface_band. Three rows of water under a lid, in hydrostatic
    tension (p = -rho g d at the lid), nothing below. The whole layer is within a kernel of its
    free surface (S_F). With `surface` only the bottom row is free of tension and the lid
    holds the layer: its force is the layer's weight within 8 % to 0.15 s (measured 0.956-1.053;
    it drips from 0.2 s on, as a hanging layer must). With `s_f` no wall pulls the layer and
    it falls off at once (lid force < 10 % of the weight from 0.03 s; measured at most a push
    of 0.052). The logged force is the one the fluid feels: before the probe took the scheme's
    no-pull rule, the lid read up to 3.05 times the weight with wall_wet_fraction 0.2 while
    nothing held the layer."""
    from taichi_sph.output.probes import BodyForces
    from taichi_sph.runner.solver import Solver
    from taichi_sph.scheme import eos

    dx, rows = 0.01, 3
    raw = lid_box([{"name": "layer", "box": [0.0, 0.2 - rows * dx, 0.4, 0.2]}])
    raw["scheme"] = {"surface_band": band, "wall_wet_fraction": 0.2}
    cs = C.build(config.resolve(raw))
    a, ph = cs.arrays, cs.phases[0]
    w = a["kind"] == 0
    p = -1000.0 * G * (a["pos"][w, 1] - (0.2 - rows * dx))
    a["rho"][w] = eos.density_numpy(p, ph.rho0, ph.c0, ph.gamma)
    a["mass"][w] = a["rho"][w] * dx**2
    weight = a["mass"][w].sum() * G
    s = Solver(cs)
    forces = BodyForces(s.ps, s.grid, s.prm, [1], ["lid"])
    held = []
    while s.t < 0.15:
        s.begin_step()
        if s.t > 0.03:
            held.append(-forces.sample()[1] / weight)
        s.finish_step()
    held = np.asarray(held)
    if band == "surface":
        assert np.all(np.abs(held - 1.0) < 0.08), (held.min(), held.max())
    else:
        assert np.all(np.abs(held) < 0.1), (held.min(), held.max())
