"""A water jet meeting a wall head-on: the wall pressure and force against free-streamline
theory (configs/jet_impact.yaml, 10 particles across the half jet)."""

import numpy as np
import pytest

from conftest import run_case
from validation.references import impinging_jet_pressure, jet_impact_errors


def test_free_streamline_solution_carries_the_momentum_flux():
    y = np.linspace(0.0, 20.0, 20001)  # B = 1: p decays like exp(-pi y / B)
    p = impinging_jet_pressure(y, 1.0)
    assert p[0] == 1.0 and abs(p[-1]) < 1e-12
    # one side carries half the flux: (rho U^2 / 2) * integral = rho U^2 B / 2
    assert abs(np.sum((p[1:] + p[:-1]) / 2 * np.diff(y)) - 1.0) < 1e-6


@pytest.fixture(scope="module")
def jet(tmp_path_factory):
    run = run_case("jet_impact", tmp_path_factory.mktemp("jet"), args=["--resolution", "10"])
    return jet_impact_errors(run)


def test_wall_pressure_follows_the_free_streamline_solution(jet):
    """Within 0.05 rho U^2 / 2 from the floor to 3 b up the wall (measured: <= 0.035)."""
    assert jet["max_abs_error"] < 0.05, jet


def test_wall_force_is_the_momentum_flux(jet):
    """F_x = rho U^2 b within 3 % (measured -0.8 %; -3.6 % while the force probe counted the
    wall pulls that the no-pull rule of numerics §8 takes from the sheet's S_F water, -5.2 %
    while the sheet's surface held tension)."""
    assert abs(jet["fx_rel_error"]) < 0.03, jet
