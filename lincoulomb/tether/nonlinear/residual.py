r"""Why the nonlinear separation does not settle: the out-of-plane libration.

Natarajan & Schaub (2006, Sec. V) attribute the steady oscillation of the
nonlinear dL to Q_ref being only the linearized equilibrium. The exact
equilibrium (`lincoulomb.nonlinear.equilibrium`) differs from Q_ref by a few
parts in 1e13 for Table 1, far too little; the residual comes instead from the
pitch angle theta, which no charge can damp (Eq. 41a) and which drives the
in-plane motion at second order.

From the Lagrangian of the relative motion in the Hill frame (the same
dynamics as Eq. 2, written in L, psi, theta), with theta = theta_0 cos 2tau:

.. math::

    x'' &= \dots + \theta'^2 - 4\theta^2 = \dots - 4\theta_0^2 \cos 4\tau \\
    \psi'' &= \dots + 2\theta\theta' = \dots - 2\theta_0^2 \sin 4\tau

so the closed loop is forced at 4 Omega with amplitude proportional to
theta_0^2, whatever the reference charge. `libration_residual` gives its steady
response from the closed-loop linear model.
"""

from dataclasses import dataclass

import numpy as np

from ..linear import IN_PLANE, closed_loop_matrix

__all__ = ["LibrationResidual", "libration_residual", "theta_amplitude"]


@dataclass(frozen=True)
class LibrationResidual:
    """Steady in-plane response to the second-order forcing of the theta libration.

    Attributes
    ----------
    theta_amplitude : float
        Amplitude theta_0 of the pitch libration [rad].
    x_amplitude, psi_amplitude : float
        Amplitudes of x = dL/L_ref and psi at 4 Omega.
    """

    theta_amplitude: float
    x_amplitude: float
    psi_amplitude: float

    def dL_peak_to_peak(self, separation):
        """Predicted peak-to-peak of dL [m] for a reference separation [m]."""
        return 2.0 * self.x_amplitude * separation


def theta_amplitude(initial, orbit_rate):
    """Amplitude of the linear libration theta'' = -4 theta from theta(0) and theta_dot(0)."""
    return float(np.hypot(initial.theta, initial.theta_dot / (2.0 * orbit_rate)))


def libration_residual(law, amplitude):
    """Steady response of the closed loop to the theta forcing of the module docstring.

    Parameters
    ----------
    law : charge law with ``gain_nd``
    amplitude : float
        theta_0 [rad].
    """
    a = closed_loop_matrix(law)[IN_PLANE, IN_PLANE]
    # forcing Re(F e^{4 j tau}): -2 th^2 sin 4tau on psi'', -4 th^2 cos 4tau on x''
    forcing = np.array([0.0, 2j * amplitude**2, 0.0, -4.0 * amplitude**2])
    z = np.linalg.solve(4j * np.eye(4) - a, forcing)
    return LibrationResidual(theta_amplitude=float(amplitude), x_amplitude=float(abs(z[2])),
                             psi_amplitude=float(abs(z[0])))
