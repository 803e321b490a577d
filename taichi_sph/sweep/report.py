"""The sweep's table and plots once its runs are over: one row per run (its tags, the overrides
it varies, status, wall time) with the deck's headline figures (`taichi_sph.tools.deck_figures`)
for deck cases and the sweep file's own `figures`; table.csv (a row per run), table.md (a column
per run, the paper's value beside ours) and plots/ (time series overlaid, figures against a tag).
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np

from taichi_sph.output.rundir import RunDirError, moving_average, read_csv
from taichi_sph.tools import deck_figures

from .spec import Sweep

OVERLAYS = (  # family, columns, unit: the time series every deck sweep overlays
    ("forces", ("platform_Fx", "platform_Fy"), "N/m"),
    ("pressure", ("FP1", "BP1"), "Pa"),
    ("green_water", ("V_G",), "m³/m"),
)


def _stat(values: np.ndarray, stat: str) -> float:
    return (
        float({"max": np.nanmax, "min": np.nanmin, "mean": np.nanmean}[stat](values))
        if (stat != "last")
        else float(values[-1])
    )


def figures(sweep: Sweep, directory: Path) -> dict:
    """The table's figures of one finished run."""
    out = {}
    forces = directory / "probes" / "forces.csv"
    if forces.is_file() and "platform_Fy" in read_csv(forces):
        slam = sweep.slam
        out.update(
            deck_figures.analyse(directory, slam["filter"], slam["impact_load"], slam["near"])
        )
    for f in sweep.figures:
        path = directory / "probes" / f"{f['family']}.csv"
        try:
            table = read_csv(path)
            out[f["name"]] = _stat(table[f["column"]], f["stat"])
        except (RunDirError, OSError, KeyError):
            out[f["name"]] = float("nan")
    return out


def rows(sweep: Sweep, entries: dict) -> list[dict]:
    """One row per leaf run: name, tags, varied overrides, status, wall time, worker, figures."""
    out = []
    for r in sweep.leaves:
        e = entries.get(r.name, {})
        row = {"run": r.name, "case": r.case.stem}
        row.update({f"tag.{k}": v for k, v in r.tags.items()})
        row.update(r.varied)
        row.update(status=e.get("status"), **{"wall time [s]": e.get("wall_s")})
        row["worker"] = e.get("worker")
        if e.get("status") == "done":
            try:
                row.update(figures(sweep, Path(e["dir"])))
            except (RunDirError, OSError, KeyError, ValueError) as exc:
                row["figures"] = f"unreadable: {exc}"
        else:
            row["reason"] = e.get("reason")
        out.append(row)
    return out


def _text(v) -> str:
    if isinstance(v, float):
        return "-" if math.isnan(v) else f"{v:.4g}"
    return "-" if v is None else str(v)


def _columns(table: list[dict]) -> list[str]:
    """run, case, tags, varied overrides, status and reason first; then the figures."""
    keys = list(dict.fromkeys(k for row in table for k in row))
    first = ["run", "case"] + sorted(k for k in keys if k.startswith("tag."))
    first += [k for k in keys if "." in k and not k.startswith("tag.") and "[" not in k]
    first += [k for k in ("status", "reason", "wall time [s]", "worker") if k in keys]
    return first + [k for k in keys if k not in first]


def write_table(sweep: Sweep, table: list[dict], out: Path) -> Path:
    keys = _columns(table)
    with open(out / "table.csv", "w", newline="", encoding="utf-8") as fh:
        w = csv.DictWriter(fh, fieldnames=keys)
        w.writeheader()
        w.writerows(table)
    lines = [f"# Sweep {sweep.name}", ""]
    if sweep.description:
        lines += [sweep.description.strip(), ""]
    lines += ["| | " + " | ".join(row["run"] for row in table) + " |"]
    lines += ["|---|" + "---|" * len(table)]
    for k in keys[1:]:
        cells = []
        for row in table:
            ref = deck_figures.PAPER.get(row["case"], {}).get(k)
            cells.append(_text(row.get(k)) + (f" (paper {ref})" if ref is not None else ""))
        lines.append(f"| {k} | " + " | ".join(cells) + " |")
    md = out / "table.md"
    md.write_text("\n".join(lines) + "\n")
    return md


def plots(sweep: Sweep, table: list[dict], entries: dict, out: Path) -> list[Path]:
    """PNG figures in out/plots (none without matplotlib: the table does not need it)."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return []
    folder = out / "plots"
    folder.mkdir(exist_ok=True)
    made = []
    window = sweep.slam["filter"]  # s: the same moving average as the figures
    done = [row for row in table if row.get("status") == "done"]
    for family, columns, unit in OVERLAYS:
        series = []
        for row in done:
            path = Path(entries[row["run"]]["dir"]) / "probes" / f"{family}.csv"
            try:
                d = read_csv(path)
            except (RunDirError, OSError):
                continue
            if all(c in d for c in columns):
                series.append((row["run"], d))
        if not series:
            continue
        fig, axes = plt.subplots(len(columns), 1, figsize=(9, 2.6 * len(columns)), sharex=True)
        for ax, col in zip(np.atleast_1d(axes), columns):
            for label, d in series:
                ax.plot(d["time"], moving_average(d["time"], d[col], window), lw=0.9, label=label)
            ax.set_ylabel(f"{col} [{unit}]")
            ax.grid(alpha=0.3)
        np.atleast_1d(axes)[0].legend(fontsize=7)
        np.atleast_1d(axes)[-1].set_xlabel("t [s]")
        fig.suptitle(f"{sweep.name}: {family} ({1e3 * window:.0f} ms moving average)")
        fig.tight_layout()
        made.append(folder / f"{family}.png")
        fig.savefig(made[-1], dpi=120)
        plt.close(fig)
    for i, p in enumerate(sweep.plots):
        xs = [row.get(p["x"]) for row in done]
        if not done or any(not isinstance(x, (int, float)) for x in xs):
            continue
        order = np.argsort(xs)
        fig, axes = plt.subplots(1, len(p["y"]), figsize=(4.2 * len(p["y"]), 3.4), squeeze=False)
        for ax, col in zip(axes[0], p["y"]):
            ys = [row.get(col, float("nan")) for row in done]
            ax.plot(np.array(xs)[order], np.array(ys, dtype=float)[order], "o-")
            ax.set_xlabel(p["x"])
            ax.set_ylabel(col)
            ax.grid(alpha=0.3)
        fig.suptitle(sweep.name)
        fig.tight_layout()
        made.append(folder / f"{i + 1}_vs_{_safe(p['x'])}.png")
        fig.savefig(made[-1], dpi=120)
        plt.close(fig)
    return made


def _safe(text: str) -> str:
    return "".join(c if c.isalnum() or c in "._-" else "_" for c in text)[:120]
