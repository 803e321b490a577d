"""Live view of a running simulation (`simulate --live`): a Taichi GGUI window showing the
particles coloured by pressure (a 3D run seen from the side: x and the vertical axis). Needs a
display and Vulkan; where the window cannot open the run says so once and carries on without it.
Closing the window stops the view, not the run."""

import numpy as np
import taichi as ti

from taichi_sph.scheme.particles import FLUID, Particles


@ti.data_oriented
class LiveView:
    def __init__(self, particles: Particles, lo, hi, p_range: float, size=(1280, 480)):
        self.ps = particles
        self.window = None
        try:
            self.window = ti.ui.Window("taichi_sph (pressure)", size, vsync=False)
        except Exception as exc:  # no Vulkan, no display: GGUI raises RuntimeError
            print(f"live view unavailable ({exc}); carrying on without it", flush=True)
            return
        self.canvas = self.window.get_canvas()
        n = particles.capacity
        self.xy = ti.Vector.field(2, ti.f32, n)
        self.rgb = ti.Vector.field(3, ti.f32, n)
        self.xy.fill(-10.0)  # unused capacity off screen
        lo, hi = np.asarray(lo, float), np.asarray(hi, float)
        lo, hi = lo[[0, -1]], hi[[0, -1]]  # x and the vertical axis
        span = float(max(hi[0] - lo[0], (hi[1] - lo[1]) * size[0] / size[1]))
        self.origin, self.scale = lo, 1.0 / span
        self.p_range = p_range
        self.radius = 0.5 / size[0]

    @ti.kernel
    def _fill(self, ox: ti.f64, oy: ti.f64, scale: ti.f64, p_range: ti.f64, aspect: ti.f64):
        for i in range(self.ps.n[None]):
            x = self.ps.pos[i]
            self.xy[i] = ti.Vector(
                [(x[0] - ox) * scale, (x[self.ps.dim - 1] - oy) * scale * aspect]
            )
            c = ti.Vector([0.55, 0.55, 0.55])
            if self.ps.kind[i] == FLUID:  # blue -> green -> red over [0, p_range]
                s = ti.min(ti.max(self.ps.p[i] / p_range, 0.0), 1.0)
                c = ti.Vector([s, 1.0 - ti.abs(2.0 * s - 1.0), 1.0 - s])
            self.rgb[i] = ti.cast(c, ti.f32)

    def update(self) -> None:
        if self.window is None:
            return
        if not self.window.running:
            self.window = None
            return
        w, h = self.window.get_window_shape()
        self._fill(self.origin[0], self.origin[1], self.scale, self.p_range, w / h)
        self.canvas.set_background_color((1.0, 1.0, 1.0))
        self.canvas.circles(self.xy, radius=self.radius, per_vertex_color=self.rgb)
        self.window.show()
