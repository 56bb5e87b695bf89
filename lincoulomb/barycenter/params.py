"""Validated parameters of the barycenter studies: the design, the Table 2 study and the charged formation.

Pure data with checks, no numerics beyond NumPy: the design-file layer
(`lincoulomb.barycenter.designfile`) builds these, the studies
(`table2`, `momentum`) consume them.
"""

import math
from dataclasses import dataclass

import numpy as np

from ..core.constants import COULOMB_CONSTANT, MU_EARTH
from ..core.errors import ParameterError

__all__ = ["SIZING_RULES", "check_masses", "DeviationStudy", "ChargedFormation", "BarycenterDesign"]

#: How an element difference is sized from a separation (module docstring).
SIZING_RULES = ("paper", "max-separation")

def check_masses(masses, count=None, field="masses"):
    """Masses as a float array; `ParameterError` unless there are at least two, all positive and finite."""
    m = np.asarray(masses, dtype=float)
    if m.ndim != 1 or m.size < 2:
        raise ParameterError(field, f"need at least two craft, got {m.size}")
    if count is not None and m.size != count:
        raise ParameterError(field, f"must have one value per craft ({count}), got {m.size}")
    if not np.all(np.isfinite(m)) or np.any(m <= 0):
        raise ParameterError(field, "masses must be positive and finite")
    return m



@dataclass(frozen=True)
class DeviationStudy:
    """Settings of the Table 2 study.

    Parameters
    ----------
    max_separation : float
        Largest craft-to-barycenter separation D [m] (1000 in the paper).
    steps : int
        Equal steps of the sweep (10 in the paper).
    sizing : {"paper", "max-separation"}
        How a difference is sized from D (module docstring).
    eval_M : float or None
        Mean anomaly [rad] of the OEB where the deviation is evaluated; None for the chief's.
    """

    max_separation: float = 1000.0
    steps: int = 10
    sizing: str = "paper"
    eval_M: float | None = None

    def __post_init__(self):
        if not np.isfinite(self.max_separation) or self.max_separation <= 0:
            raise ParameterError("max_separation", f"must be positive, got {self.max_separation!r}")
        if int(self.steps) != self.steps or self.steps < 1:
            raise ParameterError("steps", f"must be a positive integer, got {self.steps!r}")
        if self.sizing not in SIZING_RULES:
            raise ParameterError("sizing", f"must be one of {', '.join(SIZING_RULES)}, got {self.sizing!r}")
        if self.eval_M is not None and not np.isfinite(self.eval_M):
            raise ParameterError("eval_M", "must be finite")


def _vectors(field_name, values, count):
    v = np.asarray(values, dtype=float)
    if v.shape != (count, 3):
        raise ParameterError(field_name, f"must be {count} vectors of 3 components, got shape {v.shape}")
    if not np.all(np.isfinite(v)):
        raise ParameterError(field_name, "must be finite")
    return tuple(tuple(float(c) for c in row) for row in v)


