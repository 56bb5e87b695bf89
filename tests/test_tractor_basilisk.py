"""lincoulomb's tractor law against Basilisk's ``etSphericalControl`` (the ``basilisk`` extra)."""

import dataclasses

import numpy as np
import pytest

Basilisk = pytest.importorskip("Basilisk", reason="Basilisk (pip install 'lincoulomb[basilisk]') is not installed")

import lincoulomb as lc  # noqa: E402
from lincoulomb.tractor.basilisk import basilisk_law, compare_with_basilisk, random_states  # noqa: E402

from conftest import DESIGNS  # noqa: E402


@pytest.fixture(scope="module")
def design():
    d = lc.load_design(DESIGNS / "geo-tractor.toml")
    return dataclasses.replace(d, stiffness_gains=(4e-7, 2e-7, 3e-7), damping_gains=(1e-3, 2e-3, 1.5e-3))


@pytest.mark.parametrize("position", ["leading", "trailing"])
def test_law_equals_etSphericalControl_over_random_states(design, position):
    result = compare_with_basilisk(dataclasses.replace(design, position=position), count=100, seed=7)
    assert result.max_relative_difference < 1e-9
    assert result.max_thrust > 1e-3


def test_law_reproduces_basilisks_unit_test_truth():
    """The numbers of Basilisk's own test_etSphericalControl.py (its Matlab truth), through lincoulomb."""
    from Basilisk.utilities import macros, orbitalMotion

    from lincoulomb.tractor.law import hogan_schaub_function

    mu = 3.986004418e14
    oe = orbitalMotion.ClassicElements()
    oe.a, oe.e, oe.i, oe.Omega, oe.omega, oe.f = 42164e3, 0.0, 10 * macros.D2R, 20 * macros.D2R, 30 * macros.D2R, \
        40 * macros.D2R
    r, v = (np.array(x) for x in orbitalMotion.elem2rv(mu, oe))
    rho = np.array([2.0, -20.0, -3.0])
    L, rt, rd, vt, vd, kc = np.linalg.norm(rho), 2.0, 3.0, 25e3, -25e3, 8.9875517923e9
    q_t = L * (L * rt * vt - rt * rd * vd) / (kc * (L**2 - rt * rd))
    q_d = L * (L * rd * vd - rt * rd * vt) / (kc * (L**2 - rt * rd))
    fc = kc * q_t * q_d / L**2 * (-rho / L)
    k, p = 4e-7, 1.85 * 4e-7**0.5
    got = np.asarray(hogan_schaub_function(False)(r, v, r + rho, v, fc, [500, 2000], [k] * 3, [p] * 3, [30, 0, 0],
                                                  mu)).ravel()
    truth = [-0.00714223893615245, 0.00267752848271998, 0.000883681113161883]
    assert np.allclose(got, truth, rtol=1e-8)


def test_wrap_is_the_one_deviation(design):
    """A trailing hover with the debris just below the servicer: Basilisk sees theta - pi near -2 pi, lincoulomb
    wraps it; without the wrap the two agree."""
    from lincoulomb.tractor.law import hogan_schaub_function, thrust_command

    trailing = dataclasses.replace(design, position="trailing")
    s = random_states(trailing, 1, seed=1)[0].copy()
    r, v = s[0:3], s[3:6]
    ih = np.cross(r, v) / np.linalg.norm(np.cross(r, v))
    ir = r / np.linalg.norm(r)
    it = np.cross(ih, ir)
    s[6:9] = r + 15.0 * it - 0.1 * ir        # theta = atan2(-0.1, -15): just past -pi
    theirs = basilisk_law(trailing, s[None, :])[0]
    ours = thrust_command(trailing, s[0:3], s[3:6], s[6:9], s[9:12], s[12:15])
    raw = np.asarray(hogan_schaub_function(False)(s[0:3], s[3:6], s[6:9], s[9:12], s[12:15], [500, 1000],
                                                  list(trailing.stiffness_gains), list(trailing.damping_gains),
                                                  [15.0, np.pi, 0.0], trailing.mu)).ravel()
    assert np.allclose(raw, theirs, rtol=1e-12)
    assert np.linalg.norm(ours - theirs) > 0.1 * np.linalg.norm(theirs)


def test_exported_scenario_drifts_at_the_gauss_rate():
    """`lincoulomb export basilisk` of the shipped design, flown in Basilisk for one orbit: the debris's drift
    is lincoulomb's Gauss rate in vacuum (msmForceTorque has no plasma) and the hover holds."""
    from lincoulomb.tractor.scenario import basilisk_reorbit

    run = basilisk_reorbit(lc.load_design(DESIGNS / "geo-tractor.toml"), 1.0)
    assert run.relative_difference < 1e-4
    assert run.measured_rate * 86400 / 1e3 == pytest.approx(1.8003, abs=1e-3)
    assert abs(run.final_separation_m - 15.0) < 1e-3


def test_export_cli_writes_the_tractor_scenario(tmp_path, capsys):
    from lincoulomb.cli import main

    out = tmp_path / "s.py"
    assert main(["export", "basilisk", str(DESIGNS / "geo-tractor.toml"), "--out", str(out)]) == 0
    text = out.read_text()
    assert "etSphericalControl" in text and "msmForceTorque" in text and "L_REF = 15.0" in text
    compile(text, str(out), "exec")
