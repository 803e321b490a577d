"""The air phase (numerics §13): a two-layer tank, a box of air under a piston, air seeded at
air.start_time (domain or window), and the air section's mistakes."""

import glob
import json
import math
import subprocess
import sys

import meshio
import numpy as np
import pytest
import yaml

from conftest import CONFIGS, run_case
from taichi_sph.setup.config import ConfigError, resolve
from validation.references import load_probe_csv

RHO_W, RHO_A, G = 1000.0, 1.29, 9.81


def last_snapshot(run):
    return meshio.read(sorted(glob.glob(str(run / "snapshots/*.vtu")))[-1])


# ---------------------------------------------------------------- two-layer hydrostatic tank
H, TOP, DX = 0.5, 0.8, 0.5 / 20


@pytest.fixture(scope="module")
def layers(tmp_path_factory):
    return run_case("hydrostatic_air", tmp_path_factory.mktemp("hydro_air"))


def layer_state(run):
    m = last_snapshot(run)
    pd = m.point_data
    fl = pd["kind"] == 0
    x, p, ph = m.points[fl], pd["pressure"][fl], pd["phase"][fl]
    return x, p, ph == 0, ph == 1, np.linalg.norm(pd["velocity"][fl], axis=1)


def test_two_layers_keep_their_sides_and_their_mass(layers):
    """After 2 s (t sqrt(g/H) = 8.9) no water particle is above the lowest air particle, no
    particle has left the tank, and each phase's mass is what it was to round-off."""
    x, _, water, air, _ = layer_state(layers)
    assert x[water, 1].max() < x[air, 1].min()
    assert x[:, 0].min() > 0 and x[:, 0].max() < 1 and x[:, 1].min() > 0 and x[:, 1].max() < TOP
    d = load_probe_csv(layers / "probes/diagnostics.csv")
    assert d["escaped"][-1] == 0 and d["air_removed"][-1] == 0
    assert abs(d["air_mass"][-1] / d["air_mass"][0] - 1) < 1e-12
    assert d["air_particles"][-1] == np.count_nonzero(air)


def test_water_pressure_under_the_air(layers):
    """Water: p = p_s + rho_w g (H - y), p_s the air column's weight. Bounded here at 2 % RMS
    of rho_w g H; the issue's 1 % is the strict xfail below."""
    x, p, water, _, _ = layer_state(layers)
    ref = RHO_A * G * (TOP - H) + RHO_W * G * (H - x[water, 1])
    rms = np.sqrt(np.mean((p[water] - ref) ** 2)) / (RHO_W * G * H)
    assert rms < 0.02, rms


MEASURED_LAYERS = (
    "at H/dx = 20 after 2 s: water RMS 1.2 %, air +33 Pa (rising about 12 Pa/s), interface"
    " 0.4 dx, max speed 0.046 m/s = 2.1 % sqrt(gH): docs/validation.md, two-layer tank"
)


@pytest.mark.xfail(strict=True, reason=MEASURED_LAYERS)
def test_two_layer_tank_meets_the_issue_targets(layers):
    """Water RMS < 1 % of rho_w g H, air within 2 Pa of rho_a g (H_top - y), the interface flat
    within dx/2, max speed < 0.5 % sqrt(gH)."""
    x, p, water, air, speed = layer_state(layers)
    ref_w = RHO_A * G * (TOP - H) + RHO_W * G * (H - x[water, 1])
    rms = np.sqrt(np.mean((p[water] - ref_w) ** 2)) / (RHO_W * G * H)
    air_err = np.abs(p[air] - RHO_A * G * (TOP - x[air, 1])).max()
    cols = np.round(x[water, 0] / DX - 0.5).astype(int)
    tops = np.array([x[water][cols == c, 1].max() for c in np.unique(cols)])
    assert rms < 0.01, rms
    assert air_err < 2.0, air_err
    assert tops.max() - tops.min() < 0.5 * DX, (tops.max() - tops.min()) / DX
    assert speed.max() < 0.005 * math.sqrt(G * H), speed.max()


# ---------------------------------------------------------------- air under a piston
A, T, L, W = 0.06, 0.4, 0.4, 0.4  # configs/air_compression.yaml


@pytest.fixture(scope="module")
def compression(tmp_path_factory):
    return run_case("air_compression", tmp_path_factory.mktemp("compression"))


