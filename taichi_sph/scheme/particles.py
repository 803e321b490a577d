"""Particle store: one structure-of-arrays set for fluid and wall-ghost particles.

Fields are allocated once at a capacity (rounded up to a power of two so that cases of similar
size share Taichi's compiled kernels); kernels take the active count `n` from a 0-d field.
Positions are always float64 (numerics §7); every other float field uses the run's precision.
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
)
# a ghost's face (setup.walls); a store loaded without it extrapolates from every side and
# never treats a ghost as dry
WALL_GEOMETRY = ("wall_normal", "wall_depth")


@ti.data_oriented
class Particles:
    def __init__(self, dim: int, capacity: int, real):
        self.dim = dim
        self.real = real
        self.np_real = np.float64 if real == ti.f64 else np.float32
        self.capacity = bucket(capacity)
        cap = self.capacity
        vec = ti.types.vector(dim, real)
        vec64 = ti.types.vector(dim, ti.f64)
        mat = ti.types.matrix(dim, dim, real)
        self.n = ti.field(ti.i32, shape=())
        # state
        self.pos = ti.Vector.field(dim, ti.f64, cap)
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
        self.nearest_ghost = ti.field(ti.i32, cap)  # fluid: its nearest ghost, -1 none (§8)
        self.drho = ti.field(real, cap)
        self.dvel = vec.field(shape=cap)
        self.shift = vec.field(shape=cap)
        # RK4 registers
        self.pos_step = vec64.field(shape=cap)
        self.vel_step = vec.field(shape=cap)
        self.rho_step = ti.field(real, cap)
        self.acc_pos = vec64.field(shape=cap)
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

    def count(self) -> int:
        return int(self.n[None])

    def load(self, arrays: dict[str, np.ndarray]) -> None:
        """Copy host arrays (persistent fields, first n rows) into the store."""
        n = len(arrays["pos"])
        if n > self.capacity:
            raise ValueError(f"{n} particles exceed the capacity {self.capacity}")
        self.n[None] = n
        for name in PERSISTENT:
            if name in WALL_GEOMETRY and name not in arrays:
                continue
            f = getattr(self, name)
            full = f.to_numpy()
            full[:n] = arrays[name]
            if name == "body":
                full[n:] = -1
            f.from_numpy(full)

    def snapshot(self, names=PERSISTENT) -> dict[str, np.ndarray]:
        """Host copies of the active rows of the named fields (output and checkpoints only)."""
        n = self.count()
        return {name: getattr(self, name).to_numpy()[:n] for name in names}

    def set_phase_constants(self, phases: list) -> None:
        """rho0, gamma, c0 and B of each phase (setup.case.Phase, numerics §2)."""
        for k, ph in enumerate(phases):
            self.rho0[k] = ph.rho0
            self.gamma[k] = ph.gamma
            self.c0[k] = ph.c0
            self.B[k] = ph.B
