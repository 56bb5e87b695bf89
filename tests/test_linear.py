import numpy as np
import pytest

from lincoulomb import PDLaw, TwoCraftFormation, canonical_model, closed_loop, dimensional_model, nondimensionalize
from lincoulomb.tether.linear import in_plane, state_scaling, uncontrollable_modes

RNG = np.random.default_rng(20260)


def random_formation():
    return TwoCraftFormation(m1=RNG.uniform(1, 1000), m2=RNG.uniform(1, 1000), separation=RNG.uniform(2, 200),
                             orbit_rate=10 ** RNG.uniform(-5, -3), coulomb_constant=RNG.uniform(8e9, 1e10))


@pytest.mark.parametrize("trial", range(25))
def test_canonical_form_derived_from_dimensional_model(trial):
    # psi'' = -3 psi - 2 x', x'' = 2 psi' + 9 x + 3 u, theta'' = -4 theta, for any formation
    f = random_formation()
    nd = nondimensionalize(dimensional_model(f), f)
    expected_a = np.array([[0, 1, 0, 0, 0, 0],
                           [-3, 0, 0, -2, 0, 0],
                           [0, 0, 0, 1, 0, 0],
                           [0, 2, 9, 0, 0, 0],
                           [0, 0, 0, 0, 0, 1],
                           [0, 0, 0, 0, -4, 0]], dtype=float)
    expected_b = np.array([[0], [0], [0], [3], [0], [0]], dtype=float)
    np.testing.assert_allclose(nd.A, expected_a, atol=1e-9)
    np.testing.assert_allclose(nd.B, expected_b, rtol=1e-12)
    np.testing.assert_allclose(canonical_model().A, nd.A, atol=1e-9)
    np.testing.assert_allclose(canonical_model().B, nd.B, rtol=1e-12)


def test_models_have_named_signals():
    f = TwoCraftFormation(150, 150, 25, 7.2915e-5)
    dim = dimensional_model(f)
    assert dim.state_labels == ["psi", "psi_dot", "dL", "dL_dot", "theta", "theta_dot"]
    assert dim.input_labels == ["dQ"]
    can = canonical_model()
    assert can.state_labels == ["psi", "psi'", "x", "x'", "theta", "theta'"]
    assert can.input_labels == ["u"]
    cl = closed_loop(PDLaw(12, 3), f)
    assert cl.output_labels[-1] == "dQ"


@pytest.mark.parametrize("trial", range(10))
def test_dimensional_closed_loop_poles_are_canonical_times_omega(trial):
    f = random_formation()
    law = PDLaw(RNG.uniform(9.5, 30), RNG.uniform(0.1, 10))
    dim = np.sort_complex(np.linalg.eigvals(closed_loop(law, f).A))
    can = np.sort_complex(np.linalg.eigvals(closed_loop(law).A) * f.orbit_rate)
    np.testing.assert_allclose(dim, can, rtol=1e-7, atol=1e-12 * f.orbit_rate)


@pytest.mark.parametrize("trial", range(10))
def test_pd_law_eq18_equals_canonical_feedback(trial):
    # dQ of Eq. (18) in canonical units is 3u = -C1 x - C2 x'
    f = random_formation()
    law = PDLaw(RNG.uniform(-5, 30), RNG.uniform(-5, 10))
    dl, dl_dot = RNG.normal(0, 1), RNG.normal(0, 1e-3)
    dq = law.charge_product_deviation(f, dl, dl_dot)
    x, xp = dl / f.separation, dl_dot / (f.separation * f.orbit_rate)
    u = dq / abs(f.reference_charge_product)
    assert 3 * u == pytest.approx(-law.c1 * x - law.c2 * xp, rel=1e-10)
    # and the closed-loop dimensional dQ output matches the law
    cl = closed_loop(law, f)
    state = np.zeros(6)
    state[2], state[3] = dl, dl_dot
    assert (cl.C @ state)[-1] == pytest.approx(dq, rel=1e-10)


def test_characteristic_polynomial_independent_of_length_and_masses():
    law = PDLaw.from_n_alpha(12, 2.28)
    polys = []
    for _ in range(10):
        f = random_formation()
        a = closed_loop(law, f).A[:4, :4]
        # nondimensionalize the dimensional closed loop and take its polynomial
        t = state_scaling(f)[:4, :4]
        polys.append(np.poly(t @ a @ np.linalg.inv(t) / f.orbit_rate))
    np.testing.assert_allclose(polys, np.tile(polys[0], (10, 1)), rtol=1e-8, atol=1e-8)


def test_theta_is_uncontrollable_at_twice_orbit_rate():
    modes = uncontrollable_modes(canonical_model())
    np.testing.assert_allclose(np.sort(modes.imag), [-2.0, 2.0], atol=1e-12)
    np.testing.assert_allclose(modes.real, 0.0, atol=1e-12)
    # the in-plane part is fully controllable
    assert uncontrollable_modes(in_plane(canonical_model())).size == 0
