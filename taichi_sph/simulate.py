"""Command line: python -m taichi_sph.simulate CASE.yaml [options].

Exit codes: 0 done, 2 a mistake in the case or the command (one line, no traceback),
3 the simulation became unphysical (message says when, where, which quantity), 4 the run
directory could not be written (disk full, not writable), 130 / 143 stopped by SIGINT / SIGTERM
at a step boundary with a checkpoint to --resume from.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import signal
import sys
import time
from pathlib import Path

from taichi_sph._version import __version__
from taichi_sph.output import run_lock
from taichi_sph.runner.runtime import ARCHS
from taichi_sph.setup.config import ConfigError, case_differences, load_case, with_new_defaults

ARCH_ENV = "TAICHI_SPH_ARCH"  # backend of every run that does not pass --arch (e.g. the tests)


def parse_args(argv=None):
    ap = argparse.ArgumentParser(
        prog="python -m taichi_sph.simulate", description="Run a delta+ SPH case."
    )
    ap.add_argument("case", help="YAML case file (see docs/config.md)")
    ap.add_argument("--out", help="run directory (default: output.dir or runs/<case.name>)")
    ap.add_argument(
        "--arch",
        choices=ARCHS,
        help=f"Taichi backend (default: ${ARCH_ENV} if set, else runtime.arch, cpu)",
    )
    ap.add_argument(
        "--resolution",
        type=float,
        metavar="H_OVER_DX",
        help="particles per reference depth (resolution.h_over_dx)",
    )
    ap.add_argument("--end-time", type=float, metavar="T", help="simulated end time [s]")
    ap.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="override a case key, e.g. --set scheme.tic=false (repeatable)",
    )
    ap.add_argument("--resume", action="store_true", help="continue from the last checkpoint")
    ap.add_argument(
        "--branch-from",
        metavar="RUN_DIR",
        help="start from the latest checkpoint of another run of the same case "
        "(only scheme, output, runtime and case.end_time may differ), e.g. "
        "TIC off from shortly before the impact",
    )
    ap.add_argument(
        "--start-from",
        metavar="RUN_DIR",
        help="warm start: take the water of another run (same fluid, paddle and "
        "resolution; this case may add walls, e.g. a flume run for a deck case) "
        "from its snapshot nearest to --start-at",
    )
    ap.add_argument(
        "--start-at",
        type=float,
        metavar="T",
        help="time [s] of the precursor state for --start-from",
    )
    ap.add_argument(
        "--overwrite",
        action="store_true",
        help="replace the run in --out (only the files a run writes are deleted)",
    )
    ap.add_argument("--quiet", action="store_true", help="no progress line")
    ap.add_argument(
        "--live",
        action="store_true",
        help="live particle view (Taichi GGUI: needs a display and Vulkan)",
    )
    ap.add_argument(
        "--live-window",
        metavar="X0,X1,Y0,Y1",
        help="the part of the domain the live view shows [m] (default: the walls and water)",
    )
    return ap.parse_args(argv)


def resolved_config(args) -> dict:
    overrides = list(args.set)
    if args.resolution is not None:
        overrides.append(f"resolution.h_over_dx={args.resolution!r}")
    if args.end_time is not None:
        overrides.append(f"case.end_time={args.end_time!r}")
    arch = args.arch or os.environ.get(ARCH_ENV) or None
    if arch is not None:
        if arch not in ARCHS:
            raise ConfigError(f"{ARCH_ENV} = {arch!r}: must be one of {', '.join(ARCHS)}")
        overrides.append(f"runtime.arch={arch}")
    if args.out is not None:
        overrides.append(f"output.dir={json.dumps(args.out)}")
    return load_case(args.case, overrides)


# what a branch may change: not the particles (air is seeded later, at air.start_time)
BRANCH_FREE = ("scheme", "output", "runtime", "air")


def _changed_keys(old: dict, new: dict, prefix: str = "") -> dict:
    """Dotted keys whose values differ: {key: [old, new]}."""
    out = {}
    for k in sorted(set(old) | set(new)):
        a, b = old.get(k), new.get(k)
        if isinstance(a, dict) and isinstance(b, dict):
            out.update(_changed_keys(a, b, f"{prefix}{k}."))
        elif a != b:
            out[f"{prefix}{k}"] = [a, b]
    return out


def _versions() -> dict:
    import meshio
    import numpy
    import taichi

    return {
        "taichi_sph": __version__,
        "taichi": ".".join(map(str, taichi.__version__)),
        "numpy": numpy.__version__,
        "meshio": meshio.__version__,
        "python": platform.python_version(),
        "platform": platform.platform(),
    }


def _live_window(text: str | None):
    if text is None:
        return None
    try:
        box = [float(v) for v in text.split(",")]
    except ValueError:
        box = []
    if len(box) != 4 or box[1] <= box[0] or box[3] <= box[2]:
        raise ConfigError(f"--live-window {text!r}: expected X0,X1,Y0,Y1 with X0 < X1, Y0 < Y1")
    return box


def _build_case(cfg: dict, args):
    """The case, with the precursor's water when warm-started: (case, started or None)."""
    from taichi_sph.setup import case as case_mod

    case = case_mod.build(cfg)
    if (args.start_from is None) != (args.start_at is None):
        raise ConfigError("--start-from and --start-at go together")
    if args.start_from is None:
        return case, None
    if args.resume or args.branch_from:
        raise ConfigError(
            "--start-from excludes --resume and --branch-from (a resumed "
            "warm-started run continues from its own checkpoint)"
        )
    from taichi_sph.setup.warm_start import warm_start

    return case, warm_start(case, cfg, Path(args.start_from), args.start_at)