def compression_error(run) -> float:
    """Largest |p / p_Tait - 1| while the piston takes the box from 90 % to 70 % of its volume;
    p_Tait = B [(V0/V)^gamma - 1] plus the air's hydrostatics at the probe."""
    d = load_probe_csv(run / "probes/pressure.csv")
    t, p = d["time"], d["P"]
    v = W * (L - A * (1 - np.cos(2 * math.pi * t / T))) / (W * L)
    b = RHO_A * 340.0**2 / 1.4
    theory = b * (v**-1.4 - 1) + RHO_A * G * (L - 0.1)
    assert v.min() < 0.701
    sel = v <= 0.9
    return float(np.abs(p[sel] / theory[sel] - 1).max())


def test_compressed_air_follows_its_tait_law(compression):
    """Bounded at 3 % at H/dx = 32 (measured 2.5 %; 5.3 % at 16, 1.2 % at 64: first order, the
    wall ghosts' velocity in continuity, docs/numerics.md §13); the issue's 2 % is met at 64
    (the slow test below)."""
    assert compression_error(compression) < 0.03


@pytest.mark.slow  # 430 s on one thread
def test_compressed_air_within_two_percent_at_h_dx_64(tmp_path):
    run = run_case("air_compression", tmp_path, args=["--resolution", "64"])
    assert compression_error(run) < 0.02


# ---------------------------------------------------------------- seeding at air.start_time
TANK = {
    "case": {"name": "seed", "end_time": 0.35, "reference_depth": 0.2},
    "resolution": {"h_over_dx": 8},
    "fluid": [{"name": "water", "box": [0.0, 0.0, 0.4, 0.2]}],
    "walls": [{"name": "tank", "type": "tank", "box": [0.0, 0.0, 0.4, 0.4], "lid": True}],
    "air": {"region": "domain", "start_time": 0.3},
    # still water: the density-weighted pair pressure keeps the air's hydrostatics (the sum
    # form lifts it by ~170 Pa at this resolution, numerics §13)
    "scheme": {"interface_pressure": "density_weighted"},
    "probes": {"pressure": [{"name": "air", "position": [0.2, 0.3]}]},
    "output": {"checkpoint_interval": 1.0, "diagnostics_interval": 0.01},
    "runtime": {"threads": 1},
}


def simulate(cfg: dict, tmp_path, name: str, *extra):
    path = tmp_path / f"{name}.yaml"
    path.write_text(yaml.safe_dump(cfg))
    cmd = [sys.executable, "-m", "taichi_sph.simulate", str(path), "--out", str(tmp_path / name)]
    res = subprocess.run(cmd + list(extra), capture_output=True, text=True)
    return res, tmp_path / name


def test_air_is_seeded_at_start_time_after_a_checkpoint_and_survives_a_resume(tmp_path):
    res, run = simulate(TANK, tmp_path, "domain")
    assert res.returncode == 0, res.stderr
    assert "air particles seeded" in res.stderr
    d = load_probe_csv(run / "probes/diagnostics.csv")
    before, after = d["time"] < 0.3, d["time"] > 0.31
    assert np.all(d["air_particles"][before] == 0)
    # the upper half of the tank on the 0.025 m lattice: 16 columns x 8 rows
    assert np.all(d["air_particles"][after] == 128)
    # seeded at 0 at the water's level plus the air's own hydrostatics; then the air takes
    # the water's pressure error at the interface (a few Pa, as in the two-layer tank):
    # bounded at 0.5 % of rho_w g H
    p = load_probe_csv(run / "probes/pressure.csv")
    late = p["time"] > 0.3
    seeded = -RHO_A * G * 0.1
    assert abs(p["air"][late][0] - seeded) < 0.05, p["air"][late][0]
    assert np.all(np.abs(p["air"][late] - seeded) < 0.005 * RHO_W * G * 0.2), p["air"][late]
    # the run checkpointed its single-phase state before seeding (and at its end)
    ckpts = sorted(run.glob("checkpoints/ckpt_*.npz"))
    assert len(ckpts) == 2
    with np.load(ckpts[0]) as first, np.load(ckpts[1]) as last:
        assert not np.any(first["phase"] == 1) and np.count_nonzero(last["phase"] == 1) == 128
    # a resume after the seeding goes on with the same air, not seeded twice
    res = subprocess.run(
        [sys.executable, "-m", "taichi_sph.simulate", str(tmp_path / "domain.yaml"),
         "--out", str(run), "--resume", "--end-time", "0.37"],
        capture_output=True, text=True,
    )  # fmt: skip
    assert res.returncode == 0, res.stderr
    assert "air particles seeded" not in res.stderr
    d = load_probe_csv(run / "probes/diagnostics.csv")
    assert d["time"][-1] > 0.369 and d["air_particles"][-1] == 128


