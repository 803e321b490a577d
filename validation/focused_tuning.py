"""Tune the freak-wave paddle records by wave theory (no SPH; numerics §9).

For each configs/focused_hXXX.yaml the focused group's spectrum shape is fixed (its
wavemaker.focused block); two numbers are tuned:
- `crest` (linear crest amplitude A_f at the focus) so that the largest crest at WG3
  (x = 11.104 m) is 0.19 m to second order: the measured 0.19 m (paper 4.2) is a nonlinear
  crest, so the largest linear crest a at WG3 is set to the a whose Stokes second-order crest
  a + G(k_p h) k_p a^2 at the spectral peak is 0.19 m (taichi_sph.wavemaker
  .linear_amplitude_for_crest; a ~ 0.15 m, 79-80 % of 0.19 m). A record tuned to a *linear*
  0.19 m (the first records shipped) is about 25 % too strong: in SPH its group broke at WG1 and
  WG2, while the paper's wave stays unbroken until just before the deck. eta is linear in A_f, so
  one rescaling is exact;
- `focus_time` t_f so that the largest crest passes the deck front (x = 12.757 m) at t = 18.7 s:
  a shift of t_f shifts the whole group (up to the start-up taper), two passes converge.
The linear elevation is computed from the sampled paddle record itself
(taichi_sph.wavemaker.linear_elevation), i.e. with the tapers. The script writes the tuned values
into the case file, the paddle record next to it, and a table to validation/focused_tuning.md.

    python -m validation.focused_tuning [--check]     (--check: verify only, write nothing)
"""

import argparse
import re
import sys
from pathlib import Path

import numpy as np

from taichi_sph.flume import paddle as wavemaker
from taichi_sph.flume.crests import largest_crest
from taichi_sph.setup.config import load_case

ROOT = Path(__file__).resolve().parents[1]

DEPTHS = ("065", "067", "070")
X_WG3, X_DECK = 11.104, 12.757
CREST_WG3, T_DECK = 0.19, 18.7  # m (second-order crest), s
DT, T_RECORD = 0.01, 24.0  # s: the shipped CSV's sampling and length


def linear_crests(wm: dict, depth: float, g: float = 9.81):
    sig = wavemaker.from_config(wm, depth, g, source="focused")
    t = np.arange(0.0, T_RECORD + 0.5 * DT, DT)
    x = sig.state(t)[0]
    out = {}
    for name, xg in (("WG1", 6.894), ("WG3", X_WG3), ("DECK", X_DECK)):
        out[name] = largest_crest(t, wavemaker.linear_elevation(t, x, xg, depth, g))
    return sig, out


def tune(case: Path):
    cfg = load_case(case)
    wm, depth = cfg["wavemaker"], cfg["case"]["reference_depth"]
    f = wm["focused"]
    k_p = float(wavemaker.wavenumber(2 * np.pi * f["f_peak"], depth))
    target = wavemaker.linear_amplitude_for_crest(CREST_WG3, k_p, depth)
    for _ in range(3):
        _, c = linear_crests(wm, depth)
        f["crest"] *= target / c["WG3"][0]
        f["focus_time"] += T_DECK - c["DECK"][1]
    f["crest"], f["focus_time"] = round(f["crest"], 6), round(f["focus_time"], 4)
    sig, c = linear_crests(wm, depth)
    c["WG3_second_order"] = (float(wavemaker.stokes_crest(c["WG3"][0], k_p, depth)), c["WG3"][1])
    return cfg, sig, c


def main(argv=None) -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--check", action="store_true", help="verify the shipped files only")
    args = ap.parse_args(argv)
    rows = [
        "| depth H [m] | A_f [m] | t_f [s] | max stroke [m] | WG1 crest [m] @ t [s] |"
        " WG3 crest [m] @ t [s] | WG3 2nd-order crest [m] | deck crest [m] @ t [s] |",
        "|" + "---|" * 8,
    ]
    ok = True
    for d in DEPTHS:
        case = ROOT / "configs" / f"focused_h{d}.yaml"
        cfg, sig, c = tune(case)
        f = cfg["wavemaker"]["focused"]
        stroke = sig.stroke(T_RECORD)
        rows.append(
            f"| {cfg['case']['reference_depth']:.2f} | {f['crest']:.4f} |"
            f" {f['focus_time']:.3f} | {stroke:.4f} |"
            + "".join(f" {c[k][0]:.4f} @ {c[k][1]:.2f} |" for k in ("WG1", "WG3"))
            + f" {c['WG3_second_order'][0]:.4f} | {c['DECK'][0]:.4f} @ {c['DECK'][1]:.2f} |"
        )
        if args.check:
            shipped = load_case(case)["wavemaker"]["focused"]
            same = (
                abs(shipped["crest"] - f["crest"]) < 1e-5
                and abs(shipped["focus_time"] - f["focus_time"]) < 1e-3
            )
            print(f"{case.name}: {'tuned' if same else 'NOT tuned'}")
            ok &= same
            continue
        text = case.read_text()
        text = re.sub(r"(\n    focus_time: )\S+", rf"\g<1>{f['focus_time']}", text)
        text = re.sub(r"(\n    crest: )\S+", rf"\g<1>{f['crest']}", text)
        case.write_text(text)
        header = (
            f"paddle displacement x_p(t) for {cfg['case']['name']} (focused, tuned by"
            " validation/focused_tuning.py)\ncolumns: t [s], x [m] (piston home = 0)"
        )
        wavemaker.write_paddle_csv(
            case.parent / cfg["wavemaker"]["file"], sig, T_RECORD, DT, header
        )
        print(
            f"{case.name}: A_f = {f['crest']} m, t_f = {f['focus_time']} s -> wrote"
            f" {cfg['wavemaker']['file']}"
        )
    table = "\n".join(rows)
    print(table)
    if not args.check:
        (ROOT / "validation" / "focused_tuning.md").write_text(
            "# Freak-wave paddle records: tuning by wave theory\n\n"
            "Written by `python -m validation.focused_tuning` (see its docstring). Targets:"
            f" crest {CREST_WG3} m at WG3 (x = {X_WG3} m) to second order (Stokes, at the"
            f" spectral peak), largest crest at the deck front (x = {X_DECK} m) at t = {T_DECK}"
            " s. Crests and times are linear, from the sampled paddle records (far field,"
            " evanescent modes left out), except the second-order column.\n\n" + table + "\n"
        )
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
