"""Charge feedback laws for the two-craft tether.

Every law exposes ``gain_nd``: the state-feedback gain K over the in-plane
canonical states (psi, psi', x = dL/L_ref, x'), with u = dQ/|Q_ref| = -K z.
"""

from typing import TYPE_CHECKING

from ...core.lazy import lazy_exports

if TYPE_CHECKING:     # the names as type checkers see them; at run time each loads on first use
    from .lqr import LQRLaw, best_pd_gains, lq_cost
    from .pd import PDLaw

__all__ = [
    "PDLaw",
    "LQRLaw",
    "best_pd_gains",
    "lq_cost",
]

lazy_exports(__name__, globals(), {
    "PDLaw": "pd",
    "LQRLaw": "lqr",
    "best_pd_gains": "lqr",
    "lq_cost": "lqr",
})
