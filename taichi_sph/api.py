"""The Python entry point: run a case and get its run directory back.

    import taichi_sph
    run = taichi_sph.run("configs/dambreak_buchner.yaml", out="runs/db40",
                         resolution=40, scheme__tic=False)
    p = run.probes("pressure")          # {column: array}, p.units {column: unit}
    for t, path in run.snapshots():     # (time [s], .vtu file)
        ...

Keyword overrides are case keys with `__` for the dots (`scheme__tic=False` is
`--set scheme.tic=false`); `resolution`, `end_time` and `arch` are the command line's options.
"""

from __future__ import annotations

import json
from pathlib import Path

from taichi_sph.output.rundir import RunDir


class RunError(RuntimeError):
    """The run did not complete: a mistake in the case (exit 2) or an unphysical state (3)."""


def run(
    case_path: str | Path,
    out: str | Path | None = None,
    *,
    resolution: float | None = None,
    end_time: float | None = None,
    arch: str | None = None,
    quiet: bool = True,
    **overrides,
) -> RunDir:
    """Run a case as `python -m taichi_sph.simulate` does; the finished run's RunDir."""
    from taichi_sph.simulate import main

    argv = [str(case_path)]
    if out is not None:
        argv += ["--out", str(out)]
    for flag, value in (("--resolution", resolution), ("--end-time", end_time), ("--arch", arch)):
        if value is not None:
            argv += [flag, str(value)]
    for key, value in overrides.items():
        argv += ["--set", f"{key.replace('__', '.')}={json.dumps(value)}"]
    if quiet:
        argv.append("--quiet")
    rc = main(argv)
    if rc != 0:
        raise RunError(f"{case_path}: the run stopped with exit code {rc} (see the message above)")
    if out is None:
        from taichi_sph.setup.config import load_case

        cfg = load_case(case_path)
        out = cfg["output"]["dir"] or f"runs/{cfg['case']['name']}"
    return RunDir(out)
