"""Piston wave maker: paddle motions x_p(t) (numerics §9). Plain numpy, no Taichi.

Three sources behind one interface, `PaddleSignal.state(t) -> (x, u, a)` (displacement [m],
velocity [m/s], acceleration [m/s^2] along the flume, for a scalar or an array of times):

- `FileSignal`: a CSV record (t [s], x [m]) such as a measured paddle record; a C2 cubic spline
  through the samples, velocity and acceleration from the spline;
- `RegularSignal`: linear piston theory, x_p = (S/2) sin(wt) times a start-up ramp, S = H / (H/S)
  from the transfer function; optional second-order correction (Madsen 1971);
- `FocusedSignal`: a focused wave group, eta(x, t) = sum a_n cos[k_n (x - x_f) - w_n (t - t_f)],
  paddle x_p = sum (a_n / T_n) sin[w_n (t - t_f) + k_n x_f] with tapers at both ends.

`python -m taichi_sph.wavemaker CASE.yaml --out paddle.csv` (taichi_sph/wavemaker.py) writes a
case's motion as a CSV that `source: file` reads back unchanged.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np


class WaveMakerError(ValueError):
    """A paddle record or synthesis parameter that cannot drive a run (reported as one line)."""


# ---------------------------------------------------------------------------- linear theory
def wavenumber(omega, depth: float, g: float = 9.81):
    """k solving the dispersion relation w^2 = g k tanh(k h) to machine precision (Newton)."""
    omega = np.asarray(omega, dtype=float)
    y = omega**2 * depth / g  # deep-water kh
    # Fenton & McKee (1990) explicit start, then Newton on f(x) = x tanh x - y
    x = np.where(y > 0, y / np.tanh(np.maximum(y, 1e-300) ** 0.75) ** (2.0 / 3.0), 0.0)
    for _ in range(50):
        t = np.tanh(x)
        f = x * t - y
        df = t + x * (1.0 - t * t)
        step = np.where(df > 0, f / np.where(df > 0, df, 1.0), 0.0)
        x = x - step
        if np.all(np.abs(step) <= 1e-15 * np.maximum(x, 1e-300)):
            break
    return x / depth


def piston_transfer(kh):
    """Wave height over piston stroke, H/S = 2 (cosh 2kh - 1) / (sinh 2kh + 2kh)."""
    kh = np.asarray(kh, dtype=float)
    # the same ratio divided by cosh^2 kh: 2 tanh^2 / (tanh + kh / cosh^2), no overflow
    th = np.tanh(kh)
    return 2.0 * th * th / (th + kh / np.cosh(np.minimum(kh, 350.0)) ** 2)


def stokes_crest_coefficient(kh):
    """G(kh) of the second-order (Stokes) crest: eta_crest = a + G k a^2 for a wave of linear
    amplitude a, G = cosh kh (2 + cosh 2kh) / (4 sinh^3 kh) (1/2 in deep water)."""
    kh = np.minimum(np.asarray(kh, dtype=float), 100.0)
    return np.cosh(kh) * (2.0 + np.cosh(2 * kh)) / (4.0 * np.sinh(kh) ** 3)


def stokes_crest(a, k: float, depth: float):
    """Second-order crest a + G(kh) k a^2 of a wave of linear amplitude a."""
    return a + stokes_crest_coefficient(k * depth) * k * np.asarray(a, dtype=float) ** 2


def linear_amplitude_for_crest(crest: float, k: float, depth: float) -> float:
    """The linear amplitude a whose second-order crest a + G k a^2 equals `crest`."""
    gk = float(stokes_crest_coefficient(k * depth)) * k
    return (math.sqrt(1.0 + 4.0 * gk * crest) - 1.0) / (2.0 * gk)


def group_velocity(omega, depth: float, g: float = 9.81):
    k = wavenumber(omega, depth, g)
    kh = k * depth
    return 0.5 * (1.0 + 2 * kh / np.sinh(np.minimum(2 * kh, 700.0))) * omega / k


def viscous_decay(omega, depth: float, nu: float, x: float, g: float = 9.81):
    """Height ratio exp(-2 nu k^2 x / c_g) a linear wave keeps after travelling x through a fluid
    of kinematic viscosity nu (Lamb 1932, 348; with a free-slip bed the rate 2 nu k^2 holds at
    any depth): what SPH's artificial viscosity, nu = alpha h c0 / (2 (d + 2)), takes from it."""
    omega = np.asarray(omega, dtype=float)
    k = wavenumber(omega, depth, g)
    cg = group_velocity(np.maximum(omega, 1e-12), depth, g)
    return np.exp(-2.0 * nu * k * k * x / cg)


