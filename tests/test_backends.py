"""Every backend runs a case or refuses it at start in one line: Vulkan (Mesa's software
lavapipe on a machine without a GPU) against the CPU, and float64 refused on Vulkan."""

import subprocess
import sys

import meshio
import numpy as np
import pytest

from conftest import CONFIGS, ROOT
from validation.references import load_probe_csv

CASE = str(CONFIGS / "hydrostatic.yaml")


def vulkan_available() -> bool:
    probe = (
        "import taichi as ti; ti.init(ti.vulkan, log_level=ti.ERROR);"
        " print(ti.lang.impl.current_cfg().arch)"
    )
    try:
        r = subprocess.run(
            [sys.executable, "-c", probe], capture_output=True, text=True, timeout=120
        )
    except subprocess.TimeoutExpired:
        return False
    return r.returncode == 0 and "vulkan" in r.stdout


def simulate(out, *extra):
    cmd = [
        sys.executable,
        "-m",
        "taichi_sph.simulate",
        CASE,
        "--out",
        str(out),
        "--resolution",
        "10",
        "--end-time",
        "0.2",
        "--quiet",
        *extra,
    ]
    return subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT)


def test_float64_on_vulkan_is_refused_in_one_line(tmp_path):
    res = simulate(tmp_path / "r", "--arch", "vulkan")
    assert res.returncode == 2 and "runtime.precision=f32" in res.stderr
    assert "Traceback" not in res.stderr


def test_vulkan_matches_the_cpu_in_float32(tmp_path):
    if not vulkan_available():
        pytest.skip("no Vulkan device (mesa-vulkan-drivers and libvulkan1 give a software one)")
    runs = {}
    for arch in ("cpu", "vulkan"):
        res = simulate(tmp_path / arch, "--arch", arch, "--set", "runtime.precision=f32")
        assert res.returncode == 0, res.stderr
        runs[arch] = tmp_path / arch
    pc, pv = (load_probe_csv(runs[a] / "probes/pressure.csv") for a in ("cpu", "vulkan"))
    assert len(pc["time"]) == len(pv["time"]) > 30
    for name in ("bottom", "mid"):  # measured: within 0.3 Pa after 36 steps
        assert np.abs(pc[name] - pv[name]).max() < 1.0, name
    xc, xv = (
        meshio.read(sorted((runs[a] / "snapshots").glob("*.vtu"))[-1]).points
        for a in ("cpu", "vulkan")
    )
    assert np.abs(xc - xv).max() < 1e-4  # measured: 3e-5 m