def _check_branch(args, run_dir: Path, public_cfg: dict) -> dict | None:
    """What a --branch-from run records under branched_from (None without it)."""
    if not args.branch_from:
        return None
    if args.resume:
        raise ConfigError("--branch-from and --resume exclude each other")
    parent = Path(args.branch_from)
    parent_json = parent / "run.json"
    if not parent_json.exists() or not (parent / "checkpoints/latest.json").exists():
        raise ConfigError(
            f"--branch-from: {parent} holds no run with a checkpoint "
            f"(run.json and checkpoints/latest.json)"
        )
    if parent.resolve() == run_dir.resolve():
        raise ConfigError("--branch-from: the new run needs its own --out directory")
    parent_info = json.loads(parent_json.read_text())
    parent_cfg = with_new_defaults(parent_info["config"])
    diff = case_differences(parent_cfg, public_cfg, BRANCH_FREE)
    if diff:
        raise ConfigError(
            f"--branch-from: the case differs from {parent_json} in: "
            f"{', '.join(diff)} (only {', '.join(BRANCH_FREE)} and case.end_time "
            f"may change)"
        )
    changed = _changed_keys(
        {k: parent_cfg[k] for k in BRANCH_FREE}, {k: public_cfg[k] for k in BRANCH_FREE}
    )
    changed.pop("output.dir", None)
    # a branch of a warm-started run records the same start
    return {"run": str(parent), "changed": changed, "started_from": parent_info.get("started_from")}


def _check_resume(args, run_json: Path, public_cfg: dict) -> None:
    if not args.resume:
        return
    if not run_json.exists():
        raise ConfigError(f"--resume: {run_json} does not exist")
    if not (run_json.parent / "checkpoints" / "latest.json").exists():
        raise ConfigError(
            f"--resume: {run_json.parent} has no checkpoint to continue from"
            " (checkpoints/latest.json)"
        )
    diff = case_differences(json.loads(run_json.read_text())["config"], public_cfg)
    if diff:
        raise ConfigError(
            f"--resume: the case differs from the run's run.json in: "
            f"{', '.join(diff)} (only case.end_time, runtime.arch, runtime.threads and "
            f"runtime.escaped may change)"
        )


def _check_run_dir(args, run_dir: Path) -> None:
    """A run never writes into a directory that another run is using, and replaces an old
    run only with --overwrite (--resume continues it)."""
    if run_dir.exists() and not run_dir.is_dir():
        raise ConfigError(f"--out {run_dir}: is a file, not a directory")
    info_path = run_dir / "run.json"
    try:
        info = json.loads(info_path.read_text()) if info_path.is_file() else {}
    except (OSError, ValueError):
        info = {}
    if run_lock.is_live(info):
        raise ConfigError(
            f"--out {run_dir}: another run is writing there ({run_lock.describe(run_dir, info)})"
        )
    if args.resume or not run_lock.holds_a_run(run_dir):
        return
    if not args.overwrite:
        state = run_lock.describe(run_dir, info) if info else "files of a run"
        raise ConfigError(
            f"--out {run_dir}: holds a run ({state}); --resume continues it, --overwrite"
            " replaces it, or give another --out"
        )


