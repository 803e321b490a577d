import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))  # the validation package (reference data and metrics)

CONFIGS = ROOT / "configs"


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
def taichi_cpu():
    from taichi_sph import runtime

    return runtime.init("cpu", "f64")
