import os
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


@pytest.fixture(scope="session")
def taichi_backend():
    from taichi_sph.runner import runtime

    return runtime.init(suite_arch(), "f64")