def _start_backend(cfg: dict) -> dict:
    from taichi_sph.runner import runtime

    try:
        return runtime.init(
            cfg["runtime"]["arch"], cfg["runtime"]["precision"], cfg["runtime"]["threads"]
        )
    except runtime.BackendError as exc:
        raise ConfigError(str(exc)) from None


def _run_record(args, cfg: dict, public_cfg: dict, case, info: dict, run_json: Path) -> dict:
    """run.json of a run that starts now (a resumed run keeps its earlier parts' records)."""
    record = {
        "status": "running",
        "config": public_cfg,
        "case_file": cfg["_source"],
        "versions": _versions(),
        "backend": info,
        "particles": case.counts,
        "dx": case.dx,
        "h": case.h,
        "c0": case.phases[0].c0,
        "u_ref": case.u_ref,
        "started": time.strftime("%Y-%m-%dT%H:%M:%S"),
    }
    if args.resume and run_json.exists():
        old = json.loads(run_json.read_text())
        # a part killed before it finished left no summary: keep the last finished part's
        record["previous"] = old.get("summary") or old.get("previous")
        record["branched_from"] = old.get("branched_from")
        record["started_from"] = old.get("started_from")
    return record


def _announce(cfg: dict, case, info: dict, started, branch, meta) -> None:
    print(
        f"taichi_sph {__version__}: {cfg['case']['name']} on {info['arch']}, "
        f"{info['precision']} fields, {case.runtime['positions']} positions; "
        f"{case.counts['fluid']} fluid + "
        f"{case.counts['ghost']} ghost particles, dx = {case.dx:.5g} m, "
        f"c0 = {case.phases[0].c0:.4g} m/s",
        file=sys.stderr,
    )
    air = case.air
    if air is not None:
        where = "window" if air.window else "domain"
        print(
            f"air ({where} {[round(float(v), 4) for v in air.lo]} -"
            f" {[round(float(v), 4) for v in air.hi]},"
            f" up to {air.capacity} particles, c0 = {case.phases[1].c0:.4g} m/s) from"
            f" t = {air.start_time:g} s",
            file=sys.stderr,
        )
    if started is not None:
        print(
            f"warm start from {started['run']}/snapshots/{started['snapshot']} at "
            f"t = {started['t']:.6g} s",
            file=sys.stderr,
        )
    if branch is not None:
        print(
            f"branch of {branch['run']} at t = {meta['t']:.6g} s; changed: "
            + (
                ", ".join(f"{k} {v[0]} -> {v[1]}" for k, v in branch["changed"].items())
                or "nothing"
            ),
            file=sys.stderr,
        )


class _StopRequest:
    """SIGINT/SIGTERM ask the run to stop at the next step boundary (no KeyboardInterrupt from
    inside a kernel)."""

    CODES = {signal.SIGINT: 130, signal.SIGTERM: 143}

    def __init__(self):
        self.signum = None
        self._old = {}

    def __call__(self, signum, frame):
        self.signum = signum

    def __bool__(self):
        return self.signum is not None

    def __enter__(self):
        for sig in self.CODES:
            try:
                self._old[sig] = signal.signal(sig, self)
            except ValueError:  # not the main thread: leave the signals alone
                pass
        return self

    def __exit__(self, *exc):
        for sig, old in self._old.items():
            signal.signal(sig, old)


def _write_record(run_json: Path, record: dict) -> None:
    from taichi_sph.output import writers as output

    output.write_json(run_json, record)


def _summarised(summary: dict, setup_s: float, t0: float) -> dict:
    """The part's figures for run.json: stepping, set-up and total wall time, steps, speed."""
    summary.update(setup_s=setup_s, total_wall_s=time.perf_counter() - t0)
    # the whole run over its --resume parts: checkpoints carry the stepping time before them,
    # so a part killed after its last checkpoint counts up to that checkpoint
    summary["run_wall_s"] = summary.pop("run_stepping_wall_s") + setup_s
    return summary


def _finish(run_dir: Path, record: dict, summary: dict, setup_s: float, t0: float) -> int:
    record.update(status="complete", summary=_summarised(summary, setup_s, t0))
    _write_record(run_dir / "run.json", record)
    print(
        f"done: t = {summary['t_end']:.4g} s in {summary['steps']} steps, "
        f"{summary['wall_s']:.1f} s wall ({summary['setup_s']:.1f} s set-up), "
        f"{summary['particle_steps_per_s']:.3g} particle-steps/s -> {run_dir}",
        file=sys.stderr,
    )
    return 0


