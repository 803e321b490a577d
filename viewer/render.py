"""Offscreen frames of a run: `python -m viewer.render RUN_DIR [options]`.

One PNG per snapshot: a contour view (particles interpolated to a grid, filled contours and
iso-lines) or a particle view, with a colour bar in units, the time, and the walls (tank, piston,
deck: the wall-ghost particles) drawn in grey. Air is drawn faintly in the same colours (the
pressure of an air pocket reads off the same bar; --hide-air leaves it out) and the water-air
interface as a black line. The colour range is fixed across frames (given
with --range, or the percentiles of every frame drawn); the paper's suction views start at -1000 Pa:
`--range=-1000,auto` (or -800 for its Fig. 21; the `=` keeps the minus sign from
reading as an option).

Frames are named after their snapshot (number and time). Backends: matplotlib (default; Agg,
needs no OpenGL; axes, iso-lines) and pyvista/VTK offscreen (EGL or OSMesa; fastest for big
particle clouds). `--backend auto` uses pyvista for the particle view when it can open an
offscreen window and matplotlib otherwise.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

from .fields import hydrostatic, particle_values, to_grid, vorticity
from .rundir import FIELDS, UNITS, RunDir, ViewerError, run_cli

LABELS = {
    "pressure": "pressure",
    "dynamic_pressure": "dynamic pressure p − ρg(h − y)",
    "velocity": "|u|",
    "vorticity": "vorticity ω_z",
    "density": "density",
    "phase": "phase (0 water, 1 air)",
}
AIR_ALPHA = 0.35  # air drawn faintly over the same colour scale (its pressure in a pocket)


def parse_pair(text: str | None, what: str, n: int = 2, allow_auto: bool = False):
    if text is None:
        return None
    cells = [c.strip() for c in text.split(",")]
    if len(cells) != n:
        raise ViewerError(f"--{what} {text!r}: expected {n} comma-separated numbers")
    out = []
    for c in cells:
        if allow_auto and c in ("", "auto"):
            out.append(None)
            continue
        try:
            out.append(float(c))
        except ValueError:
            raise ViewerError(f"--{what} {text!r}: {c!r} is not a number") from None
    return out


class Frame:
    """What one image shows: the data, prepared once, independent of the backend."""

    def __init__(
        self,
        snap: dict,
        t: float,
        field: str,
        view: str,
        dx: float,
        window,
        hide_air: bool,
        spacing: float | None,
        pixels: int = 1400,
        p_hydrostatic=None,
    ):
        if field not in FIELDS:
            raise ViewerError(f"--field {field!r}: one of {', '.join(FIELDS)}")
        need = {"velocity": "velocity", "vorticity": "velocity", "dynamic_pressure": "pressure"}
        need = need.get(field, field)
        if need not in snap:
            raise ViewerError(
                f"snapshot has no field {need!r} (fields: "
                f"{', '.join(k for k in snap if k != 'points')})"
            )
        self.t, self.field, self.view, self.dx = t, field, view, dx
        kind = snap["kind"]
        fluid = kind == 0
        if hide_air and "phase" in snap:
            fluid &= snap["phase"] == 0
        pts = snap["points"]
        x0, x1, y0, y1 = window
        margin = 4.0 * dx  # the kernel support reaches this far into the window
        near = (
            (pts[:, 0] > x0 - margin)
            & (pts[:, 0] < x1 + margin)
            & (pts[:, 1] > y0 - margin)
            & (pts[:, 1] < y1 + margin)
        )
        fluid &= near
        self.walls = pts[(kind == 1) & near]
        self.points = pts[fluid]
        self.window = window
        # air is drawn faintly, water in full; the interface is the grid's phase fraction 1/2
        phase = snap["phase"][fluid] if "phase" in snap else np.zeros(len(self.points), int)
        self.air = phase == 1
        self.interface = []  # polylines [(k, 2)] where water meets air
        if self.air.any() and (~self.air).any():
            s_if = spacing or max(0.5 * dx, (window[1] - window[0]) / (0.8 * pixels))
            X, Y, F, _ = to_grid(self.points, self.air.astype(float), dx, window, s_if)
            self.interface = interface_lines(X, Y, F[..., 0])
        if view == "particles":
            if field == "vorticity":
                raise ViewerError(
                    "--field vorticity needs the contour view (it is computed on the grid)"
                )
            self.values = particle_values(snap, field, p_hydrostatic)[fluid]
        else:
            # grid no finer than dx/2 nor than the image's pixels (a 20 m flume on 1600 px)
            s = spacing or max(0.5 * dx, (window[1] - window[0]) / (0.8 * pixels))
            if field == "vorticity":
                X, Y, F, _ = to_grid(
                    self.points, snap["velocity"][fluid, :2], dx, window, s, walls=self.walls
                )
                self.grid = (X, Y, vorticity(F[..., 0], F[..., 1], s))
            else:
                values = particle_values(snap, field, p_hydrostatic)[fluid]
                X, Y, F, _ = to_grid(self.points, values, dx, window, s, walls=self.walls)
                self.grid = (X, Y, F[..., 0])

    def data_range(self):
        v = self.values if self.view == "particles" else self.grid[2]
        v = v[np.isfinite(v)]
        if not len(v):
            return 0.0, 1.0
        return float(np.percentile(v, 1)), float(np.percentile(v, 99))


def interface_lines(X, Y, air_fraction) -> list:
    """Polylines where the interpolated air fraction is 1/2, only between wet grid nodes (the
    air's and the water's free edges are not an interface)."""
    import contourpy

    gen = contourpy.contour_generator(X, Y, np.ma.masked_invalid(air_fraction))
    return [line for line in gen.lines(0.5) if len(line) > 1]


# ---------------------------------------------------------------------------- matplotlib
def draw_matplotlib(
    frame: Frame, path: Path, size, vrange, title: str, vertical: str = "y"
) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    w, h = size
    dpi = 100
    fig = plt.figure(figsize=(w / dpi, h / dpi), dpi=dpi)
    ax = fig.add_axes([0.06, 0.12, 0.80, 0.78])
    cax = fig.add_axes([0.88, 0.12, 0.02, 0.78])
    x0, x1, y0, y1 = frame.window
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal", adjustable="box")
    fig.canvas.draw()
    bbox = ax.get_window_extent()
    px_per_m = min(bbox.width / (x1 - x0), bbox.height / (y1 - y0))
    marker = (max(frame.dx * px_per_m, 0.6) * 72 / dpi) ** 2
    vmin, vmax = vrange
    cmap = plt.get_cmap("jet")
    if frame.view == "particles":
        for part, alpha in ((frame.air, AIR_ALPHA), (~frame.air, 1.0)):  # art: the water's
            art = ax.scatter(
                frame.points[part, 0],
                frame.points[part, 1],
                c=frame.values[part],
                s=marker,
                marker="s",
                linewidths=0,
                cmap=cmap,
                vmin=vmin,
                vmax=vmax,
                alpha=alpha,
            )
    else:
        X, Y, F = frame.grid
        levels = np.linspace(vmin, vmax, 25)
        Fc = np.clip(F, vmin, vmax)
        art = ax.contourf(X, Y, Fc, levels=levels, cmap=cmap, extend="neither")
        if np.isfinite(F).sum() > 4 and vmax > vmin:
            ax.contour(X, Y, Fc, levels=levels[::3], colors="k", linewidths=0.3)
    for line in frame.interface:
        ax.plot(line[:, 0], line[:, 1], color="k", linewidth=1.0)
    if len(frame.walls):
        ax.scatter(
            frame.walls[:, 0], frame.walls[:, 1], s=marker, marker="s", c="0.55", linewidths=0
        )
    cb = fig.colorbar(art, cax=cax)
    cb.set_label(f"{LABELS[frame.field]} [{UNITS[frame.field]}]")
    ax.set_title(f"{title}    t = {frame.t:.3f} s", fontsize=10)
    ax.set_xlabel("x [m]")
    ax.set_ylabel(f"{vertical} [m]")
    fig.savefig(path, dpi=dpi)
    plt.close(fig)


# ---------------------------------------------------------------------------- pyvista
class PyvistaRenderer:
    """One warm offscreen plotter reused for every frame."""

    def __init__(self, size):
        import os

        os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")
        import pyvista as pv

        self.pv = pv
        pv.global_theme.allow_empty_mesh = True  # a window the water has not reached yet
        self.size = size
        self.plotter = pv.Plotter(off_screen=True, window_size=list(size))
        self.plotter.set_background("white")

    def draw(self, frame: Frame, path: Path, vrange, title: str) -> None:
        pv, pl = self.pv, self.plotter
        pl.clear()
        x0, x1, y0, y1 = frame.window
        w, _ = self.size
        px = max(2.0, frame.dx * 0.86 * w / (x1 - x0))
        bar = dict(
            title=f"{LABELS[frame.field]} [{UNITS[frame.field]}]",
            color="black",
            vertical=True,
            position_x=0.9,
            position_y=0.15,
            height=0.7,
            width=0.05,
            fmt="%.4g",
            n_labels=5,
        )
        if frame.view == "particles":
            for part, opacity in ((~frame.air, 1.0), (frame.air, AIR_ALPHA)):
                if not part.any():
                    continue
                pts = np.column_stack([frame.points[part], np.zeros(int(part.sum()))])
                cloud = pv.PolyData(pts)
                cloud["v"] = frame.values[part]
                pl.add_mesh(
                    cloud,
                    scalars="v",
                    cmap="jet",
                    clim=vrange,
                    point_size=px,
                    style="points",
                    render_points_as_spheres=False,
                    scalar_bar_args=bar,
                    opacity=opacity,
                )
        else:
            X, Y, F = frame.grid
            s = X[0, 1] - X[0, 0]
            img = pv.ImageData(
                dimensions=(X.shape[1], X.shape[0], 1),
                spacing=(s, s, 1),
                origin=(X[0, 0], Y[0, 0], 0),
            )
            img["v"] = np.clip(F, *vrange).ravel()
            pl.add_mesh(
                img,
                scalars="v",
                cmap="jet",
                clim=vrange,
                nan_opacity=0.0,
                scalar_bar_args=bar,
                n_colors=24,
            )
            finite = np.nan_to_num(F, nan=vrange[0] - 1e9).ravel()
            img["c"] = finite
            lines = img.contour(np.linspace(*vrange, 9)[1:-1], scalars="c")
            if lines.n_points:
                pl.add_mesh(lines, color="black", line_width=1)
        for line in frame.interface:
            pts = np.column_stack([line, np.full(len(line), 0.01)])
            pl.add_mesh(pv.lines_from_points(pts), color="black", line_width=2)
        if len(frame.walls):
            wp = pv.PolyData(np.column_stack([frame.walls, np.zeros(len(frame.walls))]))
            pl.add_mesh(wp, color="grey", point_size=px, style="points")
        pl.add_text(
            f"{title}    t = {frame.t:.3f} s", position="upper_left", font_size=10, color="black"
        )
        pl.camera_position = "xy"
        pl.enable_parallel_projection()
        cx, cy = 0.5 * (x0 + x1), 0.5 * (y0 + y1)
        pl.camera.focal_point = (cx + 0.06 * (x1 - x0), cy, 0)
        pl.camera.position = (cx + 0.06 * (x1 - x0), cy, 10)
        aspect = self.size[0] / self.size[1]
        pl.camera.parallel_scale = 0.5 * max(y1 - y0, (x1 - x0) * 1.15 / aspect)
        pl.camera_set = True  # keep this camera: no automatic reset on the first render
        pl.screenshot(str(path))

    def close(self):
        self.plotter.close()


def pick_backend(name: str, size):
    """A PyvistaRenderer, or None for matplotlib (printing once why)."""
    if name == "matplotlib":
        return None
    try:
        r = PyvistaRenderer(size)
        r.plotter.screenshot(return_img=True)  # opens the render window now
        return r
    except Exception as exc:
        if name == "pyvista":
            raise ViewerError(f"--backend pyvista: cannot render offscreen ({exc})") from None
        print(
            f"viewer: pyvista/VTK offscreen rendering unavailable ({type(exc).__name__});"
            " using matplotlib",
            file=sys.stderr,
        )
        return None


def default_window(snap: dict):
    p = snap["points"]
    lo, hi = p.min(axis=0), p.max(axis=0)
    return [float(lo[0]), float(hi[0]), float(lo[1]), float(hi[1])]


def frame_size(window, size):
    if size is not None:
        return size
    w = 1400
    x0, x1, y0, y1 = window
    h = int(np.clip(w * 0.86 * (y1 - y0) / (x1 - x0) / 0.78 + 60, 240, 1400))
    return (w, h - h % 2)


def add_render_options(ap: argparse.ArgumentParser) -> None:
    """The options of a frame series, shared by viewer.render and viewer.animate."""
    ap.add_argument("run_dir", help="run directory (finished or still running)")
    ap.add_argument(
        "--field",
        default="pressure",
        help=f"what to colour by: {', '.join(FIELDS)} (dynamic_pressure: the still water's"
        " hydrostatic pressure removed; default pressure)",
    )
    ap.add_argument(
        "--view",
        default="contour",
        choices=("contour", "particles"),
        help="contours on a grid, or the particles themselves (default contour)",
    )
    ap.add_argument("--window", help="x0,x1,y0,y1 [m] to show (default: the whole domain)")
    ap.add_argument(
        "--range",
        dest="vrange",
        help="MIN,MAX colour range, either may be 'auto' (default: the 1st-99th"
        " percentiles over every frame drawn), e.g. --range=-1000,auto",
    )
    ap.add_argument("--every", type=int, default=1, help="draw every N-th snapshot")
    ap.add_argument("--times", metavar="T0:T1", help="only snapshots with T0 <= t <= T1 [s]")
    ap.add_argument("--at", type=float, metavar="T", help="only the snapshot nearest to T [s]")
    ap.add_argument("--hide-air", action="store_true", help="leave out air particles")
    ap.add_argument("--size", help="WxH pixels (default: 1400 wide, height from the window)")
    ap.add_argument(
        "--spacing",
        type=float,
        help="contour grid spacing [m] (default: dx/2, or coarser to match the image's pixels)",
    )
    ap.add_argument(
        "--backend",
        default="matplotlib",
        choices=("matplotlib", "pyvista", "auto"),
        help="matplotlib (default, with axes), pyvista (VTK offscreen, fast for big"
        " particle clouds) or auto (pyvista for particles when it can render)",
    )
    ap.add_argument("--out", help="frame folder (default RUN_DIR/frames)")


def parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(
        prog="python -m viewer.render", description=__doc__.splitlines()[0]
    )
    add_render_options(ap)
    return ap


def main(argv=None) -> int:
    args = parser().parse_args(argv)

    def body():
        written = render(args)
        print(f"wrote {len(written)} frames to {written[0].parent if written else '-'}")

    return run_cli(body)


def select(snaps: list, every: int = 1, times: str | None = None, at: float | None = None):
    """(index, time, file) of the snapshots to draw; index is the snapshot's own number."""
    rows = [(k, t, f) for k, (t, f) in enumerate(snaps)]
    if at is not None:
        return [min(rows, key=lambda r: abs(r[1] - at))]
    if times is not None:
        t0, t1 = parse_pair(times.replace(":", ","), "times", 2, allow_auto=True)
        rows = [r for r in rows if (t0 is None or r[1] >= t0) and (t1 is None or r[1] <= t1)]
        if not rows:
            raise ViewerError(f"--times {times}: no snapshot between those times")
    return rows[:: max(1, every)]


