"""Live view of a running simulation (`simulate --live`): a Taichi GGUI window showing the
particles coloured by pressure (a 3D run seen from the side: x and the vertical axis), fitted to
the case's walls and water (or `--live-window`) with its aspect kept, particles drawn Δx wide,
the time, the step rate and a pressure scale that follows the run. Needs a display and Vulkan
(on a headless machine: Xvfb and Mesa's software Vulkan); where the window cannot open the run
says so once and carries on without it. Closing the window stops the view, not the run.
With TAICHI_SPH_LIVE_SAVE=FILE.png every shown frame is also saved there."""

import os
import sys
import time

import numpy as np
import taichi as ti

from taichi_sph.scheme.particles import FLUID, Particles

BAR = 24  # circles of the pressure scale


@ti.data_oriented
class LiveView:
    def __init__(self, particles: Particles, lo, hi, p_floor: float, dx: float, size=(1280, 480)):
        """lo, hi: the box to show, (x, vertical) [m]; p_floor: the smallest pressure scale
        [Pa]; dx: the particle spacing [m]."""
        self.ps = particles
        self.window = None
        if sys.platform.startswith("linux") and not (
            os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")
        ):  # GLFW would end the process rather than raise
            print(
                "live view unavailable (no display: DISPLAY is not set); carrying on without it",
                flush=True,
            )
            return
        try:
            self.window = ti.ui.Window("taichi_sph (pressure)", size, vsync=False)
        except Exception as exc:  # no Vulkan, no display: GGUI raises RuntimeError
            print(f"live view unavailable ({exc}); carrying on without it", flush=True)
            return
        self.canvas = self.window.get_canvas()
        n = particles.capacity
        self.xy = ti.Vector.field(2, ti.f32, n)
        self.rgb = ti.Vector.field(3, ti.f32, n)
        self.bar_xy = ti.Vector.field(2, ti.f32, BAR)
        self.bar_rgb = ti.Vector.field(3, ti.f32, BAR)
        self.p_max = ti.field(ti.f64, shape=())
        self.xy.fill(-10.0)  # unused capacity off screen
        self.lo, self.hi = np.asarray(lo, float), np.asarray(hi, float)
        self.dx, self.p_floor, self.p_range = dx, p_floor, p_floor
        self.save = os.environ.get("TAICHI_SPH_LIVE_SAVE")
        self._t_wall, self._steps = time.perf_counter(), None
        self.rate = 0.0

    def _fit(self, w: int, h: int):
        """Origin [m], metres-to-window scale along x and y: the box fills the window left of
        the pressure scale with its aspect kept."""
        span = self.hi - self.lo
        s = 0.9 / max(span[0], span[1] * w / h)  # fraction of the width per metre
        sx, sy = s, s * w / h
        centre = np.array([0.46 / sx, 0.5 / sy])  # the box's centre at (0.46, 0.5) of the window
        return 0.5 * (self.lo + self.hi) - centre, sx, sy

    @ti.kernel
    def _fill(self, ox: ti.f64, oy: ti.f64, sx: ti.f64, sy: ti.f64, p_range: ti.f64):
        self.p_max[None] = 0.0
        for i in range(self.ps.n[None]):
            x = self.ps.position(i)
            xy = ti.Vector([(x[0] - ox) * sx, (x[self.ps.dim - 1] - oy) * sy])
            self.xy[i] = ti.cast(xy, ti.f32)
            c = ti.Vector([0.55, 0.55, 0.55])
            if self.ps.kind[i] == FLUID:
                ti.atomic_max(self.p_max[None], ti.cast(self.ps.p[i], ti.f64))
                c = colour(self.ps.p[i] / p_range)
            self.rgb[i] = ti.cast(c, ti.f32)
        for k in range(BAR):
            self.bar_xy[k] = ti.cast(ti.Vector([0.965, 0.15 + 0.7 * k / (BAR - 1)]), ti.f32)
            self.bar_rgb[k] = ti.cast(colour(k / (BAR - 1)), ti.f32)

    def update(self, t: float, steps: int) -> None:
        if self.window is None:
            return
        if not self.window.running:
            self.window = None
            return
        now = time.perf_counter()
        if self._steps is not None and now > self._t_wall:
            self.rate = (steps - self._steps) / (now - self._t_wall)
        self._t_wall, self._steps = now, steps
        w, h = self.window.get_window_shape()
        origin, sx, sy = self._fit(w, h)
        self._fill(origin[0], origin[1], sx, sy, self.p_range)
        # the scale follows the run: up at once, down slowly
        self.p_range = max(self.p_floor, float(self.p_max[None]), 0.97 * self.p_range)
        self.canvas.set_background_color((1.0, 1.0, 1.0))
        radius = max(0.5 * self.dx * sy, 0.5 / h)  # GGUI radii are fractions of the height
        self.canvas.circles(self.xy, radius=radius, per_vertex_color=self.rgb)
        self.canvas.circles(self.bar_xy, radius=0.012, per_vertex_color=self.bar_rgb)
        with self.window.get_gui().sub_window("run", 0.01, 0.01, 0.24, 0.16) as g:
            g.text(f"t = {t:.3f} s   step {steps}")
            g.text(f"{self.rate:.1f} steps/s")
            g.text(f"pressure 0 (blue) .. {self.p_range:.4g} Pa (red)")
        if self.save:
            self.window.save_image(self.save)
        self.window.show()


@ti.func
def colour(s):
    """Blue -> green -> red over s in [0, 1] (clamped)."""
    s = ti.min(ti.max(s, 0.0), 1.0)
    return ti.Vector([s, 1.0 - ti.abs(2.0 * s - 1.0), 1.0 - s])
