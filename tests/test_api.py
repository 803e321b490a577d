"""The Python entry point: taichi_sph.run gives the run directory, its probes with units and its
snapshots; a mistake in the case raises RunError instead of exiting."""

import numpy as np
import pytest

import taichi_sph
from conftest import CONFIGS


def test_run_returns_the_run_directory_with_units_and_snapshots(tmp_path):
    run = taichi_sph.run(
        CONFIGS / "hydrostatic.yaml",
        out=tmp_path / "r",
        resolution=10,
        end_time=0.1,
        output__snapshot_interval=0.05,
    )
    p = run.probes("pressure")
    assert p.units == {"time": "s", "bottom": "Pa", "mid": "Pa"}
    # the sensor 0.25 m under the still surface reads its hydrostatic pressure within 2 %
    assert abs(np.mean(p["mid"]) / (1000 * 9.81 * 0.25) - 1) < 0.02
    times = [t for t, _ in run.snapshots()]
    assert times[0] == 0.0 and times[-1] >= 0.1 - 1e-9 and len(times) >= 3
    assert run.info["config"]["output"]["snapshot_interval"] == 0.05


def test_run_without_out_returns_the_default_run_directory(tmp_path, monkeypatch):
    """No `out`: the run goes to runs/<case.name> and run() returns it (it imported a module
    that does not exist before)."""
    monkeypatch.chdir(tmp_path)
    run = taichi_sph.run(CONFIGS / "hydrostatic.yaml", resolution=10, end_time=0.02)
    assert run.path.resolve() == (tmp_path / "runs" / "hydrostatic").resolve()
    assert (tmp_path / "runs" / "hydrostatic" / "run.json").exists()


def test_a_mistake_in_the_overrides_raises(tmp_path):
    with pytest.raises(taichi_sph.RunError):
        taichi_sph.run(CONFIGS / "hydrostatic.yaml", out=tmp_path / "r", scheme__nope=1)
