"""Paddle motions (taichi_sph.wavemaker): linear theory, CSV records, the focused-wave tuning."""

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from taichi_sph.flume import paddle as wm
from taichi_sph.setup.case import build
from taichi_sph.setup.config import ConfigError, load_case

ROOT = Path(__file__).resolve().parents[1]
G = 9.81


# ----------------------------------------------------------------------------- dispersion
@pytest.mark.parametrize("kh", [1e-3, 0.1, 0.5, 1.0, 2.0, 5.0, 20.0])
def test_dispersion_solver_inverts_the_dispersion_relation_to_machine_precision(kh):
    h = 0.7
    omega = math.sqrt(G * kh / h * math.tanh(kh))
    k = float(wm.wavenumber(omega, h, G))
    assert abs(k * h - kh) <= 1e-13 * max(kh, 1.0)


def test_dispersion_against_tabulated_values():
    # paper 4.1: h = 0.5 m, T = 1.5 s -> kH = 1.112; paper 4.2: T = 1.563 s, lambda = 3.312 m
    # (which holds for h = 0.70 m, the depth of the authors' earlier freak-wave case; 3.245 m at
    # 0.65 m); deep and shallow limits
    assert abs(wm.wavenumber(2 * math.pi / 1.5, 0.5) * 0.5 - 1.112) < 1e-3  # 1.1115 (g = 9.81)
    assert abs(2 * math.pi / wm.wavenumber(2 * math.pi / 1.563, 0.70) - 3.312) < 2e-3
    w = 2 * math.pi / 0.5
    assert abs(wm.wavenumber(w, 50.0) - w * w / G) < 1e-12 * w * w / G
    w = 2 * math.pi / 200.0
    assert abs(wm.wavenumber(w, 0.1) / (w / math.sqrt(G * 0.1)) - 1) < 1e-5


def test_transfer_function_limits_and_value():
    kh = np.array([1e-4, 1e-3])
    assert np.allclose(wm.piston_transfer(kh), kh, rtol=1e-5)  # shallow: H/S -> kh
    assert np.allclose(wm.piston_transfer([30.0, 1e4]), 2.0, rtol=1e-12)  # deep: H/S -> 2
    x = 1.112
    assert (
        abs(wm.piston_transfer(x) - 2 * (math.cosh(2 * x) - 1) / (math.sinh(2 * x) + 2 * x)) < 1e-14
    )


def test_second_order_crest_coefficient_and_its_inverse():
    # deep water: eta = a cos + (k a^2 / 2) cos 2theta (Stokes); the finite-depth form at kh = 1
    assert abs(wm.stokes_crest_coefficient(60.0) - 0.5) < 1e-12
    x = 1.0
    g_ref = math.cosh(x) * (2 + math.cosh(2 * x)) / (4 * math.sinh(x) ** 3)
    assert abs(wm.stokes_crest_coefficient(x) - g_ref) < 1e-14
    # the linear amplitude whose second-order crest is 0.19 m in 0.65 m at the peak (T = 1.563 s)
    k = float(wm.wavenumber(2 * math.pi / 1.563, 0.65))
    a = wm.linear_amplitude_for_crest(0.19, k, 0.65)
    assert abs(a + wm.stokes_crest_coefficient(k * 0.65) * k * a * a - 0.19) < 1e-12
    assert 0.14 < a < 0.16


def test_regular_paddle_gives_the_target_wave_in_linear_theory():
    sig = wm.RegularSignal(0.1, 1.5, 0.5, ramp=3.0)
    t = np.arange(0.0, 40.0, 0.01)
    x, u, a = sig.state(t)
    assert x[0] == 0 and u[0] == 0 and a[0] == 0  # starts at rest
    assert abs(np.abs(x[t > 10]).max() / (0.5 * sig.stroke_1) - 1) < 1e-3
    # velocity and acceleration are the derivatives of the displacement
    assert np.abs(np.gradient(x, t) - u)[5:-5].max() < 1e-4
    assert np.abs(np.gradient(u, t) - a)[5:-5].max() < 1e-3
    eta = wm.linear_elevation(t, x, 6.894, 0.5)
    sel = (t > 20) & (t < 30)
    assert abs(0.5 * (eta[sel].max() - eta[sel].min()) - 0.05) < 2e-4
    # with an equivalent viscosity the steady wave keeps exp(-2 nu k^2 x / c_g) of its height
    nu = 2e-3
    k = float(wm.wavenumber(2 * np.pi / 1.5, 0.5))
    cg = float(wm.group_velocity(2 * np.pi / 1.5, 0.5))
    damped = wm.linear_elevation(t, x, 6.894, 0.5, nu=nu)
    ratio = (damped[sel].max() - damped[sel].min()) / (eta[sel].max() - eta[sel].min())
    assert abs(ratio - np.exp(-2 * nu * k * k * 6.894 / cg)) < 2e-3


