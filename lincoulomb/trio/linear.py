r"""Linear model of the three-craft tether in the Hill frame, its modes and their stability.

Clohessy-Wiltshire plus the full Coulomb force for the relative vectors
:math:`\mathbf s = \mathbf r_2 - \mathbf r_1` and :math:`\mathbf u = \mathbf r_3 - \mathbf r_2`
(the CW equations are linear, so each relative vector obeys them), in units of
:math:`r_{12}` and :math:`1/\Omega` (Natarajan & Schaub 2006, Eq. 2):

.. math:: \ddot s_x - 2\dot s_y - 3s_x = a_{s,x},\quad \ddot s_y + 2\dot s_x = a_{s,y},\quad \ddot s_z + s_z = a_{s,z}

and the same for :math:`\mathbf u`, with the charge products (over the largest
equilibrium product) as inputs. The Jacobians come from CasADi (`hill_model`);
`finite_difference_model` is the independent check (central differences of a
NumPy right-hand side on `lincoulomb.invariant.shape.coulomb_accelerations`).

Stability is judged twice, by the eigenvalues and by the Routh array
(`lincoulomb.lti.routh`) of the characteristic polynomial (`stability`). For any
masses and separations the in-plane polynomial contains :math:`\lambda^4 - 2\lambda^2 - 27`
and the out-of-plane one :math:`\lambda^2 + 4`: the homothetic stretch with the
rigid pitch, and the rigid tilt, obey Natarajan & Schaub's canonical two-craft
model (:math:`\psi'' = -3\psi - 2x'`, :math:`x'' = 2\psi' + 9x`; :math:`\theta'' = -4\theta`).
"""

from dataclasses import dataclass
from functools import cached_property

import numpy as np

__all__ = ["STATES", "IN_PLANE", "OUT_OF_PLANE", "HillModel", "hill_model", "numpy_rhs", "finite_difference_model",
           "stability", "mode_table", "two_craft_factors", "INPUTS"]

#: The state of the linear (and Hill-frame) model, lengths in r12, time in 1/Omega.
STATES = ("sx", "sy", "sz", "ux", "uy", "uz", "sx'", "sy'", "sz'", "ux'", "uy'", "uz'")
#: Indices of the in-plane (radial, along-track) and out-of-plane (orbit-normal) states.
IN_PLANE = (0, 1, 3, 4, 6, 7, 9, 10)
OUT_OF_PLANE = (2, 5, 8, 11)
#: Names of the product inputs.
INPUTS = ("dQ12", "dQ13", "dQ23")


def _coulomb(tether, scale, s, u, p):
    """Coulomb accelerations of s and u [r12 Omega^2] for products p (CasADi), in units of ``scale`` C^2."""
    import casadi as ca

    m1, m2, m3 = tether.masses
    kappa = tether.coulomb_constant * scale / (tether.length**3 * tether.orbit_rate**2) * p

    def pair(d, k):
        return kappa[k] * d / ca.norm_2(d) ** 3

    f12, f13, f23 = pair(s, 0), pair(s + u, 1), pair(u, 2)
    a1, a2, a3 = -(f12 + f13) / m1, (f12 - f23) / m2, (f13 + f23) / m3
    return a2 - a1, a3 - a2


