import math

import numpy as np
import pytest

from lincoulomb import PDLaw, routh_array
from lincoulomb.tether.response import settling_time
from lincoulomb.tether.stability import coupled_poles, loop_margins, loop_transfer, modes, stability_figures

RNG = np.random.default_rng(7)


@pytest.mark.parametrize("trial", range(20))
def test_gain_margin_matches_routh_on_scaled_gains(trial):
    # A loop gain k scales both gains: Eq. (45) gives stability iff k C1 > 9 and k C2 > 0,
    # so the lower gain margin is 9 / C1 and there is no upper one.
    law = PDLaw(RNG.uniform(9.5, 40), RNG.uniform(0.2, 10))
    m = loop_margins(law)
    assert m.gain_margin == pytest.approx(9.0 / law.c1, rel=1e-6)
    assert m.gain_margin_lower == pytest.approx(9.0 / law.c1, rel=1e-6)
    assert math.isinf(m.gain_margin_upper)
    def verdict(k):
        return routh_array([1, k * law.c2, k * law.c1 - 2, 3 * k * law.c2, 3 * (k * law.c1 - 9)]).verdict
    assert verdict(m.gain_margin * (1 - 1e-4)) == "unstable"
    assert verdict(m.gain_margin * (1 + 1e-4)) == "stable"
    assert verdict(1e6) == "stable"


def test_phase_margin_is_at_unit_loop_gain():
    law = PDLaw.from_n_alpha(12, 2.28)
    m = loop_margins(law)
    loop = loop_transfer(law)
    s = 1j * m.gain_crossover_nd
    value = (loop.C @ np.linalg.solve(s * np.eye(4) - loop.A, loop.B))[0, 0]
    assert abs(value) == pytest.approx(1.0, rel=1e-6)
    assert np.degrees(np.angle(value)) % 360 - 180 == pytest.approx(m.phase_margin_deg, abs=1e-4)
    # a pure phase lag of the margin puts a closed-loop pole on the imaginary axis
    lag = np.exp(-1j * np.radians(m.phase_margin_deg))
    assert abs(1 + lag * value) == pytest.approx(0.0, abs=1e-6)


def test_modes_damping_and_frequency():
    poles = coupled_poles(PDLaw.from_n_alpha(12, 2.28))
    for mode in modes(poles):
        assert mode.natural_frequency == pytest.approx(abs(mode.pole))
        assert mode.damping == pytest.approx(-mode.pole.real / abs(mode.pole))
    # product of the four poles is the constant term 3 (C1 - 9) of Eq. (44)
    assert np.prod(poles).real == pytest.approx(9.0)


def test_settling_time_of_exponential():
    t = np.linspace(0, 10, 100001)
    assert settling_time(t, np.exp(-t)) == pytest.approx(math.log(50), abs=1e-3)
    assert settling_time(t, np.cos(t)) is None
    assert settling_time(t, np.zeros_like(t)) == 0.0


def test_paper_design_converges_in_about_one_orbit(paper_design):
    # Natarajan & Schaub, Sec. V: "the dL and psi states have converged after about 0.9 orbits"
    fig = stability_figures(paper_design)
    assert 0.7 < fig.settling_orbits_psi < 1.2
    assert 0.7 < fig.settling_orbits_dL < 1.2
    assert fig.asymptotically_stable
    np.testing.assert_allclose(fig.poles_rad_s, fig.poles_nd * 7.2915e-5)


def test_polynomial_margins_equal_python_control_on_random_loops():
    """`lincoulomb.lti.margins` is python-control's polynomial method without python-control: same numbers."""
    import control as ct

    from lincoulomb.lti.margins import frequency_response, loop_margins as polynomial_margins

    rng = np.random.default_rng(7)
    laws = [PDLaw.from_n_alpha(12, 2.28), PDLaw(12, 4), PDLaw(8, 3), PDLaw(10, -1)]
    laws += [PDLaw(rng.uniform(-5, 40), rng.uniform(-5, 20)) for _ in range(60)]
    for law in laws:
        loop = loop_transfer(law)
        expected = ct.stability_margins(loop)[:5]
        found = polynomial_margins(loop.A, loop.B, loop.C)
        got = (found.gain_margin, found.phase_margin_deg, found.stability_margin, found.phase_crossover,
               found.gain_crossover)
        np.testing.assert_array_equal(got, expected)
        np.testing.assert_array_equal(found.gain_margins, ct.stability_margins(loop, returnall=True)[0])
    w = np.logspace(-3, 4, 500)
    np.testing.assert_array_equal(frequency_response(loop.A, loop.B, loop.C, w), np.asarray(loop(1j * w)).ravel())


def test_exact_linear_response_equals_python_control():
    import control as ct

    from lincoulomb.tether.linear import closed_loop
    from lincoulomb.tether.response import _free_response

    tau = np.linspace(0, 6 * np.pi, 601)
    z0 = np.array([0.1, 0.0, 0.02, 0.0, 0.1, 0.0])
    for law in (PDLaw.from_n_alpha(12, 2.28), PDLaw(12, 4), PDLaw(30, 1)):
        y = np.asarray(ct.initial_response(closed_loop(law), tau, z0).outputs)
        z, u = _free_response(law, tau, z0)
        np.testing.assert_array_equal(z, y[:6])
        np.testing.assert_array_equal(u, y[6])
