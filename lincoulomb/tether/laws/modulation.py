r"""The separation modulation that drains the out-of-plane libration: the law (its physics and averaged
prediction: `lincoulomb.tether.libration`).

From the measured theta and theta' (tau = Omega t) the law forms the amplitude A^2 = theta^2 + theta'^2/4
and the phase signals s = theta theta'/A^2, c = (theta'^2/4 - theta^2)/A^2, and modulates the separation
reference x_ref = eps(A) s, x_ref' = 4 eps c, x_ref'' = -16 eps s with the gain schedule eps(A), through
the law's own gains and a feedforward: the command gains K z_ref + (x_ref'' - 9 x_ref)/3.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from ...core.errors import ParameterError
from ...core.validate import finite

__all__ = ["RAMPS", "LibrationLaw", "LibrationCommand", "amplitude_estimate", "schedule", "reference",
           "modulation_command"]

#: The shapes of the ramp of `schedule` between ``off`` and ``on``.
RAMPS = ("linear", "smoothstep")
#: Added to A^2 in the normalized signals s and c: keeps them finite (zero) at theta = theta' = 0.
_FLOOR = 1e-30


@dataclass(frozen=True)
class LibrationLaw:
    """The separation modulation's gain schedule (immutable).

    Parameters
    ----------
    amplitude : float
        Peak of the reference x_ref = dL_ref/L_ref at full gain (>= 0; negative pumps, for tests only
        through ``pump=True``). 0 switches the modulation off.
    on : float
        Libration amplitude [rad] above which the gain is full.
    off : float
        Libration amplitude [rad] below which the modulation is exactly zero (0 <= off <= on).
    ramp : {"linear", "smoothstep"}
        The shape of the gain between ``off`` and ``on``.
    enabled : bool
        False: the law alone (the command gets no term at all).
    pump : bool
        Reverse the sign of the modulation (it then feeds the libration): for checking the sign.
    """

    amplitude: float = 0.008
    on: float = 0.025
    off: float = 0.02
    ramp: str = "linear"
    enabled: bool = True
    pump: bool = False

    def __post_init__(self):
        for name in ("amplitude", "on", "off"):
            value = finite(name, getattr(self, name))
            if value < 0:
                raise ParameterError(name, f"must not be negative, got {value!r}")
            object.__setattr__(self, name, value)
        if self.amplitude > 0.2:
            raise ParameterError("amplitude", f"must be at most 0.2 (a fifth of L_ref), got {self.amplitude!r}")
        if self.off > self.on:
            raise ParameterError("off", f"must not exceed on ({self.on!r}), got {self.off!r}")
        if self.ramp not in RAMPS:
            raise ParameterError("ramp", f"must be one of {RAMPS}, got {self.ramp!r}")
        for name in ("enabled", "pump"):
            if not isinstance(getattr(self, name), bool):
                raise ParameterError(name, f"must be true or false, got {getattr(self, name)!r}")

    @property
    def active(self) -> bool:
        """Whether the law adds anything to the command."""
        return self.enabled and self.amplitude > 0

    @property
    def sign(self) -> float:
        """+1 damps, -1 pumps."""
        return -1.0 if self.pump else 1.0


def _symbolic(value):
    return isinstance(value, (ca.SX, ca.MX, ca.DM))


def _clip01(u):
    if _symbolic(u):
        return ca.fmin(ca.fmax(u, 0.0), 1.0)
    return np.clip(u, 0.0, 1.0)


def amplitude_estimate(theta, theta_rate):
    """The libration amplitude A = sqrt(theta^2 + theta'^2/4) (theta' = d theta/d tau); exact on A cos(2 tau + phi).

    Numbers, arrays or CasADi expressions.
    """
    return (theta**2 + theta_rate**2 / 4.0) ** 0.5


def schedule(amplitude, law):
    """The gain eps(A): ``law.amplitude`` above ``law.on``, 0 below ``law.off``, the law's ramp between.

    Numbers, arrays or CasADi expressions of the libration amplitude A [rad]. Signed by ``law.sign``.
    """
    gain = law.sign * law.amplitude
    if law.on == law.off:                             # a step
        u = ca.if_else(amplitude > law.off, 1.0, 0.0) if _symbolic(amplitude) else np.where(amplitude > law.off, 1.0, 0.0)
    else:
        u = _clip01((amplitude - law.off) / (law.on - law.off))
    if law.ramp == "smoothstep":
        u = u * u * (3.0 - 2.0 * u)
    return gain * u


def reference(hill, law):
    """(x_ref, x_ref', x_ref'') of the modulation from the Hill coordinates (L/L_ref, psi, theta, L', psi', theta').

    x_ref = eps(A) s, x_ref' = 4 eps c, x_ref'' = -16 eps s with s = theta theta'/A^2 and
    c = (theta'^2/4 - theta^2)/A^2 (the module docstring). Zero at theta = theta' = 0.
    """
    theta, rate = hill[2], hill[5]
    a2 = theta**2 + rate**2 / 4.0
    eps = schedule(a2**0.5, law)
    s = theta * rate / (a2 + _FLOOR)
    c = (rate**2 / 4.0 - theta**2) / (a2 + _FLOOR)
    return eps * s, 4.0 * eps * c, -16.0 * eps * s


def modulation_command(gain, hill, law):
    """The term the modulation adds to Q_c/|Q_ref|: K z_ref + (x_ref'' - 9 x_ref)/3, z_ref = (0, 0, x_ref, x_ref').

    ``gain`` is the law's K (4 values on psi, psi', x, x'); numbers or CasADi expressions of ``hill``.
    """
    x_ref, rate, accel = reference(hill, law)
    return float(gain[2]) * x_ref + float(gain[3]) * rate + (accel - 9.0 * x_ref) / 3.0


@dataclass(frozen=True)
class LibrationCommand:
    """`modulation_command` of a law and a gain as a hashable callable of the Hill coordinates.

    What `lincoulomb.tether.nonlinear.simulate.nonlinear_response` takes as ``extra``.
    """

    law: LibrationLaw
    gain: tuple

    def __call__(self, hill):
        return modulation_command(self.gain, hill, self.law)
