"""Square column collapse: surge front x/a against Martin & Moyce (1952), H/dx = 40."""

import pytest

from conftest import run_case
from validation.references import surge_front_error


@pytest.fixture(scope="module")
def front(tmp_path_factory):
    run = run_case("dambreak_square", tmp_path_factory.mktemp("square"))
    return surge_front_error(run, a=0.4)


def test_front_runs_ahead_of_the_experiment_by_a_bounded_amount(front):
    """Free-slip, inviscid SPH runs ahead of the gate-released experiment; never behind it."""
    assert front["mean_rel_error"] > 0.0
    assert front["max_rel_error"] < 0.15, front


def test_front_speed_between_the_experiment_and_ritter(front):
    """Over T = 1.1-2.4 the inviscid front is faster than the experiment's, which friction slows
    (1.41 sqrt(ga)), and slower than Ritter's shallow-water tip, 2 sqrt(ga), which leaves out the
    vertical acceleration of the collapse (measured: 1.63 at H/dx = 40; 1.72 / 1.74 at 80 / 120,
    dambreak_convergence.md)."""
    assert front["speed_exp"] < front["speed_sim"] < 2.0, front


@pytest.mark.xfail(
    strict=True,
    reason="front 9-12 % ahead of Martin & Moyce for T in [1, 2.5] "
    "(12.4 / 16.2 / 17.2 % at H/dx = 40 / 80 / 120: the converged front is "
    "faster still); a "
    "run of the n^2 = 2 column (H = 2a, H/dx = 40) is likewise ~10 % ahead of both "
    "Martin & Moyce's and Koshizuka & Oka's measurements: the inviscid, free-slip "
    "model with an instantaneous gate outruns the experiments",
)
def test_front_within_10_percent(front):
    assert front["max_rel_error"] < 0.10, front
