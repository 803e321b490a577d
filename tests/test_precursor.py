"""Warm start of a deck case from a flume-only precursor run (simulate --start-from/--start-at).

The deck of tests/cases/deck_short.yaml sits more than the kernel support above still water, so
until the wave reaches it the deck run and its flume-only precursor compute the same water: a
deck run started from the precursor's snapshot must continue the precursor's water to round-off
(only the particle order differs), with the deck's ghosts present and its probes from there on.
"""

import json
from pathlib import Path

import meshio
import numpy as np
import pytest
import yaml

from taichi_sph.simulate import main

DECK = Path(__file__).parent / "cases" / "deck_short.yaml"


def flume_only(tmp: Path) -> Path:
    """deck_short without its platform (and the probes on it): the precursor case."""
    cfg = yaml.safe_load(DECK.read_text())
    cfg["case"]["name"] = "deck_short_flume"
    cfg["walls"] = [w for w in cfg["walls"] if w["name"] != "platform"]
    cfg["probes"] = {}
    cfg["output"] = {"snapshot_interval": 0.25, "probe_interval": 0.005, "checkpoint_interval": 0.0}
    path = tmp / "flume.yaml"
    path.write_text(yaml.safe_dump(cfg))
    return path


def fluid_by_id(run: Path, which: int = -1) -> tuple[float, dict]:
    import xml.etree.ElementTree as ET

    ds = list(ET.parse(run / "snapshots.pvd").getroot().iter("DataSet"))[which]
    m = meshio.read(run / ds.get("file"))
    f = m.point_data["kind"] == 0
    order = np.argsort(m.point_data["id"][f])
    return float(ds.get("timestep")), {
        "pos": m.points[f][order, :2],
        "vel": m.point_data["velocity"][f][order, :2],
    }


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("precursor")
    flume = flume_only(tmp)
    pre = tmp / "flume"
    assert main([str(flume), "--out", str(pre), "--end-time", "0.7", "--quiet"]) == 0
    deck = tmp / "deck"
    assert (
        main(
            [
                str(DECK),
                "--out",
                str(deck),
                "--end-time",
                "0.7",
                "--quiet",
                "--set",
                "output.snapshot_interval=0.1",
                "--start-from",
                str(pre),
                "--start-at",
                "0.45",
            ]
        )
        == 0
    )
    return {"tmp": tmp, "flume": flume, "pre": pre, "deck": deck}


def test_deck_run_continues_the_precursor_water(runs):
    info = json.loads((runs["deck"] / "run.json").read_text())
    start = info["started_from"]
    assert abs(start["t"] - 0.5) < 0.01 and start["snapshot"] == "snap_00002.vtu"  # nearest
    t_pre, a = fluid_by_id(runs["pre"])
    t_deck, b = fluid_by_id(runs["deck"])
    assert t_pre == pytest.approx(0.7, abs=0.01) and t_deck == pytest.approx(t_pre, abs=1e-9)
    # same water to round-off after ~0.2 s of steps: the deck is not yet touched
    np.testing.assert_allclose(b["pos"], a["pos"], rtol=0, atol=1e-9)
    np.testing.assert_allclose(b["vel"], a["vel"], rtol=0, atol=1e-7)
    # the deck's own records begin at the start time, and its platform is there
    forces = (runs["deck"] / "probes/forces.csv").read_text().splitlines()[1:]  # past the units
    assert forces[0].startswith("time,platform_Fx")
    assert float(forces[1].split(",")[0]) == pytest.approx(start["t"], abs=1e-12)
    assert (
        info["particles"]["ghost"]
        > json.loads((runs["pre"] / "run.json").read_text())["particles"]["ghost"]
    )


def test_a_precursor_with_other_water_is_refused(runs, capsys):
    rc = main(
        [
            str(DECK),
            "--out",
            str(runs["tmp"] / "bad"),
            "--quiet",
            "--resolution",
            "12",
            "--start-from",
            str(runs["pre"]),
            "--start-at",
            "0.5",
        ]
    )
    assert rc == 2
    err = capsys.readouterr().err
    assert "--start-from" in err and "resolution" in err and "Traceback" not in err


def test_a_new_wall_in_the_water_at_the_start_time_is_refused(runs, capsys):
    """A body placed where the precursor's wave has already risen: start earlier."""
    t, water = fluid_by_id(runs["pre"], 2)
    x, y = water["pos"][:, 0], water["pos"][:, 1]
    sel = (x > 0.3) & (x < 2.0)
    k = np.nonzero(sel)[0][np.argmax(y[sel])]
    xp, yp = water["pos"][k]
    dx = 0.02
    assert yp > 0.29 + 0.8 * dx  # the wave has risen above the still-water lattice
    # a ghost column through xp, the lowest ghost row 0.2 dx below the particle
    lo_x, lo_y = xp - 5.5 * dx, yp - 0.7 * dx
    cfg = yaml.safe_load(DECK.read_text())
    cfg["walls"].append(
        {
            "name": "block",
            "type": "rectangle",
            "box": [float(lo_x), float(lo_y), float(lo_x + 11 * dx), float(lo_y + 6 * dx)],
        }
    )
    case = runs["tmp"] / "blocked.yaml"
    case.write_text(yaml.safe_dump(cfg))
    rc = main(
        [
            str(case),
            "--out",
            str(runs["tmp"] / "blocked"),
            "--quiet",
            "--start-from",
            str(runs["pre"]),
            "--start-at",
            str(t),
        ]
    )
    assert rc == 2
    err = capsys.readouterr().err
    assert "lie within dx/2 of this case's walls" in err and "start earlier" in err
