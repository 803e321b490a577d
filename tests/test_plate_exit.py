"""Water exit of a flat plate (configs/plate_exit.yaml, numerics §8): the wall rules under suction.

A plate lying on still water is pulled up at 5 m/s^2; the water under it is held in tension and
follows, and the plate carries the suction of its added mass. The reference is linear potential
flow in the same tank (validation/plate_exit.py, tabulated in validation/data). Over the first
two acoustic periods of the depth (0-0.064 s, the plate risen less than 0.05 a) the impulse of
F_y is within 1 % of it at a/dx = 10 and +5 % at a/dx = 20 (docs/validation.md, "Water exit of a
plate")."""

import pytest

from conftest import run_case
from taichi_sph.output.rundir import read_csv
from validation.plate_exit import plate_exit_errors


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    out = tmp_path_factory.mktemp("plate_exit")
    return run_case("plate_exit", out, args=["--resolution", "20"])  # a / dx = 10


def test_the_plate_carries_the_suction_of_its_added_mass(run):
    first = plate_exit_errors(run)[0]
    assert first["window"] == (0.0, 0.064)
    assert abs(first["ratio"] - 1.0) < 0.1, first


def test_no_water_is_pulled_into_the_plate(run):
    diag = read_csv(run / "probes" / "diagnostics.csv")
    assert diag["in_walls"].max() == 0
    assert diag["escaped"].max() == 0
