"""python -m taichi_sph.sweep SWEEP.yaml [--scheduler tcp://HOST:8786] [--workers N]
[--threads-per-run K] [--out DIR] [--dry-run] [--retry-failed] [--arch ARCH] [--set KEY=VALUE]
[--only GLOB]

Exit codes: 0 every run done, 1 some run failed (the manifest and the summary say which and
why), 2 a mistake in the sweep file or the command (one line).
"""

from __future__ import annotations

import argparse
import os
import signal
import sys
import time
from pathlib import Path

from . import execute, manifest
from .plan import CONFLICT, KEEP_FAILED, SKIP, plan
from .spec import SweepError, load


def parse_args(argv=None):
    ap = argparse.ArgumentParser(
        prog="python -m taichi_sph.sweep",
        description="Run a parameter study (a sweep file) on Dask: local by default, a "
        "cluster by --scheduler.",
    )
    ap.add_argument("sweep", help="sweep file (YAML; see docs/sweeps.md)")
    ap.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="a running Dask scheduler, e.g. tcp://HOST:8786 (default: a LocalCluster here)",
    )
    ap.add_argument(
        "--workers",
        type=int,
        help="LocalCluster: runs at a time (default: CPU cores / --threads-per-run)",
    )
    ap.add_argument(
        "--threads-per-run", type=int, default=1, metavar="K", help="CPU threads of each run"
    )
    ap.add_argument("--out", help="sweep directory (default runs/sweeps/<sweep name>)")
    ap.add_argument("--dry-run", action="store_true", help="say what each run would do; run none")
    ap.add_argument(
        "--retry-failed", action="store_true", help="run failed runs again (from scratch)"
    )
    ap.add_argument("--arch", help="Taichi backend of every run (simulate --arch)")
    ap.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="add to the sweep's set (every run and stage), e.g. resolution.h_over_dx=50",
    )
    ap.add_argument(
        "--only",
        action="append",
        default=[],
        metavar="GLOB",
        help="run only the runs whose names match (and the stages they need), e.g. 'h065__*'",
    )
    return ap.parse_args(argv)


def _client(args):
    try:
        from distributed import Client, LocalCluster
    except ImportError:
        raise SweepError(
            "the sweep needs dask[distributed]: pip install -e .[sweep] (or .[dev])"
        ) from None
    import logging

    logging.getLogger("distributed").setLevel(logging.WARNING)
    if args.scheduler:
        try:
            return Client(args.scheduler, timeout="20s"), None
        except (OSError, TimeoutError) as exc:
            raise SweepError(f"--scheduler {args.scheduler}: cannot connect ({exc})") from None
    workers = args.workers or max(1, (os.cpu_count() or 1) // max(1, args.threads_per_run))
    cluster = LocalCluster(
        n_workers=workers, threads_per_worker=1, processes=False, dashboard_address=":0"
    )
    return Client(cluster), cluster


class _Terminated(KeyboardInterrupt):
    """SIGTERM to the sweep: stop as Ctrl-C does."""

    signum = signal.SIGTERM


def _raise_terminated(signum, frame):
    raise _Terminated


def _interrupted(signum: int, name: str, out: Path, scheduler: str | None) -> int:
    """Stop the sweep's local runs at a checkpoint (a signal sent to the sweep alone has not
    reached them: pass it on) and say how to resume; the exit code 128 + signum."""
    if scheduler:
        print(
            f"sweep {name}: interrupted; its runs on the workers of {scheduler} go on until"
            " those workers stop",
            file=sys.stderr,
        )
    else:
        print(f"sweep {name}: interrupted; its runs stop at a checkpoint", file=sys.stderr)
    try:
        left = execute.stop_all(signum)
    except KeyboardInterrupt:  # a second Ctrl-C: stop waiting
        left = 0
    still = f"; {left} runs did not stop in time" if left else ""
    print(
        f"sweep {name}: the same command resumes it ({out / 'sweep.json'}){still}", file=sys.stderr
    )
    return 128 + signum


def main(argv=None) -> int:
    args = parse_args(argv)
    try:
        if args.threads_per_run < 1 or (args.workers is not None and args.workers < 1):
            raise SweepError("--workers and --threads-per-run: at least 1")
        sweep = load(args.sweep, args.set)
        sweep.only(args.only)
        out = Path(args.out or f"runs/sweeps/{sweep.name}").resolve()
        before = manifest.read(out)
        steps = plan(sweep, out, args.retry_failed, before)
        if args.dry_run:
            for name, s in steps.items():
                print(f"{s.action:13s} {name}  ({s.why})")
            return 0
        out.mkdir(parents=True, exist_ok=True)
        client, cluster = _client(args)
    except SweepError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    from . import driver, report

    t0 = time.perf_counter()
    todo = sum(s.action not in (SKIP, KEEP_FAILED, CONFLICT) for s in steps.values())
    print(f"sweep {sweep.name}: {len(steps)} runs ({todo} to run) -> {out}", file=sys.stderr)
    try:
        old_term = signal.signal(signal.SIGTERM, _raise_terminated)
    except ValueError:  # not the main thread: leave the signals alone
        old_term = None
    try:
        entries = driver.run(sweep, steps, out, client, args.threads_per_run, args.arch, before)
    except KeyboardInterrupt as exc:
        return _interrupted(getattr(exc, "signum", signal.SIGINT), sweep.name, out, args.scheduler)
    finally:
        if old_term is not None:
            signal.signal(signal.SIGTERM, old_term)
        client.close()
        if cluster is not None:
            cluster.close()
    table = report.rows(sweep, entries)
    md = report.write_table(sweep, table, out)
    report.plots(sweep, table, entries, out)
    manifest.write(out, sweep, entries, wall_s=round(time.perf_counter() - t0, 1))
    bad = {n: e for n, e in entries.items() if e["status"] != "done"}
    done = len(entries) - len(bad)
    print(
        f"sweep {sweep.name}: {done}/{len(entries)} done, {len(bad)} not"
        + "".join(f"; {n}: {e['status']} ({e.get('reason', '')})" for n, e in bad.items())
        + f"; {time.perf_counter() - t0:.0f} s; table {md}",
        file=sys.stderr,
    )
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