def linear_velocity_amplitude(
    height: float, period: float, depth: float, z: float, g: float = 9.81
) -> float:
    """Amplitude of the horizontal orbital velocity at z (m, negative below still water)."""
    w = 2 * math.pi / period
    k = float(wavenumber(w, depth, g))
    return 0.5 * height * w * math.cosh(k * (depth + z)) / math.sinh(k * depth)


def linear_elevation(
    t, x_p, x: float, depth: float, g: float = 9.81, pad: float = 2.0, nu: float = 0.0
):
    """Far-field linear elevation eta(x, t) produced by a sampled paddle record x_p(t).

    Each Fourier component of the stroke makes a progressive wave of height H = (H/S) S that
    travels at its own phase speed: eta_n = i (H/S)(k_n h) exp(-i k_n x) X_n (x_p = (S/2) sin wt
    gives eta = (H/2) cos(wt - kx)). Evanescent modes are left out (they decay within ~2h of
    the paddle). The record is zero-padded `pad` times its length so nothing wraps around.
    nu > 0 [m^2/s] damps each component as a wave in a fluid of that kinematic viscosity,
    a ~ exp(-2 nu k^2 x / c_g) (Lamb 1932, 348): the estimate of what SPH's artificial
    viscosity (nu = alpha h c0 / (2 (d + 2))) takes from the waves on their way to x."""
    t = np.asarray(t, float)
    n, omega, k, waves = stroke_waves(t, x_p, depth, g, pad)
    # components that would need longer than the padding to reach x (short, slow waves from the
    # record's ends) would wrap around in time: leave them out
    cg = np.full_like(omega, math.sqrt(g * depth))
    cg[1:] = group_velocity(omega[1:], depth, g)
    waves[x / cg > pad * len(t) * (t[1] - t[0])] = 0.0
    damping = np.ones_like(omega)
    damping[1:] = viscous_decay(omega[1:], depth, nu, x, g)
    eta = np.fft.irfft(damping * np.exp(-1j * k * x) * waves, n)
    return eta[: len(t)]


def stroke_waves(t, x_p, depth: float, g: float = 9.81, pad: float = 2.0):
    """The progressive waves a sampled paddle record x_p(t) makes, by linear piston theory:
    (n, omega, k, waves), waves = i (H/S)(k h) X on the rfft grid of the record zero-padded to
    n = (1 + pad) samples, so eta(x, t) = irfft(waves exp(-i k x), n) (0 at omega = 0)."""
    n = int(len(t) * (1 + pad))
    spec = np.fft.rfft(np.asarray(x_p, float) - x_p[0], n)
    omega = 2 * np.pi * np.fft.rfftfreq(n, t[1] - t[0])
    k = np.zeros_like(omega)
    k[1:] = wavenumber(omega[1:], depth, g)
    transfer = np.zeros_like(omega)
    transfer[1:] = piston_transfer(k[1:] * depth)
    return n, omega, k, 1j * transfer * spec


# ---------------------------------------------------------------------------- tapers
def _taper(s):
    """Quintic smoothstep on s in [0, 1] and its first two derivatives with respect to s."""
    s = np.clip(s, 0.0, 1.0)
    r = s**3 * (10 - 15 * s + 6 * s * s)
    dr = 30 * s * s * (1 - s) ** 2
    ddr = 60 * s * (1 - s) * (1 - 2 * s)
    return r, dr, ddr


