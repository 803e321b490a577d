"""Water exit of a flat plate (configs/plate_exit.yaml) against linear potential flow.

The reference solves the linearised problem in the same tank, in time: Laplace's equation for
phi, dphi/dn = 0 on the tank's walls and floor, dphi/dy = V(t) on the plate's face, and on the
free surface phi_t = -g eta, eta_t = phi_y (both at y = 0). Finite volumes on a uniform grid,
one sparse LU for every solve, RK4 in time. The plate's pressure is p = -rho psi - rho g d(t),
where psi = phi_t solves the same problem with psi = -g eta on the surface and dpsi/dy = a(t) on
the plate; F_y is p integrated over the plate. At t = 0 the force is -m_a a(0): the added mass
m_a is rho pi a^2 / 2 on deep, wide water (a plate on a free surface, phi = 0 there).

python -m validation.plate_exit [RUN ...] [--write-reference]   (each run's impulses against it)
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from taichi_sph.flume.motion import Sine
from taichi_sph.output.rundir import read_csv
from taichi_sph.setup.config import load_case


class LinearPlateExit:
    """Linear potential flow under a plate lying on the surface of a tank of width `width` and
    depth `depth`, the plate over [x0, x1], moving vertically with d(t), V(t), a(t); water of
    density rho under gravity g [m/s^2, > 0]."""

    def __init__(self, width, depth, x0, x1, cell, rho, g):
        self.rho, self.g = rho, g
        self.nx, self.ny = round(width / cell), round(depth / cell)
        self.dx = width / self.nx
        xc = (np.arange(self.nx) + 0.5) * self.dx
        self.plate = (xc > x0) & (xc < x1)  # top faces under the plate
        self.free = ~self.plate
        n = self.nx * self.ny
        idx = np.arange(n).reshape(self.ny, self.nx)  # row 0 is the top row
        diag = np.zeros(n)
        pairs = [(idx[:, :-1], idx[:, 1:]), (idx[:-1, :], idx[1:, :])]  # neighbouring cells
        a = np.concatenate([p.ravel() for p, _ in pairs])
        b = np.concatenate([q.ravel() for _, q in pairs])
        np.add.at(diag, a, -1.0)
        np.add.at(diag, b, -1.0)
        # free-surface faces: Dirichlet at the face, half a cell away
        top = idx[0]
        diag[top[self.free]] -= 2.0
        ones = np.ones(2 * a.size)
        m = sp.coo_matrix((ones, (np.concatenate([a, b]), np.concatenate([b, a]))), (n, n))
        self.lu = spla.splu((m + sp.diags(diag)).tocsc())
        self.top = top

    def solve(self, surface_value, plate_flux):
        """Cell values of the potential with `surface_value` on the free-surface faces and
        d/dy = plate_flux on the plate's faces; returns (cells, d/dy at the free-surface faces)."""
        rhs = np.zeros(self.nx * self.ny)
        rhs[self.top[self.free]] -= 2.0 * surface_value
        rhs[self.top[self.plate]] -= plate_flux * self.dx
        phi = self.lu.solve(rhs)
        top = phi[self.top]
        dphidy = 2.0 * (surface_value - top[self.free]) / self.dx
        return phi, dphidy

    def plate_force(self, psi_cells, accel):
        """F_y of -rho psi over the plate, psi extrapolated from the top cells to the face."""
        face = psi_cells[self.top[self.plate]] + 0.5 * self.dx * accel
        return -self.rho * face.sum() * self.dx

    def run(self, motion, t_end, dt):
        """Times and the plate's F_y for a vertical motion t -> (d, V, a)."""
        nf = int(self.free.sum())
        phi_s, eta = np.zeros(nf), np.zeros(nf)

        def rate(t, phi_s, eta):
            _, v, _ = motion(t)
            _, phi_y = self.solve(phi_s, v)
            return -self.g * eta, phi_y

        times, forces = [], []
        t = 0.0
        while t <= t_end + 1e-12:
            d, _, a = motion(t)
            psi, _ = self.solve(-self.g * eta, a)
            times.append(t)
            # the plate stands at y = d: hydrostatics adds -rho g d over its width
            hydrostatic = self.rho * self.g * d * self.plate.sum() * self.dx
            forces.append(self.plate_force(psi, a) - hydrostatic)
            k1 = rate(t, phi_s, eta)
            k2 = rate(t + dt / 2, phi_s + dt / 2 * k1[0], eta + dt / 2 * k1[1])
            k3 = rate(t + dt / 2, phi_s + dt / 2 * k2[0], eta + dt / 2 * k2[1])
            k4 = rate(t + dt, phi_s + dt * k3[0], eta + dt * k3[1])
            phi_s = phi_s + dt / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
            eta = eta + dt / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
            t += dt
        return np.array(times), np.array(forces)


