"""The viewer's view of a run directory: the run-directory reader (taichi_sph.output.rundir),
the fields it can draw with their units, and the one-line error handling of its commands."""

from __future__ import annotations

import sys

from taichi_sph.output.rundir import RunDir, RunDirError, read_csv  # noqa: F401

FIELDS = ("pressure", "dynamic_pressure", "velocity", "vorticity", "density", "phase")
UNITS = {
    "pressure": "Pa",
    "dynamic_pressure": "Pa",
    "velocity": "m/s",
    "vorticity": "1/s",
    "density": "kg/m³",
    "phase": "-",
}


# a run directory that cannot be shown as asked (reported as one line, no traceback)
ViewerError = RunDirError


def run_cli(body) -> int:
    """Run a viewer command: 0 when it completes, 2 with one line on a ViewerError."""
    try:
        body()
    except ViewerError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    return 0
