"""A short deck run: the wave hits the platform, the sensors, forces and green water respond."""

from pathlib import Path

import numpy as np
import pytest

from taichi_sph.simulate import main
from validation.references import load_probe_csv

CASE = Path(__file__).parent / "cases" / "deck_short.yaml"
RHO, G = 1000.0, 9.81


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    out = tmp_path_factory.mktemp("deck")
    assert main([str(CASE), "--out", str(out), "--quiet"]) == 0
    return {
        f: load_probe_csv(out / f"probes/{f}.csv")
        for f in ("pressure", "forces", "green_water", "regions")
    }


def test_sensors_are_dry_before_the_wave_and_loaded_by_the_impact(run):
    p = run["pressure"]
    early = p["time"] < 0.3
    assert np.abs(p["FP1"][early]).max() == 0 and np.abs(p["BP1"][early]).max() == 0
    # the crest rises above the 0.07 m clearance: at least a hydrostatic head of 1 cm
    assert p["FP1"].max() > RHO * G * 0.01
    assert p["BP1"].max() > RHO * G * 0.01


def test_forces_respond_lift_at_the_impact(run):
    f = run["forces"]
    assert np.abs(f["platform_Fy"][f["time"] < 0.3]).max() < 1e-9  # dry deck, no force
    assert f["platform_Fy"].max() > 5.0  # N/m: upward slam on the bottom
    assert f["platform_Fx"].max() > 5.0  # N/m: horizontal push on the front face
    # the bottom sensor's peak comes while the deck is lifted
    p = run["pressure"]
    k = np.argmax(p["BP1"])
    assert f["platform_Fy"][np.argmin(np.abs(f["time"] - p["time"][k]))] > 0


def test_region_counts_see_the_water_under_the_deck(run):
    r = run["regions"]
    assert r["under_deck_particles"].max() > r["under_deck_particles"][0]
    assert (run["green_water"]["V_G"] >= 0).all()
