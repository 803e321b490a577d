"""The air window's open edges (numerics §13): air that leaves the window box is removed.

Outside the window the water keeps its free surface, so air carried out of the box (by the
jet, or pushed out as the pocket escapes) would only be a cloud with nothing to balance it.
A removed particle becomes ESCAPED (frozen, outside every sum) and is counted in
diagnostics.csv (air_removed).
"""

import taichi as ti

from taichi_sph.scheme.particles import AIR, ESCAPED, FLUID, Particles


@ti.data_oriented
class AirWindow:
    def __init__(self, ps: Particles, lo, hi):
        self.ps = ps
        self.lo = ti.Vector.field(ps.dim, ti.f64, shape=())
        self.hi = ti.Vector.field(ps.dim, ti.f64, shape=())
        self.lo[None], self.hi[None] = list(map(float, lo)), list(map(float, hi))

    @ti.kernel
    def remove_outside(self):
        """Air outside the box becomes ESCAPED (diagnostics count it from there: no read back
        here, so no host-device sync per step)."""
        for i in range(self.ps.n[None]):
            if self.ps.kind[i] == FLUID and self.ps.phase[i] == AIR:
                x = self.ps.position(i)
                inside = 1
                for a in ti.static(range(self.ps.dim)):
                    if x[a] < self.lo[None][a] or x[a] > self.hi[None][a]:
                        inside = 0
                if inside == 0:
                    self.ps.kind[i] = ESCAPED
