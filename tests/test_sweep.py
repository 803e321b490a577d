"""Parameter sweeps on Dask (taichi_sph.sweep): the sweep file, a 2 x 2 sweep of tiny runs on a
LocalCluster (manifest, skip and resume on a second pass, a failing run reported while the
others finish, the table's numbers equal to the runs' probes), and the distributed path: a
`dask scheduler` and two `dask worker` processes on 127.0.0.1."""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import yaml

from taichi_sph.output.rundir import read_csv
from taichi_sph.sweep import spec
from taichi_sph.sweep.__main__ import main as sweep_main

pytest.importorskip("distributed")

ROOT = Path(__file__).resolve().parents[1]
TINY = ROOT / "tests" / "cases" / "sweep_tiny.yaml"
HYDRO = ROOT / "configs" / "hydrostatic.yaml"
BROKEN = "hydrostatic__runtime.domain=_0.0__0.0__0.5__0.5_"


def write_sweep(path: Path, doc: dict) -> Path:
    path.write_text(yaml.safe_dump(doc, sort_keys=False))
    return path


def test_a_sweep_file_expands_to_named_runs_with_one_stage_per_resolution(tmp_path):
    doc = {
        "sweep": "study",
        "stages": {"flume": {"case": str(HYDRO), "set": {"case.end_time": 0.5}}},
        "runs": {
            "case": str(HYDRO),
            "start_from": "flume",
            "start_at": 0.5,
            "grid": {"resolution.h_over_dx": [10, 20], "scheme.tic": [True, False]},
        },
    }
    sw = spec.load(write_sweep(tmp_path / "s.yaml", doc))
    stages = [r for r in sw.runs.values() if r.stage]
    assert sorted(r.name for r in stages) == [
        "flume__resolution.h_over_dx=10",
        "flume__resolution.h_over_dx=20",
    ]
    assert len(sw.leaves) == 4
    leaf = sw.runs["hydrostatic__resolution.h_over_dx=20__scheme.tic=false"]
    assert leaf.start_from == "flume__resolution.h_over_dx=20" and leaf.start_at == 0.5
    assert leaf.set_args() == ["resolution.h_over_dx=20", "scheme.tic=false"]
    names = list(sw.runs)  # every run after the runs it starts from
    assert all(names.index(n) < names.index(r.name) for r in sw.runs.values() for n in r.needs)
    assert spec.load(tmp_path / "s.yaml").runs.keys() == sw.runs.keys()  # deterministic
    # the command's --set joins the file's set: every run and stage
    doc["runs"]["grid"].pop("resolution.h_over_dx")
    sw = spec.load(write_sweep(tmp_path / "s.yaml", doc), ["resolution.h_over_dx=40"])
    assert list(sw.runs) == [
        "flume",
        "hydrostatic__scheme.tic=true",
        "hydrostatic__scheme.tic=false",
    ]
    assert all(r.overrides["resolution.h_over_dx"] == 40 for r in sw.runs.values())
    sw.only(["*tic=false"])  # a subset, with the stage it needs
    assert list(sw.runs) == ["flume", "hydrostatic__scheme.tic=false"]
    with pytest.raises(spec.SweepError, match="--only x: matches no run"):
        sw.only(["x"])


@pytest.mark.parametrize(
    "change, message",
    [
        ({"runs": {"case": "nope.yaml"}}, "runs.case: nope.yaml: no such case file"),
        ({"colour": 1}, "sweep file.colour: unknown key"),
        ({"slam": {"impact_load": "high"}}, "slam.impact_load: a number >= 0"),
        ({"runs": {"case": str(HYDRO), "branch_from": "x"}}, "runs.branch_from: no stage 'x'"),
        (
            {"runs": {"case": str(HYDRO), "zip": {"scheme.tic": [True], "scheme.delta": [1, 2]}}},
            "runs.zip: lists of different lengths",
        ),
        ({"runs": {"case": str(HYDRO), "grid": {"scheme.tic": True}}}, "a non-empty list"),
        (
            {"runs": {"case": str(HYDRO), "grid": {"scheme.colour": [1]}}},
            "scheme.colour: unknown key",
        ),
    ],
)
def test_a_mistake_in_a_sweep_file_stops_it_with_one_line(tmp_path, capsys, change, message):
    doc = {"runs": {"case": str(HYDRO)}, **change}
    rc = sweep_main([str(write_sweep(tmp_path / "s.yaml", doc)), "--out", str(tmp_path / "o")])
    err = capsys.readouterr().err.strip()
    assert rc == 2 and len(err.splitlines()) == 1 and message in err, err
    assert "Traceback" not in err


