"""Tait equation of state per phase (paper eq. 4; numerics §2):
p = B[(rho/rho0)^gamma - 1], B = c0^2 rho0/gamma."""

import numpy as np
import taichi as ti


def stiffness(rho0: float, c0: float, gamma: float) -> float:
    return c0 * c0 * rho0 / gamma


def pressure_numpy(rho, rho0: float, c0: float, gamma: float):
    return stiffness(rho0, c0, gamma) * ((np.asarray(rho) / rho0) ** gamma - 1.0)


def density_numpy(p, rho0: float, c0: float, gamma: float):
    """Inverse EOS, used to initialise densities from a pressure field."""
    b = stiffness(rho0, c0, gamma)
    return rho0 * np.maximum(1.0 + np.asarray(p) / b, 1e-6) ** (1.0 / gamma)


@ti.func
def pressure(rho, rho0, b, gamma):
    """Eq. 4."""
    return b * (ti.pow(rho / rho0, gamma) - 1.0)


@ti.func
def density(p, rho0, b, gamma, floor):
    """Inverse of eq. 4 (ghost density seen by a phase, numerics §8); rho/rho0 >= floor^(1/gamma)
    (scheme.eos_floor on 1 + p/B: a tension beyond -B has no density)."""
    return rho0 * ti.pow(ti.max(1.0 + p / b, floor), 1.0 / gamma)
