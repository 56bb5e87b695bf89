r"""Linear models of the three-craft shape dynamics about an invariant shape.

Circular shapes: in the frame spinning at n the design is a fixed point and the
linear model :math:`\dot x = A x + B_Q\,\delta p` is time-invariant
(`circular_model`). Elliptic shapes: the design is a periodic orbit and
:math:`A(\tau), B(\tau)` are periodic in the anomaly (`periodic_model`); the
monodromy of the periodic linear model (`linear_monodromy`, integrated over the
eccentric anomaly) gives the Floquet multipliers.

Everything is the CasADi Jacobian of the plant (`lincoulomb.invariant.plant`),
i.e. of the equations the verification integrates. `finite_difference_model`
is the independent check: central differences of a NumPy right-hand side
built from `lincoulomb.invariant.shape.coulomb_accelerations` (a separate
implementation of Hogan & Schaub's Eq. 4) plus the frame terms.

Units: state scaled by the apoapsis r12 and 1/n; product input
:math:`p = Q/Q_s`, :math:`Q_s = \max|Q_{ij}|` of the design; charge input
:math:`q/\sqrt{Q_s}` with :math:`B_q = B_Q\,\partial Q/\partial q`
(`lincoulomb.invariant.plant.pair_jacobian`).
"""

import math
from dataclasses import dataclass

import numpy as np

from ..core.errors import ParameterError
from .shape import coulomb_accelerations

__all__ = ["LinearModel", "in_coordinates", "circular_model", "periodic_model", "numpy_rhs",
           "finite_difference_model", "linear_monodromy"]


@dataclass(frozen=True)
class LinearModel:
    """Linear model at one point of the design orbit.

    Attributes
    ----------
    a, b_products, b_charges : ndarray
        12 x 12, 12 x 3, 12 x 3 in the scaled Cartesian state (s, u, s', u').
    t : ndarray
        12 x 12 Jacobian of the shape coordinates (`lincoulomb.invariant.plant.COORDINATES`).
    a_y, b_y : ndarray
        The same model in shape coordinates: T A T^-1 (+ dT/dtau T^-1 when time-varying) and T B.
    """

    a: np.ndarray
    b_products: np.ndarray
    b_charges: np.ndarray
    t: np.ndarray
    a_y: np.ndarray
    b_y: np.ndarray


def in_coordinates(a, b, t, t_dot=None):
    r"""The model :math:`\dot x = Ax + Bu` in coordinates :math:`y = T x`: :math:`((\dot T + TA)T^{-1},\ TB)`."""
    t_inv = np.linalg.inv(t)
    a_y = (t @ a + (0.0 if t_dot is None else t_dot)) @ t_inv
    return a_y, t @ b


def circular_model(plant):
    """Time-invariant linear model of a circular shape in the frame spinning with it.

    Parameters
    ----------
    plant : ShapePlant
        A circular shape in the spinning frame.

    Returns
    -------
    LinearModel
    """
    if plant.shape.elliptic or plant.frame != "spinning":
        raise ParameterError("plant", "circular_model needs a circular shape in the spinning frame; use "
                                      "periodic_model")
    a, b = plant.linearize()
    t = np.array(plant.coordinate_jacobian(plant.x0))
    a_y, b_y = in_coordinates(a, b, t)
    return LinearModel(a, b, plant.charge_input_matrix(b), t, a_y, b_y)


def periodic_model(plant, tau):
    r"""Linear models about the design orbit at scaled times ``tau`` (periodic, period 2 pi).

    A(tau) and B(tau) are the CasADi Jacobians at the closed-form Kepler state
    (`ShapePlant.design_state`); the shape coordinates then move along the orbit,
    so their form includes :math:`\dot T T^{-1}`.

    Returns
    -------
    list of LinearModel
    """
    out = []
    xs = plant.design_state(tau)
    for k in range(xs.shape[1]):
        x = xs[:, k]
        a, b = plant.linearize(x)
        t = np.array(plant.coordinate_jacobian(x))
        xdot = np.array(plant.f(x, plant.p0)).ravel()
        a_y, b_y = in_coordinates(a, b, t, np.array(plant.coordinate_jacobian_rate(x, xdot)))
        out.append(LinearModel(a, b, plant.charge_input_matrix(b), t, a_y, b_y))
    return out