def frame_path(out: Path, args, index: int, t: float) -> Path:
    """A frame's file, keyed to its snapshot (number and time), so frames of different
    selections or of an earlier run never pass for each other."""
    return out / f"{args.field}_{args.view}_{index:05d}_t{t:010.4f}.png"


def _colour_range(args, rows, make) -> list:
    """--range, with 'auto' ends from the 1st/99th percentiles of every frame to be drawn
    (`make(t, file)` gives a frame's values: the particles', so no grid is built twice)."""
    given = parse_pair(args.vrange, "range", 2, allow_auto=True) or [None, None]
    if None in given:
        values = []
        for _, t, f in rows:
            fr = make(t, f)
            v = fr.values if fr.view == "particles" else fr.grid[2]
            values.append(np.asarray(v)[np.isfinite(v)].ravel())
        v = np.concatenate(values) if values else np.zeros(0)
        lo, hi = np.percentile(v, [1, 99]) if len(v) else (0.0, 1.0)
        given = [
            given[0] if given[0] is not None else float(lo),
            given[1] if given[1] is not None else float(hi),
        ]
    if given[1] <= given[0]:
        given[1] = given[0] + 1.0
    return given


def render(args) -> list[Path]:
    run = RunDir(args.run_dir)
    state = run.state()
    if state != "complete":  # e.g. "stopped at t = 12.5 s (its last checkpoint): ..."
        print(f"{run.path}: {state}", file=sys.stderr)
    rows = select(
        run.snapshots(), args.every, getattr(args, "times", None), getattr(args, "at", None)
    )
    dx = run.dx()
    first = run.read(rows[0][2])
    window = parse_pair(args.window, "window", 4) or default_window(first)
    if window[1] <= window[0] or window[3] <= window[2]:
        raise ViewerError(f"--window {args.window!r}: needs x0 < x1 and y0 < y1")
    size = None
    if args.size:
        try:
            size = tuple(int(v) for v in args.size.lower().split("x"))
            assert len(size) == 2 and min(size) >= 32
        except (ValueError, AssertionError):
            raise ViewerError(f"--size {args.size!r}: expected WxH, e.g. 1200x400") from None
    size = frame_size(window, size)
    out = Path(args.out) if args.out else run.path / "frames"
    out.mkdir(parents=True, exist_ok=True)
    p_h = hydrostatic(run.info)

    def make(t, f):
        return Frame(
            run.read(f),
            t,
            args.field,
            args.view,
            dx,
            window,
            args.hide_air,
            args.spacing,
            size[0],
            p_h,
        )

    def values_of(t, f):  # the contour grid only where the field lives on it (vorticity)
        view = "contour" if args.field == "vorticity" else "particles"
        return Frame(
            run.read(f), t, args.field, view, dx, window, args.hide_air, args.spacing, size[0], p_h
        )

    vrange = _colour_range(args, rows, values_of)
    choice = args.backend
    if choice == "auto" and args.view == "contour":
        choice = "matplotlib"
    backend = pick_backend(choice, size)
    written = []
    t0 = time.perf_counter()
    tty = sys.stderr.isatty()
    try:
        for n, (k, t, f) in enumerate(rows):
            frame = make(t, f)
            path = frame_path(out, args, k, t)
            if backend is None:
                draw_matplotlib(frame, path, size, vrange, run.name, "z" if run.dim == 3 else "y")
            else:
                backend.draw(frame, path, vrange, run.name)
            written.append(path)
            per = (time.perf_counter() - t0) / (n + 1)
            if tty:  # a live counter on a terminal, nothing in a log file
                print(
                    f"\rframe {n + 1}/{len(rows)}  {per:.2f} s/frame  ETA"
                    f" {per * (len(rows) - n - 1):.0f} s",
                    end="",
                    file=sys.stderr,
                    flush=True,
                )
        if tty:
            print(file=sys.stderr)
    finally:
        if backend is not None:
            backend.close()
    return written


if __name__ == "__main__":
    sys.exit(main())
