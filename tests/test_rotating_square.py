"""Rotating square patch (L = 1, omega = 1, no gravity): tensile instability control."""

import numpy as np
import pytest

from conftest import CONFIGS, F32_CELL, run_apart, run_case
from validation.references import load_probe_csv


def diag(tmp_path_factory, name, *sets):
    run = run_case("rotating_square", tmp_path_factory.mktemp(name), *sets)  # L/dx = 50
    return load_probe_csv(run / "probes/diagnostics.csv")


@pytest.fixture(scope="module")
def with_tic(tmp_path_factory):
    return diag(tmp_path_factory, "tic")


@pytest.fixture(scope="module")
def without_tic(tmp_path_factory):
    return diag(tmp_path_factory, "notic", "scheme.tic=false")


@pytest.fixture(scope="module")
def f32_with_tic(tmp_path_factory):
    out = tmp_path_factory.mktemp("tic_f32")
    run = run_apart(CONFIGS / "rotating_square.yaml", out, *F32_CELL)
    return load_probe_csv(run / "probes/diagnostics.csv")


def test_float32_with_cell_positions_keeps_tic_free_of_voids(with_tic, f32_with_tic):
    """The GPU form (numerics §7): no voids to omega t = 6, and the kinetic energy at omega t = 2
    within 0.5 % of float64's."""
    assert f32_with_tic["time"][-1] >= 6.0 - 1e-9
    assert f32_with_tic["interior_voids"].max() == 0
    k = np.argmin(np.abs(with_tic["time"] - 2.0))
    ke, ke32 = with_tic["kinetic_energy"], f32_with_tic["kinetic_energy"]
    assert abs(ke32[k] / ke[k] - 1) < 0.005


def test_with_tic_no_interior_voids_up_to_omega_t_6(with_tic):
    assert with_tic["time"][-1] >= 6.0 - 1e-9
    assert with_tic["interior_voids"].max() == 0


def test_core_rotates_at_omega_at_omega_t_2(with_tic):
    k = np.argmin(np.abs(with_tic["time"] - 2.0))
    assert abs(with_tic["core_angular_velocity"][k] - 1.0) < 0.05


def test_patch_keeps_its_kinetic_energy_and_volume(with_tic):
    ke = with_tic["kinetic_energy"]
    k = np.argmin(np.abs(with_tic["time"] - 2.0))
    assert ke[k] / ke[0] > 0.9
    assert abs(with_tic["volume"][k] / with_tic["volume"][0] - 1) < 0.01


def test_without_tic_voids_appear(without_tic):
    # scheme.tic=false with shifting "auto" is the classic delta-SPH: the negative core pressure
    # opens a void (measured: 56 interior free-surface particles at omega t = 4, L/dx = 50)
    assert without_tic["interior_voids"].max() > 10
