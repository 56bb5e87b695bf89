"""Barycenter design files (``[chief]`` table): TOML dict in, `BarycenterDesign` out.

`lincoulomb.designfile.load_design` dispatches here when a design has a ``[chief]`` table::

    name = "schaub-kim-table1"
    [chief]                      # the OEB / chief orbit (Table 1)
    a_m = 6739.6e3
    e = 9.0e-4
    i_deg = 51.7
    raan_deg = 14.6
    argp_deg = -33.0
    M_deg = -19.0
    mu_m3_s2 = 3.986004418e14    # optional
    [craft]
    masses_kg = [1.0, 1.0]       # at least two; only the ratios matter
    [study]                      # optional: Table 2 / Figs. 1-2 settings
    max_separation_m = 1000.0
    steps = 10
    sizing = "paper"             # or "max-separation"
    eval_M_deg = -19.0           # optional: where the deviation is taken (default M_deg)
    [momentum]                   # optional: charged N-craft integration
    masses_kg = [50.0, 75.0, 100.0]
    positions_m = [[20, 0, 5], [-10, 25, -5], [0, -20, 10]]   # Hill frame of the CB
    velocities_m_s = [...]       # optional (Clohessy-Wiltshire no-drift)
    charges_C = [2e-6, -1.5e-6, 1.8e-6]
    charge_periods_s = [1800, 2700, 3600]
    charge_phases_deg = [0, 30, 60]     # optional
    orbits = 1.0                 # optional
    samples = 201                # optional
    j2 = true                    # optional (false)
    debye_length_m = 100.0       # optional (vacuum)
    scales = [0.5, 1, 2, 4]      # optional
    coulomb_constant = 8.99e9    # optional
"""

import math
from dataclasses import dataclass

import numpy as np

from ..constants import COULOMB_CONSTANT, MU_EARTH
from ..designfile import Table, context
from .momentum import ChargedFormation
from .table2 import SIZING_RULES, DeviationStudy

__all__ = ["BarycenterDesign", "barycenter_from_dict"]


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


def _chief(t):
    a = t.number("a_m", required=True, positive=True)
    e = t.number("e", required=True, nonnegative=True)
    if e >= 1:
        raise t.error("e", f"must be below 1 (elliptic orbits only), got {e!r}")
    inc = t.number("i_deg", required=True)
    if not 0 <= inc <= 180:
        raise t.error("i_deg", f"must be in [0, 180], got {inc!r}")
    angles = [t.number(k, required=True) for k in ("raan_deg", "argp_deg", "M_deg")]
    mu = t.number("mu_m3_s2", default=MU_EARTH, positive=True)
    t.finish()
    return (a, e, math.radians(inc), *(math.radians(x) for x in angles)), mu


def _study(t):
    if t is None:
        return DeviationStudy()
    eval_M = t.number("eval_M_deg")
    with context(t.prefix):
        study = DeviationStudy(
            max_separation=t.number("max_separation_m", default=1000.0, positive=True),
            steps=t.integer("steps", default=10, minimum=1),
            sizing=t.string("sizing", default="paper", choices=SIZING_RULES),
            eval_M=None if eval_M is None else math.radians(eval_M))
    t.finish()
    return study


def _vectors(t, name, count, required=False):
    value = t.raw(name, required)
    if value is None:
        return None
    if (not isinstance(value, list) or len(value) != count
            or any(not isinstance(row, list) or len(row) != 3 for row in value)):
        raise t.error(name, f"must be a list of {count} [x, y, z] vectors (one per craft)")
    for row in value:
        for c in row:
            if isinstance(c, bool) or not isinstance(c, (int, float)) or not math.isfinite(c):
                raise t.error(name, f"components must be finite numbers, got {c!r}")
    return tuple(tuple(float(c) for c in row) for row in value)


def _boolean(t, name, default):
    value = t.raw(name, default=default)
    if not isinstance(value, bool):
        raise t.error(name, f"must be true or false, got {value!r}")
    return value


def _momentum(t):
    if t is None:
        return None
    masses = t.numbers("masses_kg", required=True, min_count=2, positive=True)
    n = len(masses)
    positions = _vectors(t, "positions_m", n, required=True)
    velocities = _vectors(t, "velocities_m_s", n)
    charges = t.numbers("charges_C", required=True, count=n)
    periods = t.numbers("charge_periods_s", required=True, count=n, positive=True)
    phases = t.numbers("charge_phases_deg", count=n)
    scales = t.numbers("scales", min_count=2, positive=True)
    with context(t.prefix):
        formation = ChargedFormation(
            masses=tuple(masses), positions=positions, velocities=velocities, charge_amplitudes=tuple(charges),
            charge_periods=tuple(periods),
            charge_phases=None if phases is None else tuple(math.radians(p) for p in phases),
            orbits=t.number("orbits", default=1.0, positive=True),
            samples=t.integer("samples", default=201, minimum=2),
            j2=_boolean(t, "j2", False),
            debye_length=t.number("debye_length_m", positive=True),
            scales=(0.5, 1.0, 2.0, 4.0) if scales is None else tuple(scales),
            coulomb_constant=t.number("coulomb_constant", default=COULOMB_CONSTANT, positive=True))
    t.finish()
    return formation


def barycenter_from_dict(data, path=None):
    """Validate a parsed barycenter design (a dict with a ``[chief]`` table) into a `BarycenterDesign`.

    Raises
    ------
    lincoulomb.errors.DesignFileError
        Naming the offending key (``chief.e: must be below 1 ...``).
    """
    top = Table(data)
    name = top.design_name()
    chief, mu = _chief(top.table("chief", required=True))
    craft = top.table("craft", required=True)
    masses = craft.numbers("masses_kg", required=True, min_count=2, positive=True)
    craft.finish()
    study = _study(top.table("study"))
    momentum = _momentum(top.table("momentum"))
    top.finish()
    return BarycenterDesign(name=name, chief=chief, masses=tuple(masses), study=study, momentum=momentum, mu=mu)