def _runs(out: Path) -> dict:
    return json.loads((out / "sweep.json").read_text())["runs"]


def test_a_sweep_on_a_local_cluster_skips_and_resumes_on_a_second_pass(tmp_path, capsys):
    out = tmp_path / "sweep"
    rc = sweep_main([str(TINY), "--out", str(out), "--workers", "2"])
    err = capsys.readouterr().err
    runs = _runs(out)
    assert rc == 1  # one run failed ...
    assert runs[BROKEN]["status"] == "failed" and runs[BROKEN]["exit_code"] == 2
    assert "runtime.domain" in runs[BROKEN]["reason"] and BROKEN in err.splitlines()[-1]
    leaves = [n for n, e in runs.items() if e["stage"] is None and n != BROKEN]
    assert len(leaves) == 4 and all(runs[n]["status"] == "done" for n in leaves)  # ... the rest ran
    assert runs["tank"]["status"] == "done"
    for n in leaves:  # each branched from the shared stage at its end
        info = json.loads((Path(runs[n]["dir"]) / "run.json").read_text())
        assert info["branched_from"]["run"] == runs["tank"]["dir"]
        assert info["branched_from"]["t"] == pytest.approx(0.03, abs=0.01)
        assert runs[n]["worker"] is not None and runs[n]["wall_s"] > 0
    # the table's numbers are the runs' own probes
    import csv

    with open(out / "table.csv", newline="") as fh:
        table = {row["run"]: row for row in csv.DictReader(fh)}
    assert set(table) == set(leaves) | {BROKEN}
    for n in leaves:
        p = read_csv(Path(runs[n]["dir"]) / "probes" / "pressure.csv")
        assert float(table[n]["bottom mean [Pa]"]) == pytest.approx(np.mean(p["bottom"]), 1e-9)
        assert float(table[n]["bottom last [Pa]"]) == pytest.approx(p["bottom"][-1], 1e-9)
    assert (out / "table.md").read_text().count("| bottom mean [Pa] |") == 1

    # a second pass: done runs are skipped, the failed one is not retried
    stamp = {n: (Path(runs[n]["dir"]) / "run.json").stat().st_mtime_ns for n in leaves}
    rc = sweep_main([str(TINY), "--out", str(out), "--workers", "2"])
    assert rc == 1 and "(0 to run)" in capsys.readouterr().err
    assert all((Path(runs[n]["dir"]) / "run.json").stat().st_mtime_ns == stamp[n] for n in leaves)
    assert _runs(out)[leaves[0]]["reused"] is True

    # a longer end time: the four leaves continue from their checkpoints; the stage is kept
    doc = yaml.safe_load(TINY.read_text())
    doc["runs"][0]["set"]["case.end_time"] = 0.08
    for v in doc["stages"].values():
        v["case"] = str(HYDRO)
    doc["runs"][0]["case"] = doc["runs"][1]["case"] = str(HYDRO)
    longer = write_sweep(tmp_path / "longer.yaml", doc)
    rc = sweep_main([str(longer), "--out", str(out), "--workers", "2"])
    runs = _runs(out)
    assert rc == 1 and runs["tank"]["reused"] is True
    for n in leaves:
        info = json.loads((Path(runs[n]["dir"]) / "run.json").read_text())
        assert info["resumed_from"] is not None and info["summary"]["t_end"] >= 0.08 - 1e-9
    capsys.readouterr()


