"""Paddle-record correction (taichi_sph.tools.paddle_correction) on a flume with a known answer."""

import numpy as np

from taichi_sph.flume import paddle as wavemaker
from taichi_sph.flume.crests import largest_crest
from taichi_sph.tools import paddle_correction

DEPTH, X_GAUGE = 0.70, 11.104


def design():
    sig = wavemaker.FocusedSignal(
        DEPTH, 12.45, 18.54, 0.16, 0.35, 1.0, 40, "jonswap", 0.6398, 3.3, 1.5, 2.0, 24.0
    )
    t = np.arange(0.0, 24.0 + 1e-9, 0.01)
    return t, sig.state(t)[0]


def flume(t, x_p, nu=0.004, delay=-0.8):
    """A linear 'numerical flume' that damps short waves (viscosity nu) and focuses early."""
    eta = wavemaker.linear_elevation(t, x_p, X_GAUGE, DEPTH, nu=nu)
    return np.interp(t - delay, t, eta, left=0.0, right=0.0)


def test_two_corrections_restore_the_designed_group_in_a_damping_early_flume():
    t, x_p = design()
    target = wavemaker.linear_elevation(t, x_p, X_GAUGE, DEPTH)
    c_t, c_m = largest_crest(t, target), largest_crest(t, flume(t, x_p))
    assert c_m[0] < 0.8 * c_t[0] and c_m[1] < c_t[1] - 0.7  # the flume's error is real
    x1, info = paddle_correction.correct(
        t, x_p, flume(t, x_p), target, (4.0, 22.0), (0.35, 1.0), stop=24.0
    )
    assert info["gain"].max() > 2  # short components amplified against the damping
    assert x1[0] == 0.0 and abs(x1[-1]) < 1e-12  # starts and ends at rest
    c1 = largest_crest(t, flume(t, x1))
    assert abs(c1[0] - c_t[0]) < 0.04 * c_t[0] and abs(c1[1] - c_t[1]) < 0.02
    x2, _ = paddle_correction.correct(
        t, x1, flume(t, x1), target, (4.0, 22.0), (0.35, 1.0), stop=24.0
    )
    c2 = largest_crest(t, flume(t, x2))
    assert abs(c2[0] - c_t[0]) < 0.01 * c_t[0] and abs(c2[1] - c_t[1]) < 0.01
    win = (t > 12) & (t < 21)
    assert np.abs(flume(t, x2) - target)[win].max() < 0.05 * c_t[0]  # the whole group


def test_a_record_that_already_fits_is_kept():
    t, x_p = design()
    target = wavemaker.linear_elevation(t, x_p, X_GAUGE, DEPTH)
    x_new, info = paddle_correction.correct(
        t, x_p, target, target, (4.0, 22.0), (0.35, 1.0), stop=24.0
    )
    assert np.allclose(info["gain"], 1.0) and np.abs(x_new - x_p).max() < 1e-9


def test_the_gain_is_capped_where_the_measured_group_is_weak():
    t, x_p = design()
    target = wavemaker.linear_elevation(t, x_p, X_GAUGE, DEPTH)
    x_new, info = paddle_correction.correct(
        t, x_p, 0.01 * target, target, (4.0, 22.0), (0.35, 1.0), max_gain=2.5, stop=24.0
    )
    assert np.all(info["gain"] > 50)  # the raw ratio
    ratio = np.abs(x_new).max() / np.abs(x_p).max()
    assert 2.3 < ratio < 2.7  # limited to max_gain
