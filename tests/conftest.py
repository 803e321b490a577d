import os
import subprocess
import sys
from pathlib import Path

import pytest

from taichi_sph.runner.runtime import ARCHS
from taichi_sph.simulate import ARCH_ENV  # its default backend; set by --arch below

ROOT = Path(__file__).resolve().parents[1]

CONFIGS = ROOT / "configs"


def pytest_addoption(parser):
    parser.addoption(
        "--arch",
        choices=ARCHS,
        default=os.environ.get(ARCH_ENV, "cpu"),
        help="Taichi backend of every run the tests make (default: cpu)",
    )


def pytest_configure(config):
    # in-process runs and subprocess runs alike take their backend from the environment
    os.environ[ARCH_ENV] = config.getoption("--arch")


def suite_arch() -> str:
    """The backend the suite runs on."""
    return os.environ.get(ARCH_ENV, "cpu")


def run_case(name: str, out: Path, *sets: str, args=()) -> Path:
    """Run configs/<name>.yaml in-process into `out`; fail the test unless it completes."""
    from taichi_sph.simulate import main

    argv = [str(CONFIGS / f"{name}.yaml"), "--out", str(out), "--quiet", *args]
    for s in sets:
        argv += ["--set", s]
    rc = main(argv)
    assert rc == 0, f"run of {name} exited with {rc}"
    return out


# float32 fields with positions as an integer cell and a float32 offset: the GPU form (numerics §7)
F32_CELL = ("runtime.precision=f32", "runtime.positions=cell")


def run_apart(case: Path, out: Path, *sets: str) -> Path:
    """Run a case file in a process of its own (a float32 run re-initialises Taichi; the test
    worker's own runs and fields stay float64); fail the test unless it completes."""
    cmd = [sys.executable, "-m", "taichi_sph.simulate", str(case), "--out", str(out), "--quiet"]
    for s in sets:
        cmd += ["--set", s]
    res = subprocess.run(cmd, capture_output=True, text=True)
    assert res.returncode == 0, res.stderr[-3000:]
    return out


@pytest.fixture(scope="session")
def taichi_backend():
    from taichi_sph.runner import runtime

    return runtime.init(suite_arch(), "f64")
