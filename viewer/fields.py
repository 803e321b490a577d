"""Particles to a regular grid for contour views: Shepard interpolation with the solver's kernel.

f(x) = sum_j f_j W(x - x_j) V_j / sum_j W V_j over fluid particles within 2h; a node whose kernel
sum is below 1/2 (outside the water: the free surface sits where it is 1/2) is left empty (NaN).
Vorticity is computed on the grid from the interpolated velocity.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.sparse import coo_matrix
from scipy.spatial import cKDTree


def wendland(r, h):
    """Wendland C2 in 2D (numerics §1)."""
    q = np.clip(r / h, 0.0, 2.0)
    return 7.0 / (4.0 * math.pi * h * h) * (1 - q / 2) ** 4 * (2 * q + 1)


def hydrostatic(run_info: dict):
    """p_h(y) = rho0 g max(level - y, 0) of a run's still water (its config): the part a
    dynamic-pressure frame removes."""
    cfg = run_info.get("config", {})
    rho0 = cfg.get("physics", {}).get("water", {}).get("rho0", 1000.0)
    g = float(np.linalg.norm(cfg.get("physics", {}).get("gravity", [0.0, -9.81])))
    level = cfg.get("probes", {}).get("still_water_level")
    if level is None:
        level = cfg.get("case", {}).get("reference_depth", 0.0)
    return lambda y: rho0 * g * np.maximum(level - y, 0.0)


def particle_values(snap: dict, field: str, p_hydrostatic=None) -> np.ndarray:
    if field == "pressure":
        return snap["pressure"]
    if field == "dynamic_pressure":
        return snap["pressure"] - p_hydrostatic(snap["points"][:, 1])
    if field == "density":
        return snap["density"]
    if field == "phase":
        return snap["phase"].astype(float)
    if field in ("velocity", "vorticity"):
        return np.linalg.norm(snap["velocity"][:, :2], axis=1)
    raise KeyError(field)


def to_grid(
    points: np.ndarray,
    values: np.ndarray,
    dx: float,
    window,
    spacing: float | None = None,
    h_ratio: float = 2.0,
    walls: np.ndarray | None = None,
):
    """(X, Y, F, S): grid nodes, interpolated values (one column per value component), kernel sum.

    `values` is (n,) or (n, k); `window` = (x0, x1, y0, y1). With the wall ghosts' positions
    (`walls`) a node next to a wall is wet when fluid and wall together fill its kernel, so the
    water reaches the wall face instead of stopping dx/2 short of it."""
    x0, x1, y0, y1 = window
    s = spacing or dx
    h = h_ratio * dx
    xs = np.arange(x0, x1 + 0.5 * s, s)
    ys = np.arange(y0, y1 + 0.5 * s, s)
    X, Y = np.meshgrid(xs, ys)
    nodes = np.column_stack([X.ravel(), Y.ravel()])
    keep = (
        (points[:, 0] > x0 - 2 * h)
        & (points[:, 0] < x1 + 2 * h)
        & (points[:, 1] > y0 - 2 * h)
        & (points[:, 1] < y1 + 2 * h)
    )
    pts = points[keep]
    vals = np.asarray(values, float)[keep]
    if vals.ndim == 1:
        vals = vals[:, None]
    if len(pts) == 0:
        return X, Y, np.full(X.shape + (vals.shape[1],), np.nan), np.zeros(X.shape)
    dist = cKDTree(nodes).sparse_distance_matrix(cKDTree(pts), 2 * h, output_type="coo_matrix")
    w = coo_matrix(
        (wendland(dist.data, h) * dx * dx, (dist.row, dist.col)), shape=(len(nodes), len(pts))
    ).tocsr()
    S = np.asarray(w.sum(axis=1)).ravel()
    F = w @ vals
    with np.errstate(invalid="ignore", divide="ignore"):
        F = F / S[:, None]
    wet = S >= 0.5
    if walls is not None and len(walls):
        near = cKDTree(walls).sparse_distance_matrix(
            cKDTree(nodes), 2 * h, output_type="coo_matrix"
        )
        S_w = np.bincount(near.col, weights=wendland(near.data, h) * dx * dx, minlength=len(nodes))
        wet |= (S >= 0.15) & (S + S_w >= 0.9)
    F[~wet] = np.nan
    return X, Y, F.reshape(X.shape + (vals.shape[1],)), S.reshape(X.shape)


def vorticity(U: np.ndarray, V: np.ndarray, spacing: float) -> np.ndarray:
    """omega_z = dv/dx - du/dy on the grid (NaN where a neighbour node is empty)."""
    dv_dx = np.gradient(V, spacing, axis=1)
    du_dy = np.gradient(U, spacing, axis=0)
    return dv_dx - du_dy