def vertical(motion):
    """t -> (d, V, a) of a wall motion's vertical component (taichi_sph.flume.motion)."""

    def state(t):
        d, v, a = motion.state(t)
        return d[1], v[1], a[1]

    return state


CONFIG = Path(__file__).resolve().parents[1] / "configs" / "plate_exit.yaml"


def case_geometry(path: Path = CONFIG) -> dict:
    """Tank width, water depth, the plate's span and its motion, the water's density and
    gravity, from the case file."""
    cfg = load_case(path)
    tank = next(w for w in cfg["walls"] if w["type"] == "tank")["box"]
    plate = next(w for w in cfg["walls"] if w["name"] == "plate")
    water = cfg["fluid"][0]["box"]
    m = plate["motion"]
    return dict(
        width=tank[2] - tank[0],
        depth=water[3] - water[1],
        x0=plate["box"][0] - tank[0],
        x1=plate["box"][2] - tank[0],
        motion=vertical(Sine(m["amplitude"], m["period"], m["phase"])),
        rho=cfg["physics"]["water"]["rho0"],
        g=-cfg["physics"]["gravity"][1],
    )


def reference(cell=0.005, t_end=0.12, dt=5e-4):
    """The linear reference for configs/plate_exit.yaml: times and F_y [N/m], Richardson-
    extrapolated from cells of `cell` and `cell` / 2 (the scheme converges at first order: the
    plate's edges are square-root singular; added mass 1.071 and 1.061 rho pi a^2 / 2 there)."""
    case = case_geometry()
    runs = [
        LinearPlateExit(
            case["width"], case["depth"], case["x0"], case["x1"], c, case["rho"], case["g"]
        ).run(case["motion"], t_end, dt)
        for c in (cell, cell / 2)
    ]
    return runs[1][0], 2.0 * runs[1][1] - runs[0][1]


def impulse(t, f, t0, t1):
    """The integral of f over [t0, t1], trapezoid over the samples inside."""
    m = (t >= t0 - 1e-12) & (t <= t1 + 1e-12)
    return float(np.trapezoid(f[m], t[m]))


DATA = Path(__file__).resolve().parent / "data" / "plate_exit_linear.csv"
# impulse windows [s]: two acoustic periods of the depth (4 D / c_w = 32 ms each), while the plate
# has risen less than 0.05 a (the linear reference holds), then two later ones
WINDOWS = ((0.0, 0.064), (0.064, 0.096), (0.096, 0.12))


def write_reference(path: Path = DATA) -> None:
    t, f = reference()
    lines = [
        "# Linear potential flow for configs/plate_exit.yaml (validation/plate_exit.py):",
        "# the plate's F_y per unit width, Richardson-extrapolated from 5 and 2.5 mm cells",
        "# columns: time [s], Fy [N/m]",
        "time,Fy",
        *(f"{a:.6f},{b:.6f}" for a, b in zip(t, f, strict=True)),
    ]
    path.write_text("\n".join(lines) + "\n")


def plate_exit_errors(run: Path) -> list[dict]:
    """The run's plate F_y impulse in each of WINDOWS against the tabulated reference's."""
    ref = read_csv(DATA)
    forces = read_csv(Path(run) / "probes" / "forces.csv")
    rows = []
    for t0, t1 in WINDOWS:
        i_sim = impulse(forces["time"], forces["plate_Fy"], t0, t1)
        i_ref = impulse(ref["time"], ref["Fy"], t0, t1)
        rows.append({"window": (t0, t1), "sim": i_sim, "ref": i_ref, "ratio": i_sim / i_ref})
    return rows


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="*", type=Path)
    ap.add_argument("--write-reference", action="store_true", help=f"recompute {DATA.name}")
    a = ap.parse_args(argv)
    if a.write_reference:
        write_reference()
    ref = read_csv(DATA)
    case = case_geometry()
    half, accel0 = (case["x1"] - case["x0"]) / 2, case["motion"](0.0)[2]
    print(
        f"reference: F_y(0) = {ref['Fy'][0]:.1f} N/m: added mass {-ref['Fy'][0] / accel0:.2f} kg/m"
        f" (deep, wide water: rho pi a^2 / 2 = {case['rho'] * math.pi * half**2 / 2:.2f})"
    )
    for run in a.runs:
        cells = "; ".join(
            f"{r['window'][0]:g}-{r['window'][1]:g} s: {r['sim']:.2f} / {r['ref']:.2f} N s/m"
            f" ({r['ratio']:.2f})"
            for r in plate_exit_errors(run)
        )
        print(f"{run}: {cells}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
