"""Who owns a run directory: the files the solver writes there, and the lock in run.json (pid,
host, heartbeat) that tells a live run from one that stopped without saying so.

Plain Python (no Taichi): the viewer and `--resume` read it too.
"""

from __future__ import annotations

import json
import os
import socket
import time
from pathlib import Path

HEARTBEAT_S = 30.0  # a live run rewrites its lock at least this often (wall seconds)
STALE_S = 600.0  # a lock not refreshed for this long is a run that stopped


def new_lock() -> dict:
    """The lock a run starting now writes into its run.json."""
    return {"pid": os.getpid(), "host": socket.gethostname(), "heartbeat": time.time()}


def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # someone else's process: it exists
        return True
    return True


def is_live(info: dict) -> bool:
    """Whether the run that wrote this run.json is still running: status running, a fresh
    heartbeat and, on this host, its process alive."""
    lock = info.get("lock") or {}
    if info.get("status") != "running" or "pid" not in lock:
        return False
    if time.time() - lock.get("heartbeat", 0.0) > STALE_S:
        return False
    if lock.get("host") == socket.gethostname():
        return _pid_alive(int(lock["pid"])) and int(lock["pid"]) != os.getpid()
    return True


def last_time(run_dir: Path) -> float | None:
    """Simulated time of the run's last checkpoint (None without one)."""
    latest = Path(run_dir) / "checkpoints" / "latest.json"
    try:
        return float(json.loads(latest.read_text())["t"])
    except (OSError, ValueError, KeyError):
        return None


def describe(run_dir: Path, info: dict) -> str:
    """One line on the state of the run in run_dir: complete, live, or where it stopped."""
    status = info.get("status", "unknown")
    lock = info.get("lock") or {}
    if status == "running" and is_live(info):
        return f"running (pid {lock.get('pid')} on {lock.get('host')})"
    t = last_time(run_dir)
    at = f" at t = {t:.6g} s (its last checkpoint)" if t is not None else ""
    if status == "running":
        return f"stopped{at}: its process is gone without a word"
    if status in ("interrupted", "failed"):
        return f"{status}{at}"
    return status


def _solver_csv(path: Path) -> bool:
    """A probe CSV a run wrote: it opens with the units line (or, from runs before units were
    written, with the `time,` header)."""
    try:
        with open(path, encoding="utf-8", errors="replace") as fh:
            first = fh.readline()
    except OSError:
        return False
    return first.startswith("# units:") or first.startswith("time,")


def solver_files(run_dir: Path) -> list[Path]:
    """The files a run writes in its directory (and its temporaries); nothing else there is
    ever deleted."""
    d = Path(run_dir)
    files = [d / "run.json", d / "snapshots.pvd", d / "checkpoints" / "latest.json"]
    files += [f for f in sorted((d / "probes").glob("*.csv")) if _solver_csv(f)]
    files += sorted((d / "snapshots").glob("snap_*.vtu"))
    files += sorted((d / "checkpoints").glob("ckpt_*.npz"))
    files += sorted(d.rglob("*.tmp")) + sorted(d.rglob("*.tmp.npz"))
    return [f for f in files if f.is_file()]


def holds_a_run(run_dir: Path) -> bool:
    return bool(solver_files(run_dir))


def clear(run_dir: Path) -> None:
    """Delete the solver's files (an --overwrite); the user's own files stay."""
    for f in solver_files(run_dir):
        f.unlink()
