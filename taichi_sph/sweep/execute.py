"""One run of a sweep on a worker: `python -m taichi_sph.simulate` in its own process (one
Taichi initialisation per run), its output in the sweep's logs/. Never raises: the result says
done or failed, with the exit code and the log's last line.

Plain Python (no Dask, no Taichi): a Dask worker calls `run_one` with the task the driver built
and the results of the runs it starts from; paths are absolute, so a worker on another machine
needs the same file system and the project installed.
"""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

# the simulations this process is running: a signal to the sweep alone reaches them through
# stop_all (a Ctrl-C reaches them through the terminal's process group anyway)
_live: set[subprocess.Popen] = set()
_live_lock = threading.Lock()


def command(task: dict, needs: dict) -> list[str]:
    """The simulate command of a task ({name, case, dir, set, action, start_from, start_at,
    branch_from, threads, arch}); `needs`: name -> run directory of the runs it starts from."""
    cmd = [sys.executable, "-m", "taichi_sph.simulate", task["case"], "--out", task["dir"]]
    cmd += ["--quiet"]
    for kv in task["set"]:
        cmd += ["--set", kv]
    if task.get("threads"):
        cmd += ["--set", f"runtime.threads={task['threads']}"]
    if task.get("arch"):
        cmd += ["--arch", task["arch"]]
    if task["action"] == "resume":
        return cmd + ["--resume"]
    if task["action"] == "rerun":
        cmd += ["--overwrite"]
    if task.get("start_from"):
        cmd += ["--start-from", needs[task["start_from"]], "--start-at", repr(task["start_at"])]
    if task.get("branch_from"):
        cmd += ["--branch-from", needs[task["branch_from"]]]
    return cmd


def last_line(log: Path) -> str:
    try:
        lines = [ln.strip() for ln in log.read_text(errors="replace").splitlines() if ln.strip()]
    except OSError:
        return ""
    return lines[-1] if lines else ""


def _worker_name() -> str:
    try:
        from distributed import get_worker

        w = get_worker()
        return str(w.name if w.name is not None else w.address)
    except (ImportError, ValueError):
        return socket.gethostname()


def run_one(task: dict, *needed: dict) -> dict:
    """Run one task after the runs it needs (their results); the result for the manifest."""
    result = {"name": task["name"], "dir": task["dir"], "worker": _worker_name()}
    blocked = [n for n in needed if n.get("status") != "done"]
    if blocked:
        first = blocked[0]
        return result | {
            "status": "not run",
            "reason": f"needs {first['name']}, which is {first.get('status')}",
        }
    log = Path(task["log"])
    log.parent.mkdir(parents=True, exist_ok=True)
    cmd = command(task, {n["name"]: n["dir"] for n in needed})
    t0, started = time.perf_counter(), time.strftime("%Y-%m-%dT%H:%M:%S")
    env = dict(os.environ)
    with open(log, "a", encoding="utf-8") as fh:
        fh.write(f"# {started} on {result['worker']}: {' '.join(cmd)}\n")
        fh.flush()
        proc = subprocess.Popen(cmd, stdout=fh, stderr=subprocess.STDOUT, env=env)
        with _live_lock:
            _live.add(proc)
        try:
            rc = proc.wait()
        finally:
            with _live_lock:
                _live.discard(proc)
    result.update(
        started=started,
        wall_s=round(time.perf_counter() - t0, 2),
        exit_code=rc,
        command=cmd,
    )
    if rc == 0:
        return result | {"status": "done"}
    why = last_line(log)
    if rc in (130, 143):  # stopped by a signal with a checkpoint: the next pass resumes it
        return result | {"status": "interrupted", "reason": f"exit {rc}: {why}"}
    if rc < 0:
        why = f"killed by {signal.Signals(-rc).name}" + (f" ({why})" if why else "")
    return result | {"status": "failed", "reason": f"exit {rc}: {why}"}


def stop_all(signum: int, timeout: float = 300.0) -> int:
    """Send `signum` to every simulation this process runs, so each stops at its next step with
    a checkpoint, and wait up to `timeout` s for them; the number still running after it."""
    with _live_lock:
        procs = list(_live)
    for p in procs:
        try:
            p.send_signal(signum)
        except ProcessLookupError:
            pass
    deadline = time.monotonic() + timeout
    for p in procs:
        try:
            p.wait(timeout=max(0.0, deadline - time.monotonic()))
        except subprocess.TimeoutExpired:
            pass
    return sum(p.poll() is None for p in procs)
