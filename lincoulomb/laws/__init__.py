"""Charge feedback laws for the two-craft tether.

Every law exposes ``gain_nd``: the state-feedback gain K over the in-plane
canonical states (psi, psi', x = dL/L_ref, x'), with u = dQ/|Q_ref| = -K z.
"""

from .lqr import LQRLaw, best_pd_gains, lq_cost
from .pd import PDLaw

__all__ = ["PDLaw", "LQRLaw", "best_pd_gains", "lq_cost"]