def test_target_x_makes_up_the_viscous_decay_to_the_target_gauge():
    """target_x: the stroke is raised so the damped linear wave has the target height there."""
    nu, x_t = 1.107e-3, 6.894  # the scheme's nu at H/dx = 50 (alpha 0.02, h 0.02 m, c0 22.15 m/s)
    plain = wm.RegularSignal(0.1, 1.5, 0.5, ramp=3.0)
    sig = wm.RegularSignal(0.1, 1.5, 0.5, ramp=3.0, target_x=x_t, nu=nu)
    decay = float(wm.viscous_decay(2 * np.pi / 1.5, 0.5, nu, x_t))
    assert abs(sig.stroke_1 * decay / plain.stroke_1 - 1) < 1e-14
    assert 1.05 < sig.gain < 1.06
    t = np.arange(0.0, 40.0, 0.01)
    eta = wm.linear_elevation(t, sig.state(t)[0], x_t, 0.5, nu=nu)
    sel = (t > 20) & (t < 30)
    assert abs(eta[sel].max() - eta[sel].min() - 0.1) < 4e-4
    # the case passes the scheme's own nu = alpha h c0 / (2 (d + 2)), so it follows the resolution
    from taichi_sph.setup.case import paddle_signal

    gains = [
        paddle_signal(
            load_case(
                ROOT / "configs/regular_h050.yaml",
                [f"resolution.h_over_dx={r}", f"wavemaker.regular.target_x={x_t}"],
            ),
            G,
        ).gain
        for r in (25, 50)
    ]
    assert abs(math.log(gains[0]) / math.log(gains[1]) - 2) < 1e-9
    assert (
        abs(gains[1] - 1 / wm.viscous_decay(2 * np.pi / 1.5, 0.5, 0.02 * 0.02 * 22.147 / 8, x_t))
        < 1e-4
    )


def test_madsen_second_order_stroke_is_small_and_positive_here():
    s1 = wm.RegularSignal(0.1, 1.5, 0.5, second_order=False)
    s2 = wm.RegularSignal(0.1, 1.5, 0.5, second_order=True)
    assert s1.amp_2 == 0 and 0 < s2.amp_2 < 0.01 * s2.stroke_1


def test_focused_group_focuses_where_and_when_asked():
    sig = wm.FocusedSignal(0.65, 12.45, 18.5, 0.2, 0.35, 1.0, 40, "jonswap", 0.64)
    t = np.arange(0.0, 26.0, 0.01)
    assert abs(sig.elevation(12.45, 18.5) - 0.2) < 1e-12  # all crests meet: sum a_n = A_f
    eta = wm.linear_elevation(t, sig.state(t)[0], 12.45, 0.65)
    k = np.argmax(eta)
    assert abs(t[k] - 18.5) < 0.02 and abs(eta[k] - 0.2) < 0.005


@pytest.mark.parametrize("spectrum", wm.SPECTRA)
def test_focused_amplitudes_sum_to_the_crest(spectrum):
    a = wm.focused_amplitudes(np.linspace(0.4, 1.0, 20), 0.15, spectrum, 0.65, f_peak=0.64)
    assert abs(a.sum() - 0.15) < 1e-14 and (a > 0).all()


# ----------------------------------------------------------------------------- CSV records
def write(tmp_path, text):
    p = tmp_path / "paddle.csv"
    p.write_text(text)
    return p


@pytest.mark.parametrize(
    "text, message",
    [
        ("t,x\n0,0\n0.2,1\n0.1,2\n0.3,0\n0.4,0\n", "unsorted time 0.1"),
        ("t,x\n0,0\n0.1,1\n0.1,2\n0.3,0\n0.4,0\n", "duplicate time 0.1"),
        ("t,x\n0,0\n0.1,abc\n0.2,0\n0.3,0\n", "line 3"),
        ("t,x\n0,0\n0.1\n0.2,0\n0.3,0\n", "not two numbers"),
        ("t,x\n0,0\n0.1,nan\n0.2,0\n0.3,0\n", "line 3"),
        ("t,x\n0,0\n0.1,0\n", "at least 4 samples"),
        # a first row with a number in it is data, not a header
        ("nan,0\n0.1,0\n0.2,0\n0.3,0\n0.4,0\n", "line 1"),
        ("time [s],x [m]\nt,x\n0,0\n0.1,0\n0.2,0\n0.3,0\n", "line 2"),
    ],
)
def test_csv_reader_names_the_bad_row(tmp_path, text, message):
    with pytest.raises(wm.WaveMakerError, match=message):
        wm.read_paddle_csv(write(tmp_path, text))


def test_record_shorter_than_the_run_stops_the_case(tmp_path):
    src = (ROOT / "configs/regular_h050.yaml").read_text()
    rec = "# a short record\nt,x\n" + "".join(f"{0.1 * i!r},0.0\n" for i in range(11))
    (tmp_path / "short.csv").write_text(rec)
    case = tmp_path / "case.yaml"
    case.write_text(src.replace("  source: regular", "  source: file\n  file: short.csv"))
    cfg = load_case(case)
    with pytest.raises(
        ConfigError,
        match=r"wavemaker.file .*covers t = 0\.\.1 s but the run"
        r" needs 0\.\.20 s",
    ):
        build(cfg)


