"""Particle store: one structure-of-arrays set for fluid and wall-ghost particles.

Fields are allocated once at a capacity (rounded up to a power of two so that cases of similar
size share Taichi's compiled kernels); kernels take the active count `n` from a 0-d field.
Positions are float64 by default; `positions: cell` holds each as an integer cell index (the
neighbour grid's cell, `anchor`) and a float32 offset from that cell's corner, which resolves
small displacements anywhere in a long flume without float64 (numerics §7); `positions: f32`
(plain float32, for comparison only) does not. Every other float field uses the run's precision.
"""

import numpy as np
import taichi as ti

FLUID = 0
WALL = 1
ESCAPED = 2  # a fluid particle that left the domain: frozen, outside every sum
WATER = 0
AIR = 1
N_PHASES = 2
MAX_BODIES = 32
# the kind of a pair (i fluid, j any) within the support (numerics §1)
SAME_PHASE = 0
OTHER_PHASE = 1
GHOST = 2


def bucket(n: int, minimum: int = 1024) -> int:
    """Next power of two >= n."""
    size = minimum
    while size < n:
        size *= 2
    return size


# Fields that describe a particle and survive a step; reordering and checkpoints move these.
PERSISTENT = (
    "pos",
    "vel",
    "rho",
    "mass",
    "kind",
    "phase",
    "body",
    "pos_init",
    "pid",
    "wall_normal",
    "wall_depth",
    "wall_corner",
)
# a ghost's face (setup.walls); a store loaded without it extrapolates from every side and
# never treats a ghost as dry
WALL_GEOMETRY = ("wall_normal", "wall_depth", "wall_corner")
POSITIONS = ("f64", "cell", "f32")  # runtime.positions (numerics §7)