def test_a_sigterm_to_the_sweep_alone_stops_its_runs_at_a_checkpoint(tmp_path):
    """`kill PID` reaches the sweep but not its runs (they are not in a terminal's process group
    here): the sweep passes the signal on, each run checkpoints and exits, none is left running,
    and the same command would resume them. Before, the sweep died and its run ran on."""
    doc = {
        "sweep": "long",
        "set": {"resolution.h_over_dx": 8, "output.snapshot_interval": 0.0},
        "runs": {
            "case": str(HYDRO),
            "set": {"case.end_time": 100.0, "output.checkpoint_interval": 50.0},
            "grid": {"scheme.tic": [True]},
        },
    }
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "taichi_sph.sweep", str(write_sweep(tmp_path / "l.yaml", doc))]
    sweep = subprocess.Popen(
        cmd + ["--out", str(out), "--workers", "1"],
        cwd=ROOT,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,  # the test's signal goes to the sweep's pid only
    )
    try:
        deadline = time.monotonic() + 240
        while not any("first step" in f.read_text() for f in out.glob("logs/*.log")):
            assert sweep.poll() is None and time.monotonic() < deadline
            time.sleep(0.5)
        (run_json,) = out.glob("runs/*/run.json")
        pid = json.loads(run_json.read_text())["lock"]["pid"]
        sweep.send_signal(signal.SIGTERM)
        rc, err = sweep.wait(timeout=120), sweep.stderr.read()
    finally:
        if sweep.poll() is None:
            os.killpg(sweep.pid, signal.SIGKILL)
    time.sleep(0.5)
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        pass
    else:
        os.kill(pid, signal.SIGKILL)
        pytest.fail("the sweep's run went on running after the sweep stopped")
    info = json.loads(run_json.read_text())
    assert rc == 143 and "resumes it" in err and "Traceback" not in err
    assert info["status"] == "interrupted" and 0 < info["summary"]["t_end"] < 100
    assert (run_json.parent / "checkpoints" / "latest.json").exists()


def _dask_cli(*args) -> list[str]:
    exe = shutil.which("dask", path=str(Path(sys.executable).parent)) or shutil.which("dask")
    return [exe, *args] if exe else [sys.executable, "-m", "dask", *args]


def test_a_sweep_runs_on_a_dask_scheduler_and_two_workers(tmp_path):
    sched_file = tmp_path / "scheduler.json"
    procs = []
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    try:
        procs.append(
            subprocess.Popen(
                _dask_cli(
                    "scheduler",
                    "--host",
                    "127.0.0.1",
                    "--port",
                    "0",
                    "--no-dashboard",
                    "--scheduler-file",
                    str(sched_file),
                ),
                env=env,
                stdout=subprocess.DEVNULL,
                stderr=subprocess.DEVNULL,
            )
        )
        deadline = time.time() + 60
        while not sched_file.is_file() and time.time() < deadline:
            time.sleep(0.2)
        address = json.loads(sched_file.read_text())["address"]
        for i in range(2):
            procs.append(
                subprocess.Popen(
                    _dask_cli(
                        "worker",
                        address,
                        "--nthreads",
                        "1",
                        "--nworkers",
                        "1",
                        "--name",
                        f"w{i}",
                        "--no-dashboard",
                        "--host",
                        "127.0.0.1",
                    ),
                    env=env,
                    stdout=subprocess.DEVNULL,
                    stderr=subprocess.DEVNULL,
                )
            )
        from distributed import Client

        with Client(address, timeout="30s") as c:
            c.wait_for_workers(2, timeout=60)
        doc = {
            "sweep": "remote",
            "set": {"resolution.h_over_dx": 8, "case.end_time": 0.03},
            "runs": {"case": str(HYDRO), "grid": {"scheme.tic": [True, False]}},
        }
        out = tmp_path / "out"
        rc = sweep_main(
            [str(write_sweep(tmp_path / "r.yaml", doc)), "--scheduler", address, "--out", str(out)]
        )
        runs = _runs(out)
        assert rc == 0 and all(e["status"] == "done" for e in runs.values())
        assert {e["worker"] for e in runs.values()} <= {"w0", "w1"}
        for e in runs.values():
            assert read_csv(Path(e["dir"]) / "probes" / "pressure.csv")["time"][-1] > 0.02
    finally:
        for p in procs[::-1]:
            p.send_signal(signal.SIGINT)
        for p in procs[::-1]:
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                p.kill()


