import casadi as ca
import numpy as np
import pytest

from lincoulomb import PDLaw, closed_loop, pd_characteristic_polynomial, routh_array
from lincoulomb.lti.symbolic import readable
from lincoulomb.tether.polynomial import pd_gain_symbols

RNG = np.random.default_rng(44)


def eq44(c1, c2):
    """Natarajan & Schaub (2006), Eq. (44)."""
    return [1.0, c2, c1 - 2.0, 3.0 * c2, 3.0 * (c1 - 9.0)]


def test_eq44_symbolic_form():
    coeffs = pd_characteristic_polynomial()
    assert [readable(c) for c in coeffs] == ["1", "C2", "C1 - 2", "3*C2", "3*(C1 - 9)"]


@pytest.mark.parametrize("trial", range(50))
def test_eq44_coefficients_symbolic_and_numeric_paths(trial):
    c1, c2 = RNG.uniform(-30, 30), RNG.uniform(-10, 10)
    s1, s2 = pd_gain_symbols()
    symbolic = ca.Function("p", [s1, s2], [ca.vertcat(*pd_characteristic_polynomial())])
    from_symbols = np.asarray(symbolic(c1, c2)).ravel()
    numeric = np.poly(closed_loop(PDLaw(c1, c2)).A[:4, :4])   # from eigenvalues, no CasADi
    np.testing.assert_allclose(from_symbols, eq44(c1, c2), rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(numeric, eq44(c1, c2), rtol=1e-9, atol=1e-9)


def test_routh_conditions_equivalent_to_eq45():
    r = routh_array(pd_characteristic_polynomial(), symbols=list(pd_gain_symbols()))
    assert r.readable_conditions() == ["C2 > 0", "C1 - 5 > 0", "12*C2/(C1 - 5) > 0", "3*(C1 - 9) > 0"]
    assert r.reduced_conditions() == ["C1 > 9", "C2 > 0"]
    f = r.stable_function()
    for c1, c2 in [(12, 3.9), (9.01, 0.01), (8.99, 3), (12, -0.01), (4, -1), (4.0, 1.0)]:
        assert bool(f(c1, c2)) == (c1 > 9 and c2 > 0)


def eigen_verdict(c1, c2, tol=1e-9):
    roots = np.roots(eq44(c1, c2))
    worst = roots.real.max()
    if worst > tol:
        return "unstable"
    if worst < -tol:
        return "stable"
    axis = roots[np.abs(roots.real) <= tol]
    # repeated imaginary-axis roots grow (Jordan block): unstable
    for i in range(axis.size):
        for j in range(i + 1, axis.size):
            if abs(axis[i] - axis[j]) < 1e-5:
                return "unstable"
    return "marginal"


def boundary_points():
    pts = []
    for c2 in np.concatenate([RNG.uniform(-10, 10, 300), [0.0]]):
        for c1 in (9.0, 9.0 + 1e-6, 9.0 - 1e-6):
            pts.append((c1, c2))
    for c1 in np.concatenate([RNG.uniform(-20, 40, 300), [9.0, 5.0, 2.0]]):
        for c2 in (0.0, 1e-6, -1e-6):
            pts.append((c1, c2))
    return pts


def test_routh_verdict_equals_eigenvalue_verdict():
    interior = list(zip(RNG.uniform(-20, 40, 4000), RNG.uniform(-10, 10, 4000)))
    points = interior + boundary_points()
    counts = {"stable": 0, "marginal": 0, "unstable": 0}
    for c1, c2 in points:
        expected = eigen_verdict(c1, c2)
        got = routh_array(eq44(c1, c2)).verdict
        assert got == expected, (c1, c2, routh_array(eq44(c1, c2)).reasons)
        counts[got] += 1
    assert min(counts.values()) > 100   # every verdict is exercised


def test_routh_counts_right_half_plane_roots():
    for _ in range(500):
        coeffs = RNG.normal(size=RNG.integers(2, 9))
        r = routh_array(coeffs)
        if r.verdict == "unstable" and "repeated" not in r.reasons[-1]:
            assert r.rhp_roots == np.count_nonzero(np.roots(coeffs).real > 0)
        elif r.verdict == "stable":
            assert np.all(np.roots(coeffs).real < 0)


@pytest.mark.parametrize("coeffs, verdict, reason", [
    ([1, 0, 1], "marginal", "all zeros"),              # s^2 + 1
    ([1, 0, 10, 0, 9], "marginal", "all zeros"),       # (s^2+1)(s^2+9)
    ([1, 0, 2, 0, 1], "unstable", "repeated"),         # (s^2+1)^2
    ([1, 2, 0], "marginal", "origin"),                 # s (s + 2)
    ([1, 0, 0], "unstable", "repeated"),               # s^2
    ([1, 1, 2, 2, 3], "unstable", "zero leading element"),   # in the s^2 row
    ([1, 0, 3e8, 3e12], "unstable", "zero leading element"),  # [1, 0, 3, 3] in time units 1e-4
    ([1, 1, 1, 1], "marginal", "all zeros"),           # (s + 1)(s^2 + 1)
    ([2, 4, 8, 0, 0, 0], "unstable", "origin"),
])
def test_degenerate_arrays_never_divide_by_zero(coeffs, verdict, reason):
    r = routh_array(coeffs)
    assert r.verdict == verdict
    assert any(reason in text for text in r.reasons)
    assert all(np.isfinite(v) for v in r.first_column)


def test_symbolic_degenerate_cases():
    a, b = ca.SX.sym("a"), ca.SX.sym("b")
    # s^4 + a s^2 + b: the s^3 row is identically zero -> never asymptotically stable
    r = routh_array([1, 0, a, 0, b])
    assert any("identically zero" in text for text in r.reasons)
    assert not bool(r.stable_function()(1.0, 2.0))
    # s^3 + a s^2 + 0 s + b: contradictory conditions (a > 0, -b/a > 0, b > 0)
    r = routh_array([1, a, 0, b])
    assert r.reduced_conditions() == ["False"]


def test_symbolic_generic_cubic():
    a, b, c = ca.SX.sym("a"), ca.SX.sym("b"), ca.SX.sym("c")
    r = routh_array([1, a, b, c])
    assert set(r.reduced_conditions()) == {"a > 0", "c > 0", "a*b - c > 0"}
    f = r.stable_function()
    for _ in range(200):
        x = RNG.uniform(-3, 3, 3)
        assert bool(f(*x)) == bool(np.all(np.roots([1, *x]).real < 0))


def test_verdict_does_not_depend_on_the_time_unit():
    # p(s) and p(s / w) w^n have the same roots up to the factor w: same verdict
    for _ in range(400):
        base = RNG.integers(-3, 4, size=RNG.integers(3, 7)).astype(float)
        base[0] = 1.0
        if base[-1] == 0:
            base[-1] = 1.0
        n = base.size - 1
        verdicts = {routh_array(base * w ** np.arange(n + 1)).verdict for w in (1e-4, 1.0, 1e4)}
        assert len(verdicts) == 1, (base, verdicts)


def test_even_powers_keep_their_nonzero_condition():
    c1, c2 = pd_gain_symbols()
    r = routh_array([1, c1, (c2 - 1) ** 2])
    assert r.reduced_conditions() == ["C1 > 0", "Ne(C2 - 1, 0)"]