def ramp_window(t, ramp_up: float, t_end: float | None = None, ramp_down: float = 0.0):
    """w(t), w', w'': 0 -> 1 over [0, ramp_up], 1 -> 0 over [t_end - ramp_down, t_end]."""
    t = np.asarray(t, dtype=float)
    w, dw, ddw = np.ones_like(t), np.zeros_like(t), np.zeros_like(t)
    if ramp_up > 0:
        r, dr, ddr = _taper(t / ramp_up)
        w, dw, ddw = r, dr / ramp_up, ddr / ramp_up**2
    else:
        w = np.where(t < 0, 0.0, 1.0)
    if t_end is not None and ramp_down > 0:
        r, dr, ddr = _taper((t_end - t) / ramp_down)
        dr, ddr = -dr / ramp_down, ddr / ramp_down**2
        w, dw, ddw = w * r, dw * r + w * dr, ddw * r + 2 * dw * dr + w * ddr
    return w, dw, ddw


# ---------------------------------------------------------------------------- signals
class PaddleSignal:
    """Paddle displacement along x with its derivatives; subclasses fill `_raw`."""

    t_end = math.inf  # last time the signal is defined

    def state(self, t):
        x, u, a = self._raw(np.asarray(t, dtype=float))
        if np.ndim(t) == 0:
            return float(x), float(u), float(a)
        return x, u, a

    def _raw(self, t):
        raise NotImplementedError

    def stroke(self, t_end: float, step: float = 1e-3) -> float:
        """max |x| over [0, t_end] (the whole record where it is shorter), sampled every `step`
        seconds from 0: a fixed grid, so a longer run sees the same samples and more."""
        t = np.arange(0.0, min(t_end, self.t_end) + 0.5 * step, step)
        return float(np.max(np.abs(self.state(t)[0])))


class FileSignal(PaddleSignal):
    """A (t, x) CSV record; C2 cubic spline (not-a-knot) through every sample."""

    def __init__(self, path: str | Path):
        from scipy.interpolate import CubicSpline

        self.path = Path(path)
        t, x = read_paddle_csv(self.path)
        self.t0, self.t_end = t[0], t[-1]
        self._spline = CubicSpline(t, x)
        self._d1, self._d2 = self._spline.derivative(1), self._spline.derivative(2)

    def require(self, end_time: float) -> None:
        if self.t_end < end_time - 1e-12 or self.t0 > 1e-12:
            raise WaveMakerError(
                f"paddle record {str(self.path)!r} covers t = {self.t0:g}..{self.t_end:g} s but the"
                f" run needs 0..{end_time:g} s"
            )

    def _raw(self, t):
        tc = np.clip(t, self.t0, self.t_end)
        return self._spline(tc), self._d1(tc), self._d2(tc)


class RegularSignal(PaddleSignal):
    """Linear piston theory for a regular wave of height H and period T in depth h.

    With `target_x` the wave has height H there rather than at the paddle: the paddle makes
    H / viscous_decay(x) so that a viscosity nu [m^2/s] (the scheme's artificial one) leaves H
    at x, as a laboratory sets its stroke for the target height at a reference gauge."""

    def __init__(
        self,
        height: float,
        period: float,
        depth: float,
        ramp: float = 0.0,
        second_order: bool = False,
        g: float = 9.81,
        target_x: float | None = None,
        nu: float = 0.0,
    ):
        self.omega = 2 * math.pi / period
        self.k = float(wavenumber(self.omega, depth, g))
        kh = self.k * depth
        self.transfer = float(piston_transfer(kh))
        self.gain = (
            1.0
            if target_x is None
            else 1.0 / float(viscous_decay(self.omega, depth, nu, target_x, g))
        )
        self.paddle_height = height * self.gain  # height of the wave leaving the paddle
        self.stroke_1 = self.paddle_height / self.transfer  # S
        self.ramp = ramp
        # Madsen (1971): second-order stroke that cancels the free second harmonic
        self.amp_2 = (
            (
                self.paddle_height**2
                / (32 * depth)
                * (3 * math.cosh(kh) / math.sinh(kh) ** 3 - 2 / self.transfer)
            )
            if second_order
            else 0.0
        )

    def _raw(self, t):
        w = self.omega
        s1, c1 = np.sin(w * t), np.cos(w * t)
        s2, c2 = np.sin(2 * w * t), np.cos(2 * w * t)
        A1, A2 = 0.5 * self.stroke_1, self.amp_2
        f = A1 * s1 + A2 * s2
        df = A1 * w * c1 + 2 * A2 * w * c2
        ddf = -A1 * w * w * s1 - 4 * A2 * w * w * s2
        r, dr, ddr = ramp_window(t, self.ramp)
        return r * f, dr * f + r * df, ddr * f + 2 * dr * df + r * ddf