def test_a_checkpoint_from_before_ghost_faces_resumes_with_its_seeded_air(tmp_path):
    """A checkpoint written before ghosts carried wall_normal and wall_depth takes them from
    the case by particle id; the air seeded during that run has ids the case does not hold and
    gets no face (the main job's 19.05 s checkpoint failed with an IndexError before)."""
    res, run = simulate(dict(TANK, case=dict(TANK["case"], end_time=0.31)), tmp_path, "old")
    assert res.returncode == 0, res.stderr
    ckpt = sorted(run.glob("checkpoints/ckpt_*.npz"))[-1]
    with np.load(ckpt) as data:
        arrays = {k: data[k] for k in data.files}
    faces = {k: arrays.pop(k) for k in ("wall_normal", "wall_depth")}
    np.savez(ckpt, **arrays)
    cfg = dict(TANK, case=dict(TANK["case"], end_time=0.31))
    res, _ = simulate(cfg, tmp_path, "old", "--resume", "--end-time", "0.32")
    assert res.returncode == 0, res.stderr
    with np.load(sorted(run.glob("checkpoints/ckpt_*.npz"))[-1]) as data:
        order = np.argsort(data["pid"])
        assert np.count_nonzero(data["phase"] == 1) == 128
        for k, v in faces.items():
            assert np.array_equal(data[k][order], v[np.argsort(arrays["pid"])]), k


def test_a_branch_adds_air_to_a_single_phase_precursor(tmp_path):
    """--branch-from may add the air section: the branch seeds at its start and equals the
    run that had the air from the beginning."""
    single = {k: v for k, v in TANK.items() if k != "air"}
    res, parent = simulate(dict(single, case=dict(TANK["case"], end_time=0.3)), tmp_path, "p")
    assert res.returncode == 0, res.stderr
    res, child = simulate(TANK, tmp_path, "child", "--branch-from", str(parent))
    assert res.returncode == 0, res.stderr
    info = json.loads((child / "run.json").read_text())
    assert info["branched_from"]["changed"]["air.region"] == ["none", "domain"]
    res, direct = simulate(TANK, tmp_path, "direct")
    assert res.returncode == 0, res.stderr
    a = load_probe_csv(direct / "probes/pressure.csv")
    b = load_probe_csv(child / "probes/pressure.csv")
    assert np.array_equal(a["time"][-5:], b["time"][-5:])
    assert np.allclose(a["air"][-5:], b["air"][-5:], rtol=0, atol=1e-9)


def column_under_air(end_time: float, window_top: float, output: dict) -> dict:
    """A 0.2 m water column in a 0.6 m x 0.4 m tank, air in a window up to `window_top` from
    the start (H/dx = 8)."""
    return {
        "case": {"name": "window", "end_time": end_time, "reference_depth": 0.2},
        "resolution": {"h_over_dx": 8},
        "fluid": [{"name": "water", "box": [0.0, 0.0, 0.2, 0.2]}],
        "walls": [{"name": "tank", "type": "tank", "box": [0.0, 0.0, 0.6, 0.4]}],
        "air": {"region": "window", "window": [0.0, 0.0, 0.6, window_top], "start_time": 0.0},
        "output": output,
    }