@ti.data_oriented
class Particles:
    def __init__(self, dim: int, capacity: int, real, positions: str = "f64", frame=None):
        """positions: one of POSITIONS; `cell` needs frame = (lo, cell size), the neighbour
        grid's (neighbours.grid_frame), so that a particle's anchor is its grid cell."""
        self.dim = dim
        self.real = real
        self.np_real = np.float64 if real == ti.f64 else np.float32
        self.capacity = bucket(capacity)
        cap = self.capacity
        vec = ti.types.vector(dim, real)
        vec64 = ti.types.vector(dim, ti.f64)
        mat = ti.types.matrix(dim, dim, real)
        self.n = ti.field(ti.i32, shape=())
        if positions not in POSITIONS:
            raise ValueError(f"positions must be one of {POSITIONS}, not {positions!r}")
        self.positions = positions
        self.cells = positions == "cell"  # static: anchor + offset (numerics §7)
        self.pos_real = ti.f64 if positions == "f64" else ti.f32
        self.np_pos = np.float64 if positions == "f64" else np.float32
        self.ivec = ti.types.vector(dim, ti.i32)
        self.frame_lo = vec64.field(shape=())
        self.frame_cs = ti.field(ti.f64, shape=())
        self.frame = None
        if self.cells:
            if frame is None:
                raise ValueError("positions: cell needs the neighbour grid's frame")
            self.frame = (np.asarray(frame[0], dtype=np.float64), float(frame[1]))
            self.frame_lo[None] = self.frame[0].tolist()
            self.frame_cs[None] = self.frame[1]
        # state
        self.pos = ti.Vector.field(dim, self.pos_real, cap)  # cell: offset from anchor's corner
        self.anchor = self.ivec.field(shape=cap if self.cells else 1)  # cell: grid cell index
        # fields that reordering moves (checkpoints hold PERSISTENT, positions absolute)
        self.persistent = PERSISTENT + (("anchor",) if self.cells else ())
        self.vel = vec.field(shape=cap)
        self.rho = ti.field(real, cap)
        self.mass = ti.field(real, cap)  # fluid: mass [kg]; ghost: lattice volume dx^d [m^d]
        self.kind = ti.field(ti.i32, cap)
        self.phase = ti.field(ti.i32, cap)
        self.body = ti.field(ti.i32, cap)  # wall body index, -1 for fluid
        self.pos_init = vec64.field(shape=cap)  # ghost reference position (body at rest)
        self.pid = ti.field(ti.i32, cap)  # original index, stable across reordering
        self.wall_normal = vec.field(shape=cap)  # ghost: unit vector toward its face's fluid side
        self.wall_depth = ti.field(real, cap)  # ghost: distance to that face [m]
        self.wall_corner = ti.field(ti.i32, cap)  # ghost: 1 where that point is a convex corner
        # derived each stage
        self.p = ti.field(real, cap)  # fluid: its pressure; ghost: the water state (numerics §8)
        self.p_air = ti.field(real, cap)  # ghost: the air state, from the air only
        self.rho_air = ti.field(real, cap)  # ghost: the density air sees (inverse EOS)
        self.L = mat.field(shape=cap)  # renormalisation matrix (numerics §2)
        self.grad_rho = vec.field(shape=cap)  # <grad rho>^L
        self.normal = vec.field(shape=cap)
        self.lam = ti.field(real, cap)
        self.fs = ti.field(ti.i32, cap)  # 1 = free-surface particle
        self.n_fluid_nb = ti.field(ti.i32, cap)
        self.tension_free = ti.field(ti.i32, cap)  # 1: water at a free surface (numerics §8)
        self.tension_floor = ti.field(real, cap)  # the least p it keeps: 0, or the air's (§13)
        self.nearest_ghost = ti.field(ti.i32, cap)  # fluid: its nearest ghost, -1 none (§8)
        self.drho = ti.field(real, cap)
        self.dvel = vec.field(shape=cap)
        self.shift = vec.field(shape=cap)
        # RK4 registers
        self.pos_step = ti.Vector.field(dim, self.pos_real, cap)
        self.vel_step = vec.field(shape=cap)
        self.rho_step = ti.field(real, cap)
        self.acc_pos = ti.Vector.field(dim, self.pos_real, cap)
        self.acc_vel = vec.field(shape=cap)
        self.acc_rho = ti.field(real, cap)
        # per-phase constants (eq. 4) and per-body kinematics (numerics §8)
        self.rho0 = ti.field(real, N_PHASES)
        self.gamma = ti.field(real, N_PHASES)
        self.c0 = ti.field(real, N_PHASES)
        self.B = ti.field(real, N_PHASES)
        self.body_disp = vec64.field(shape=MAX_BODIES)
        self.body_vel = vec.field(shape=MAX_BODIES)
        self.body_acc = vec.field(shape=MAX_BODIES)

    @ti.func
    def pair_kind(self, phase_i, j):
        """SAME_PHASE, OTHER_PHASE or GHOST: what neighbour j is to a fluid particle of
        phase_i (numerics §1; every pair rule of the scheme is stated per kind)."""
        res = GHOST
        if self.kind[j] == FLUID:
            res = OTHER_PHASE
            if self.phase[j] == phase_i:
                res = SAME_PHASE
        return res

    @ti.func
    def behind(self, j, r_ji):
        """A fluid particle at r_j - r_ji lies behind ghost j's plane, (r_i - r_j).n_j < 0: on a
        thin body's far face, or inside the wall (numerics §8)."""
        return r_ji.dot(self.wall_normal[j]) > 0.0  # r_ji = r_j - r_i

    @ti.func
    def ghost_state(self, j, phase_i):
        """(p_j, rho_j) of ghost j as a particle of phase_i sees it: each phase reads the state
        extrapolated from its own phase (numerics §8, §13)."""
        p_j, rho_j = self.p[j], self.rho[j]
        if phase_i != WATER:
            p_j, rho_j = self.p_air[j], self.rho_air[j]
        return p_j, rho_j

    # ------------------------------------------------------------------ positions (numerics §7)
    @ti.func
    def anchor_of(self, i):
        """Particle i's anchor cell (zero unless positions: cell)."""
        a = ti.Vector.zero(ti.i32, self.dim)
        if ti.static(self.cells):
            a = self.anchor[i]
        return a

    @ti.func
    def offset(self, j, a, x):
        """r_j - (a, x) in the store's precision, for the point x in the frame of anchor a
        (positions f64/f32: a = 0 and x absolute); exact cell differences in cell mode."""
        r = ti.cast(self.pos[j] - x, self.real)
        if ti.static(self.cells):
            cells = ti.cast(self.anchor[j] - a, ti.f32) * ti.cast(self.frame_cs[None], ti.f32)
            r += ti.cast(cells, self.real)
        return r

    @ti.func
    def separation(self, i, j):
        """r_i - r_j in the store's precision."""
        return self.offset(i, self.anchor_of(j), self.pos[j])

    @ti.func
    def position(self, i):
        """Particle i's absolute position in float64 (probes, windows, binning)."""
        x = ti.cast(self.pos[i], ti.f64)
        if ti.static(self.cells):
            x += self.frame_lo[None] + ti.cast(self.anchor[i], ti.f64) * self.frame_cs[None]
        return x

    @ti.func
    def set_position(self, i, x):
        """Particle i at the absolute float64 position x."""
        if ti.static(self.cells):
            a = ti.cast(ti.floor((x - self.frame_lo[None]) / self.frame_cs[None]), ti.i32)
            self.anchor[i] = a
            x = x - self.frame_lo[None] - ti.cast(a, ti.f64) * self.frame_cs[None]
        self.pos[i] = ti.cast(x, self.pos_real)

    @ti.kernel
    def rebase(self):
        """cell: move each particle's anchor to the cell its offset has reached."""
        if ti.static(self.cells):
            cs = ti.cast(self.frame_cs[None], ti.f32)
            for i in range(self.n[None]):
                x = self.pos[i]
                if (ti.abs(x) < 1e30).all():  # a non-finite one is the grid's to report
                    k = ti.cast(ti.floor(x / cs), ti.i32)
                    self.anchor[i] += k
                    self.pos[i] = x - ti.cast(k, ti.f32) * cs

    def absolute(self, pos: np.ndarray, anchor: np.ndarray | None) -> np.ndarray:
        """Host: absolute float64 positions of offsets pos in the cells anchor."""
        pos = pos.astype(np.float64)
        if self.cells:
            lo, cs = self.frame
            pos = pos + lo + anchor.astype(np.float64) * cs
        return pos

    def position_host(self, i: int) -> np.ndarray:
        """Host: particle i's absolute position (messages)."""
        a = self.anchor[i].to_numpy() if self.cells else None
        return self.absolute(self.pos[i].to_numpy()[None], None if a is None else a[None])[0]

    def count(self) -> int:
        return int(self.n[None])

    def load(self, arrays: dict[str, np.ndarray]) -> None:
        """Copy host arrays (persistent fields, first n rows) into the store."""
        n = len(arrays["pos"])
        if n > self.capacity:
            raise ValueError(f"{n} particles exceed the capacity {self.capacity}")
        self.n[None] = n
        arrays = dict(arrays)
        if self.cells:  # absolute -> anchor cell + offset (numerics §7)
            lo, cs = self.frame
            x = np.asarray(arrays["pos"], dtype=np.float64)
            a = np.floor((x - lo) / cs).astype(np.int32)
            arrays["anchor"] = a
            arrays["pos"] = x - lo - a * cs
        for name in self.persistent:
            if name in WALL_GEOMETRY and name not in arrays:
                continue
            f = getattr(self, name)
            full = f.to_numpy()
            full[:n] = arrays[name]
            if name == "body":
                full[n:] = -1
            f.from_numpy(full)

    def snapshot(self, names=PERSISTENT) -> dict[str, np.ndarray]:
        """Host copies of the active rows of the named fields (output and checkpoints only);
        positions absolute, in float64."""
        n = self.count()
        out = {name: getattr(self, name).to_numpy()[:n] for name in names}
        if "pos" in out:
            a = self.anchor.to_numpy()[:n] if self.cells else None
            out["pos"] = self.absolute(out["pos"], a)
        return out

    def set_phase_constants(self, phases: list) -> None:
        """rho0, gamma, c0 and B of each phase (setup.case.Phase, numerics §2)."""
        for k, ph in enumerate(phases):
            self.rho0[k] = ph.rho0
            self.gamma[k] = ph.gamma
            self.c0[k] = ph.c0
            self.B[k] = ph.B
