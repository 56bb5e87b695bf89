r"""An invariant shape as a control plant: Eq. (4) with the charge products as inputs, shape coordinates, design orbit.

The plant is the expression the verification integrates (`lincoulomb.invariant.simulate._dynamics`,
Hogan & Schaub 2010, Eq. 4), with the three charge products a CasADi *symbol*
instead of numbers, so that the same equations are linearized with respect to
them (`lincoulomb.invariant.linearize`) and integrated under feedback
(`lincoulomb.invariant.hold`).

State (12, scaled as in ``simulate.py``): the relative vectors
:math:`\mathbf s = \mathbf r_2 - \mathbf r_1` and :math:`\mathbf u = \mathbf r_3 - \mathbf r_2`
and their rates in the plant's frame, lengths in units of the apoapsis
separation :math:`L = r_{12}`, time in :math:`1/n`. Input: the products
:math:`Q_{ij} = q_i q_j` in units of `ShapePlant.product_scale` (the largest
design :math:`|Q_{ij}|`), order (Q12, Q13, Q23).

Shape coordinates (`ShapePlant.coordinates`), exact functions of the state that
do not depend on where the formation points (the symmetry of internal forces):

* :math:`r_{12} = |\mathbf s|,\ r_{23} = |\mathbf u|` and their rates;
* the in-plane bending angle :math:`\beta = \operatorname{atan2}((\mathbf s\times\mathbf u)_z,\ \mathbf s\cdot\mathbf u)`
  (zero when collinear) and its rate;
* the phase :math:`\varphi = \operatorname{atan2}((\mathbf s + \mathbf u)_y, (\mathbf s + \mathbf u)_x)`
  of the line 1-3 and the angular momentum :math:`H_z` (inertial, per unit total mass);
* the out-of-plane direction cosines :math:`\zeta_s = s_z/|\mathbf s|,\ \zeta_u = u_z/|\mathbf u|`
  and their rates (:math:`\zeta_u - \zeta_s` bends the line out of the spin plane,
  :math:`\zeta_s = \zeta_u` tilts it rigidly).

The design orbit (`ShapePlant.design_state`) is the Kepler solution of Hogan &
Schaub's Sec. IV: both relative vectors lie on the line at the true anomaly f(t)
with lengths :math:`a(1 - e\cos E)` (Eqs. 30-31), in closed form from the
eccentric anomaly E (`lincoulomb.core.kepler`).
"""

import math
from dataclasses import dataclass
from functools import cached_property

import casadi as ca
import numpy as np

from ..core.errors import ParameterError
from ..core.kepler import kepler_eccentric_anomaly
from .charges import design_charges
from .shape import charges_from_products
from .simulate import _dynamics, _scaled_state, initial_state

__all__ = ["ShapePlant", "COORDINATES", "SHAPE", "IN_PLANE", "OUT_OF_PLANE", "PHASE", "HZ", "BEND",
           "pair_jacobian"]

#: Names of the shape coordinates, in the order of `ShapePlant.coordinates`.
COORDINATES = ("r12", "r23", "beta", "r12'", "r23'", "beta'", "phi", "Hz",
               "zeta_s", "zeta_u", "zeta_s'", "zeta_u'")
#: The six in-plane shape coordinates (the reduced state of the control law).
SHAPE = slice(0, 6)
#: Index of the phase of the line and of the angular momentum H_z.
PHASE, HZ = 6, 7
#: In-plane coordinates (shape, phase, H_z) and out-of-plane ones.
IN_PLANE = slice(0, 8)
OUT_OF_PLANE = slice(8, 12)
#: Indices of (zeta_s, zeta_u, zeta_s', zeta_u'): the out-of-plane bend is zeta_u - zeta_s.
BEND = (8, 9, 10, 11)


def pair_jacobian(charges):
    r"""Jacobian of the products (q1 q2, q1 q3, q2 q3) with respect to (q1, q2, q3).

    .. math:: \frac{\partial Q}{\partial q} = \begin{pmatrix} q_2 & q_1 & 0 \\ q_3 & 0 & q_1 \\ 0 & q_3 & q_2\end{pmatrix},
              \quad \det = -2 q_1 q_2 q_3

    so the charges are as good an input as the products wherever no charge is zero.

    >>> float(np.linalg.det(pair_jacobian([1.0, -2.0, 3.0])))
    12.0
    """
    q1, q2, q3 = (float(v) for v in charges)
    return np.array([[q2, q1, 0.0], [q3, 0.0, q1], [0.0, q3, q2]])