def test_air_that_leaves_the_window_is_removed_and_counted(tmp_path):
    """A column of water collapses under a window of air: the air it pushes out of the window
    is removed (air_removed), none is left outside, the water's volume is kept (within 1 %: its
    dynamic pressure, about rho g H, compresses it by up to 1 % at c0 = 10 sqrt(gH))."""
    cfg = column_under_air(0.15, 0.25, {"diagnostics_interval": 0.01})
    cfg["runtime"] = {"threads": 1}
    res, run = simulate(cfg, tmp_path, "window")
    assert res.returncode == 0, res.stderr
    d = load_probe_csv(run / "probes/diagnostics.csv")
    seeded = d["air_particles"][1] + d["air_removed"][1]
    assert np.all(d["air_particles"][1:] + d["air_removed"][1:] == seeded)
    assert d["air_removed"][-1] > 0
    m = last_snapshot(run)
    air = (m.point_data["kind"] == 0) & (m.point_data["phase"] == 1)
    assert np.all(m.points[air, 1] <= 0.25 + 1e-9)
    assert abs(d["volume"][-1] / d["volume"][0] - 1) < 1e-2


def air_spacing(run) -> tuple[list, list]:
    """Per snapshot: the closest distance between two air particles [dx] and how many air
    particles have an air neighbour closer than dx/2."""
    from scipy.spatial import cKDTree

    dx = json.loads((run / "run.json").read_text())["dx"]
    closest, close = [], []
    for path in sorted(glob.glob(str(run / "snapshots/*.vtu"))):
        m = meshio.read(path)
        air = (m.point_data["kind"] == 0) & (m.point_data["phase"] == 1)
        d, _ = cKDTree(m.points[air, :2]).query(m.points[air, :2], 2)
        closest.append(d[:, 1].min() / dx)
        close.append(int(np.count_nonzero(d[:, 1] < 0.5 * dx)))
    return closest, close


@pytest.fixture(scope="module")
def column_spacing(tmp_path_factory):
    """A column collapsing under a window of air (H/dx = 8, to 0.1 s, snapshots every 25 ms),
    with the acoustic interface term (k = 1)."""
    cfg = column_under_air(0.1, 0.3, {"snapshot_interval": 0.025})
    cfg["scheme"] = {"interface_dissipation": 1.0}
    res, run = simulate(cfg, tmp_path_factory.mktemp("spacing"), "window")
    assert res.returncode == 0, res.stderr
    return air_spacing(run)


def test_the_acoustic_interface_term_keeps_air_from_pairing_up(column_spacing):
    """numerics §13, scheme.interface_dissipation = 1: air a kernel ahead of the moving water
    keeps its spacing. Measured: at most 4 air particles closer than dx/2 to
    another, none closer than 0.44 dx; without the term (k = 0) 32 of 224 and 0.08 dx, the air
    particles crossing each other at up to 1.3 m/s."""
    closest, close = column_spacing
    assert min(closest) > 0.3, closest
    assert max(close) <= 8, close


@pytest.mark.xfail(
    strict=True,
    reason="with the acoustic interface term 4 of 212 air particles come within dx/2 of another"
    " (0.44 dx) by 0.1 s; at H/dx = 16, 0.3 s after release, up to 37 of 870 (0.16 dx); 97 and"
    " 0.01 dx without the term (the default, k = 0: 32 of 224 and 0.08 dx at H/dx = 8)."
    " Background pressure, tension-free interface pairs and full interface shifting were tried"
    " and not kept (docs/validation.md)",
)
def test_air_next_to_a_moving_water_surface_keeps_its_spacing(column_spacing):
    """No two air particles closer than dx/2 in any snapshot."""
    closest, _ = column_spacing
    assert min(closest) > 0.5, closest


def test_water_beside_air_holds_no_more_tension_than_the_air(tmp_path):
    """numerics §13, scheme.surface_tension: interface. A column collapsing under air
    (H/dx = 8, to 0.1 s): every free-surface water particle with air in its support is at
    least at the air's lowest pressure there (or 0). Measured: 3 Pa above it at worst; with
    `release` (water beside air keeps what continuity gives) the toe falls 288-671 Pa below
    it, and in Buchner's dam break with air (H/dx = 20) the run-up jet's tip to -157 kPa."""
    from scipy.spatial import cKDTree

    cfg = column_under_air(0.1, 0.3, {"snapshot_interval": 0.01})
    cfg["scheme"] = {"surface_tension": "interface"}
    cfg["runtime"] = {"threads": 1}
    res, run = simulate(cfg, tmp_path, "window")
    assert res.returncode == 0, res.stderr
    h = json.loads((run / "run.json").read_text())["h"]
    worst = []
    for path in sorted(glob.glob(str(run / "snapshots/*.vtu"))):
        m = meshio.read(path)
        fl = m.point_data["kind"] == 0
        x, p = m.points[fl, :2], m.point_data["pressure"][fl]
        ph, fs = m.point_data["phase"][fl], m.point_data["free_surface"][fl]
        p_air = p[ph == 1]
        air = cKDTree(x[ph == 1])
        for i in np.nonzero((ph == 0) & (fs == 1))[0]:
            nb = air.query_ball_point(x[i], 2 * h)
            if nb:
                worst.append(p[i] - min(p_air[nb].min(), 0.0))
    assert len(worst) > 50 and min(worst) > -1.0, min(worst)