def numpy_rhs(plant, x, p):
    """Independent NumPy right-hand side: `coulomb_accelerations` of the three craft plus the frame terms.

    Used only to check the CasADi model (slower and not differentiable).
    """
    shape = plant.shape
    length, time = plant.length, plant.time
    m = np.asarray(shape.masses, dtype=float)
    s, u = np.asarray(x[0:3]) * length, np.asarray(x[3:6]) * length
    r1 = -(m[1] * s + m[2] * (s + u)) / m.sum()
    pos = np.array([r1, r1 + s, r1 + s + u])
    acc = coulomb_accelerations(m, pos, np.asarray(p) * plant.product_scale, shape.coulomb_constant,
                                shape.debye_length) * time**2 / length
    acc_s, acc_u = acc[1] - acc[0], acc[2] - acc[1]
    w = plant.spin
    sd, ud = np.asarray(x[6:9]), np.asarray(x[9:12])
    for a_, r_, v_ in ((acc_s, x[0:3], sd), (acc_u, x[3:6], ud)):
        a_ += np.array([2 * w * v_[1] + w * w * r_[0], -2 * w * v_[0] + w * w * r_[1], 0.0])
    return np.concatenate([sd, ud, acc_s, acc_u])


def finite_difference_model(plant, x=None, p=None, step=1e-6):
    """(A, B) by central differences of `numpy_rhs` (error O(step^2) plus rounding/step)."""
    x = plant.x0 if x is None else np.asarray(x, dtype=float)
    p = plant.p0 if p is None else np.asarray(p, dtype=float)
    a = np.column_stack([(numpy_rhs(plant, x + step * e, p) - numpy_rhs(plant, x - step * e, p)) / (2 * step)
                         for e in np.eye(12)])
    b = np.column_stack([(numpy_rhs(plant, x, p + step * e) - numpy_rhs(plant, x, p - step * e)) / (2 * step)
                         for e in np.eye(3)])
    return a, b


def _design_state_of_anomaly(plant, big_e):
    """CasADi expression of the design state at eccentric anomaly E (inertial frame)."""
    import casadi as ca

    e = plant.shape.eccentricity
    chi = plant.shape.chi
    a = 0.5 * (plant.shape.separations[0] + plant.shape.periapsis[0]) / plant.length
    den = 1 - e * ca.cos(big_e)
    rad = a * den
    c = (ca.cos(big_e) - e) / den
    s = math.sqrt(1 - e * e) * ca.sin(big_e) / den
    rdot = a * e * ca.sin(big_e) / den
    rfdot = a * math.sqrt(1 - e * e) / den
    vx, vy = rdot * c - rfdot * s, rdot * s + rfdot * c
    return ca.vertcat(rad * c, rad * s, 0, chi * rad * c, chi * rad * s, 0, vx, vy, 0, chi * vx, chi * vy, 0)


def linear_monodromy(plant, rel_tol=1e-12, abs_tol=1e-14):
    r"""Monodromy of the periodic linear model over one period, integrated in the eccentric anomaly.

    :math:`d\Phi/dE = A(x^*(E))\,\Phi\,(1 - e\cos E)` (since :math:`d\tau/dE = 1 - e\cos E`) from
    :math:`\Phi(0) = I` to :math:`E = 2\pi`, with CVODES. Independent of
    `lincoulomb.invariant.simulate.floquet_multipliers`, which differentiates the nonlinear
    flow from the initial state instead.
    """
    import casadi as ca

    from ..core.integrate import integrator, solve

    if plant.frame != "inertial":
        raise ParameterError("plant", "linear_monodromy works in the inertial frame")
    x, p, rhs = plant._sym
    big_e = ca.SX.sym("E")
    phi = ca.SX.sym("Phi", 12, 12)
    a = ca.substitute(ca.jacobian(rhs, x), ca.vertcat(x, p),
                      ca.vertcat(_design_state_of_anomaly(plant, big_e), ca.DM(plant.p0)))
    ode = ca.vec(ca.mtimes(a, phi) * (1 - plant.shape.eccentricity * ca.cos(big_e)))
    flow = integrator("linear_monodromy", {"x": ca.vec(phi), "t": big_e, "ode": ode}, tf=2 * math.pi,
                      rel_tol=rel_tol, abs_tol=abs_tol)
    return solve(flow, what="linear monodromy", x0=np.eye(12).ravel(order="F"))["xf"].reshape(12, 12, order="F")
