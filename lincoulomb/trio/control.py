r"""The charge law of the three-craft tether: Bryson LQR on the in-plane model, flown sampled.

The out-of-plane block (rigid tilt :math:`\theta` and out-of-plane bend) is not
controllable at first order (every Coulomb force lies along the line), as
Natarajan & Schaub found for the two-craft :math:`\theta`; the in-plane block is
controllable as a whole (the gravity-gradient torque breaks the rotational
symmetry, so unlike a spinning shape in deep space no in-plane direction is
lost). `lqr_law` designs python-control ``lqr`` on the in-plane model with
Bryson's weights, :math:`J = \int z^TQz + \delta p^TR\,\delta p\,d\tau`, and flies
``dlqr`` on its exact zero-order-hold discretization (``c2d``) at the control period.
"""

import math
from dataclasses import dataclass

import numpy as np

from ..core.errors import ParameterError
from ..core.fmt import brief

__all__ = ["TrioLaw", "bryson_weights", "lqr_law", "check_charge_bound"]


def bryson_weights(tether, charges, product_scale, separation_error, along_track_error, charge_margin):
    """Bryson's-rule weights on the in-plane state (s_x, s_y, u_x, u_y and rates) and the three products.

    1/(dr/r12)^2 on s_x, u_x (separation errors), 1/(dy/r12)^2 on s_y, u_y (rotation and in-plane bend of
    the line), 0 on the rates; each product may change by margin max|q| (|q_i| + |q_j|).
    """
    dr = separation_error / tether.length
    dy = along_track_error / tether.length
    q = np.diag([1 / dr**2, 1 / dy**2, 1 / dr**2, 1 / dy**2, 0.0, 0.0, 0.0, 0.0])
    c = np.abs(np.asarray(charges))
    dq = charge_margin * c.max()
    dp = np.array([dq * (c[i] + c[j]) for i, j in ((0, 1), (0, 2), (1, 2))]) / product_scale
    return q, np.diag(1 / dp**2)


def check_charge_bound(equilibrium, q_max):
    """Raise `ParameterError` (``q_max``) when the bound is below the least largest equilibrium charge of the
    one-parameter family: no member of Q^ + gamma N fits, whatever the feedback."""
    need = equilibrium.max_abs_charge
    if q_max < need:
        raise ParameterError("q_max", f"the tether cannot be held with |q| ≤ {q_max * 1e6:.6g} μC: the least "
                                      f"largest equilibrium charge is {need * 1e6:.6g} μC; raise the bound by "
                                      f"{(need - q_max) * 1e6:.6g} μC ({100 * (need - q_max) / q_max:.3g} %)")


@dataclass(frozen=True)
class TrioLaw:
    """The sampled LQR law: dp = -K_d (y_in - y*_in), y the exact Hill-frame relative state.

    Attributes
    ----------
    gain : ndarray (3, 8)
        Discrete gain (product input units over the in-plane state in r12 and 1/Omega).
    continuous_gain : ndarray (3, 8)
        The continuous LQR gain.
    poles : ndarray
        Continuous closed-loop poles [Omega].
    discrete_eigenvalues : ndarray
        Eigenvalues of the sampled closed loop per step.
    continuous_sampled_radius : float
        Spectral radius per step of the continuous gain flown with the zero-order hold.
    steps : int
        Control steps per orbit.
    q_max : float
        Charge bound [C].
    """

    gain: np.ndarray
    continuous_gain: np.ndarray
    poles: np.ndarray
    discrete_eigenvalues: np.ndarray
    continuous_sampled_radius: float
    steps: int
    q_max: float

    @property
    def dt(self):
        """Control period in units of 1/Omega."""
        return 2 * math.pi / self.steps

    @property
    def multipliers(self):
        """Eigenvalues of the sampled closed loop over one orbit (its Floquet multipliers)."""
        return self.discrete_eigenvalues.astype(complex) ** self.steps

    @property
    def max_abs_multiplier(self):
        return float(np.max(np.abs(self.multipliers)))

    def __repr__(self) -> str:
        return brief(self, f"discrete LQR, {self.steps} steps per orbit, |q| ≤ {self.q_max * 1e6:.4g} μC",
                     f"slowest continuous decay {float(-np.max(np.real(self.poles))):.4g} Ω",
                     f"largest |Floquet multiplier| {self.max_abs_multiplier:.4g} per orbit")


def lqr_law(model, weights, steps, q_max):
    """python-control ``lqr`` on the in-plane model and ``dlqr`` on its ``c2d`` (zoh) discretization."""
    import control as ct

    a, b = model.in_plane()
    q, r = weights
    k, _, _ = ct.lqr(a, b, q, r)
    k = np.asarray(k)
    dt = 2 * math.pi / steps
    sysd = ct.c2d(ct.ss(a, b, np.eye(8), np.zeros((8, 3))), dt, "zoh")
    kd = np.asarray(ct.dlqr(sysd.A, sysd.B, q * dt, r * dt)[0])
    radius = float(np.max(np.abs(np.linalg.eigvals(sysd.A - sysd.B @ k))))
    return TrioLaw(kd, k, np.linalg.eigvals(a - b @ k), np.linalg.eigvals(sysd.A - sysd.B @ kd), radius, steps,
                   float(q_max))
