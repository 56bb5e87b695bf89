r"""Point-mass gravity differences free of cancellation, shared by the tethers' nonlinear models.

Two craft a few metres apart at GEO sit 4.2e7 m from the Earth, so the difference
of their gravity accelerations, formed naively, loses six digits to round-off.
With :math:`r_2^2 - r_1^2 = -\boldsymbol\rho\cdot(\mathbf r_1 + \mathbf r_2)` for
:math:`\mathbf r_1 - \mathbf r_2 = \boldsymbol\rho`,

.. math::

    g(\mathbf r_1) - g(\mathbf r_2) = -\mu\left[\frac{\boldsymbol\rho}{r_1^3}
      - \mathbf r_2\,\frac{\boldsymbol\rho\cdot(\mathbf r_1+\mathbf r_2)\,(r_1^2 + r_1 r_2 + r_2^2)}
      {(r_1 + r_2)\,r_1^3 r_2^3}\right]

and no small difference of large numbers is ever formed. Used by the two-craft
tether (`lincoulomb.tether.nonlinear.equations`, Natarajan & Schaub 2006, Eq. 48) and
the three-craft tether (`lincoulomb.trio.nonlinear`).
"""

__all__ = ["differential_gravity"]


def _norm(v):
    import casadi as ca

    return ca.sqrt(ca.dot(v, v))


def differential_gravity(r1, r2, rho_scaled, mu):
    """(g(r1) - g(r2)) / eps where r1 - r2 = eps * rho_scaled, free of cancellation (CasADi expressions).

    The small separation enters only through ``rho_scaled``; ``mu`` in the units of ``r1`` and ``r2``.
    """
    import casadi as ca

    n1, n2 = _norm(r1), _norm(r2)
    s = r1 + r2
    # (|r2|^3 - |r1|^3) / eps = -(rho.s)(n1^2 + n1 n2 + n2^2)/(n1 + n2)
    cube_diff = -ca.dot(rho_scaled, s) * (n1**2 + n1 * n2 + n2**2) / (n1 + n2)
    return -mu * (rho_scaled / n1**3 + r2 * cube_diff / (n1**3 * n2**3))
