"""Command line: python -m taichi_sph.wavemaker CASE.yaml --out paddle.csv [options].

Writes a case's paddle motion x_p(t) (any source, docs/numerics.md §9) as a (t, x) CSV that a
`wavemaker.source: file` case reads back unchanged. Exit 2 with one line on a mistake.
"""

from __future__ import annotations

import argparse
import sys

import numpy as np

from taichi_sph.flume.paddle import WaveMakerError, write_paddle_csv
from taichi_sph.setup.case import paddle_signal
from taichi_sph.setup.config import ConfigError, load_case


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(
        prog="python -m taichi_sph.wavemaker",
        description="Write a case's paddle motion x_p(t) to CSV.",
    )
    ap.add_argument("case", help="case YAML with a wavemaker section")
    ap.add_argument("--out", required=True, help="CSV to write (t [s], x [m])")
    ap.add_argument(
        "--source",
        choices=("file", "regular", "focused"),
        help="synthesise this source instead of wavemaker.source",
    )
    ap.add_argument("--dt", type=float, default=0.005, help="sample interval [s] (default 0.005)")
    ap.add_argument("--end-time", type=float, help="last time [s] (default case.end_time)")
    ap.add_argument(
        "--resolution",
        type=float,
        metavar="H_OVER_DX",
        help="H/dx: sets the artificial viscosity a regular wave's target_x makes up",
    )
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    args = ap.parse_args(argv)
    sets = args.set + ([f"resolution.h_over_dx={args.resolution!r}"] if args.resolution else [])
    try:
        cfg = load_case(args.case, sets)
        g = float(np.linalg.norm(cfg["physics"]["gravity"]))
        src = args.source or cfg["wavemaker"]["source"]
        sig = paddle_signal(cfg, g, src)
        if sig is None:
            raise WaveMakerError("wavemaker.source 'none': no paddle motion to synthesise")
        t_end = args.end_time if args.end_time is not None else cfg["case"]["end_time"]
        header = (
            f"paddle displacement x_p(t) for {cfg['case']['name']} ({src}), written by"
            f" python -m taichi_sph.wavemaker\ncolumns: t [s], x [m] (piston home = 0)"
        )
        write_paddle_csv(args.out, sig, t_end, args.dt, header)
    except (ConfigError, WaveMakerError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    gain = getattr(sig, "gain", 1.0)
    extra = (
        f"; stroke x{gain:.4f} for the viscous decay to target_x at H/dx ="
        f" {cfg['resolution']['h_over_dx']:g}"
        if gain != 1.0
        else ""
    )
    print(
        f"wrote {args.out}: 0..{t_end:g} s every {args.dt:g} s, max |x| ="
        f" {sig.stroke(t_end):.4f} m{extra}"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
