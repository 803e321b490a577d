"""Viewer (offscreen): frames show the data, animations read back, probe plots with references."""

import json
import subprocess
import sys

import numpy as np
import pytest

from conftest import ROOT
from taichi_sph.output.writers import ProbeCSV, write_pvd, write_vtu

H, DX = 0.5, 0.02


def hydrostatic_run(tmp_path, frames=3):
    """A run directory with a still water column (p = rho g (H - y)) in the solver's format."""
    xs = (np.arange(int(1.0 / DX)) + 0.5) * DX
    ys = (np.arange(int(H / DX)) + 0.5) * DX
    X, Y = np.meshgrid(xs, ys)
    fluid = np.column_stack([X.ravel(), Y.ravel()])
    wall = np.array([[x, -0.5 * DX - k * DX] for x in xs for k in range(3)])
    pos = np.concatenate([fluid, wall])
    n, nf = len(pos), len(fluid)
    p = np.concatenate([1000 * 9.81 * (H - fluid[:, 1]), np.zeros(len(wall))])
    (tmp_path / "snapshots").mkdir()
    entries = []
    for k in range(frames):
        fields = {
            "pos": pos,
            "vel": np.zeros((n, 2)),
            "p": p,
            "rho": np.full(n, 1000.0),
            "phase": np.zeros(n, int),
            "kind": np.r_[np.zeros(nf), np.ones(len(wall))],
            "fs": np.zeros(n, int),
            "pid": np.arange(n),
        }
        write_vtu(tmp_path / "snapshots" / f"snap_{k:05d}.vtu", fields, 2)
        entries.append((0.1 * k, f"snapshots/snap_{k:05d}.vtu"))
    write_pvd(tmp_path / "snapshots.pvd", entries)
    (tmp_path / "run.json").write_text(
        json.dumps({"dx": DX, "config": {"case": {"name": "hydro"}}})
    )
    return tmp_path


