"""A reconfiguration manoeuvre of the two-craft tether: the ``[manoeuvre]`` keys (flown by
`lincoulomb.tether.reconfigure`)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

from ..core.errors import ParameterError
from ..core.validate import finite

if TYPE_CHECKING:
    from .formation import TwoCraftFormation

__all__ = ["Manoeuvre", "REFERENCES", "SEPARATION_FACTOR"]

#: The reference blends.
REFERENCES = ("minimum-jerk", "cosine")
#: The target separation must lie within this factor of L_ref (either way).
SEPARATION_FACTOR = 3.0


@dataclass(frozen=True)
class Manoeuvre:
    """A reconfiguration from L_ref to ``target_separation_m`` (module notes for the keys and defaults)."""

    target_separation_m: float
    duration_orbits: float
    control_period_s: float = 600.0
    horizon_orbits: float = 0.5
    settle_orbits: float = 0.5
    reference: str = "minimum-jerk"
    max_abs_charge_uC: float | None = None
    weight_separation: float = 1.0
    weight_separation_rate: float = 1.0
    weight_angle: float = 1.0
    weight_angle_rate: float = 1.0
    weight_charge: float = 0.1
    weight_terminal: float = 1.0

    def __post_init__(self):
        for name in ("target_separation_m", "duration_orbits", "control_period_s", "horizon_orbits"):
            value = finite(name, getattr(self, name))
            if value <= 0:
                raise ParameterError(name, f"must be positive, got {value!r}")
            object.__setattr__(self, name, value)
        settle = finite("settle_orbits", self.settle_orbits)
        if settle < 0:
            raise ParameterError("settle_orbits", f"must not be negative, got {settle!r}")
        object.__setattr__(self, "settle_orbits", settle)
        if self.reference not in REFERENCES:
            raise ParameterError("reference", f"must be one of {REFERENCES}, got {self.reference!r}")
        if self.max_abs_charge_uC is not None:
            value = finite("max_abs_charge_uC", self.max_abs_charge_uC)
            if value <= 0:
                raise ParameterError("max_abs_charge_uC", f"must be positive, got {value!r}")
            object.__setattr__(self, "max_abs_charge_uC", value)
        for name in ("weight_separation", "weight_separation_rate", "weight_angle", "weight_angle_rate",
                     "weight_charge", "weight_terminal"):
            value = finite(name, getattr(self, name))
            if value < 0:
                raise ParameterError(name, f"must not be negative, got {value!r}")
            object.__setattr__(self, name, value)
        if self.weight_charge == 0:
            raise ParameterError("weight_charge", "must be positive (the NLP needs a charge penalty)")

    def check(self, formation: TwoCraftFormation) -> None:
        """Raise ParameterError (naming the key) if the manoeuvre does not suit the formation (the charge
        bound is checked with the design: `lincoulomb.tether.reconfigure.check_manoeuvre`)."""
        l_ref = formation.separation
        ratio = self.target_separation_m / l_ref
        if not 1.0 / SEPARATION_FACTOR <= ratio <= SEPARATION_FACTOR:
            raise ParameterError("target_separation_m", f"must lie within a factor {SEPARATION_FACTOR:g} of the "
                                 f"design's separation {l_ref:g} m, got {self.target_separation_m:g} m")
        period = formation.orbit_period
        if self.control_period_s * 4 > self.duration_orbits * period:
            raise ParameterError("control_period_s", f"must fit at least 4 times in the manoeuvre's "
                                 f"{self.duration_orbits * period:.6g} s, got {self.control_period_s:g} s")
        if self.horizon_orbits * period < self.control_period_s:
            raise ParameterError("horizon_orbits", "must hold at least one control period")
