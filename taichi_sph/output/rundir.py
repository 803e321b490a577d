"""Read a run directory (run.json, probes/<family>.csv with their units, snapshots): the one
reader the viewer, the validation scripts and `taichi_sph.run` share.

Works on finished and still-running runs; a missing or broken piece raises RunDirError with one
line that says what and where. Plain numpy/meshio: importing it starts no Taichi.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np

UNITS_PREFIX = "# units:"  # the first line of every probe CSV: one unit per column


class RunDirError(RuntimeError):
    """A run directory that cannot be read as asked (reported as one line, no traceback)."""


class ProbeTable(dict):
    """{column: array} of one probe CSV, with `units` {column: unit} (empty for files that carry
    no units line)."""

    def __init__(self, columns: dict, units: dict):
        super().__init__(columns)
        self.units = units


class RunDir:
    def __init__(self, path: str | Path):
        self.path = Path(path)
        if not self.path.is_dir():
            raise RunDirError(f"{self.path}: no such run directory")
        info = self.path / "run.json"
        try:
            self.info = json.loads(info.read_text()) if info.is_file() else {}
        except json.JSONDecodeError as exc:
            raise RunDirError(f"{info}: not valid JSON ({exc})") from None
        self.name = self.info.get("config", {}).get("case", {}).get("name", self.path.name)
        self.dim = self.info.get("config", {}).get("case", {}).get("dim", 2)

    def state(self) -> str:
        """One line: complete, running (pid, host), interrupted or failed at t, or stopped at t
        without a word (a stale 'running')."""
        from taichi_sph.output import run_lock

        return run_lock.describe(self.path, self.info)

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
            raise RunDirError(
                f"{self.path}: no snapshots (no snapshots.pvd and no snapshots/*.vtu)"
            )
        return out

    def dx(self) -> float:
        if "dx" in self.info:
            return float(self.info["dx"])
        raise RunDirError(f"{self.path / 'run.json'}: missing, cannot tell the particle spacing")

    def read(self, path: Path) -> dict:
        """Particles of one snapshot: points (n, 2) and the point fields. A 3D run is shown as
        its side view: the particle layer nearest the middle of the water's span, in (x, z)."""
        import meshio

        if not path.is_file():
            raise RunDirError(f"{path}: snapshot file missing")
        try:
            m = meshio.read(path)
        except (Exception, SystemExit) as exc:  # meshio even exits on some broken files
            raise RunDirError(
                f"{path}: cannot read snapshot ({type(exc).__name__}"
                f"{': ' + str(exc) if str(exc) else ''})"
            ) from None
        data = {k: np.asarray(v) for k, v in m.point_data.items()}
        for need in ("kind",):
            if need not in data:
                raise RunDirError(f"{path}: field {need!r} missing")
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

    def probes(self, family: str) -> ProbeTable:
        """probes/<family>.csv as {column: array} with `.units` {column: unit}."""
        path = self.path / "probes" / f"{family}.csv"
        if not path.is_file():
            raise RunDirError(f"{path}: no such probe file")
        return read_csv(path)


def mid_span_layer(points: np.ndarray, kind: np.ndarray, dx: float) -> np.ndarray:
    """Mask of the particles (fluid and walls) less than dx/2 along y from the fluid particle
    nearest the middle of the fluid's extent along y: one particle layer, a 2D side view."""
    y = points[:, 1]
    fy = y[kind == 0] if np.any(kind == 0) else y
    mid = 0.5 * (fy.min() + fy.max())
    layer = fy[np.argmin(np.abs(fy - mid))]
    return np.abs(y - layer) < 0.5 * dx


def run_wall_s(summary: dict):
    """A run's wall time from run.json's summary: all its finished --resume parts."""
    return summary.get("run_wall_s", summary.get("total_wall_s"))  # older runs: the last part


def moving_average(t, y, window: float):
    """Moving average over `window` seconds of a probe column (a transducer's finite response);
    0 = raw."""
    if window <= 0 or len(t) < 3:
        return y
    n = max(1, int(round(window / np.median(np.diff(t)))))
    return np.convolve(y, np.ones(n) / n, mode="same")


def read_csv(path: Path) -> ProbeTable:
    """A CSV with '#' comment lines and a header row, as float columns, with the units of its
    `# units:` line (bad rows are skipped: the last line of a running run may be half
    written)."""
    text = Path(path).read_text().splitlines()
    unit_line = next((ln for ln in text if ln.startswith(UNITS_PREFIX)), None)
    lines = [ln for ln in text if ln.strip() and not ln.startswith("#")]
    if not lines:
        raise RunDirError(f"{path}: empty")
    head = [c.strip() for c in lines[0].split(",")]
    units = [u.strip() for u in unit_line[len(UNITS_PREFIX) :].split(",")] if unit_line else []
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
    return ProbeTable(
        {h: arr[:, k] for k, h in enumerate(head)},
        dict(zip(head, units)) if len(units) == len(head) else {},
    )