@dataclass(frozen=True)
class ChargedFormation:
    """An N-craft charged formation about a barycenter orbit, and how long to fly it.

    Parameters
    ----------
    masses : sequence of float
        [kg], at least two.
    positions : sequence of (x, y, z)
        Initial positions relative to the barycenter in its Hill frame (x radial, y along-track,
        z orbit normal) [m]; the mass-weighted mean is removed.
    charge_amplitudes : sequence of float
        Q_i [C] of q_i(t) = Q_i cos(2 pi t / P_i + phi_i).
    charge_periods : sequence of float
        P_i [s].
    charge_phases : sequence of float, optional
        phi_i [rad] (0).
    velocities : sequence of (x', y', z'), optional
        Hill-frame relative velocities [m/s]; None for the Clohessy-Wiltshire no-drift velocity
        y' = -2 n x. The mass-weighted mean is removed.
    orbits : float
        Duration in orbits of the barycenter (2 pi / n).
    samples : int
        Output times, equally spaced from 0.
    j2 : bool
        Include the Earth's J2 in gravity.
    debye_length : float or None
        Debye length [m] of the shielded Coulomb force; None for vacuum.
    scales : sequence of float
        Separation scale factors of `oeb_scaling`.
    coulomb_constant : float
        k_c [N m^2/C^2].
    """

    masses: tuple
    positions: tuple
    charge_amplitudes: tuple
    charge_periods: tuple
    charge_phases: tuple | None = None
    velocities: tuple | None = None
    orbits: float = 1.0
    samples: int = 201
    j2: bool = False
    debye_length: float | None = None
    scales: tuple = (0.5, 1.0, 2.0, 4.0)
    coulomb_constant: float = COULOMB_CONSTANT

    def __post_init__(self):
        m = check_masses(self.masses, field="masses")
        n = m.size
        object.__setattr__(self, "masses", tuple(float(x) for x in m))
        object.__setattr__(self, "positions", _vectors("positions", self.positions, n))
        if self.velocities is not None:
            object.__setattr__(self, "velocities", _vectors("velocities", self.velocities, n))
        for name in ("charge_amplitudes", "charge_periods", "charge_phases"):
            value = getattr(self, name)
            if value is None:
                value = (0.0,) * n
            value = np.asarray(value, dtype=float)
            if value.shape != (n,) or not np.all(np.isfinite(value)):
                raise ParameterError(name, f"must be {n} finite values, got {getattr(self, name)!r}")
            object.__setattr__(self, name, tuple(float(x) for x in value))
        if any(p <= 0 for p in self.charge_periods):
            raise ParameterError("charge_periods", "must be positive")
        pos = np.array(self.positions)
        gaps = np.linalg.norm(pos[:, None, :] - pos[None, :, :], axis=-1)[np.triu_indices(n, 1)]
        if np.any(gaps <= 0):
            raise ParameterError("positions", "two craft start at the same place")
        if not np.isfinite(self.orbits) or self.orbits <= 0:
            raise ParameterError("orbits", f"must be positive, got {self.orbits!r}")
        if int(self.samples) != self.samples or self.samples < 2:
            raise ParameterError("samples", f"must be an integer of at least 2, got {self.samples!r}")
        if self.debye_length is not None and not self.debye_length > 0:
            raise ParameterError("debye_length", f"must be positive, got {self.debye_length!r}")
        scales = np.asarray(self.scales, dtype=float)
        if (scales.ndim != 1 or np.unique(scales).size < 2 or np.any(scales <= 0)
                or not np.all(np.isfinite(scales))):
            raise ParameterError("scales", "need at least two distinct positive, finite scale factors")
        object.__setattr__(self, "scales", tuple(float(s) for s in scales))
        if not self.coulomb_constant > 0:
            raise ParameterError("coulomb_constant", "must be positive")

    @property
    def size(self):
        return len(self.masses)


@dataclass(frozen=True)
class BarycenterDesign:
    """A validated barycenter design.

    Attributes
    ----------
    name : str
    chief : tuple
        OEB (chief) elements (a [m], e, i, raan, argp, M [rad]).
    masses : tuple
        Craft masses of the deviation study [kg].
    study : DeviationStudy
    momentum : ChargedFormation or None
    mu : float
        Gravitational parameter [m^3/s^2].
    """

    name: str
    chief: tuple
    masses: tuple
    study: DeviationStudy
    momentum: ChargedFormation | None = None
    mu: float = MU_EARTH

    @property
    def chief_elements(self):
        return np.array(self.chief, dtype=float)

    def chief_dict(self):
        a, e, i, raan, argp, M = self.chief
        return {"a_m": a, "e": e, "i_deg": math.degrees(i), "raan_deg": math.degrees(raan),
                "argp_deg": math.degrees(argp), "M_deg": math.degrees(M)}