@dataclass(frozen=True)
class HillModel:
    """The CW + Coulomb model of a tether about its equilibrium (12 states `STATES`, 3 product inputs)."""

    tether: object
    products: np.ndarray

    @property
    def product_scale(self):
        """Unit of the product input: the largest equilibrium |Q_ij| [C^2]."""
        return float(np.max(np.abs(self.products)))

    @property
    def p0(self):
        return np.asarray(self.products) / self.product_scale

    @property
    def x0(self):
        """The equilibrium: the line on the radial, at rest."""
        return np.array([1.0, 0, 0, self.tether.chi, 0, 0, 0, 0, 0, 0, 0, 0])

    @cached_property
    def _sym(self):
        import casadi as ca

        x = ca.SX.sym("x", 12)
        p = ca.SX.sym("p", 3)
        s, u, sd, ud = x[0:3], x[3:6], x[6:9], x[9:12]
        cs, cu = _coulomb(self.tether, self.product_scale, s, u, p)

        def cw(r, v):
            return ca.vertcat(3 * r[0] + 2 * v[1], -2 * v[0], -r[2])

        return x, p, ca.vertcat(sd, ud, cw(s, sd) + cs, cw(u, ud) + cu)

    @cached_property
    def _jacobians(self):
        import casadi as ca

        x, p, rhs = self._sym
        return ca.Function("trio_AB", [x, p], [ca.jacobian(rhs, x), ca.jacobian(rhs, p)])

    def linearize(self, x=None, p=None):
        """(A, B) at ``x`` and products ``p`` (input units); the equilibrium by default."""
        a, b = self._jacobians(self.x0 if x is None else x, self.p0 if p is None else p)
        return np.array(a), np.array(b)

    def in_plane(self):
        """(A, B) of the in-plane block at the equilibrium."""
        a, b = self.linearize()
        idx = list(IN_PLANE)
        return a[np.ix_(idx, idx)], b[idx]


def hill_model(tether, products):
    """The `HillModel` of a tether about the equilibrium ``products`` [C^2]."""
    return HillModel(tether, np.asarray(products, dtype=float))


def numpy_rhs(model, x, p):
    """Independent NumPy CW + Coulomb right-hand side (`coulomb_accelerations`), for the finite-difference check."""
    t = model.tether
    length, w = t.length, t.orbit_rate
    m = np.asarray(t.masses, dtype=float)
    s, u = np.asarray(x[0:3]) * length, np.asarray(x[3:6]) * length
    r1 = -(m[1] * s + m[2] * (s + u)) / m.sum()
    pos = np.array([r1, r1 + s, r1 + s + u])
    from ..invariant.shape import coulomb_accelerations

    acc = coulomb_accelerations(m, pos, np.asarray(p) * model.product_scale, t.coulomb_constant) / (length * w * w)
    out = []
    for k, r_, v_ in ((0, x[0:3], x[6:9]), (1, x[3:6], x[9:12])):
        out.append(acc[k + 1] - acc[k] + np.array([3 * r_[0] + 2 * v_[1], -2 * v_[0], -r_[2]]))
    return np.concatenate([x[6:12], out[0], out[1]])


def finite_difference_model(model, step=1e-6):
    """(A, B) by central differences of `numpy_rhs` at the equilibrium."""
    x0, p0 = model.x0, model.p0
    a = np.column_stack([(numpy_rhs(model, x0 + step * e, p0) - numpy_rhs(model, x0 - step * e, p0)) / (2 * step)
                         for e in np.eye(12)])
    b = np.column_stack([(numpy_rhs(model, x0, p0 + step * e) - numpy_rhs(model, x0, p0 - step * e)) / (2 * step)
                         for e in np.eye(3)])
    return a, b


#: Coefficients below this fraction of the largest are rounding of exact zeros (``numpy.poly`` leaves ~1e-13
#: where a conservative open loop has an even polynomial, and the Routh array would read them as non-zero).
POLY_ZERO_RTOL = 1e-10


def stability(a, b=None, gain=None, idx=IN_PLANE):
    """Eigenvalues and the Routh-Hurwitz verdict of the block ``idx`` of A (or of A - B K).

    Two independent answers: ``numpy.linalg.eigvals`` and the Routh array of the characteristic
    polynomial (``numpy.poly``), whose first-column sign changes count the right-half-plane roots.

    Returns
    -------
    dict
        ``eigenvalues``, ``max_real``, ``rhp_eigenvalues``, ``characteristic_polynomial`` (highest power
        first), ``routh_verdict``, ``routh_rhp_roots``.
    """
    from ..lti.routh import routh_array

    idx = list(idx)
    blk = a[np.ix_(idx, idx)]
    if gain is not None:
        blk = blk - b[idx] @ gain
    eig = np.linalg.eigvals(blk)
    poly = np.real(np.poly(blk))
    poly[np.abs(poly) < POLY_ZERO_RTOL * np.max(np.abs(poly))] = 0.0
    r = routh_array(list(poly))
    return {"eigenvalues": eig, "max_real": float(np.max(eig.real)), "rhp_eigenvalues": int(np.sum(eig.real > 1e-9)),
            "characteristic_polynomial": poly, "routh_verdict": r.verdict, "routh_rhp_roots": r.rhp_roots}