def _stopped(run_dir: Path, record: dict, status: str, message: str, code: int) -> int:
    """Record how the run ended (when run.json can still be written) and say it in one line."""
    record.update(status=status, error=message)
    for tmp in list(run_dir.rglob("*.tmp")) + list(run_dir.rglob("*.tmp.npz")):
        tmp.unlink(missing_ok=True)  # first: a full disk gets its space back
    try:
        _write_record(run_dir / "run.json", record)
    except OSError:  # no room for a second copy: rewrite the file in place
        try:
            (run_dir / "run.json").write_text(json.dumps(record, indent=2, default=str))
        except OSError:
            pass
    print(f"{'error: ' if code in (3, 4) else ''}{message}", file=sys.stderr)
    return code


def _execute(args, case, run_dir: Path, info: dict, record: dict, started, resume: bool) -> int:
    """Build the simulation, run it, keep run.json current; the exit code."""
    from taichi_sph.runner.simulation import Simulation, SimulationError

    run_json = run_dir / "run.json"
    record["lock"] = run_lock.new_lock()
    t0 = time.perf_counter()

    def heartbeat(t: float) -> None:
        record["lock"].update(heartbeat=time.time(), t=t)
        _write_record(run_json, record)

    with _StopRequest() as stop:
        try:
            sim = Simulation(
                case,
                run_dir,
                info,
                resume=resume,
                quiet=args.quiet,
                live=args.live,
                start_time=started["t"] if started else 0.0,
                live_window=_live_window(args.live_window),
            )
            record.update(
                dt=sim.solver.dt, resumed_from=sim.resumed_from, probe_units=sim.probe_units()
            )
            setup_s = time.perf_counter() - t0
            _write_record(run_json, record)
            if sim.resumed_from:
                print(f"resumed from t = {sim.resumed_from['t']:.6g} s", file=sys.stderr)
            print(f"set-up and compile {setup_s:.1f} s", file=sys.stderr)
            summary = sim.run(stop=stop, heartbeat=heartbeat)
        except SimulationError as exc:
            snaps = run_dir / "snapshots"
            return _stopped(
                run_dir, record, "failed", f"{exc}\n(the last good snapshot is in {snaps})", 3
            )
        except OSError as exc:
            return _stopped(
                run_dir,
                record,
                "failed",
                f"writing the run directory {run_dir} failed: {exc.strerror or exc}"
                f" ({exc.filename or run_dir})",
                4,
            )
    if stop:
        name = signal.Signals(stop.signum).name
        # a run stopped on purpose (a time slot, Ctrl-C) keeps its figures: how far, how fast
        record["summary"] = _summarised(summary, setup_s, t0)
        return _stopped(
            run_dir,
            record,
            "interrupted",
            f"{name}: stopped at t = {summary['t_end']:.6g} s with a checkpoint;"
            f" --resume continues from there",
            _StopRequest.CODES[stop.signum],
        )
    return _finish(run_dir, record, summary, setup_s, t0)


def main(argv=None) -> int:
    args = parse_args(argv)
    try:
        cfg = resolved_config(args)
        case, started = _build_case(cfg, args)
        run_dir = Path(cfg["output"]["dir"] or f"runs/{cfg['case']['name']}")
        public_cfg = {k: v for k, v in cfg.items() if not k.startswith("_")}
        branch = _check_branch(args, run_dir, public_cfg)
        _check_resume(args, run_dir / "run.json", public_cfg)
        _check_run_dir(args, run_dir)
        _live_window(args.live_window)
        info = _start_backend(cfg)
    except ConfigError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    from taichi_sph.output import writers as output

    try:
        run_dir.mkdir(parents=True, exist_ok=True)
        if args.resume:
            old = json.loads((run_dir / "run.json").read_text())
            print(f"{run_dir}: {run_lock.describe(run_dir, old)}", file=sys.stderr)
        record = _run_record(args, cfg, public_cfg, case, info, run_dir / "run.json")
        if started is not None:
            record["started_from"] = started
        meta = None
        if branch is not None:
            meta = output.branch_run(Path(args.branch_from), run_dir)
            branch.update(t=meta["t"], steps=meta["steps"])
            record["started_from"] = branch.pop("started_from")
            record["branched_from"] = branch
    except OSError as exc:
        print(
            f"error: --out {run_dir}: cannot write there ({exc.strerror or exc})", file=sys.stderr
        )
        return 4
    _announce(cfg, case, info, started, branch, meta)
    return _execute(
        args, case, run_dir, info, record, started, resume=args.resume or branch is not None
    )


if __name__ == "__main__":
    sys.exit(main())
