"""The sweep's manifest, sweep.json: every run with its case, overrides, what it starts from,
status, wall time, worker and, for a failure, why. Rewritten atomically (a temporary file
renamed over it) whenever a run finishes, so a reader never sees half a file.
"""

from __future__ import annotations

import json
import os
import time
from pathlib import Path

from .spec import Sweep

NAME = "sweep.json"


def read(out: Path) -> dict:
    """The manifest's runs from an earlier pass ({} without one)."""
    try:
        return json.loads((out / NAME).read_text()).get("runs", {})
    except (OSError, ValueError):
        return {}


def entry(sweep: Sweep, name: str, directory: Path) -> dict:
    r = sweep.runs[name]
    return {
        "case": str(r.case),
        "stage": r.stage,
        "overrides": r.overrides,
        "varied": r.varied,
        "tags": r.tags,
        "start_from": r.start_from,
        "start_at": r.start_at,
        "branch_from": r.branch_from,
        "dir": str(directory),
        "status": "pending",
    }


def write(out: Path, sweep: Sweep, runs: dict, **extra) -> None:
    doc = {
        "sweep": sweep.name,
        "file": str(sweep.file),
        "description": sweep.description,
        "updated": time.strftime("%Y-%m-%dT%H:%M:%S"),
        **extra,
        "runs": runs,
    }
    tmp = out / f".{NAME}.{os.getpid()}.tmp"
    tmp.write_text(json.dumps(doc, indent=1, default=str))
    os.replace(tmp, out / NAME)
