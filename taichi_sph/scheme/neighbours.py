"""Cell-linked neighbour search on a uniform grid (counting sort + prefix sum) and reordering.

Cells are 2h / reach wide, so all neighbours of a particle lie in the (2 reach + 1)^d surrounding
cells; cells are numbered with x fastest, so each row of 2 reach + 1 cells is one contiguous range
of the sorted index. reach = 2 (cells h wide) checks 25 h^2 of candidates per particle in 2D
instead of the 36 h^2 of reach = 1.
Escaped particles (runtime.escaped = remove) go to one extra cell after the last, which no
neighbour range reaches, so they drop out of every sum and reordering moves them to the end.
Inside a cell particles are ordered by (sub-cell, index), which makes the order, and so every sum
over neighbours, independent of thread scheduling: runs are bit-reproducible on the CPU.
"""

import math

import numpy as np
import taichi as ti

from taichi_sph.scheme.particles import ESCAPED, FLUID, Particles, bucket

SCAN_BLOCK = 1024


def grid_frame(lo, support: float, reach: int = 2):
    """(lower corner, cell size) of the grid over a domain starting at lo: `reach` padding cells
    on every side, cells support / reach wide. positions: cell anchors particles to these
    cells (numerics §7), so the store is built with this frame."""
    return np.asarray(lo, dtype=float) - support, support / reach