def test_a_run_directory_holding_another_case_or_a_failure_is_left_alone(tmp_path):
    from taichi_sph.sweep import plan as P

    doc = {"runs": {"case": str(HYDRO), "grid": {"scheme.tic": [True]}}}
    sw = spec.load(write_sweep(tmp_path / "s.yaml", doc))
    (run,) = sw.leaves
    d = P.run_dir(tmp_path / "out", run)
    (d / "probes").mkdir(parents=True)
    (d / "probes" / "pressure.csv").write_text("# units: s,Pa\ntime,bottom\n0,1\n")
    cfg = P.resolved(run, d)
    other = json.loads(json.dumps(cfg))
    other["scheme"]["delta"] = 0.2  # the base case changed since that run
    (d / "run.json").write_text(json.dumps({"status": "complete", "config": other}))
    step = P.decide(run, d, retry_failed=False)
    assert step.action == P.CONFLICT and "differs in scheme" in step.why
    (d / "run.json").write_text(json.dumps({"status": "failed", "config": cfg, "error": "x\ny"}))
    assert P.decide(run, d, retry_failed=False).action == P.KEEP_FAILED
    assert P.decide(run, d, retry_failed=True).action == P.RERUN
    summary = {"t_end": cfg["case"]["end_time"]}
    (d / "run.json").write_text(
        json.dumps({"status": "complete", "config": cfg, "summary": summary})
    )
    assert P.decide(run, d, retry_failed=False).action == P.SKIP
    # a run that failed at its start left no run.json: the manifest remembers it
    fresh = P.run_dir(tmp_path / "elsewhere", run)
    before = {"status": "failed", "reason": "exit 2: error: ..."}
    assert P.decide(run, fresh, False, before).action == P.KEEP_FAILED
    assert P.decide(run, fresh, True, before).action == P.RERUN


def test_the_solver_never_imports_dask():
    code = (
        "import sys, taichi_sph.simulate, taichi_sph.runner.simulation;"
        "bad = [m for m in ('dask', 'distributed') if m in sys.modules];"
        "sys.exit(1 if bad else 0)"
    )
    assert subprocess.run([sys.executable, "-c", code], cwd=ROOT).returncode == 0


def _timed_run(task: dict, *needed: dict) -> dict:
    """A stand-in for execute.run_one: sleeps for its case.end_time in seconds."""
    seconds = float(next(kv for kv in task["set"] if kv.startswith("case.end_time=")).split("=")[1])
    t0 = time.monotonic()
    time.sleep(seconds)
    _TIMES[task["name"]] = (t0, time.monotonic(), seconds)
    return {"name": task["name"], "dir": task["dir"], "status": "done", "wall_s": seconds}


_TIMES: dict = {}


class _CountingClient:
    """A Dask client that records how many of its futures were unfinished at each submit."""

    def __init__(self, client):
        self.client, self.futures, self.in_flight = client, [], []

    def submit(self, *args, **kwargs):
        self.in_flight.append(sum(not f.done() for f in self.futures) + 1)
        self.futures.append(self.client.submit(*args, **kwargs))
        return self.futures[-1]

    def __getattr__(self, name):
        return getattr(self.client, name)


def test_runs_wait_for_a_free_worker_so_none_queues_behind_a_long_one(tmp_path, monkeypatch):
    """Two workers, four runs (two short, then two long): a run is handed to Dask only when a
    worker thread is free, so the long two run side by side. Before, all four were handed over
    at once, and Dask, which cannot know a run's length and does not move a queued run, put
    both long runs of the tic_phase sweep (H/dx = 25) on one worker while the other stood idle
    for 25 minutes."""
    from distributed import Client, LocalCluster

    from taichi_sph.sweep import driver
    from taichi_sph.sweep.plan import plan

    doc = {
        "sweep": "queue",
        "runs": {"case": str(HYDRO), "grid": {"case.end_time": [0.2, 0.21, 1.5, 1.51]}},
    }
    sweep = spec.load(write_sweep(tmp_path / "q.yaml", doc))
    (tmp_path / "out").mkdir()
    steps = plan(sweep, tmp_path / "out")
    monkeypatch.setattr(driver, "run_one", _timed_run)
    _TIMES.clear()
    cluster = LocalCluster(
        n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None
    )
    with cluster, Client(cluster) as client:
        counting = _CountingClient(client)
        entries = driver.run(sweep, steps, tmp_path / "out", counting)
    assert all(e["status"] == "done" for e in entries.values())
    assert max(counting.in_flight) <= 2, counting.in_flight  # never more than the threads
    (a0, a1), (b0, b1) = [(a, b) for a, b, s in _TIMES.values() if s > 1.0]
    assert min(a1, b1) - max(a0, b0) > 1.0, _TIMES  # the long two ran side by side