SPECTRA = ("constant_amplitude", "constant_steepness", "jonswap")


def focused_amplitudes(
    freqs,
    crest: float,
    spectrum: str,
    depth: float,
    g: float = 9.81,
    f_peak: float | None = None,
    gamma: float = 3.3,
):
    """Component amplitudes a_n with sum a_n = crest (linear crest at the focus)."""
    freqs = np.asarray(freqs, dtype=float)
    if spectrum == "constant_amplitude":
        shape = np.ones_like(freqs)
    elif spectrum == "constant_steepness":
        shape = 1.0 / wavenumber(2 * np.pi * freqs, depth, g)  # a_n k_n = const
    elif spectrum == "jonswap":  # NewWave: a_n proportional to S(f_n) df
        fp = f_peak if f_peak is not None else freqs[len(freqs) // 2]
        sigma = np.where(freqs <= fp, 0.07, 0.09)
        peak = gamma ** np.exp(-((freqs - fp) ** 2) / (2 * sigma**2 * fp**2))
        shape = freqs**-5.0 * np.exp(-1.25 * (fp / freqs) ** 4) * peak
    else:
        raise WaveMakerError(f"unknown spectrum {spectrum!r}; allowed: {', '.join(SPECTRA)}")
    return crest * shape / shape.sum()


class FocusedSignal(PaddleSignal):
    """Focused wave group: linear crest `crest` at x = focus_x, t = focus_time."""

    def __init__(
        self,
        depth: float,
        focus_x: float,
        focus_time: float,
        crest: float,
        f_min: float,
        f_max: float,
        components: int = 32,
        spectrum: str = "constant_steepness",
        f_peak: float | None = None,
        gamma: float = 3.3,
        ramp_up: float = 1.0,
        ramp_down: float = 1.0,
        duration: float | None = None,
        g: float = 9.81,
    ):
        if not 0 < f_min < f_max:
            raise WaveMakerError(f"focused: need 0 < f_min < f_max, got {f_min:g}, {f_max:g}")
        self.depth, self.g = depth, g
        self.focus_x, self.focus_time = focus_x, focus_time
        self.freqs = np.linspace(f_min, f_max, components)
        self.omega = 2 * np.pi * self.freqs
        self.k = wavenumber(self.omega, depth, g)
        self.a = focused_amplitudes(self.freqs, crest, spectrum, depth, g, f_peak, gamma)
        self.transfer = piston_transfer(self.k * depth)
        self.ramp_up, self.ramp_down = ramp_up, ramp_down
        self.t_stop = duration  # None: no down-ramp; else the paddle rests at home after it

    def elevation(self, x: float, t):
        """Linear target elevation at x (not including the paddle tapers)."""
        t = np.asarray(t, dtype=float)[..., None]
        return (
            self.a * np.cos(self.k * (x - self.focus_x) - self.omega * (t - self.focus_time))
        ).sum(-1)

    def _raw(self, t):
        tt = t[..., None]
        amp = self.a / self.transfer
        ph = self.omega * (tt - self.focus_time) + self.k * self.focus_x
        f = (amp * np.sin(ph)).sum(-1)
        df = (amp * self.omega * np.cos(ph)).sum(-1)
        ddf = -(amp * self.omega**2 * np.sin(ph)).sum(-1)
        w, dw, ddw = ramp_window(t, self.ramp_up, self.t_stop, self.ramp_down)
        return w * f, dw * f + w * df, ddw * f + 2 * dw * df + w * ddf


# ---------------------------------------------------------------------------- CSV
def _is_float(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def read_paddle_csv(path: str | Path):
    """Read a (t, x) record: '#' comments, an optional header row, then two numeric columns."""
    path = Path(path)
    if not path.is_file():
        raise WaveMakerError(f"paddle record {str(path)!r}: no such file")
    ts, xs = [], []
    rows = 0  # non-comment rows so far: only the first may be a header
    for lineno, line in enumerate(path.read_text().splitlines(), 1):
        line = line.strip()
        if not line or line.startswith("#"):
            continue
        rows += 1
        cells = [c.strip() for c in line.split(",")]
        try:
            if len(cells) < 2:
                raise ValueError
            t, x = float(cells[0]), float(cells[1])
            if not (math.isfinite(t) and math.isfinite(x)):
                raise ValueError
        except ValueError:
            if rows == 1 and not any(_is_float(c) for c in cells):
                continue  # a header row holds no number (nan and inf count as numbers)
            raise WaveMakerError(
                f"paddle record {str(path)!r} line {lineno}: {line!r} is not two numbers t, x"
                " (both finite)"
            ) from None
        if ts and t <= ts[-1]:
            what = "duplicate" if t == ts[-1] else "unsorted"
            raise WaveMakerError(
                f"paddle record {str(path)!r} line {lineno}: {what} time {t!r}"
                f" (previous {ts[-1]!r}); times must increase strictly"
            )
        ts.append(t)
        xs.append(x)
    if len(ts) < 4:
        raise WaveMakerError(
            f"paddle record {str(path)!r}: needs at least 4 samples, has {len(ts)}"
        )
    return np.asarray(ts), np.asarray(xs)


def write_paddle_csv(
    path: str | Path, signal: PaddleSignal, t_end: float, dt: float, header: str = ""
) -> None:
    """Sample a signal on [0, t_end] every dt and write it as a (t, x) CSV (repr precision)."""
    n = int(round(t_end / dt))
    t = np.arange(n + 1) * dt
    write_record(path, t, signal.state(t)[0], header)


def write_record(path: str | Path, t, x, header: str = "") -> None:
    """Write samples (t, x) as a paddle CSV: '#' header lines, then t,x at repr precision."""
    lines = [f"# {line}" for line in header.splitlines()] if header else []
    lines.append("t,x")
    lines += [f"{ti!r},{xi!r}" for ti, xi in zip(t.tolist(), x.tolist())]
    path = Path(path)
    tmp = path.with_suffix(path.suffix + ".tmp")
    tmp.write_text("\n".join(lines) + "\n")
    tmp.replace(path)


# ---------------------------------------------------------------------------- from a case
def from_config(
    wm: dict,
    depth: float,
    g: float,
    case_dir: Path | None = None,
    source: str | None = None,
    nu: float = 0.0,
) -> PaddleSignal:
    """Build the signal of a case's `wavemaker` section (`source` overrides its source); nu
    [m^2/s] is the viscosity a regular wave's `target_x` compensates (the scheme's)."""
    source = source or wm["source"]
    d = wm["depth"] if wm["depth"] is not None else depth
    if source == "file":
        p = Path(wm["file"])
        if not p.is_absolute() and case_dir is not None:
            p = case_dir / p
        return FileSignal(p)
    if source == "regular":
        r = wm["regular"]
        return RegularSignal(
            r["height"], r["period"], d, r["ramp"], r["second_order"], g, r["target_x"], nu
        )
    if source == "focused":
        f = wm["focused"]
        return FocusedSignal(
            d,
            f["focus_x"],
            f["focus_time"],
            f["crest"],
            f["f_min"],
            f["f_max"],
            f["components"],
            f["spectrum"],
            f["f_peak"],
            f["gamma"],
            f["ramp_up"],
            f["ramp_down"],
            f["duration"],
            g,
        )
    raise WaveMakerError(f"wavemaker.source {source!r}: no paddle motion to synthesise")
