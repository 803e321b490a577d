"""Run directory: run.json, probes/<family>.csv, VTK snapshots + .pvd, checkpoints.

Whole files are written to a temporary name and renamed into place, so a killed run never leaves
a half-written snapshot, index or checkpoint. Probe CSVs grow one whole line per write; on resume
they are cut back to the checkpoint's time (and any torn last line is dropped).
"""

from __future__ import annotations

import json
import os
import shutil
from pathlib import Path

import numpy as np

from taichi_sph.output import run_lock
from taichi_sph.output.rundir import UNITS_PREFIX

SNAPSHOT_FIELDS = ("pressure", "velocity", "density", "phase", "kind", "free_surface")


def _replace_via(tmp: Path, path: Path, write) -> None:
    """write() the temporary file, then rename it into place; a failed write (a full disk)
    leaves neither a torn file nor the temporary."""
    try:
        write()
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def atomic_write_text(path: Path, text: str) -> None:
    tmp = path.with_name(path.name + ".tmp")
    _replace_via(tmp, path, lambda: tmp.write_text(text))


def write_json(path: Path, data: dict) -> None:
    atomic_write_text(path, json.dumps(data, indent=2, default=_jsonable) + "\n")


def _jsonable(o):
    if isinstance(o, np.generic):
        return o.item()
    if isinstance(o, np.ndarray):
        return o.tolist()
    return str(o)


class ProbeCSV:
    """One probe family: a `# units:` comment line (one unit per column), then the header row
    (time, then one column per probe), then one row per sample."""

    def __init__(self, path: Path, columns: list[str], units: list[str] | None = None):
        self.path = path
        self.columns = ["time"] + list(columns)
        units = ["s"] + list(units if units is not None else ["-"] * len(columns))
        new = not path.exists() or path.stat().st_size == 0
        if not new:
            _widen(path, self.columns, units)
        self._fh = open(path, "a", buffering=1)
        if new:
            self._fh.write(f"{UNITS_PREFIX} {', '.join(units)}\n")
            self._fh.write(",".join(self.columns) + "\n")

    def write(self, t: float, values) -> None:
        # time in full precision (resume cuts the file at a time), values to 12 digits
        self._fh.write(",".join([repr(float(t)), *(f"{v:.12g}" for v in values)]) + "\n")

    def close(self) -> None:
        self._fh.close()


def _widen(path: Path, columns: list[str], units: list[str]) -> None:
    """A run resumed or branched from one that wrote other columns (an older version, or one
    without air): rewrite the file under the new header, the old rows' missing values nan, so
    the rows appended next line up with it."""
    lines = path.read_text().splitlines()
    n_head = 0
    while n_head < len(lines) and lines[n_head].startswith("#"):
        n_head += 1
    if n_head >= len(lines) or lines[n_head].split(",") == columns:
        return
    old = lines[n_head].split(",")
    rows = []
    for line in lines[n_head + 1 :]:
        cells = dict(zip(old, line.split(",")))
        rows.append(",".join(cells.get(c, "nan") for c in columns))
    text = [f"{UNITS_PREFIX} {', '.join(units)}", ",".join(columns), *rows]
    atomic_write_text(path, "\n".join(text) + "\n")


def truncate_csv(path: Path, t_keep: float) -> None:
    """Keep the comment lines, the header and the rows with time < t_keep (drops a torn last
    line)."""
    if not path.exists():
        return
    lines = path.read_text().splitlines(keepends=True)
    n_head = 0
    while n_head < len(lines) and lines[n_head].startswith("#"):
        n_head += 1
    keep = lines[: n_head + 1]
    for line in lines[n_head + 1 :]:
        if not line.endswith("\n"):
            break
        try:
            t = float(line.split(",", 1)[0])
        except ValueError:
            break
        if t < t_keep - 1e-9 * max(1.0, abs(t_keep)):
            keep.append(line)
    atomic_write_text(path, "".join(keep))


def write_vtu(path: Path, fields: dict, dim: int) -> None:
    """Particles as VTK XML unstructured grid of vertices (ParaView: Point Gaussian)."""
    import meshio

    pos = fields["pos"]
    n = len(pos)
    pts = np.zeros((n, 3))
    pts[:, :dim] = pos
    vel = np.zeros((n, 3))
    vel[:, :dim] = fields["vel"]
    data = {
        "pressure": fields["p"].astype(np.float64),
        "velocity": vel,
        "density": fields["rho"].astype(np.float64),
        "phase": fields["phase"].astype(np.int32),
        "kind": fields["kind"].astype(np.int32),
        "free_surface": fields["fs"].astype(np.int32),
        "id": fields["pid"].astype(np.int32),
    }
    mesh = meshio.Mesh(pts, [("vertex", np.arange(n).reshape(-1, 1))], point_data=data)
    tmp = path.with_name(path.name + ".tmp")
    _replace_via(tmp, path, lambda: meshio.write(tmp, mesh, file_format="vtu"))


def write_pvd(path: Path, entries: list[tuple[float, str]]) -> None:
    rows = "\n".join(
        f'    <DataSet timestep="{t:.9g}" group="" part="0" file="{f}"/>' for t, f in entries
    )
    atomic_write_text(
        path,
        '<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1">\n'
        f"  <Collection>\n{rows}\n  </Collection>\n</VTKFile>\n",
    )


def save_checkpoint(directory: Path, step: int, arrays: dict, meta: dict, keep: int = 2) -> Path:
    directory.mkdir(parents=True, exist_ok=True)
    path = directory / f"ckpt_{step:09d}.npz"
    tmp = directory / f"ckpt_{step:09d}.tmp.npz"
    _replace_via(tmp, path, lambda: np.savez(tmp, **arrays))
    write_json(directory / "latest.json", dict(meta, file=path.name, step=step))
    for old in sorted(directory.glob("ckpt_*.npz"))[:-keep]:
        if ".tmp" not in old.name:
            old.unlink()
    return path


def load_checkpoint(directory: Path) -> tuple[dict, dict] | None:
    latest = directory / "latest.json"
    if not latest.exists():
        return None
    meta = json.loads(latest.read_text())
    with np.load(directory / meta["file"]) as data:
        arrays = {k: data[k] for k in data.files}
    return arrays, meta


def branch_run(parent: Path, run_dir: Path) -> dict:
    """Start run_dir from the latest checkpoint of the run in `parent`: copy that checkpoint,
    the probe CSVs and the snapshots it lists, so the new run resumes from there and its
    records start at t = 0. The files an earlier run wrote in run_dir are
    removed (the user's own files stay). Returns the checkpoint's meta (t, steps, ...)."""
    src = parent / "checkpoints" / "latest.json"
    if not src.exists():
        raise FileNotFoundError(f"{src} does not exist")
    meta = json.loads(src.read_text())
    run_lock.clear(run_dir)  # an --overwrite's old records; the user's own files stay
    for sub in ("probes", "snapshots", "checkpoints"):
        (run_dir / sub).mkdir(parents=True, exist_ok=True)
    shutil.copy2(parent / "checkpoints" / meta["file"], run_dir / "checkpoints" / meta["file"])
    shutil.copy2(src, run_dir / "checkpoints" / "latest.json")
    for csv in (parent / "probes").glob("*.csv"):
        shutil.copy2(csv, run_dir / "probes" / csv.name)
    for _, name in meta["snapshots"]:
        shutil.copy2(parent / "snapshots" / name, run_dir / "snapshots" / name)
    return meta