# ---------------------------------------------------------------- mistakes
@pytest.mark.parametrize(
    "air, words",
    [
        ({"region": "window", "window": [0, 0, 5, 5]}, ["air.window", "outside the domain"]),
        ({"region": "window"}, ["air.window", "required"]),
        ({"region": "domain", "start_time": 9.0}, ["air.start_time", "case.end_time"]),
        ({"region": "cloud"}, ["air.region", "none, window, domain"]),
        ({"region": "window", "window": [0.1, 0.1, 0.3, 0.3]}, ["air.window", "no room"]),
    ],
)
def test_air_mistakes_name_the_key(tmp_path, air, words):
    cfg = dict(TANK, air=air)
    if air.get("window") == [0.1, 0.1, 0.3, 0.3]:  # a window filled by a solid body
        cfg["walls"] = TANK["walls"] + [
            {"name": "block", "type": "rectangle", "box": [0.05, 0.05, 0.35, 0.35]}
        ]
        cfg["probes"] = {}
    res, _ = simulate(cfg, tmp_path, "bad")
    assert res.returncode == 2, res.stderr
    line = res.stderr.strip().splitlines()[-1]
    assert "Traceback" not in res.stderr
    for w in words:
        assert w in line, line


def test_domain_air_needs_a_lid_and_phases_are_water_or_air():
    with pytest.raises(ConfigError, match="air.region.*lid"):
        resolve(dict(TANK, walls=[{"type": "tank", "box": [0, 0, 0.4, 0.4]}]))
    with pytest.raises(ConfigError, match=r"fluid\[0\].phase"):
        resolve(dict(TANK, fluid=[{"box": [0, 0, 0.4, 0.2], "phase": "oil"}]))


def test_shipped_air_cases_resolve():
    for name in ("hydrostatic_air", "air_compression"):
        resolve(yaml.safe_load((CONFIGS / f"{name}.yaml").read_text()))


def test_diagnostics_rows_have_every_column_with_or_without_fluid():
    """A run whose fluid has all left the domain wrote a diagnostics row one column short."""
    from taichi_sph.output.probes import air_diagnostics, diagnostic_columns, diagnostics

    def state(kind):
        n = len(kind)
        return {
            "pos": np.random.default_rng(0).random((n, 2)),
            "vel": np.zeros((n, 2)),
            "rho": np.full(n, 1000.0),
            "mass": np.full(n, 1.0),
            "kind": np.asarray(kind),
            "phase": np.array([0, 0, 1, 1][:n]),
            "fs": np.zeros(n, int),
        }

    for kind in ([0, 0, 0, 0], [2, 2, 2, 2]):
        row = diagnostics(state(kind), 0.0) + [0, 0] + air_diagnostics(state(kind))
        assert len(row) == len(diagnostic_columns(2)), kind


def test_progress_counts_the_particles_seeded_during_a_run():
    """The progress line showed the particle count of the start after air was seeded, and its
    particle-steps/s with it."""
    import io

    from taichi_sph.runner.progress import Progress

    out = io.StringIO()
    prog = Progress(1.0, 100, interval=0.0, stream=out)
    prog.update(0.0, 0, 1e-3, 100, 0)
    prog.update(0.5, 10, 1e-3, 300, 10 * 300)
    assert "300 particles" in out.getvalue()
    assert prog.rate > 0 and prog.last_work == 3000


