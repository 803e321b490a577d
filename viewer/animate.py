"""Animations from rendered frames: `python -m viewer.animate RUN_DIR [options]`.

Renders the frames first unless a fresh frame of every selected snapshot is there (same
options as viewer.render), then writes MP4 (H.264 through imageio-ffmpeg's bundled ffmpeg binary:
no system ffmpeg needed) and/or GIF.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from . import render
from .rundir import RunDir, ViewerError, run_cli


def write_movie(frames: list[Path], path: Path, fps: float) -> None:
    import imageio.v2 as imageio

    if not frames:
        raise ViewerError("no frames to animate")
    first = imageio.imread(frames[0])
    h, w = first.shape[:2]
    if path.suffix.lower() == ".gif":
        imageio.mimsave(
            path, [imageio.imread(f)[:, :, :3] for f in frames], duration=1.0 / fps, loop=0
        )
        return
    # H.264 wants even dimensions
    he, we = h - h % 2, w - w % 2
    with imageio.get_writer(
        path, fps=fps, codec="libx264", quality=8, macro_block_size=1, pixelformat="yuv420p"
    ) as out:
        for f in frames:
            img = imageio.imread(f)[:he, :we, :3]
            if img.shape[:2] != (he, we):
                raise ViewerError(
                    f"{f}: frame size {img.shape[1]}x{img.shape[0]} differs from"
                    f" the first frame's {we}x{he}"
                )
            out.append_data(np.ascontiguousarray(img))


def parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(
        prog="python -m viewer.animate", description=__doc__.splitlines()[0]
    )
    render.add_render_options(ap)
    ap.add_argument("--fps", type=float, default=10.0, help="frames per second (default 10)")
    ap.add_argument(
        "--format", default="mp4", choices=("mp4", "gif", "both"), help="movie format (default mp4)"
    )
    ap.add_argument("--movie", help="output file stem (default RUN_DIR/<field>_<view>)")
    ap.add_argument(
        "--rerender",
        action="store_true",
        help="render every frame again, even where a fresh one exists",
    )
    return ap


def main(argv=None) -> int:
    args = parser().parse_args(argv)

    def body():
        run = RunDir(args.run_dir)
        frames = current_frames(args, run)
        if frames is None:
            frames = render.render(args)
        stem = Path(args.movie) if args.movie else run.path / f"{args.field}_{args.view}"
        formats = ("mp4", "gif") if args.format == "both" else (args.format,)
        for fmt in formats:
            path = stem.with_suffix("." + fmt)
            write_movie(frames, path, args.fps)
            print(f"wrote {path} ({len(frames)} frames at {args.fps:g} fps)")

    return run_cli(body)


def current_frames(args, run) -> list[Path] | None:
    """The frames of exactly the selected snapshots when every one exists and is newer than its
    snapshot; None when any must be rendered (missing, stale from an earlier run, --rerender).
    A frame drawn with other options (range, window) is only replaced with --rerender."""
    if args.rerender:
        return None
    folder = Path(args.out) if args.out else run.path / "frames"
    rows = render.select(run.snapshots(), args.every, args.times, args.at)
    frames = [render.frame_path(folder, args, k, t) for k, t, _ in rows]
    fresh = all(
        fr.is_file() and fr.stat().st_mtime >= f.stat().st_mtime
        for fr, (_, _, f) in zip(frames, rows)
    )
    return frames if fresh else None


if __name__ == "__main__":
    sys.exit(main())
