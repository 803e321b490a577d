"""Fully nonlinear potential-flow waves on a periodic line: the high-order spectral (HOS) method.

An independent reference for the flume's focused groups, which SPH and linear theory disagree on.
It solves the Zakharov equations for the surface elevation eta(x, t) and the surface potential
phi_s(x, t) over a flat bed of depth h (West et al. 1987, J. Fluid Mech. 184; Dommermuth & Yue
1987, J. Fluid Mech. 184):

    eta_t   = -eta_x phi_s,x + (1 + eta_x^2) W
    phi_s,t = -g eta - phi_s,x^2 / 2 + (1 + eta_x^2) W^2 / 2

where W is the vertical velocity at the surface. W comes from an expansion of the potential in
orders of the wave steepness up to `order` M, each order a Taylor series about z = 0:

    phi^(1) = phi_s,   phi^(m) = -sum_{j=1}^{m-1} eta^j / j! d_z^j phi^(m-j)   (at z = 0)
    W = sum_{m=1}^{M} sum_{j=0}^{M-m} eta^j / j! d_z^(j+1) phi^(m)

and a Fourier mode exp(i k x) of the potential at z = 0 has d_z^j = |k|^j (j even) or
|k|^j tanh(|k| h) (j odd). Order 1 is linear theory; the products are de-aliased by keeping
|k| < 2 k_Nyquist / (M + 2). Optional weak viscous damping (`nu`). Classical RK4 in time.
Plain numpy, no Taichi: it is a check of the solver, not part of it.
"""

import math

import numpy as np


class HOS:
    """Periodic HOS wave tank of length `length` [m] with `n` points, depth `depth` [m]."""

    def __init__(
        self,
        length: float,
        n: int,
        depth: float,
        order: int = 4,
        g: float = 9.81,
        k_cut: float = math.inf,
        nu: float = 0.0,
    ):
        self.x = np.arange(n) * (length / n)
        self.depth, self.order, self.g, self.nu = depth, order, g, nu
        self.damped = np.ones(n)  # where the damping acts (1) or not (0)
        self.k = 2 * np.pi * np.fft.rfftfreq(n, length / n)
        # de-aliasing band, and no shorter waves than k_cut [rad/m]: the Taylor expansions
        # diverge for |k| eta >~ 1, so the short-wave tail must stay out (a physical cut)
        self.keep = self.k < min(2 * self.k[-1] / (order + 2), k_cut)
        th = np.tanh(self.k * depth)
        # d_z^j at z = 0 of each mode, j = 0 .. order
        self.dz = [self.k**j * (th if j % 2 else 1.0) for j in range(order + 1)]

    def _filter(self, f):
        return np.fft.irfft(np.fft.rfft(f) * self.keep, len(self.x))

    def _ddz(self, f_hat, j):
        return np.fft.irfft(f_hat * self.dz[j], len(self.x))

    def _ddx(self, f):
        return np.fft.irfft(1j * self.k * np.fft.rfft(f), len(self.x))

    def vertical_velocity(self, eta, phi_s):
        """W: the vertical velocity at the surface, to the tank's order."""
        m_max = self.order
        powers = [np.ones_like(eta)]
        for j in range(1, m_max + 1):
            powers.append(powers[-1] * eta / j)  # eta^j / j!
        modes = [np.fft.rfft(phi_s)]  # phi^(m) at z = 0, as Fourier coefficients
        for m in range(2, m_max + 1):
            acc = np.zeros_like(eta)
            for j in range(1, m):
                acc -= powers[j] * self._ddz(modes[m - 1 - j], j)
            modes.append(np.fft.rfft(self._filter(acc)))
        w = np.zeros_like(eta)
        for m in range(1, m_max + 1):
            for j in range(0, m_max - m + 1):
                w += powers[j] * self._ddz(modes[m - 1], j + 1)
        return self._filter(w)

    def _damping(self, f):
        """2 nu f_xx: the weak viscous damping of waves, a ~ exp(-2 nu k^2 t) (Lamb 1932, 348;
        Dias, Dyachenko & Zakharov 2008), so nu can stand for SPH's artificial viscosity."""
        if self.nu == 0.0:
            return 0.0
        return self.damped * np.fft.irfft(-2 * self.nu * self.k**2 * np.fft.rfft(f), len(self.x))

    def rhs(self, eta, phi_s):
        w = self.vertical_velocity(eta, phi_s)
        ex, px = self._ddx(eta), self._ddx(phi_s)
        if self.order == 1:
            return w + self._damping(eta), -self.g * eta + self._damping(phi_s)
        slope = 1.0 + ex * ex
        return (
            self._filter(-ex * px + slope * w) + self._damping(eta),
            self._filter(-self.g * eta - 0.5 * px * px + 0.5 * slope * w * w)
            + self._damping(phi_s),
        )

    def run(
        self,
        eta,
        phi_s,
        t0: float,
        t1: float,
        dt: float,
        probes,
        sample: float = 0.01,
        after_step=None,
    ):
        """Integrate from t0 to t1; return (times, {x: eta(x, t)}) at the probes every `sample` s,
        eta at a probe interpolated spectrally (exact for the band-limited field).
        after_step(t, eta, phi_s) -> (eta, phi_s), if given, acts after every step (forcing)."""
        eta, phi_s = self._filter(np.asarray(eta, float)), self._filter(np.asarray(phi_s, float))
        steps = int(math.ceil((t1 - t0) / dt))
        dt = (t1 - t0) / steps
        every = max(1, int(round(sample / dt)))
        n = len(self.x)
        kk = 2 * np.pi * np.fft.fftfreq(n, self.x[1])
        basis = {xp: np.exp(1j * kk * xp) / n for xp in probes}
        times, series = [], {xp: [] for xp in probes}

        def record(t, e):
            e_hat = np.fft.fft(e)
            times.append(t)
            for xp in probes:
                series[xp].append(float(np.real(np.dot(e_hat, basis[xp]))))

        record(t0, eta)
        for s in range(steps):
            k1 = self.rhs(eta, phi_s)
            k2 = self.rhs(eta + 0.5 * dt * k1[0], phi_s + 0.5 * dt * k1[1])
            k3 = self.rhs(eta + 0.5 * dt * k2[0], phi_s + 0.5 * dt * k2[1])
            k4 = self.rhs(eta + dt * k3[0], phi_s + dt * k3[1])
            eta = eta + dt / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
            phi_s = phi_s + dt / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
            if after_step is not None:
                eta, phi_s = after_step(t0 + (s + 1) * dt, eta, phi_s)
            if not np.all(np.isfinite(eta)):
                raise FloatingPointError(f"HOS blew up at t = {t0 + (s + 1) * dt:.3f} s")
            if (s + 1) % every == 0:
                record(t0 + (s + 1) * dt, eta)
        return np.array(times), {xp: np.array(v) for xp, v in series.items()}