@ti.data_oriented
class CellGrid:
    def __init__(self, particles: Particles, lo, hi, support: float, reach: int = 2):
        self.ps = particles
        dim = particles.dim
        self.dim = dim
        self.reach = reach
        lo, cell_size = grid_frame(lo, support, reach)
        hi = np.asarray(hi, dtype=float) + support
        if particles.cells and not (
            np.allclose(particles.frame[0], lo, rtol=0, atol=1e-12)
            and abs(particles.frame[1] - cell_size) <= 1e-12 * cell_size
        ):
            raise ValueError("a store with positions: cell must be built on this grid's frame")
        dims = [max(1, math.ceil((hi[a] - lo[a]) / cell_size)) for a in range(dim)]
        self.shape = dims
        self.n_cells = int(np.prod(dims))
        self.lo_host, self.cell_size = lo, cell_size
        cap_cells = bucket(self.n_cells + 1)
        self.n_blocks_cap = cap_cells // SCAN_BLOCK + 1
        self.lo = ti.Vector.field(dim, ti.f64, shape=())
        self.inv_cs = ti.field(ti.f64, shape=())
        self.dims = ti.Vector.field(dim, ti.i32, shape=())
        self.ncell = ti.field(ti.i32, shape=())
        self.start = ti.field(ti.i32, cap_cells + 1)
        self.cursor = ti.field(ti.i32, cap_cells + 1)
        self.fluid_count = ti.field(ti.i32, cap_cells + 1)  # fluid particles per cell
        self.block_sum = ti.field(ti.i32, self.n_blocks_cap + 1)
        cap = particles.capacity
        self.ids = ti.field(ti.i32, cap)
        self.cell = ti.field(ti.i32, cap)
        self.sub = ti.field(ti.i32, cap)
        self.bad = ti.field(ti.i32, shape=())  # first particle outside the grid or non-finite
        self.escaped = ti.field(ti.i32, shape=())  # particles removed by the last build
        self.escaped_last = ti.field(ti.i32, shape=())  # index of one of them
        self.lo[None] = lo.tolist()
        self.inv_cs[None] = 1.0 / cell_size
        self.dims[None] = dims
        self.ncell[None] = self.n_cells
        # scratch copies for reordering, one per persistent field
        self._tmp = {name: self._like(getattr(particles, name)) for name in particles.persistent}
        # rows of cells along x, (2 reach + 1)^(d-1) contiguous ranges (for_each_neighbour):
        # ri (the vertical offset) unrolled, ro (3D: the y offset) a runtime loop, so a 3D kernel
        # holds 5 copies of its neighbour-loop body, not 25 (compile time); in 2D n_outer = 1
        self.n_inner = 2 * reach + 1
        self.n_outer = 2 * reach + 1 if dim == 3 else 1

    @staticmethod
    def _like(f):
        if isinstance(f, ti.lang.matrix.MatrixField):
            return ti.Vector.field(f.n, f.dtype, f.shape)
        return ti.field(f.dtype, f.shape)

    # ------------------------------------------------------------------ device functions
    @ti.func
    def cell_of(self, a, x):
        """Cell of the point x in the frame of anchor a (Particles.offset)."""
        c = ti.Vector.zero(ti.i32, self.dim)
        if ti.static(self.ps.cells):  # the anchors are this grid's cells
            c = a + ti.cast(ti.floor(x * ti.cast(self.inv_cs[None], ti.f32)), ti.i32)
        else:
            c = ti.cast(ti.floor((x - self.lo[None]) * self.inv_cs[None]), ti.i32)
        return c

    @ti.func
    def flat(self, c):
        idx = c[self.dim - 1]
        for a in ti.static(range(self.dim - 2, -1, -1)):
            idx = idx * self.dims[None][a] + c[a]
        return idx

    @ti.func
    def row_cells(self, c, ro, ri: ti.template()):
        """Flat indices [first, last] of the row (2 reach + 1 cells along x, contiguous) around
        cell c offset by ri - reach along the vertical axis and, in 3D, by ro - reach along y;
        first > last where the row lies outside the grid."""
        d = self.dims[None]
        first, last = 0, -1
        inside = True
        cc = c
        cc[self.dim - 1] = c[self.dim - 1] + ti.static(ri - self.reach)
        if ti.static(self.dim == 3):
            cc[1] = c[1] + ro - self.reach
        for a in ti.static(range(1, self.dim)):
            if cc[a] < 0 or cc[a] >= d[a]:
                inside = False
        if inside:
            c0 = cc
            c1 = cc
            c0[0] = ti.max(c[0] - ti.static(self.reach), 0)
            c1[0] = ti.min(c[0] + ti.static(self.reach), d[0] - 1)
            first, last = self.flat(c0), self.flat(c1)
        return first, last

    @ti.func
    def row_span(self, c, ro, ri: ti.template()):
        """Sorted-index range [lo, hi) of the particles in that row (`row_cells`)."""
        first, last = self.row_cells(c, ro, ri)
        lo, hi = 0, 0
        if first <= last:
            lo, hi = self.start[first], self.start[last + 1]
        return lo, hi

    @ti.func
    def around(self, i, radius2, task: ti.template(), acc: ti.template()):
        """for_each_neighbour of particle i."""
        self.for_each_neighbour(i, self.ps.anchor_of(i), self.ps.pos[i], radius2, task, acc)

    @ti.func
    def around_point(self, x, radius2, task: ti.template(), acc: ti.template()):
        """for_each_neighbour of the absolute float64 point x (a probe)."""
        a = ti.Vector.zero(ti.i32, self.dim)
        xa = x
        if ti.static(self.ps.cells):
            a = ti.cast(ti.floor((x - self.lo[None]) * self.inv_cs[None]), ti.i32)
            xa = x - self.lo[None] - ti.cast(a, ti.f64) * self.ps.frame_cs[None]
        self.for_each_neighbour(-1, a, ti.cast(xa, self.ps.pos_real), radius2, task, acc)

    @ti.func
    def for_each_neighbour(self, i, a, x, radius2, task: ti.template(), acc: ti.template()):
        """The one neighbour loop (numerics §12): task(j, r_ji, d2, acc) for every particle
        j != i with d2 = |r_j - x|^2 < radius2, r_ji = r_j - x in the store's precision, x in
        the frame of anchor a (Particles.offset). i is the particle at x (-1 for a probe
        point); acc is the caller's struct, read and accumulated by the task. The vertical row
        offset is unrolled, the 3D spanwise one a runtime loop."""
        c = self.cell_of(a, x)
        for ro in range(self.n_outer):
            for ri in ti.static(range(self.n_inner)):
                lo, hi = self.row_span(c, ro, ri)
                for k in range(lo, hi):
                    j = self.ids[k]
                    if j != i:
                        r_ji = self.ps.offset(j, a, x)
                        d2 = r_ji.dot(r_ji)
                        if d2 < radius2:
                            task(j, r_ji, d2, acc)

    @ti.func
    def fluid_nearby(self, c):
        """Whether any fluid particle lies in the (2 reach + 1)^d cells around cell c (every
        fluid neighbour within 2h does)."""
        found = False
        for ro in range(self.n_outer):
            for ri in ti.static(range(self.n_inner)):
                first, last = self.row_cells(c, ro, ri)
                for cell in range(first, last + 1):
                    if self.fluid_count[cell] > 0:
                        found = True
        return found

    # ------------------------------------------------------------------ kernels
    @ti.func
    def _place(self, i, remove_escaped):
        """(cell, sub-cell) of particle i. Escaped particles go to the extra cell nc; a fluid
        particle outside the grid becomes ESCAPED there with remove_escaped, else it (or any
        non-finite particle) is reported in `bad`."""
        nc, d = self.ncell[None], self.dims[None]
        x = self.ps.pos[i]
        rel = ti.Vector.zero(ti.f64, self.dim)
        if ti.static(self.ps.cells):
            rel = ti.cast(self.ps.anchor[i], ti.f64) + x * self.inv_cs[None]
        else:
            rel = (x - self.lo[None]) * self.inv_cs[None]
        inside = True
        finite = True
        for a in ti.static(range(self.dim)):
            # (also false for NaN)
            if not (rel[a] >= ti.static(self.reach) and rel[a] < d[a] - ti.static(self.reach)):
                inside = False
            if not (ti.abs(x[a]) < 1e30):
                finite = False
        if self.ps.kind[i] == FLUID:
            for a in ti.static(range(self.dim)):
                if not (ti.abs(self.ps.vel[i][a]) < 1e30):
                    finite = False
            if not (ti.abs(self.ps.rho[i]) < 1e30):
                finite = False
        c = 0
        s = 0
        if self.ps.kind[i] == ESCAPED:
            c = nc
        elif inside and finite:
            ci = ti.cast(ti.floor(rel), ti.i32)
            c = self.flat(ci)
            for a in ti.static(range(self.dim)):
                if rel[a] - ci[a] >= 0.5:
                    s += 1 << a
        elif finite and remove_escaped != 0 and self.ps.kind[i] == FLUID:
            self.ps.kind[i] = ESCAPED
            c = nc
            ti.atomic_add(self.escaped[None], 1)
            ti.atomic_max(self.escaped_last[None], i)
        else:
            ti.atomic_max(self.bad[None], i)
        return c, s

    @ti.kernel
    def _bin(self, remove_escaped: ti.i32):
        """Cell, sub-cell and per-cell counts (all particles, fluid) of every particle."""
        nc = self.ncell[None]
        self.bad[None] = -1
        self.escaped[None] = 0
        self.escaped_last[None] = -1
        for c in range(nc + 2):
            self.cursor[c] = 0
            self.fluid_count[c] = 0
        for i in range(self.ps.n[None]):
            c, s = self._place(i, remove_escaped)
            self.cell[i] = c
            self.sub[i] = s
            ti.atomic_add(self.cursor[c], 1)
            if self.ps.kind[i] == FLUID:
                ti.atomic_add(self.fluid_count[c], 1)

    @ti.kernel
    def _prefix_sum(self):
        """start = exclusive prefix sum of the counts: per block, over blocks, then offsets
        (cells 0..nc, the last one holding escaped particles; start[nc + 1] = n)."""
        nc = self.ncell[None]
        nb = (nc + 1 + SCAN_BLOCK) // SCAN_BLOCK
        for b in range(nb):
            acc = 0
            for k in range(SCAN_BLOCK):
                c = b * SCAN_BLOCK + k
                if c <= nc + 1:
                    self.start[c] = acc
                    acc += self.cursor[c]
            self.block_sum[b] = acc
        ti.loop_config(serialize=True)
        for _ in range(1):  # one serial pass over the block sums
            acc = 0
            for k in range(nb):
                v = self.block_sum[k]
                self.block_sum[k] = acc
                acc += v
        for c in range(nc + 2):
            self.start[c] += self.block_sum[c // SCAN_BLOCK]
            self.cursor[c] = self.start[c]

    @ti.kernel
    def _sort(self):
        """ids: particles by cell, then inside each cell (the escaped one too) by (sub-cell,
        index), an order that does not depend on thread scheduling."""
        n, nc = self.ps.n[None], self.ncell[None]
        for i in range(n):
            k = ti.atomic_add(self.cursor[self.cell[i]], 1)
            self.ids[k] = i
        for c in range(nc + 1):
            a, b = self.start[c], self.start[c + 1]
            for k in range(a + 1, b):
                v = self.ids[k]
                kv = self.sub[v] * n + v
                m = k - 1
                while m >= a and self.sub[self.ids[m]] * n + self.ids[m] > kv:
                    self.ids[m + 1] = self.ids[m]
                    m -= 1
                self.ids[m + 1] = v

    @ti.kernel
    def _gather(self, src: ti.template(), tmp: ti.template()):
        for k in range(self.ps.n[None]):
            tmp[k] = src[self.ids[k]]
        for k in range(self.ps.n[None]):
            src[k] = tmp[k]

    @ti.kernel
    def _identity(self):
        for k in range(self.ps.n[None]):
            self.ids[k] = k

    # ------------------------------------------------------------------ host API
    def build(self, remove_escaped: bool = False) -> int:
        """Bin all particles; returns -1, or the index of a particle that is outside the grid
        or carries a non-finite value. With remove_escaped, a fluid particle with finite values
        that is outside the grid becomes ESCAPED instead (counted in `escaped`)."""
        self._bin(int(remove_escaped))
        self._prefix_sum()
        self._sort()
        return int(self.bad[None])

    def reorder(self) -> None:
        """Permute the persistent particle fields into cell order (call right after build)."""
        for name in self.ps.persistent:
            self._gather(getattr(self.ps, name), self._tmp[name])
        self._identity()
