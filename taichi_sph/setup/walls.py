"""Wall bodies as ghost particles (numerics §8), built on the host at set-up.

Each wall gives lattice layers of ghosts behind its faces. Every ghost also carries the face it
stands for:
- `wall_normal`: the unit vector from the ghost to the nearest open point of its body's faces,
  and `wall_depth`, the distance to that point (fluid that crosses the face is returned to it);
  `wall_corner` = 1 where that point is shared by faces of different directions (a convex edge
  or corner: its normal is their mean, and its plane is not the body's face).
  Its pressure is extrapolated only from fluid on that side (numerics §8), so a plate thinner
  than the kernel support keeps different pressures on its two faces.
  The same half of its support, filled with fluid or walls, tells a wetted face (which may
  hold tension) from one at a free surface (which may not).

Junctions: a face, or part of a face, that lies on or inside another wall is buried. Nothing
points at it, so a plate standing on the tank floor is one watertight boundary with the floor.
A moving wall buries no fixed wall's face: the floor under a piston's set-up position is open
floor once the piston strokes back.
Where two fixed walls meet, a ghost belongs to the body whose open face is nearest, so the floor
ghosts beside a plate's foot push on the plate. Ghosts of a later fixed wall that lie inside an
earlier fixed wall are dropped, so an overlap does not double the wall.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.spatial import cKDTree


def split_box(box, dim):
    return np.asarray(box[:dim], float), np.asarray(box[dim:], float)


def lattice(lo, hi, dx: float) -> np.ndarray:
    """Cell centres of the dx lattice filling the box [lo, hi)."""
    axes = [
        lo[a] + dx * (np.arange(max(1, int(round((hi[a] - lo[a]) / dx)))) + 0.5)
        for a in range(len(lo))
    ]
    return np.stack([g.ravel() for g in np.meshgrid(*axes, indexing="ij")], axis=1)


def tank_ghosts(box, layers: int, lid: bool, dx: float, dim: int) -> np.ndarray:
    """Ghost layers around the inner box: sides and bottom (and the top when lid)."""
    lo, hi = split_box(box, dim)
    pad = layers * dx
    outer_hi = hi + pad
    if not lid:
        outer_hi[dim - 1] = hi[dim - 1]
    pts = lattice(lo - pad, outer_hi, dx)
    inside = np.all((pts > lo) & (pts < hi), axis=1)
    return pts[~inside]


def rectangle_ghosts(box, layers: int, dx: float, dim: int) -> np.ndarray:
    """A solid body: the lattice points of the box within `layers` of its faces."""
    lo, hi = split_box(box, dim)
    pts = lattice(lo, hi, dx)
    depth = np.minimum(pts - lo, hi - pts).min(axis=1)
    return pts[depth < layers * dx]


def polyline_ghosts(points, side: str, layers: int, dx: float):
    """Layers offset from a 2D polyline on one side, convex corners filled by arcs:
    (positions, unit normals toward the fluid side, distances to the line)."""
    pts = np.asarray(points, float)
    sign = -1.0 if side == "right" else 1.0
    out, out_n, out_d, normals = [], [], [], []
    for a, b in zip(pts[:-1], pts[1:]):
        t = b - a
        length = np.linalg.norm(t)
        t /= length
        nrm = sign * np.array([-t[1], t[0]])  # toward the ghosts
        normals.append(nrm)
        m = max(1, int(round(length / dx)))
        s = (np.arange(m) + 0.5) / m * length
        for k in range(layers):
            out.append(a + np.outer(s, t) + (k + 0.5) * dx * nrm)
            out_n.append(np.tile(-nrm, (m, 1)))
            out_d.append(np.full(m, (k + 0.5) * dx))
    for v, n0, n1 in zip(pts[1:-1], normals[:-1], normals[1:]):
        a0, a1 = math.atan2(n0[1], n0[0]), math.atan2(n1[1], n1[0])
        turn = (a1 - a0 + math.pi) % (2 * math.pi) - math.pi
        for k in range(layers):
            rad = (k + 0.5) * dx
            m = int(abs(turn) * rad / dx)
            for q in range(1, m + 1):
                ang = a0 + turn * q / (m + 1)
                radial = np.array([math.cos(ang), math.sin(ang)])
                out.append((v + rad * radial)[None, :])
                out_n.append(-radial[None, :])
                out_d.append(np.array([rad]))
    allp, alln, alld = np.concatenate(out), np.concatenate(out_n), np.concatenate(out_d)
    # drop points that crowd one another at concave corners
    keep = np.ones(len(allp), bool)
    tree = cKDTree(allp)
    for i, j in sorted(tree.query_pairs(0.5 * dx)):
        if keep[i] and keep[j]:
            keep[j] = False
    return allp[keep], alln[keep], alld[keep]


class Faces:
    """The faces of a box wall that fluid may touch. Each face is (axis, coordinate, lo, hi),
    with lo, hi the box's extent on every axis. Tank: the inner box's sides and floor (and lid).
    Rectangle: its sides."""

    def __init__(self, kind: str, box, lid: bool, dim: int, pad: float):
        self.kind, self.dim = kind, dim
        self.lo, self.hi = split_box(box, dim)
        self.top_open = kind == "tank" and not lid
        self.outer_lo, self.outer_hi = self.lo - pad, self.hi + pad  # a tank's ghost layers
        if self.top_open:
            self.outer_hi[dim - 1] = self.hi[dim - 1]
        self.faces = [
            (a, c, self.lo, self.hi)
            for a in range(dim)
            for c in (self.lo[a], self.hi[a])
            if not (self.top_open and a == dim - 1 and c == self.hi[a])
        ]

    def solid(self, x: np.ndarray, eps: float) -> np.ndarray:
        """Points within eps of this wall's solid or inside it: outside a tank's inner box
        (not above an open top), or inside a rectangle."""
        if self.kind == "rectangle":
            return np.all((x > self.lo - eps) & (x < self.hi + eps), axis=1)
        out = np.zeros(len(x), bool)
        for a in range(self.dim):
            out |= x[:, a] < self.lo[a] + eps
            if not (self.top_open and a == self.dim - 1):
                out |= x[:, a] > self.hi[a] - eps
        return out

    def filled(self, x: np.ndarray, dx: float) -> np.ndarray:
        """Points strictly inside this wall's ghost layers' region (a rectangle: its box)."""
        inner = self.solid(x, -1e-9 * dx)
        if self.kind == "tank":
            inner &= np.all((x > self.outer_lo) & (x < self.outer_hi), axis=1)
        return inner

    def feet(self, x: np.ndarray) -> list[np.ndarray]:
        """The nearest point of each face to each point."""
        out = []
        for a, c, lo, hi in self.faces:
            f = np.clip(x, lo, hi)
            f[:, a] = c
            out.append(f)
        return out

    def samples(self, spacing: float) -> np.ndarray:
        """Points on every face, at most `spacing` apart (cell centres of a face grid)."""
        out = []
        for a, c, lo, hi in self.faces:
            cells = np.maximum(1, np.ceil((hi - lo) / spacing)).astype(int)
            axes = [
                [c] if k == a else lo[k] + (np.arange(cells[k]) + 0.5) * (hi[k] - lo[k]) / cells[k]
                for k in range(self.dim)
            ]
            out.append(np.stack([g.ravel() for g in np.meshgrid(*axes, indexing="ij")], axis=1))
        return np.concatenate(out)


def _nearest_open(x, b: int, claim: list, faces: dict, fixed, eps: float, spacing: float):
    """For each point of wall b: the nearest open point over the faces of the walls in `claim`
    (a face foot when it is open, else the nearest open face sample), as a unit normal (ties, a
    corner, give the mean direction), its distance, the wall it belongs to and whether it is
    such a corner. Open: not within
    eps of the solid of another wall that stays where it is against this one: a fixed wall's
    face is buried by fixed walls only (a piston moves off the floor it stood on at set-up), a
    moving wall's by every wall (the piston's foot slides on the floor)."""
    n = len(x)
    best_d = np.full(n, np.inf)
    best_v = np.zeros_like(x)
    best_b = np.full(n, b)
    tie = np.zeros_like(x)
    tol = 1e-6 * spacing

    def offer(c, vec):
        d = np.linalg.norm(vec, axis=1)
        with np.errstate(invalid="ignore"):  # buried feet: inf - inf, inf / inf
            better = d < best_d - tol
            same = np.abs(d - best_d) <= tol
            unit = vec / np.maximum(d, 1e-300)[:, None]
        tie[same] += unit[same]
        tie[better] = unit[better]
        best_v[better], best_b[better] = vec[better], c
        np.minimum(best_d, d, out=best_d)

    for c in claim:
        others = [g for k, g in faces.items() if k != c and (fixed[k] or not fixed[c])]

        def buried(p, others=others):
            return (
                np.any([g.solid(p, eps) for g in others], axis=0)
                if others
                else np.zeros(len(p), bool)
            )

        for foot in faces[c].feet(x):
            vec = foot - x
            vec[buried(foot)] = np.inf
            offer(c, vec)
        s = faces[c].samples(spacing)
        s = s[~buried(s)]
        if len(s):
            _, k = cKDTree(s).query(x)
            offer(c, s[k] - x)
    # opposite faces at equal distance (the middle of a plate) cancel: keep one of them
    flat = np.linalg.norm(tie, axis=1) < 0.5
    tie[flat] = best_v[flat] / np.maximum(best_d[flat], 1e-300)[:, None]
    normal = tie / np.maximum(np.linalg.norm(tie, axis=1), 1e-300)[:, None]
    own = best_v / np.maximum(best_d, 1e-300)[:, None]
    corner = np.isfinite(best_d) & (np.einsum("ij,ij->i", normal, own) < 1.0 - 1e-6)
    return normal, best_d, best_b, corner.astype(np.int32)


def build_ghosts(cfg: dict, dx: float, dim: int, fixed: list[bool]):
    """Ghosts of every wall of the config: positions, body index, wall_normal, wall_depth,
    wall_corner and the solid boxes (no fluid is placed inside them). `fixed[b]`: wall b never
    moves."""
    pts, body, normal, depth, corner, faces = [], [], [], [], [], {}
    for b, w in enumerate(cfg["walls"]):
        if w["type"] == "polyline":
            p, n, d = polyline_ghosts(w["points"], w["side"], w["layers"], dx)
        elif w["type"] == "tank":
            p = tank_ghosts(w["box"], w["layers"], w["lid"], dx, dim)
            n, d = np.zeros_like(p), np.zeros(len(p))
            faces[b] = Faces("tank", w["box"], w["lid"], dim, w["layers"] * dx)
        else:
            p = rectangle_ghosts(w["box"], w["layers"], dx, dim)
            n, d = np.zeros_like(p), np.zeros(len(p))
            faces[b] = Faces("rectangle", w["box"], False, dim, 0.0)
        pts.append(p)
        normal.append(n)
        depth.append(d)
        corner.append(np.zeros(len(p), np.int32))  # polyline corners are arcs: planes hold
        body.append(np.full(len(p), b))
    eps, spacing = 0.25 * dx, 0.25 * dx if dim == 2 else 0.5 * dx
    for b in faces:
        claim = [b]
        if fixed[b]:
            earlier = [faces[c] for c in faces if c < b and fixed[c]]
            if earlier:  # overlapping fixed walls: the earlier wall's ghosts fill the overlap
                keep = ~np.any([f.filled(pts[b], dx) for f in earlier], axis=0)
                pts[b], body[b] = pts[b][keep], body[b][keep]
            claim = [c for c in faces if fixed[c]]
        normal[b], depth[b], body[b], corner[b] = _nearest_open(
            pts[b], b, claim, faces, fixed, eps, spacing
        )
    if not pts:
        empty = np.zeros((0, dim)), np.zeros(0, int), np.zeros((0, dim)), np.zeros(0)
        return *empty, np.zeros(0, np.int32), []
    ghosts, bodies = np.concatenate(pts), np.concatenate(body)
    normals, depths = np.concatenate(normal), np.concatenate(depth)
    # a ghost with no open face (buried in a junction) reads inf: it returns nothing
    depths[~np.isfinite(depths)] = 0.0
    solids = [split_box(w["box"], dim) for w in cfg["walls"] if w["type"] == "rectangle"]
    return ghosts, bodies, normals, depths, np.concatenate(corner), solids
