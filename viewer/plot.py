"""Probe time series: `python -m viewer.plot RUN_DIR [RUN_DIR ...] [options]`.

One PNG per probe family (pressure sensors, gauges, velocities, forces, green water, paddle,
surge front, ...), one panel per probe column, every run overlaid (resolution or TIC on/off
comparisons), with reference curves from CSV files overlaid on the panel whose probe has the
same column name (e.g. validation/data/buchner2002_P1.csv -> panel P1).

References are often nondimensional: `--nondim H` plots time as t sqrt(g/H) and pressure as
p/(rho g H) (rho = 1000 kg/m^3), the axes of the Buchner data; or give explicit scales with
`--time-scale` and `--value-scale` (simulated values are divided by them).
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

from taichi_sph.output.rundir import moving_average

from .rundir import RunDir, ViewerError, read_csv, run_cli

UNITS = {
    "pressure": "Pa",
    "gauges": "m",
    "velocity": "m/s",
    "forces": "N/m",
    "green_water": "m³/m",
    "paddle": "m, m/s",
    "front": "m",
}


def load_reference(text: str):
    """FILE or FILE:COLUMN -> (label, {column: (t, y)})."""
    path, _, col = text.partition(":")
    p = Path(path)
    if not p.is_file():
        raise ViewerError(f"--reference {text!r}: no such file")
    d = read_csv(p)
    keys = list(d)
    if len(keys) < 2:
        raise ViewerError(f"--reference {text!r}: needs a time column and a value column")
    cols = [col] if col else keys[1:]
    for c in cols:
        if c not in d:
            raise ViewerError(f"--reference {text!r}: no column {c!r} (has {', '.join(keys)})")
    return p.stem, {c: (d[keys[0]], d[c]) for c in cols}


def plot_family(
    runs: list[RunDir],
    labels: list[str],
    family: str,
    refs,
    out: Path,
    columns=None,
    time_scale=1.0,
    value_scale=1.0,
    time_label="t [s]",
    window: float = 0.0,
    t_range=None,
) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    data = []
    for r in runs:
        try:
            data.append(r.probes(family))
        except ViewerError:
            data.append(None)
    present = [d for d in data if d is not None]
    if not present:
        raise ViewerError(f"no run has probes/{family}.csv")
    cols = columns or [c for c in present[0] if c != "time"]
    cols = [c for c in cols if any(c in d for d in present)]
    if not cols:
        raise ViewerError(f"probes/{family}.csv: none of the columns {columns} found")
    fig, axes = plt.subplots(
        len(cols), 1, figsize=(10, 2.4 * len(cols) + 0.6), sharex=True, squeeze=False
    )
    for ax, c in zip(axes[:, 0], cols):
        for d, lab in zip(data, labels):
            if d is not None and c in d:
                y = moving_average(d["time"], d[c], window)
                ax.plot(d["time"] / time_scale, y / value_scale, lw=1, label=lab)
        for name, curves in refs:
            for rc, (t, y) in curves.items():
                if rc == c:  # a reference overlays the panel of the same column name
                    ax.plot(t, y, "k.", ms=3, label=f"{name} (reference)")
        unit = "-" if value_scale != 1.0 else UNITS.get(family, "")
        ax.set_ylabel(f"{c} [{unit}]")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="best")
    axes[-1, 0].set_xlabel(time_label)
    if t_range is not None:
        axes[-1, 0].set_xlim(*t_range)
    fig.suptitle(f"{family}: {', '.join(labels)}", fontsize=10)
    fig.tight_layout()
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m viewer.plot", description=__doc__.splitlines()[0])
    ap.add_argument("run_dirs", nargs="+")
    ap.add_argument(
        "--family", default="all", help="probe file stem (pressure, gauges, ...) or all"
    )
    ap.add_argument("--columns", help="comma-separated probe columns (default: all)")
    ap.add_argument("--reference", action="append", default=[], metavar="FILE[:COLUMN]")
    ap.add_argument("--labels", help="comma-separated run labels (default: folder names)")
    ap.add_argument(
        "--nondim",
        type=float,
        metavar="H",
        help="t sqrt(g/H) and p/(rho g H) axes (pressure family)",
    )
    ap.add_argument("--time-scale", type=float, default=1.0)
    ap.add_argument("--value-scale", type=float, default=1.0)
    ap.add_argument(
        "--filter",
        type=float,
        default=0.0,
        metavar="SECONDS",
        help="moving average over this window (a transducer's response)",
    )
    ap.add_argument("--xlim", help="T0,T1: time range shown (in the plotted time axis)")
    ap.add_argument("--out", help="output folder (default: FIRST_RUN/plots)")
    args = ap.parse_args(argv)

    def body():
        runs = [RunDir(p) for p in args.run_dirs]
        labels = args.labels.split(",") if args.labels else [r.path.name for r in runs]
        if len(labels) != len(runs):
            raise ViewerError(f"--labels: {len(labels)} labels for {len(runs)} runs")
        refs = [load_reference(r) for r in args.reference]
        ts, vs, tl = args.time_scale, args.value_scale, "t [s]"
        if args.nondim:
            ts, vs = math.sqrt(args.nondim / 9.81), 1000.0 * 9.81 * args.nondim
            tl = "t sqrt(g/H)"
        families = (
            sorted({f for r in runs for f in r.probe_files()} - {"diagnostics"})
            if args.family == "all"
            else [args.family]
        )
        if not families:
            raise ViewerError(f"{runs[0].path}: no probe files")
        out = Path(args.out) if args.out else runs[0].path / "plots"
        cols = args.columns.split(",") if args.columns else None
        for fam in families:
            scale = (ts, vs if fam == "pressure" else 1.0) if args.nondim else (ts, vs)
            p = plot_family(
                runs,
                labels,
                fam,
                refs,
                out / f"{fam}.png",
                cols,
                scale[0],
                scale[1],
                tl,
                args.filter,
                [float(v) for v in args.xlim.split(",")] if args.xlim else None,
            )
            print(f"wrote {p}")

    return run_cli(body)


if __name__ == "__main__":
    sys.exit(main())
