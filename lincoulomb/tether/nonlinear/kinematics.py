r"""Exact kinematics between (L, psi, theta) and inertial states.

Natarajan & Schaub (2006), Eqs. (8)-(11) without small-angle approximations: the
unit vector from craft 2 to craft 1 has Hill-frame components (first row of [BO], Eq. 9)

.. math:: \hat b_1 = (\cos\theta\cos\psi,\ \cos\theta\sin\psi,\ -\sin\theta)

so rho = r_1 - r_2 = L b_1, and its inertial rate adds the rotation of the Hill
frame: :math:`\dot{\boldsymbol\rho}_N = \dot L\,\hat b_1 + L(\dot\psi\,\partial_\psi \hat b_1
+ \dot\theta\,\partial_\theta \hat b_1) + \omega\,\hat o_h\times\boldsymbol\rho`.
The inverse map is `lincoulomb.nonlinear.equations.TetherModel.hill`.
"""

import numpy as np

__all__ = ["initial_state"]


def initial_state(formation, initial, equilibrium):
    """Canonical nonlinear state (R, R', rho, rho') for a departure from a nadir equilibrium.

    Parameters
    ----------
    formation : TwoCraftFormation
        Sets the canonical units (r_c, L_ref, Omega).
    initial : lincoulomb.design.InitialState
        dL, psi, theta and their rates, relative to the Hill frame.
    equilibrium : NadirEquilibrium
        The centre of mass starts on its circular orbit (radius ``orbit_radius``,
        rate ``formation_rate``) at the x axis, moving along y.
    """
    w_ref, r_ref, l_ref = formation.orbit_rate, formation.orbit_radius, formation.separation
    rate = equilibrium.formation_rate
    big_r = np.array([equilibrium.orbit_radius / r_ref, 0.0, 0.0])
    big_v = np.array([0.0, equilibrium.orbit_radius * rate / (r_ref * w_ref), 0.0])
    psi, theta = initial.psi, initial.theta
    length = l_ref + initial.dL
    b1 = np.array([np.cos(theta) * np.cos(psi), np.cos(theta) * np.sin(psi), -np.sin(theta)])
    d_psi = np.array([-np.cos(theta) * np.sin(psi), np.cos(theta) * np.cos(psi), 0.0])
    d_theta = np.array([-np.sin(theta) * np.cos(psi), -np.sin(theta) * np.sin(psi), -np.cos(theta)])
    rho = length * b1
    rho_dot_hill = initial.dL_dot * b1 + length * (initial.psi_dot * d_psi + initial.theta_dot * d_theta)
    rho_dot = rho_dot_hill + np.cross([0.0, 0.0, rate], rho)
    return np.concatenate([big_r, big_v, rho / l_ref, rho_dot / (l_ref * w_ref)])
