"""Render time per frame for a large snapshot: a synthetic 400k-particle flume
(20 m x 0.5 m at dx = 5 mm, hydrostatic pressure with a wave on top) written in the solver's VTK
format, rendered with each backend and view; prints seconds per frame once the renderer is warm.

    python -m benchmarks.render_timing [--particles 400000] [--frames 3]
"""

import argparse
import json
import math
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from taichi_sph.output.writers import write_pvd, write_vtu

ROOT = Path(__file__).resolve().parents[1]


def synthetic_run(path: Path, n_target: int, frames: int) -> float:
    depth, length = 0.5, 20.0
    dx = math.sqrt(depth * length / n_target)
    xs = (np.arange(int(length / dx)) + 0.5) * dx
    ys = (np.arange(int(depth / dx)) + 0.5) * dx
    X, Y = np.meshgrid(xs, ys)
    pos = np.column_stack([X.ravel(), Y.ravel()])
    n = len(pos)
    (path / "snapshots").mkdir(parents=True)
    entries = []
    for k in range(frames):
        eta = 0.05 * np.cos(2.2 * pos[:, 0] - 0.5 * k)
        keep = pos[:, 1] < depth + eta
        p = 1000 * 9.81 * (depth + eta - pos[:, 1])
        f = {
            "pos": pos[keep],
            "vel": np.zeros((keep.sum(), 2)),
            "p": p[keep],
            "rho": np.full(keep.sum(), 1000.0),
            "phase": np.zeros(keep.sum(), int),
            "kind": np.zeros(keep.sum(), int),
            "fs": np.zeros(keep.sum(), int),
            "pid": np.arange(keep.sum()),
        }
        write_vtu(path / "snapshots" / f"snap_{k:05d}.vtu", f, 2)
        entries.append((0.1 * k, f"snapshots/snap_{k:05d}.vtu"))
    write_pvd(path / "snapshots.pvd", entries)
    (path / "run.json").write_text(
        json.dumps({"dx": dx, "config": {"case": {"name": "synthetic"}}})
    )
    return n


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--particles", type=int, default=400_000)
    ap.add_argument("--frames", type=int, default=3)
    args = ap.parse_args(argv)
    from viewer.render import main as render

    with tempfile.TemporaryDirectory() as tmp:
        run = Path(tmp) / "run"
        n = synthetic_run(run, args.particles, args.frames + 1)
        print(f"{n} particles per snapshot")
        for backend, view in (
            ("pyvista", "particles"),
            ("matplotlib", "particles"),
            ("matplotlib", "contour"),
        ):
            out = Path(tmp) / f"{backend}_{view}"
            t0 = time.perf_counter()
            rc = render(
                [
                    str(run),
                    "--backend",
                    backend,
                    "--view",
                    view,
                    "--size",
                    "1600x400",
                    "--range=0,5000",
                    "--out",
                    str(out),
                ]
            )
            wall = time.perf_counter() - t0
            if rc:
                print(f"{backend:10s} {view:9s}: unavailable")
                continue
            print(
                f"{backend:10s} {view:9s}: {wall / (args.frames + 1):.2f} s/frame over"
                f" {args.frames + 1} frames (incl. reading the .vtu)"
            )
    return 0


if __name__ == "__main__":
    sys.exit(main())
