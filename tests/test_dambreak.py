"""Buchner (2002) dam break: wall pressure at P1 and P2 against the experiment (H/dx = 40).

Tolerances of the dam break's acceptance criteria, in t sqrt(g/H) and p/(rho g H). The first-
impact plateau is not yet within tolerance at this resolution (the run-up film is one or two
particles thick, so P1 rises over 0.4 instead of jumping), nor the pressure under the run-up
film's tip: both are expected failures (strict: they turn red the day they pass) until the
scheme gets them right. The plateau depends steeply on height (2.7-3.0 mean 1.46 at y = 0.03 m,
0.37 at 0.115 m, 0.085 at 0.151-0.160 m, measured at H/dx = 40): the free-slip front is a thin wedge
(README, validation). That profile is checked against the converged delta-SPH of De Courcy et
al. (2024) at 30, 60 and 160 mm up the wall, where it agrees within 0.06 rho g H.
"""

import pytest

from conftest import CONFIGS, F32_CELL, run_apart, run_case
from validation.references import (
    P2_RISE_WINDOWS,
    P2_WINDOWS,
    dambreak_metrics,
    dambreak_quasi_steady_p1,
    dambreak_wall_profile,
)


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    return run_case("dambreak_buchner", tmp_path_factory.mktemp("db40"))


@pytest.fixture(scope="module")
def metrics(run):
    return dambreak_metrics(run)


@pytest.fixture(scope="module")
def metrics_f32(tmp_path_factory):
    out = tmp_path_factory.mktemp("db40_f32")
    return dambreak_metrics(run_apart(CONFIGS / "dambreak_buchner.yaml", out, *F32_CELL))


# slow: a second H/dx = 40 dam break (229 s); the GPU form stays in the default suite through
# test_rotating_square, test_numerics and test_backends (docs/validation.md)
@pytest.mark.slow
def test_float32_with_cell_positions_gives_the_float64_wall_pressures(metrics, metrics_f32):
    """The GPU form (float32 fields, cell positions; numerics §7) against float64: the P1 and
    P2 window means within 0.02 rho g H and the arrival within 0.02 in t sqrt(g/H)."""
    means = ["plateau_sim", "late_sim"] + [f"p2_{a}_{b}_sim" for a, b in P2_WINDOWS]
    diff = {k: metrics_f32[k] - metrics[k] for k in means}
    assert all(abs(d) < 0.02 for d in diff.values()), diff
    assert abs(metrics_f32["arrival_sim"] - metrics["arrival_sim"]) < 0.02


def test_p1_follows_the_steady_jet_value_of_the_arriving_water(run):
    """Once the impact has built up (t sqrt(g/H) 3.0-3.3), P1 is the free-streamline wall
    pressure of the water arriving at the wall, taken as a steady jet, within 0.1 rho g H
    (measured: 0.01, 0.03); before that it lags, after it the water piling up at the wall adds
    its head (README, dambreak_quasi_steady.md)."""
    rows = [r for r in dambreak_quasi_steady_p1(run) if 2.95 < r["T"] < 3.3]
    assert len(rows) >= 2
    for r in rows:
        assert abs(r["p1_sim"] - r["p1_arrived"]) < 0.1, rows


def test_wall_pressure_profile_matches_converged_delta_sph(run):
    """The pressure 30, 60 and 160 mm up the wall, as means over t sqrt(g/H) 2.7-3.0, 3.0-3.4,
    3.5-5.0 and 5.0-5.7, within 0.08 rho g H of De Courcy et al.'s (2024) delta-SPH at
    H/dx = 400 (measured at H/dx = 40: largest 0.06, at 60 mm over 3.0-3.4; the first-impact
    plateau falls from 1.46 to 0.07 rho g H over those heights)."""
    rows = dambreak_wall_profile(run)
    assert len(rows) == 12
    bad = [r for r in rows if abs(r["error"]) >= 0.08 and not _film_tip(r)]
    assert not bad, bad


def _film_tip(row) -> bool:
    return row["y_mm"] == 160 and row["window"][0] == 2.7


@pytest.mark.xfail(
    strict=True,
    reason="160 mm over t sqrt(g/H) 2.7-3.0, the run-up film's tip: -0.18 vs 0.10 rho g H at "
    "H/dx = 40 (-0.81 while the film's surface held tension, 0.07 while walls still pulled "
    "water at the free surface; numerics §8). At H/dx = 80 it is 0.095, as before the rules "
    "(0.094): the film is then thicker than the free-surface band (docs/validation.md)",
)
def test_wall_pressure_under_the_run_up_film_tip(run):
    (row,) = [r for r in dambreak_wall_profile(run) if _film_tip(r)]
    assert abs(row["error"]) < 0.08, row


def test_impact_arrival_time(metrics):
    assert abs(metrics["arrival_sim"] - metrics["arrival_exp"]) < 0.15, metrics


def test_mean_p1_after_the_impact(metrics):
    assert abs(metrics["late_sim"] - metrics["late_exp"]) < 0.08, metrics


def test_p2_rises_with_the_experiment(metrics):
    """P2 (0.494-0.584 m) rises as the run-up water comes back down the wall: its means over
    t sqrt(g/H) 4.5-5.0 and 5.0-5.5 within 0.05 rho g H of the experiment's (measured at
    H/dx = 40: +0.029, +0.025; at 80: +0.022, +0.014). After the experiment's peak (5.6) its P2
    falls while ours rises until 5.7 (6.0 before the free surface was released of tension,
    numerics §8): the run-up comes back late (dambreak_80.md)."""
    for t0, t1 in P2_RISE_WINDOWS:
        assert abs(metrics[f"p2_{t0}_{t1}_sim"] - metrics[f"p2_{t0}_{t1}_exp"]) < 0.05, metrics


def test_p2_peak(metrics):
    """P2's peak within 0.1 rho g H of the experiment's 0.24 (measured 0.228 at H/dx = 40, 0.260
    at 80; 0.41 at 40 before the wall rules of numerics §8, Marrone's delta-SPH 0.32)."""
    assert abs(metrics["p2_peak_sim"] - metrics["p2_peak_exp"]) < 0.1, metrics


@pytest.mark.xfail(
    strict=True,
    reason="P1 first-impact plateau 0.35 vs 0.67 at H/dx = 40 (0.14 while the film's surface held "
    "tension, 0.42 while walls still pulled the run-up film; numerics §8; docs/validation.md). "
    "At H/dx = 80 it is 0.483, before the rules 0.477: converged, and low with or without them",
)
def test_first_impact_plateau(metrics):
    assert abs(metrics["plateau_sim"] - metrics["plateau_exp"]) < 0.08, metrics