@dataclass(frozen=True)
class ShapePlant:
    """A designed invariant shape as a control plant: CasADi model, design orbit, shape coordinates.

    Parameters
    ----------
    shape : InvariantShape
    products : (3,) array, optional
        Design products [C^2]; `lincoulomb.invariant.design_charges` (least largest charge) by default.
    frame : {"spinning", "inertial"}, optional
        Frame of the state: spinning at n (the circular design is a fixed point there) or inertial.
        Default: spinning for circular shapes, inertial for elliptic ones (as the verification).

    Raises
    ------
    ParameterError
        ``frame`` unknown, or spinning for an elliptic shape (it has no fixed point there).
    """

    shape: object
    products: tuple | None = None
    frame: str | None = None

    def __post_init__(self):
        if self.products is None:
            object.__setattr__(self, "products", tuple(design_charges(self.shape).products))
        object.__setattr__(self, "products", tuple(float(v) for v in self.products))
        if self.frame is None:
            object.__setattr__(self, "frame", "inertial" if self.shape.elliptic else "spinning")
        if self.frame not in ("spinning", "inertial"):
            raise ParameterError("frame", f"must be 'spinning' or 'inertial', got {self.frame!r}")
        if self.frame == "spinning" and self.shape.elliptic:
            raise ParameterError("frame", "an elliptic shape has no fixed point in a uniformly spinning frame: "
                                          "use 'inertial'")

    # --- scales -----------------------------------------------------------------------------
    @property
    def spin(self):
        """Frame rate in units of n."""
        return 1.0 if self.frame == "spinning" else 0.0

    @property
    def length(self):
        """Length unit: apoapsis r12 [m]."""
        return self.shape.separations[0]

    @property
    def time(self):
        """Time unit 1/n [s]."""
        return 1.0 / self.shape.mean_motion

    @property
    def product_scale(self):
        """Unit of the product input: the largest design |Q_ij| [C^2]."""
        return float(np.max(np.abs(self.products)))

    @property
    def p0(self):
        """Design products in input units."""
        return np.array(self.products) / self.product_scale

    @cached_property
    def charges(self):
        """Design charges (q1, q2, q3) [C] (Hogan & Schaub Eq. 11)."""
        return charges_from_products(self.products)

    @cached_property
    def null(self):
        """Null vector of the design's solution line (Eq. 24, with any compensated shielding)."""
        return design_charges(self.shape).null

    # --- CasADi model ----------------------------------------------------------------------
    @cached_property
    def _sym(self):
        p = ca.SX.sym("p", 3)
        x, rhs = _dynamics(self.shape, self.product_scale * p, self.spin)
        return x, p, rhs

    @cached_property
    def f(self):
        """casadi.Function (x, p) -> dx/dtau."""
        x, p, rhs = self._sym
        return ca.Function("shape_ode", [x, p], [rhs], ["x", "p"], ["xdot"])

    @cached_property
    def _jacobians(self):
        x, p, rhs = self._sym
        return ca.Function("shape_AB", [x, p], [ca.jacobian(rhs, x), ca.jacobian(rhs, p)])

    @cached_property
    def x0(self):
        """Design state at periapsis (t = 0) in the plant's frame (scaled)."""
        return _scaled_state(self.shape, *initial_state(self.shape), spin=self.spin)

    def linearize(self, x=None, p=None):
        """(A, B) = (df/dx, df/dp) at state ``x`` (default: the design at periapsis) and products ``p`` (input units).

        CasADi's algorithmic differentiation of the plant's equations.
        """
        x = self.x0 if x is None else x
        p = self.p0 if p is None else p
        a, b = self._jacobians(x, p)
        return np.array(a), np.array(b)

    def charge_input_matrix(self, b_products):
        """Input matrix for the charges (units sqrt(product_scale)): B_q = B_Q dQ/dq at the design charges."""
        return b_products @ pair_jacobian(self.charges / math.sqrt(self.product_scale))

    # --- shape coordinates -------------------------------------------------------------------
    def _positions_velocities(self, x):
        """Craft positions and inertial velocities from the centre of mass (scaled), as CasADi expressions."""
        m1, m2, m3 = self.shape.masses
        total = m1 + m2 + m3
        s, u, sd, ud = x[0:3], x[3:6], x[6:9], x[9:12]
        w = ca.vertcat(0, 0, self.spin)
        sd, ud = sd + ca.cross(w, s), ud + ca.cross(w, u)
        r1 = -(m2 * s + m3 * (s + u)) / total
        v1 = -(m2 * sd + m3 * (sd + ud)) / total
        return (r1, r1 + s, r1 + s + u), (v1, v1 + sd, v1 + sd + ud)

    @cached_property
    def _coords(self):
        x, _, _ = self._sym
        s, u = x[0:3], x[3:6]
        r12, r23 = ca.norm_2(s), ca.norm_2(u)
        beta = ca.atan2(ca.cross(s, u)[2], ca.dot(s, u))
        line = s + u
        phi = ca.atan2(line[1], line[0])
        pos = ca.vertcat(r12, r23, beta, s[2] / r12, u[2] / r23)
        # rates along the kinematics: the positions' derivatives are the velocity states (no input enters)
        rates = ca.jtimes(pos, x, ca.vertcat(x[6:12], ca.DM.zeros(6)))
        m = np.asarray(self.shape.masses) / sum(self.shape.masses)
        rs, vs = self._positions_velocities(x)
        hvec = sum(m[i] * ca.cross(rs[i], vs[i]) for i in range(3))
        y = ca.vertcat(pos[0], pos[1], pos[2], rates[0], rates[1], rates[2], phi, hvec[2], pos[3], pos[4],
                       rates[3], rates[4])
        return x, y, hvec

    @cached_property
    def coordinates(self):
        """casadi.Function x -> the 12 shape coordinates of `COORDINATES`."""
        x, y, _ = self._coords
        return ca.Function("shape_coordinates", [x], [y])

    @cached_property
    def coordinate_jacobian(self):
        """casadi.Function x -> dy/dx (12 x 12), the linear change of coordinates T."""
        x, y, _ = self._coords
        return ca.Function("shape_T", [x], [ca.jacobian(y, x)])

    @cached_property
    def coordinate_jacobian_rate(self):
        """casadi.Function (x, xdot) -> dT/dtau along xdot (for time-varying coordinate changes)."""
        x, y, _ = self._coords
        t = ca.jacobian(y, x)
        xdot = ca.SX.sym("xdot", 12)
        return ca.Function("shape_Tdot", [x, xdot], [ca.reshape(ca.jtimes(ca.vec(t), x, xdot), 12, 12)])

    @cached_property
    def angular_momentum(self):
        """casadi.Function x -> total angular momentum per unit total mass (3, components in the plant's frame)."""
        x, _, h = self._coords
        return ca.Function("angular_momentum", [x], [h])

    @cached_property
    def h0(self):
        """H_z of the design (scaled units)."""
        return float(np.array(self.coordinates(self.x0))[HZ, 0])

    # --- design orbit -------------------------------------------------------------------------
    def _anomalies(self, tau):
        e = self.shape.eccentricity
        big_e = tau.copy() if e == 0.0 else kepler_eccentric_anomaly(tau, e)
        f = 2.0 * np.arctan2(math.sqrt(1 + e) * np.sin(big_e / 2), math.sqrt(1 - e) * np.cos(big_e / 2))
        return big_e, f

    def true_anomaly(self, tau):
        """True anomaly f of the design orbit at scaled times ``tau`` (n t after periapsis)."""
        return self._anomalies(np.atleast_1d(np.asarray(tau, dtype=float)))[1]

    def design_state(self, tau):
        r"""Design state(s) at scaled times ``tau`` (= n t after periapsis), shape (12, len(tau)), in the plant's frame.

        Closed-form Kepler motion (Hogan & Schaub Sec. IV): separations :math:`a(1 - e\cos E)`, the line at
        the true anomaly f, radial rate :math:`a e \sin E/(1 - e\cos E)` and transverse rate
        :math:`a\sqrt{1 - e^2}/(1 - e\cos E)` in units of n.
        """
        tau = np.atleast_1d(np.asarray(tau, dtype=float))
        e = self.shape.eccentricity
        a = 0.5 * (self.shape.separations[0] + self.shape.periapsis[0]) / self.length
        big_e, f = self._anomalies(tau)
        rad = a * (1 - e * np.cos(big_e))
        rdot = a * e * np.sin(big_e) / (1 - e * np.cos(big_e))
        rfdot = a * math.sqrt(1 - e * e) / (1 - e * np.cos(big_e))
        angle = f - self.spin * tau
        c, s_ = np.cos(angle), np.sin(angle)
        out = np.zeros((12, tau.size))
        # velocity in the frame: the inertial one minus spin z x r
        vx = rdot * c - (rfdot - self.spin * rad) * s_
        vy = rdot * s_ + (rfdot - self.spin * rad) * c
        for off, scale in ((0, 1.0), (3, self.shape.chi)):
            out[off] = scale * rad * c
            out[off + 1] = scale * rad * s_
            out[6 + off] = scale * vx
            out[7 + off] = scale * vy
        return out

    def design_coordinates(self, tau):
        """Shape coordinates of the design orbit at scaled times ``tau``, shape (12, n)."""
        return np.array(self.coordinates(self.design_state(tau)))
