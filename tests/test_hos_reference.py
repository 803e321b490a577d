"""The fully nonlinear potential-flow reference (validation/hos.py) used to judge the focused
group's timing: it reproduces Stokes' amplitude dispersion and linear theory, and it puts the
full-amplitude group's WG1 crest far earlier than linear theory, as SPH does."""

import math

import numpy as np
import pytest

from conftest import CONFIGS
from taichi_sph.flume import paddle as wm
from validation.focused_hos import case_signal, hos_gauges, largest_crest, nearest_crest
from validation.hos import HOS


def stokes_frequency_shift(depth: float, a: float, length: float = 2.8, g: float = 9.81):
    """HOS's (omega / omega_0 - 1) / (ka)^2 for a Stokes wave of first-order amplitude a at
    fixed k (one wavelength on the line), from the zero up-crossings at x = 0 over 20 periods."""
    k = 2 * math.pi / length
    tank = HOS(length, 64, depth, order=5, g=g)
    x = tank.x
    w0 = math.sqrt(g * k * math.tanh(k * depth))
    s = math.sinh(k * depth)
    eta = a * np.cos(k * x) + a * a * k * math.cosh(k * depth) * (2 + math.cosh(2 * k * depth)) / (
        4 * s**3
    ) * np.cos(2 * k * x)  # Stokes second order
    phi = a * g / w0 * np.sin(k * x) + 3 / 8 * a * a * w0 * math.cosh(
        2 * k * depth
    ) / s**4 * np.sin(2 * k * x)
    period = 2 * math.pi / w0
    t, p = tank.run(eta, phi, 0.0, 20 * period, period / 200, [0.0], sample=period / 200)
    y = p[0.0] - p[0.0].mean()
    i = np.nonzero((y[:-1] < 0) & (y[1:] >= 0))[0]
    tc = t[i] - y[i] * (t[i + 1] - t[i]) / (y[i + 1] - y[i])
    return (2 * math.pi / np.diff(tc).mean() / w0 - 1) / (k * a) ** 2


@pytest.mark.parametrize("depth", [0.5, 20.0])
def test_hos_reproduces_stokes_amplitude_dispersion(depth):
    k = 2 * math.pi / 2.8
    sech = 1 / math.cosh(2 * k * depth)
    fenton = (2 + 7 * sech**2) / (4 * (1 - sech) ** 2)  # Fenton (1985) C2 / C0; deep: 1/2
    assert stokes_frequency_shift(depth, 0.05) == pytest.approx(fenton, rel=0.06)


def linear_wg1_crest(sig, depth, g, nu=0.0):
    """(height, time) of the largest linear crest at WG1, viscous decay nu included."""
    t_rec = np.arange(0.0, 35.0, 0.01)
    return largest_crest(
        t_rec, wm.linear_elevation(t_rec, sig.state(t_rec)[0], 6.894, depth, g, nu=nu)
    )


@pytest.fixture(scope="module")
def group():
    cfg, depth, g, sig = case_signal(CONFIGS / "focused_h065.yaml")
    return depth, g, sig, linear_wg1_crest(sig, depth, g)


def wg1_crest(group, order, nu=0.0):
    """HOS with the relaxation-zone wavemaker at the paddle (the script's default)."""
    depth, g, sig, (_, t_lin) = group
    t, p = hos_gauges(sig, depth, g, {"WG1": 6.894}, 0.0, 14.8, order=order, nu=nu)
    return nearest_crest(t, p["WG1"], t_lin)


def test_hos_order_one_is_linear_theory_of_the_paddle_record(group):
    a, t = wg1_crest(group, 1)
    assert a == pytest.approx(group[3][0], abs=1e-3)
    assert t == pytest.approx(group[3][1], abs=0.005)


def test_fully_nonlinear_wg1_crest_of_the_full_group_leads_linear_theory(group):
    """Nonlinear physics puts WG1's crest > 0.1 s before linear theory, inviscid (0.13 s) and
    with SPH's artificial viscosity at H/dx = 25 (0.10 s; SPH there: 0.105-0.110 s), so the flume's
    0.05 s criterion cannot be met at this amplitude by a correct flume."""
    a, t = wg1_crest(group, 4)
    lead = group[3][1] - t
    assert 0.11 < lead < 0.16, lead
    assert a == pytest.approx(group[3][0], rel=0.10)
    a, t = wg1_crest(group, 4, nu=0.0033)
    assert 0.09 < group[3][1] - t < 0.13
    assert a == pytest.approx(0.134, rel=0.12)  # SPH at H/dx = 25: 0.134 m


def test_hos_damping_is_the_linear_viscous_decay(group):
    """With nu (acting from the paddle on) order 1 gives wavemaker.linear_elevation(nu=...)."""
    depth, g, sig, _ = group
    nu = 0.0033  # SPH's alpha h c0 / 8 at H/dx = 25
    a_lin, t_lin = linear_wg1_crest(sig, depth, g, nu)
    a, t = wg1_crest(group, 1, nu=nu)
    assert a == pytest.approx(a_lin, rel=0.01)
    assert t == pytest.approx(t_lin, abs=0.005)