def test_paddle_is_reproduced_exactly_from_its_own_csv(tmp_path):
    sig = wm.FocusedSignal(
        0.65,
        12.45,
        18.5,
        0.2,
        0.35,
        1.0,
        40,
        "jonswap",
        0.64,
        ramp_up=1.5,
        ramp_down=2.0,
        duration=24.0,
    )
    path = tmp_path / "p.csv"
    wm.write_paddle_csv(path, sig, 24.0, 0.01, "header")
    back = wm.FileSignal(path)
    t = np.arange(2401) * 0.01
    # every sample, to 1e-12 of the stroke: the record is written at repr precision and read
    # back through a spline whose value at a knot is the sample up to its own round-off
    x_back, x_sig = back.state(t)[0], sig.state(t)[0]
    assert np.abs(x_back - x_sig).max() <= 1e-12 * np.abs(x_sig).max()
    tm = t[:-1] + 0.005  # between samples: the spline error of a <= 1 Hz signal at 100 Hz
    for a, b, tol in zip(back.state(tm), sig.state(tm), (1e-7, 1e-5, 1e-3)):
        assert np.abs(a - b).max() < tol


def _record_rows(path: Path) -> np.ndarray:
    """A paddle CSV's (t, x) rows as numbers (comment and header lines left out)."""
    rows = [
        ln.split(",")
        for ln in path.read_text().splitlines()
        if ln and not ln.startswith("#") and ln != "t,x"
    ]
    return np.asarray(rows, float)


def test_cli_regenerates_the_shipped_record(tmp_path):
    out = tmp_path / "regen.csv"
    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "taichi_sph.wavemaker",
            "configs/focused_h065.yaml",
            "--source",
            "focused",
            "--dt",
            "0.01",
            "--end-time",
            "24",
            "--out",
            str(out),
        ],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    assert r.returncode == 0, r.stderr
    shipped, regen = _record_rows(ROOT / "configs/focused_h065_paddle.csv"), _record_rows(out)
    # the same sample times, and each displacement within 1e-12 of the stroke: the digits below
    # that are the FFT library's round-off, which changes between numpy versions
    assert shipped.shape == regen.shape and np.array_equal(shipped[:, 0], regen[:, 0])
    assert np.abs(regen[:, 1] - shipped[:, 1]).max() <= 1e-12 * np.abs(shipped[:, 1]).max()


def test_cli_reports_a_bad_case_in_one_line(tmp_path):
    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "taichi_sph.wavemaker",
            "configs/hydrostatic.yaml",
            "--out",
            str(tmp_path / "x.csv"),
        ],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert "wavemaker.source 'none'" in r.stderr


def test_shipped_freak_wave_records_meet_their_targets():
    """WG3 crest 0.19 m to second order at the spectral peak, crest at the deck front at 18.7 s,
    for each depth."""
    from validation import focused_tuning as ft

    for d in ft.DEPTHS:
        cfg = load_case(ROOT / "configs" / f"focused_h{d}.yaml")
        sig = build_signal(cfg)
        t = np.arange(0.0, 24.0, 0.01)
        x = sig.state(t)[0]
        depth = cfg["case"]["reference_depth"]
        wg3 = wm.linear_elevation(t, x, 11.104, depth)
        deck = wm.linear_elevation(t, x, 12.757, depth)
        k_p = float(wm.wavenumber(2 * np.pi * cfg["wavemaker"]["focused"]["f_peak"], depth))
        crest2 = wg3.max() + wm.stokes_crest_coefficient(k_p * depth) * k_p * wg3.max() ** 2
        assert abs(crest2 - 0.19) < 0.002, d
        assert abs(t[np.argmax(deck)] - 18.7) < 0.02, d


def build_signal(cfg):
    return wm.from_config(
        cfg["wavemaker"], cfg["case"]["reference_depth"], G, Path(cfg["_source"]).parent
    )


@pytest.mark.parametrize(
    "case, ends",
    [("tests/cases/deck_short.yaml", (2.6, 2.55)), ("configs/h065.yaml", (19.6, 19.55, 18.0))],
)
def test_the_domain_does_not_depend_on_the_end_time(case, ends):
    # The domain's room for the piston's stroke once came from the stroke sampled on a grid
    # that spanned [0, end_time], so two branches with end times 19.6 and 19.55 s had grids
    # 1e-7 m apart, summed their neighbours in another order and parted by round-off.
    domains = []
    for end in ends:
        c = build(load_case(ROOT / case, [f"case.end_time={end}", "resolution.h_over_dx=25"]))
        domains.append(np.concatenate([c.domain_lo, c.domain_hi]))
    for d in domains[1:]:
        assert np.array_equal(d, domains[0])
