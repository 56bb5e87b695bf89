"""The charge command of every two-craft law, evaluated on the exact coordinates of a state.

Natarajan & Schaub's law (Eq. 18, and the LQR in the same form) commands the charge product

.. math:: Q_c/|Q_{ref}| = q_{eq} - K z, \\qquad z = (\\psi, \\psi', x, x'),\\ x = L/L_{ref} - 1

about the equilibrium product ``q_eq`` (`lincoulomb.tether.nonlinear.equilibrium`), with z read
off the exact Hill coordinates (L/L_ref, psi, theta and their tau-rates) of the state, plus a
measurement error where a study adds one. The nonlinear simulations, the loop with actuators
and the robustness studies all build their command here.
"""

__all__ = ["measured_state", "charge_command"]


def measured_state(hill, noise=None):
    """z = (psi, psi', x, x') from the Hill coordinates (L/L_ref, psi, theta, L', psi', theta') (+ ``noise``)."""
    z = (hill[1], hill[4], hill[0] - 1.0, hill[3])
    if noise is not None:
        z = tuple(zk + noise[i] for i, zk in enumerate(z))
    return z


def charge_command(gain, q_eq, hill, noise=None):
    """Q_c/|Q_ref| = q_eq - K z (Eq. 18) as an expression of the Hill coordinates ``hill`` (CasADi or numbers).

    Only the measured states whose gain is not zero enter: the PD law never builds the ψ terms into
    the right-hand side.
    """
    z = measured_state(hill, noise)
    return q_eq - sum((float(k) * zk for k, zk in zip(gain, z) if k != 0.0), 0.0 * hill[0])