def test_a_branch_of_a_run_with_fewer_probe_columns_keeps_its_csv_aligned(tmp_path):
    """A run branched from one written before the air columns existed appended rows four values
    longer than the header; the file is now rewritten under the new header (old rows nan)."""
    from taichi_sph.output.rundir import read_csv
    from taichi_sph.output.writers import ProbeCSV

    path = tmp_path / "diagnostics.csv"
    old = ProbeCSV(path, ["volume", "escaped"], ["m^3/m", "-"])
    old.write(0.0, [1.0, 0])
    old.close()
    new = ProbeCSV(path, ["volume", "escaped", "air_particles"], ["m^3/m", "-", "-"])
    new.write(0.1, [1.0, 0, 12])
    new.close()
    d = read_csv(path)
    assert list(d) == ["time", "volume", "escaped", "air_particles"]
    assert np.isnan(d["air_particles"][0]) and d["air_particles"][1] == 12
    assert path.read_text().splitlines()[0].endswith("m^3/m, -, -")


# ---------------------------------------------------------------- a violent flow
def test_a_dam_break_in_air_stays_stable_and_the_phases_apart(tmp_path):
    """A 0.3 m column collapsing in a closed tank of air (tests/cases/dambreak_air_small.yaml,
    H/dx = 15, 0.4 s): water no faster than 1.5 times the Ritter front speed 2 sqrt(gH), air
    no faster than 4 times it (air squeezed out under the front is fast: measured 6.9 m/s
    once; with the density-weighted pair pressure the air passed 26 m/s by 0.17 s and the run
    blew up), both masses kept, and few interior water particles (not free-surface) with a
    majority of air among their neighbours: 2 of 157 measured, bounded at 2 % (one particle
    is 0.6 % of this small column)."""
    from scipy.spatial import cKDTree

    from conftest import ROOT

    out = tmp_path / "db"
    case = ROOT / "tests/cases/dambreak_air_small.yaml"
    cmd = [sys.executable, "-m", "taichi_sph.simulate", str(case), "--out", str(out),
           "--end-time", "0.4", "--quiet"]  # fmt: skip
    res = subprocess.run(cmd, capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    d = load_probe_csv(out / "probes/diagnostics.csv")
    ritter = 2 * math.sqrt(G * 0.3)
    assert d["max_speed"].max() < 1.5 * ritter and d["air_max_speed"].max() < 4 * ritter
    assert abs(d["air_mass"][-1] / d["air_mass"][0] - 1) < 1e-12 and d["escaped"][-1] == 0
    m = last_snapshot(out)
    fl = m.point_data["kind"] == 0
    x, ph, fs = m.points[fl, :2], m.point_data["phase"][fl], m.point_data["free_surface"][fl]
    tree = cKDTree(x)
    interior = np.nonzero((ph == 0) & (fs == 0))[0]
    mixed = 0
    for i in interior:
        nb = tree.query_ball_point(x[i], 2 * 0.02 * 2)  # the support, 2h = 4 dx
        mixed += np.mean(ph[nb] == 1) > 0.5
    assert mixed < 0.02 * len(interior), (mixed, len(interior))


# ---------------------------------------------------------------- pairs across the interface
def mixed_block() -> dict:
    """A 10 x 10 block of water inside a frame of air, no gravity, 10 dx from every wall, TIC
    off (the sum form throughout): every force is a pair force. The acoustic term on (k = 1)."""
    frame = [[0.15, 0.1, 0.45, 0.2], [0.15, 0.3, 0.45, 0.4], [0.15, 0.2, 0.25, 0.3],
             [0.35, 0.2, 0.45, 0.3]]  # fmt: skip
    return {
        "case": {"name": "mixed", "end_time": 1.0, "reference_depth": 0.1},
        "resolution": {"h_over_dx": 10},
        "physics": {"gravity": [0.0, 0.0], "u_ref": 1.0},
        "fluid": [{"name": "water", "box": [0.25, 0.2, 0.35, 0.3]}]
        + [{"name": f"air{n}", "box": b, "phase": "air"} for n, b in enumerate(frame)],
        "walls": [{"name": "tank", "type": "tank", "box": [0.0, 0.0, 0.6, 0.5]}],
        "scheme": {"tic": False, "interface_dissipation": 1.0},
    }


def steps_from_random_velocities():
    """One step with k = 1 and the same step again with k = 0 (a run-time constant, one
    solver), from random velocities (0.1 m/s): the states before and after each."""
    from taichi_sph.runner.solver import Solver
    from taichi_sph.setup import case as C

    cs = C.build(resolve(mixed_block()))
    a = cs.arrays
    fl = a["kind"] == 0
    a["vel"][fl] = np.random.default_rng(3).normal(0.0, 0.1, (fl.sum(), 2))
    s = Solver(cs)
    before = s.state()
    meta = {"t": s.t, "steps": s.steps, "acc_max": s.acc_max, "air_seeded": s.air_seeded}
    s.step()
    with_term = s.state()
    s.load_state({k: v.copy() for k, v in before.items()}, meta)
    s.prm.interface_dissipation[None] = 0.0
    s.step()
    return before, with_term, s.state()


def test_the_acoustic_interface_term_conserves_momentum_pair_by_pair(taichi_backend):
    """numerics §13: the term is the same on both sides of a water-air pair, so one step from
    random velocities keeps the total momentum to round-off (measured 1.2e-16 kg m/s), while
    it changes the air's by 1.0e-5 kg m/s, 1.7 % of the air's momentum (it acts)."""

    def momentum(st, phase=None):
        sel = (st["kind"] == 0) & ((st["phase"] == phase) if phase is not None else True)
        return (st["mass"][sel, None] * st["vel"][sel]).sum(0)

    b1, a1, a0 = steps_from_random_velocities()
    fl = b1["kind"] == 0
    scale = (b1["mass"][fl, None] * np.abs(b1["vel"][fl])).sum()
    assert np.abs(momentum(a1) - momentum(b1)).max() < 1e-12 * scale
    assert np.abs(momentum(a1, 1) - momentum(a0, 1)).max() > 1e-3 * np.abs(momentum(b1, 1)).max()


@pytest.mark.parametrize("stray_y", [0.05, 0.0], ids=["free", "on_the_floor"])
def test_stray_air_holds_no_tension_while_a_pocket_of_air_keeps_its_own(taichi_backend, stray_y):
    """numerics §8 and §13, isolated_pairs: both (auto with air). Air expanded 6 % (about
    -8 kPa): four particles on their own (isolated: 3 air neighbours) are back at p >= 0 after
    one step, while a 10 x 10 pocket of the same air keeps its expansion in its interior.
    Before, the four kept their -8.8 kPa: stray air that a deck sensor read after the water had
    left (the main job with the acoustic term, docs/validation.md). On the floor, the four
    once kept it too: the floor's ghosts take their air state from the four, so they read
    the same tension and the face counted as holding them (the main job's FP1, FP2 and BP1 at
    -6.5, -9.5 and -5.5 kPa at 19.455 s, with only such air at the deck's front corner)."""
    from taichi_sph.runner.solver import Solver
    from taichi_sph.setup import case as C

    dx = 0.01
    raw = {
        "case": {"name": "stray", "end_time": 1.0, "reference_depth": 0.1},
        "resolution": {"h_over_dx": 10},
        "physics": {"gravity": [0.0, 0.0], "u_ref": 1.0},
        "fluid": [
            {"name": "water", "box": [0.05, 0.05, 0.15, 0.15]},
            {"name": "pocket", "box": [0.3, 0.2, 0.4, 0.3], "phase": "air"},
            {
                "name": "stray",
                "box": [0.5, stray_y, 0.5 + 2 * dx, stray_y + 2 * dx],
                "phase": "air",
            },
        ],
        "walls": [{"name": "tank", "type": "tank", "box": [0.0, 0.0, 0.6, 0.5]}],
        "scheme": {"tic": False},
    }
    cs = C.build(resolve(raw))
    a = cs.arrays
    air = (a["kind"] == 0) & (a["phase"] == 1)
    a["rho"][air] *= 0.94
    s = Solver(cs)
    assert cs.lone_pairs == "both"
    s.step()
    s.begin_step()
    st = s.state(("pos", "p", "kind", "phase"))
    x, p = st["pos"], st["p"]
    air = (st["kind"] == 0) & (st["phase"] == 1)  # (the step may reorder the particles)
    stray = air & (x[:, 0] > 0.45)
    core = air & (np.abs(x[:, 0] - 0.35) < 0.02) & (np.abs(x[:, 1] - 0.25) < 0.02)
    assert stray.sum() == 4 and p[stray].min() >= 0.0, p[stray]
    assert p[core].max() < -5e3, p[core]
