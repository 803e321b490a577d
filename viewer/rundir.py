"""Read a run directory written by taichi_sph: snapshots (.pvd/.vtu), probes (CSV), run.json.

Works on finished and still-running runs; a missing or broken piece raises ViewerError with one
line that says what and where.
"""
from __future__ import annotations

import json
import re
import sys
from pathlib import Path

import numpy as np

FIELDS = ("pressure", "velocity", "vorticity", "density", "phase")
UNITS = {"pressure": "Pa", "velocity": "m/s", "vorticity": "1/s", "density": "kg/m³",
         "phase": "-"}


class ViewerError(RuntimeError):
    """A run directory that cannot be shown as asked (reported as one line, no traceback)."""


def run_cli(body) -> int:
    """Run a viewer command: 0 when it completes, 2 with one line on a ViewerError."""
    try:
        body()
    except ViewerError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    return 0


class RunDir:
    def __init__(self, path: str | Path):
        self.path = Path(path)
        if not self.path.is_dir():
            raise ViewerError(f"{self.path}: no such run directory")
        info = self.path / "run.json"
        try:
            self.info = json.loads(info.read_text()) if info.is_file() else {}
        except json.JSONDecodeError as exc:
            raise ViewerError(f"{info}: not valid JSON ({exc})") from None
        self.name = self.info.get("config", {}).get("case", {}).get("name", self.path.name)
        self.dim = self.info.get("config", {}).get("case", {}).get("dim", 2)

    # ------------------------------------------------------------------ snapshots
    def snapshots(self) -> list[tuple[float, Path]]:
        """(time, file) of every snapshot, from the .pvd index (or the files, if it is missing)."""
        pvd = self.path / "snapshots.pvd"
        out = []
        if pvd.is_file():
            for t, f in re.findall(r'timestep="([^"]+)"[^>]*file="([^"]+)"', pvd.read_text()):
                out.append((float(t), self.path / f))
        else:
            for f in sorted((self.path / "snapshots").glob("*.vtu")):
                out.append((float("nan"), f))
        if not out:
            raise ViewerError(f"{self.path}: no snapshots (no snapshots.pvd and no"
                              " snapshots/*.vtu)")
        return out

    def dx(self) -> float:
        if "dx" in self.info:
            return float(self.info["dx"])
        raise ViewerError(f"{self.path / 'run.json'}: missing, cannot tell the particle spacing")

    def read(self, path: Path) -> dict:
        """Particles of one snapshot: points (n, 2) and the point fields. A 3D run is shown as
        its side view: the particle layer nearest the middle of the water's span, in (x, z)."""
        import meshio

        if not path.is_file():
            raise ViewerError(f"{path}: snapshot file missing")
        try:
            m = meshio.read(path)
        except (Exception, SystemExit) as exc:  # meshio even exits on some broken files
            raise ViewerError(f"{path}: cannot read snapshot ({type(exc).__name__}"
                              f"{': ' + str(exc) if str(exc) else ''})") from None
        data = {k: np.asarray(v) for k, v in m.point_data.items()}
        for need in ("kind",):
            if need not in data:
                raise ViewerError(f"{path}: field {need!r} missing")
        pts = np.asarray(m.points)
        if self.dim == 3:
            keep = mid_span_layer(pts, data["kind"], self.dx())
            data = {k: v[keep] for k, v in data.items()}
            pts = pts[keep][:, [0, 2]]
            if "velocity" in data:
                data["velocity"] = data["velocity"][:, [0, 2]]
        data["points"] = pts[:, :2]
        return data

    # ------------------------------------------------------------------ probes
    def probe_files(self) -> dict[str, Path]:
        return {p.stem: p for p in sorted((self.path / "probes").glob("*.csv"))}

    def probes(self, family: str) -> dict[str, np.ndarray]:
        path = self.path / "probes" / f"{family}.csv"
        if not path.is_file():
            raise ViewerError(f"{path}: no such probe file")
        return read_csv(path)


def mid_span_layer(points: np.ndarray, kind: np.ndarray, dx: float) -> np.ndarray:
    """Mask of the particles (fluid and walls) less than dx/2 along y from the fluid particle
    nearest the middle of the fluid's extent along y: one particle layer, a 2D side view."""
    y = points[:, 1]
    fy = y[kind == 0] if np.any(kind == 0) else y
    mid = 0.5 * (fy.min() + fy.max())
    layer = fy[np.argmin(np.abs(fy - mid))]
    return np.abs(y - layer) < 0.5 * dx


def read_csv(path: Path) -> dict[str, np.ndarray]:
    """A CSV with '#' comment lines and a header row, as float columns (bad rows are skipped:
    the last line of a running run may be half written)."""
    lines = [ln for ln in Path(path).read_text().splitlines() if ln.strip() and not ln.startswith("#")]
    if not lines:
        raise ViewerError(f"{path}: empty")
    head = [c.strip() for c in lines[0].split(",")]
    rows = []
    for ln in lines[1:]:
        cells = ln.split(",")
        if len(cells) != len(head):
            continue
        try:
            rows.append([float(c) for c in cells])
        except ValueError:
            continue
    arr = np.asarray(rows, float).reshape(-1, len(head))
    return {h: arr[:, k] for k, h in enumerate(head)}
