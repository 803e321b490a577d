"""What each run of a sweep has to do, from what its run directory already holds: nothing (done
with the same resolved case), continue (interrupted, or a shorter end time), run it, or not
touch it (a failed run without --retry-failed; a directory holding another case or a live run).
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

from taichi_sph.output import run_lock
from taichi_sph.setup.config import ConfigError, case_differences, load_case

from .spec import Run, Sweep, SweepError

SKIP, RESUME, RUN, RERUN, KEEP_FAILED, CONFLICT = (
    "skip",  # done with the same resolved case
    "resume",  # --resume from its last checkpoint
    "run",  # a new run
    "rerun",  # --overwrite: a failed run again (--retry-failed), or one that left no checkpoint
    "failed before",  # failed earlier; --retry-failed runs it again
    "conflict",  # another case, or a live run, in its directory: left alone
)


@dataclass
class Step:
    run: Run
    dir: Path
    action: str
    why: str
    config: dict  # the resolved case (run.json's "config" of the run it makes)


def run_dir(out: Path, run: Run) -> Path:
    return out / "runs" / run.name


def resolved(run: Run, directory: Path) -> dict:
    """The case the run's simulate command resolves (SweepError naming the run on a mistake)."""
    overrides = run.set_args() + [f"output.dir={json.dumps(str(directory))}"]
    try:
        cfg = load_case(run.case, overrides)
    except ConfigError as exc:
        raise SweepError(f"run {run.name}: {exc}") from None
    return {k: v for k, v in cfg.items() if not k.startswith("_")}


def decide(run: Run, directory: Path, retry_failed: bool, before: dict | None = None) -> Step:
    """`before`: the run's entry in the sweep's manifest from an earlier pass (a run that failed
    at its start leaves no run.json)."""
    cfg = resolved(run, directory)
    info_path = directory / "run.json"
    try:
        info = json.loads(info_path.read_text()) if info_path.is_file() else None
    except (OSError, ValueError):
        info = None
    if info is None or not run_lock.holds_a_run(directory):
        if (before or {}).get("status") == "failed":
            if not retry_failed:
                return Step(run, directory, KEEP_FAILED, before.get("reason", "failed"), cfg)
            return Step(run, directory, RERUN, "failed before: --retry-failed", cfg)
        return Step(run, directory, RUN, "new", cfg)
    if run_lock.is_live(info):
        return Step(run, directory, CONFLICT, run_lock.describe(directory, info), cfg)
    diff = case_differences(info.get("config", {}), cfg)
    if diff:
        return Step(
            run,
            directory,
            CONFLICT,
            f"holds a run of another case (differs in {', '.join(diff)}): remove it or give"
            " another --out",
            cfg,
        )
    end = cfg["case"]["end_time"]
    status = info.get("status")
    checkpoint = run_lock.last_time(directory) is not None
    if status == "complete":
        t_end = info.get("summary", {}).get("t_end", 0.0)
        if t_end >= end * (1 - 1e-9):
            return Step(run, directory, SKIP, "done", cfg)
        return Step(run, directory, RESUME, f"done to {t_end:.6g} s; continues to {end} s", cfg)
    if status == "failed":
        if retry_failed:
            return Step(run, directory, RERUN, "failed before: --retry-failed", cfg)
        return Step(run, directory, KEEP_FAILED, info.get("error", "failed").splitlines()[0], cfg)
    state = run_lock.describe(directory, info)
    if checkpoint:
        return Step(run, directory, RESUME, state, cfg)
    return Step(run, directory, RERUN, f"{state}, no checkpoint", cfg)


def plan(
    sweep: Sweep, out: Path, retry_failed: bool = False, before: dict | None = None
) -> dict[str, Step]:
    """A Step per run, in the sweep's order (each after the runs it needs); `before`: the
    manifest's runs from an earlier pass."""
    before = before or {}
    return {
        name: decide(r, run_dir(out, r), retry_failed, before.get(name))
        for name, r in sweep.runs.items()
    }
