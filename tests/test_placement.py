"""Probes, boxes, blocks and bodies are checked against the domain and the walls at start, the
resolution against the thinnest body, and water that gets through a wall is counted."""

import numpy as np
import pytest

from conftest import ROOT
from taichi_sph.setup.case import build
from taichi_sph.setup.config import ConfigError, load_case

DECK = ROOT / "tests/cases/deck_short.yaml"  # dx = 0.02 m, tank [-0.3, 0, 3, 0.8]


def build_with(*sets, case=DECK):
    return build(load_case(case, list(sets)))


def test_the_shipped_main_job_needs_the_resolution_of_its_piston():
    """At H/dx = 10 the h070 piston (0.16 m) is thinner than the kernel support: it leaked."""
    with pytest.raises(ConfigError) as err:
        build_with("resolution.h_over_dx=10", case=ROOT / "configs/h070.yaml")
    msg = str(err.value)
    assert "walls[1] (piston)" in msg and "needs H/dx >= 17.5" in msg and "\n" not in msg


@pytest.mark.parametrize(
    "sets, words",
    [
        (["probes.gauges=[{name: G, x: 3.5}]"], ["probes.gauges[0] (G)", "outside"]),
        (
            ["probes.pressure=[{name: P, position: [1.4, 0.43]}]"],
            ["probes.pressure[0] (P)", "inside the solid walls[2]"],
        ),
        (
            ["probes.velocity=[{name: V, position: [-0.5, 0.2]}]"],
            ["probes.velocity[0] (V)", "outside"],
        ),
        (["fluid.0.box=[0.0, 0.0, 3.4, 0.3]"], ["fluid:", "outside every tank"]),
        (
            ["probes.regions=[{name: R, box: [10, 0, 11, 1]}]"],
            ["probes.regions[0] (R)", "outside the domain"],
        ),
        (["walls.2.box=[1.2, 0.37, 1.6, 0.40]"], ["walls[2] (platform)", "needs H/dx >="]),
        (["walls.0.layers=2"], ["walls[0].layers = 2", "4 dx"]),
        (
            ["walls.1.box=[-0.1, 0.03, 0.0, 0.8]"],
            ["walls[1] (piston) and walls[0] (flume)", "0.03 m gap", "H/dx >= 20"],
        ),
    ],
)
def test_a_misplaced_or_unresolved_item_stops_the_case_naming_it(sets, words):
    with pytest.raises(ConfigError) as err:
        build_with(*sets)
    for w in words:
        assert w in str(err.value), str(err.value)


def test_water_that_gets_through_a_wall_is_counted():
    from taichi_sph.output.probes import Diagnostics

    case = build_with()
    diag = Diagnostics(None, case, 0.0)
    x = np.array(
        [
            [0.5, 0.1],  # in the water
            [1.4, 0.43],  # inside the platform
            [3.2, 0.1],  # beyond the tank's end wall
            [0.5, 1.5],  # spray above the open tank: no leak
            [-0.05, 0.3],
        ]
    )  # inside the piston at rest
    assert diag._through_walls(x, 0.0).tolist() == [False, True, True, False, True]