@pytest.mark.parametrize(
    "backend, view", [("matplotlib", "contour"), ("matplotlib", "particles"), ("auto", "particles")]
)
def test_frame_shows_the_pressure_gradient(tmp_path, backend, view):
    import imageio.v2 as imageio

    from viewer.render import main

    run = hydrostatic_run(tmp_path, frames=1)
    out = tmp_path / "frames"
    assert (
        main(
            [
                str(run),
                "--size",
                "640x400",
                "--window",
                "0,1,-0.1,0.6",
                "--view",
                view,
                "--backend",
                backend,
                "--out",
                str(out),
            ]
        )
        == 0
    )
    files = sorted(out.glob("*.png"))
    assert len(files) == 1
    img = imageio.imread(files[0])[:, :, :3].astype(float)
    assert img.shape[:2] == (400, 640)
    # sample a vertical line through the water: jet colours run from red (bottom, high p) to
    # blue (top, low p)
    band = img[:, 150:400]
    coloured = (band.max(axis=2) - band.min(axis=2)) > 60  # saturated: not white, grey or black
    rows = np.nonzero(coloured.mean(axis=1) > 0.8)[0]
    assert len(rows) > 50, "no coloured water in the image"
    col = band[rows[0] : rows[-1] + 1].mean(axis=1)
    top, bottom = col[: len(col) // 5].mean(axis=0), col[-len(col) // 5 :].mean(axis=0)
    assert top[2] > top[0] + 50, f"top not blue: {top}"
    assert bottom[0] > bottom[2] + 50, f"bottom not red: {bottom}"


def test_fixed_range_and_clear_errors(tmp_path):
    from viewer.render import main

    run = hydrostatic_run(tmp_path, frames=1)
    assert (
        main(
            [
                str(run),
                "--range=-1000,auto",
                "--size",
                "320x200",
                "--backend",
                "matplotlib",
                "--out",
                str(tmp_path / "f"),
            ]
        )
        == 0
    )
    r = subprocess.run(
        [sys.executable, "-m", "viewer.render", str(tmp_path / "nothing")],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    assert r.returncode == 2 and "no such run directory" in r.stderr and "Traceback" not in r.stderr
    empty = tmp_path / "empty"
    empty.mkdir()
    r = subprocess.run(
        [sys.executable, "-m", "viewer.render", str(empty)],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    assert r.returncode == 2 and "no snapshots" in r.stderr
    (run / "snapshots" / "snap_00000.vtu").write_text("<VTKFile garbage")
    r = subprocess.run(
        [sys.executable, "-m", "viewer.render", str(run)], cwd=ROOT, capture_output=True, text=True
    )
    assert r.returncode == 2 and "cannot read snapshot" in r.stderr and "Traceback" not in r.stderr
    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "viewer.render",
            str(
                hydrostatic_run(tmp_path / "x" if (tmp_path / "x").mkdir() is None else tmp_path, 1)
            ),
            "--field",
            "salt",
        ],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    assert r.returncode == 2 and "--field 'salt'" in r.stderr


def test_animation_of_three_frames_reads_back(tmp_path):
    import imageio.v3 as iio

    from viewer.animate import main

    run = hydrostatic_run(tmp_path, frames=3)
    assert (
        main(
            [
                str(run),
                "--size",
                "320x240",
                "--backend",
                "matplotlib",
                "--format",
                "both",
                "--fps",
                "5",
            ]
        )
        == 0
    )
    frames = iio.imread(run / "pressure_contour.mp4")
    assert frames.shape[0] == 3 and frames.shape[1:3] == (240, 320)
    assert iio.imread(run / "pressure_contour.gif").shape[0] == 3


def test_probe_plot_with_reference_overlay(tmp_path):
    from viewer.plot import main

    run = hydrostatic_run(tmp_path, frames=1)
    (run / "probes").mkdir()
    csv = ProbeCSV(run / "probes" / "pressure.csv", ["P1", "P2"])
    for t in np.linspace(0, 1.7, 50):
        csv.write(t, [1000 * 9.81 * 0.6 * 0.5 * (t > 0.6), 0.0])
    csv.close()
    out = tmp_path / "plots"
    assert (
        main(
            [
                str(run),
                "--family",
                "pressure",
                "--nondim",
                "0.6",
                "--reference",
                str(ROOT / "validation/data/buchner2002_P1.csv"),
                "--out",
                str(out),
            ]
        )
        == 0
    )
    assert (out / "pressure.png").stat().st_size > 10_000


def test_live_view_without_a_display_says_so_once_and_the_run_completes(tmp_path):
    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "taichi_sph.simulate",
            "configs/hydrostatic.yaml",
            "--out",
            str(tmp_path / "run"),
            "--end-time",
            "0.02",
            "--live",
            "--quiet",
        ],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    assert r.returncode == 0, r.stderr
    assert (r.stdout + r.stderr).count("live view unavailable") <= 1


def test_frames_are_keyed_to_their_snapshots_and_a_rerun_is_drawn_again(tmp_path):
    import os

    from viewer.animate import main

    run = hydrostatic_run(tmp_path, frames=3)
    argv = [str(run), "--size", "320x240", "--format", "gif", "--fps", "5"]
    assert main(argv) == 0
    frames = sorted((run / "frames").glob("*.png"))
    assert [f.name for f in frames] == [
        f"pressure_contour_{k:05d}_t{0.1 * k:010.4f}.png" for k in range(3)
    ]
    # a new run into the same directory: its snapshots are newer than the old frames
    old = {f: f.stat().st_mtime for f in frames}
    for f in frames:
        os.utime(f, (old[f] - 100, old[f] - 100))
    assert main(argv) == 0
    assert all(f.stat().st_mtime > old[f] - 50 for f in frames), "stale frames were reused"


def test_times_and_at_pick_the_snapshots(tmp_path):
    from viewer.render import main

    run = hydrostatic_run(tmp_path, frames=4)
    base = [str(run), "--size", "320x240", "--out", str(tmp_path / "f")]
    assert main(base + ["--times", "0.05:0.25"]) == 0
    names = sorted(p.name for p in (tmp_path / "f").glob("*.png"))
    assert [n.split("_")[2] for n in names] == ["00001", "00002"]
    assert main(base + ["--at", "0.29", "--out", str(tmp_path / "g")]) == 0
    assert [p.name.split("_")[2] for p in (tmp_path / "g").glob("*.png")] == ["00003"]


def test_the_colour_range_covers_every_frame_drawn(tmp_path):
    """The slam may sit in any snapshot, not only the first, middle or last."""
    import argparse

    from viewer import render

    run = render.RunDir(hydrostatic_run(tmp_path, frames=5))
    rows = render.select(run.snapshots())
    peak = {1: 9.0}  # snapshot 1 holds nine times the pressure of the others

    class F:
        view = "particles"

        def __init__(self, t, f):
            k = int(round(t / 0.1))
            self.values = run.read(f)["pressure"] * peak.get(k, 1.0)

    args = argparse.Namespace(vrange=None)
    lo, hi = render._colour_range(args, rows, F)
    assert hi > 5 * 1000 * 9.81 * H


def test_contours_reach_the_wall_and_dynamic_pressure_removes_the_still_water(tmp_path):
    from viewer.fields import hydrostatic
    from viewer.render import Frame

    run = hydrostatic_run(tmp_path, frames=1)
    snap = read_first(run)
    frame = Frame(snap, 0.0, "pressure", "contour", DX, [0, 1, -0.1, 0.6], False, 0.25 * DX)
    X, Y, F = frame.grid
    face = (Y > -0.3 * DX) & (Y <= 0.0) & (X > 0.2) & (X < 0.8)
    assert np.isfinite(F[face]).all(), "the contours stop short of the wall face"
    info = {"config": {"case": {"reference_depth": H}}}
    dyn = Frame(
        snap,
        0.0,
        "dynamic_pressure",
        "particles",
        DX,
        [0, 1, -0.1, 0.6],
        False,
        None,
        p_hydrostatic=hydrostatic(info),
    )
    assert np.abs(dyn.values).max() < 1e-6 * 1000 * 9.81 * H


def read_first(run):
    from viewer.render import RunDir

    r = RunDir(run)
    return r.read(r.snapshots()[0][1])


def test_every_option_of_render_and_animate_has_help():
    from viewer import animate, render

    for mod in (render, animate):
        missing = [a.dest for a in mod.parser()._actions if a.dest != "help" and not a.help]
        assert not missing, (mod.__name__, missing)


def test_live_view_under_xvfb_shows_the_water_in_colour(tmp_path):
    """simulate --live under a virtual display with Mesa's software Vulkan (lavapipe): the
    window fits the --live-window, particles are drawn dx wide, so the saved frame is coloured
    over most of the water's area."""
    import os
    import shutil
    import time
    from pathlib import Path

    import imageio.v2 as imageio

    icd = Path("/usr/share/vulkan/icd.d")
    if not shutil.which("Xvfb") or not list(icd.glob("lvp_icd*.json")):
        pytest.skip("needs Xvfb and Mesa's software Vulkan (xvfb, mesa-vulkan-drivers)")
    display = f":{90 + os.getpid() % 9}"
    xvfb = subprocess.Popen(
        ["Xvfb", display, "-screen", "0", "1600x900x24"],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    try:
        time.sleep(1.0)
        shot = tmp_path / "live.png"
        env = dict(os.environ, DISPLAY=display, TAICHI_SPH_LIVE_SAVE=str(shot))
        r = subprocess.run(
            [
                sys.executable,
                "-m",
                "taichi_sph.simulate",
                str(ROOT / "configs/dambreak_buchner.yaml"),
                "--out",
                str(tmp_path / "run"),
                "--end-time",
                "0.1",
                "--live",
                "--live-window",
                "0,3.22,0,0.8",
                "--quiet",
            ],
            cwd=tmp_path,  # GGUI leaves its imgui.ini in the working directory
            capture_output=True,
            text=True,
            env=env,
            timeout=300,
        )
    finally:
        xvfb.terminate()
        xvfb.wait()
    assert r.returncode == 0, r.stderr
    if "live view unavailable" in r.stdout + r.stderr:
        pytest.skip("the virtual display gave no Vulkan window")
    img = imageio.imread(shot)[:, :, :3].astype(float)
    h, w = img.shape[:2]
    coloured = ((img.max(axis=2) - img.min(axis=2)) > 60).sum()
    px_per_m = 0.9 * w / 3.22  # the window is width-limited: 3.22 m over 90 % of the width
    water = 1.2 * 0.6 * px_per_m**2  # the column's area (conserved) in pixels
    assert coloured > 0.6 * water, (coloured, water)


def test_render_writes_no_carriage_returns_into_a_log(tmp_path):
    run = hydrostatic_run(tmp_path, frames=2)
    r = subprocess.run(
        [sys.executable, "-m", "viewer.render", str(run), "--size", "320x240"],
        capture_output=True,
        text=True,
        cwd=ROOT,
    )
    assert r.returncode == 0, r.stderr
    assert "\r" not in r.stdout + r.stderr and "wrote 2 frames" in r.stdout


def test_air_is_faint_with_the_interface_drawn_or_hidden(tmp_path):
    """Air above y = 0.3 m: its particles are paler than the water's, a dark line marks the
    interface, and --hide-air leaves the air out."""
    import imageio.v2 as imageio

    from viewer.render import main

    run = hydrostatic_run(tmp_path, frames=1)
    snap = tmp_path / "snapshots" / "snap_00000.vtu"
    import meshio

    m = meshio.read(snap)
    y, kind = m.points[:, 1], m.point_data["kind"]
    fields = {
        "pos": m.points[:, :2],
        "vel": np.zeros((len(y), 2)),
        "p": np.where(y > 0.3, 0.0, 1000 * 9.81 * (0.3 - y)) * (kind == 0),
        "rho": np.where(y > 0.3, 1.29, 1000.0),
        "phase": ((y > 0.3) & (kind == 0)).astype(int),
        "kind": kind,
        "fs": np.zeros(len(y), int),
        "pid": np.arange(len(y)),
    }
    write_vtu(snap, fields, 2)
    rows = {}
    for name, extra in (("shown", []), ("hidden", ["--hide-air"])):
        out = tmp_path / name
        args = [str(run), "--size", "640x400", "--window", "0,1,-0.1,0.6", "--view", "particles"]
        assert main(args + ["--backend", "matplotlib", "--out", str(out)] + extra) == 0
        img = imageio.imread(sorted(out.glob("*.png"))[0])[:, :, :3].astype(float)
        band = img[:, 150:400]
        rows[name] = band.mean(axis=1)  # mean colour of each image row
    # image rows: y = 0.6 at the top, -0.1 at the bottom of the axes
    shown, hidden = rows["shown"], rows["hidden"]
    sat = shown.max(axis=1) - shown.min(axis=1)
    water, air = sat[250:300].mean(), sat[120:160].mean()
    assert water > 100 and 10 < air < 0.7 * water, (water, air)
    assert np.all(hidden[120:160].min(axis=1) > 240), "air drawn with --hide-air"
    # the interface: one line at y = 0.3 m, none along the air's or the water's free edges
    from viewer.render import Frame
    from viewer.rundir import RunDir

    frame = Frame(RunDir(run).read(snap), 0.0, "pressure", "particles", DX, (0, 1, -0.1, 0.6),
                  False, None)  # fmt: skip
    ys = np.concatenate([line[:, 1] for line in frame.interface])
    assert len(ys) and np.all(np.abs(ys - 0.3) < DX), ys