def two_craft_factors(a):
    """Remainders of the in-plane polynomial by l^4 - 2 l^2 - 27 and of the out-of-plane one by l^2 + 4 (relative),
    and the quotients: Natarajan & Schaub's two-craft tether inside every three-craft tether."""
    p_in = stability(a)["characteristic_polynomial"]
    p_out = stability(a, idx=OUT_OF_PLANE)["characteristic_polynomial"]
    q_in, r_in = np.polydiv(p_in, [1, 0, -2, 0, -27])
    q_out, r_out = np.polydiv(p_out, [1, 0, 4])
    return {"in_plane_remainder": float(np.max(np.abs(r_in)) / np.max(np.abs(p_in))),
            "out_of_plane_remainder": float(np.max(np.abs(r_out)) / np.max(np.abs(p_out))),
            "in_plane_quotient": q_in, "out_of_plane_quotient": q_out}


def _rank(m, rtol=1e-9):
    sv = np.linalg.svd(m, compute_uv=False)
    return int(np.sum(sv > rtol * sv[0]))


def mode_table(a, b, chi, rtol=1e-9):
    """The open-loop modes and what holds each of them.

    Per eigenvalue [Omega]: PBH controllability, the share of each block in the mode shape (radial s_x, u_x;
    along-track s_y, u_y; out-of-plane s_z, u_z), the homothetic share (the part in which s and u move alike,
    u = chi s: the rigid or stretching line of the two-craft tether), the mode's name and what holds it: an
    unstable mode needs the charges, a controllable oscillation is damped by them, an uncontrollable one is
    restored by the gravity gradient and the line tension and damped by nothing.
    """
    vals, vecs = np.linalg.eig(a)
    h = np.array([1.0, chi]) / np.hypot(1.0, chi)
    rows = []
    scale = np.max(np.abs(vals))
    for k in np.argsort(-vals.real):
        lam = vals[k]
        lam = complex(0.0 if abs(lam.real) < 1e-12 * scale else lam.real, lam.imag)   # conservative: +-i w exactly
        v = vecs[:6, k]
        mag = np.abs(v)
        share = {"radial": float(np.hypot(mag[0], mag[3])), "along_track": float(np.hypot(mag[1], mag[4])),
                 "out_of_plane": float(np.hypot(mag[2], mag[5]))}
        total = sum(share.values()) or 1.0
        share = {key: val / total for key, val in share.items()}
        homothetic = float(sum(abs(v[c] * h[0] + v[3 + c] * h[1]) ** 2 for c in range(3)) / np.sum(mag**2))
        out = share["out_of_plane"] > 0.5
        if out:
            name = "tilt θ (rigid, the two-craft θ)" if homothetic > 0.5 else "out-of-plane bend"
        else:
            name = ("stretch and pitch ψ (homothetic: the two-craft δL and ψ)" if homothetic > 0.5
                    else "ratio r23/r12 and in-plane bend")
        controllable = _rank(np.hstack([a - lam * np.eye(12), b]), rtol) == 12
        if lam.real > 1e-9:
            holds = "unstable: the charges must stabilize it"
        elif lam.real < -1e-9:
            holds = "the decaying half of an unstable pair"
        elif controllable:
            holds = "oscillation: the charges damp it"
        else:
            holds = "oscillation, uncontrollable: restored by the gravity gradient and the line tension, undamped"
        rows.append({"eigenvalue": complex(lam), "mode": name, "pbh_controllable": controllable, **share,
                     "homothetic_share": homothetic, "held_by": holds})
    return rows
