"""The sweep on Dask: one future per run, each submitted once the runs it starts from are over
and a worker thread is free, so a precursor's dependants start as soon as it is done and
independent runs fill every worker. (Handed all at once, Dask may queue two long runs on one
worker while another stands idle: it cannot know how long a run takes, and does not move it.)
The manifest is rewritten as each run finishes; a progress line says how many are done,
running and failed, and when the rest should be.
"""

from __future__ import annotations

import sys
import time
import uuid
from pathlib import Path

from taichi_sph.output.rundir import run_wall_s

from . import manifest
from .execute import run_one
from .plan import CONFLICT, KEEP_FAILED, SKIP, Step
from .spec import Sweep

PROGRESS_S = 60.0  # wall seconds between progress lines when nothing changes


def task(step: Step, out: Path, threads: int, arch: str | None) -> dict:
    r = step.run
    return {
        "name": r.name,
        "case": str(r.case),
        "dir": str(step.dir),
        "log": str(out / "logs" / f"{r.name}.log"),
        "set": r.set_args(),
        "action": step.action,
        "start_from": r.start_from,
        "start_at": r.start_at,
        "branch_from": r.branch_from,
        "threads": threads,
        "arch": arch,
    }


def _previous_wall(step: Step) -> float | None:
    import json

    try:
        info = json.loads((step.dir / "run.json").read_text())
    except (OSError, ValueError):
        return None
    return run_wall_s(info.get("summary", {}))


class Progress:
    """The live line: runs done / running / failed / waiting and an ETA from the finished runs'
    wall times over the workers."""

    def __init__(self, name: str, total: int, slots: int, stream=None):
        self.name, self.total, self.slots, self.stream = name, total, max(1, slots), stream
        self.walls: list[float] = []
        self.last, self.shown = "", 0.0

    def line(self, done: int, running: int, failed: int) -> str:
        left = self.total - done - failed
        eta = ""
        if self.walls and left:
            mean = sum(self.walls) / len(self.walls)
            eta = f", ETA {mean * left / self.slots / 60:.0f} min"
        waiting = left - running
        return (
            f"sweep {self.name}: {done}/{self.total} done, {running} running, {failed} failed,"
            f" {waiting} waiting{eta}"
        )

    def show(self, done: int, running: int, failed: int) -> None:
        text = self.line(done, running, failed)
        if text != self.last or time.monotonic() - self.shown > PROGRESS_S:
            print(text, file=self.stream or sys.stderr, flush=True)
            self.last, self.shown = text, time.monotonic()


def run(
    sweep: Sweep,
    steps: dict[str, Step],
    out: Path,
    client,
    threads: int = 1,
    arch: str | None = None,
    before: dict | None = None,
) -> dict:
    """Run the planned steps on the client's workers; the manifest's runs when all are over."""
    from distributed import wait

    entries = {n: manifest.entry(sweep, n, s.dir) for n, s in steps.items()}
    values, futures = {}, {}  # name -> result (not run now) / future
    todo = []  # to run, in the sweep's order (each after the runs it needs)
    for name, step in steps.items():
        base = {"name": name, "dir": str(step.dir)}
        if step.action == SKIP:  # done before: its earlier record (worker, wall time) stays
            old = (before or {}).get(name, {})
            old = old if old.get("status") == "done" else {"wall_s": _previous_wall(step)}
            values[name] = {**old, **base, "status": "done", "reused": True}
        elif step.action in (KEEP_FAILED, CONFLICT):
            values[name] = base | {"status": "failed", "reason": step.why}
        else:
            todo.append(name)
    for name, v in values.items():
        entries[name].update(v)
    keys, pending = {}, set()

    def submit_ready() -> None:
        """Submit runs whose needs are over while a worker thread is free."""
        while todo and len(pending) < _threads(client):
            name = next((n for n in todo if _over(steps[n].run.needs, values, futures)), None)
            if name is None:
                return
            todo.remove(name)
            needs = [futures.get(n, values.get(n)) for n in steps[name].run.needs]
            key = f"{name}@{uuid.uuid4().hex[:8]}"
            futures[name] = client.submit(
                run_one, task(steps[name], out, threads, arch), *needs, key=key, pure=False
            )
            keys[key] = name
            pending.add(futures[name])
            entries[name]["status"] = "submitted"

    submit_ready()
    dash = _dashboard(client)
    slots = _threads(client)
    manifest.write(out, sweep, entries, workers=slots, dashboard=dash)
    if dash:
        print(f"sweep {sweep.name}: Dask dashboard at {dash}", file=sys.stderr)
    progress = Progress(sweep.name, len(steps), slots)
    while True:
        done = sum(e["status"] == "done" for e in entries.values())
        failed = sum(e["status"] in ("failed", "not run", "interrupted") for e in entries.values())
        running = sum(_processing(client, keys).values())
        progress.show(done, running, failed)
        if not pending:
            break
        try:
            finished, left = wait(pending, timeout=5.0, return_when="FIRST_COMPLETED")
        except TimeoutError:  # none finished in 5 s: refresh the progress line
            continue
        pending.intersection_update(left)
        for fut in finished:
            name = keys[fut.key]
            try:
                result = fut.result()
            except Exception as exc:  # a worker lost or the task itself broken: that run only
                result = {"status": "failed", "reason": f"{type(exc).__name__}: {exc}"}
            entries[name].update(result)
            entries[name].pop("command", None)
            if result.get("status") == "done" and result.get("wall_s"):
                progress.walls.append(result["wall_s"])
            manifest.write(out, sweep, entries, workers=slots, dashboard=dash)
            if result.get("status") != "done":
                print(f"  {name}: {result['status']}: {result.get('reason', '')}", file=sys.stderr)
        submit_ready()
    return entries


def _over(needs: list[str], values: dict, futures: dict) -> bool:
    """Whether every run in `needs` is over: done before, or its future finished."""
    return all(n in values or (n in futures and futures[n].done()) for n in needs)


def _threads(client) -> int:
    """Worker threads the scheduler has now (a cluster may grow or shrink during a sweep)."""
    try:
        workers = client.scheduler_info()["workers"].values()
    except Exception:  # noqa: BLE001 - a lost scheduler shows in the futures, not here
        return 1
    return max(1, sum(w.get("nthreads", 1) for w in workers))


def _processing(client, keys: dict) -> dict:
    """Runs being worked on now, per worker: the scheduler's tasks on it (some may wait in its
    queue) up to its thread count."""
    try:
        proc = client.processing()
        threads = {w: i.get("nthreads", 1) for w, i in client.scheduler_info()["workers"].items()}
    except Exception:  # noqa: BLE001 - a progress line must not stop a sweep
        return {}
    return {w: min(sum(k in keys for k in ks), threads.get(w, 1)) for w, ks in proc.items()}


def _dashboard(client) -> str | None:
    try:
        services = client.scheduler_info().get("services", {})
    except Exception:  # noqa: BLE001
        return None
    return client.dashboard_link if "dashboard" in services else None
