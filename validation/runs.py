"""Running cases from the study and report scripts: the one `simulate` command line they share."""

from __future__ import annotations

import argparse
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def report_parser(description: str, resolution: float) -> argparse.ArgumentParser:
    """The options every report script shares: --resolution, --out, --arch, --skip-run."""
    ap = argparse.ArgumentParser(description=description)
    ap.add_argument("--resolution", type=float, default=resolution)
    ap.add_argument("--out", default=str(ROOT / "validation/out"))
    ap.add_argument("--arch", default="cpu")
    ap.add_argument("--skip-run", action="store_true", help="reuse existing run directories")
    return ap


def simulate_cmd(case, out, resolution, *extra, end_time=None, arch=None) -> list[str]:
    """`python -m taichi_sph.simulate` for `case` into `out` at H/dx = resolution, quiet; a
    study reruns into its own run directories (--overwrite)."""
    cmd = [
        sys.executable,
        "-m",
        "taichi_sph.simulate",
        "--overwrite",
        str(case),
        "--out",
        str(out),
        "--resolution",
        str(resolution),
        "--quiet",
    ]
    if end_time is not None:
        cmd += ["--end-time", str(end_time)]
    if arch is not None:
        cmd += ["--arch", str(arch)]
    return cmd + [str(e) for e in extra]


def simulate(case, out, resolution, *extra, end_time=None, arch=None) -> None:
    """Run the case to completion (an error stops the study)."""
    subprocess.run(
        simulate_cmd(case, out, resolution, *extra, end_time=end_time, arch=arch),
        check=True,
        cwd=ROOT,
    )
