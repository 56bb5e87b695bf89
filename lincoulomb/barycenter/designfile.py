"""Barycenter design files (``[chief]`` table): TOML dict in, `BarycenterDesign` out.

The design registry (`lincoulomb.design`) dispatches here when a design has a ``[chief]`` table::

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

from ..core.constants import COULOMB_CONSTANT, MU_EARTH, R_EARTH
from ..core.designfile import Table, context
from .params import SIZING_RULES, BarycenterDesign, ChargedFormation, DeviationStudy

__all__ = ["TEMPLATE", "BarycenterDesign", "barycenter_from_dict"]


#: Largest deviation-study steps, integration samples, craft and scales.
MAX_STEPS = 1000
MAX_SAMPLES = 100_000
MAX_CRAFT = 50

TOP_KEYS = ("name", "chief", "craft", "study", "momentum")
CHIEF_KEYS = ("a_m", "e", "i_deg", "raan_deg", "argp_deg", "M_deg", "mu_m3_s2")
STUDY_KEYS = ("max_separation_m", "steps", "sizing", "eval_M_deg")
MOMENTUM_KEYS = ("masses_kg", "positions_m", "velocities_m_s", "charges_C", "charge_periods_s", "charge_phases_deg",
                 "orbits", "samples", "j2", "debye_length_m", "scales", "coulomb_constant")
_STUDY = {"max_separation": "max_separation_m", "steps": "steps", "sizing": "sizing", "eval_M": "eval_M_deg"}
_MOMENTUM = {"masses": "masses_kg", "positions": "positions_m", "velocities": "velocities_m_s",
             "charge_amplitudes": "charges_C", "charge_periods": "charge_periods_s",
             "charge_phases": "charge_phases_deg", "orbits": "orbits", "samples": "samples",
             "debye_length": "debye_length_m", "scales": "scales", "coulomb_constant": "coulomb_constant"}
_ANGLE = {"minimum": -1e6, "maximum": 1e6}


def _chief(t):
    a = t.number("a_m", required=True, minimum=1e3, maximum=1e12)
    e = t.number("e", required=True, nonnegative=True)
    if e >= 1:
        raise t.error("e", f"must be below 1 (elliptic orbits only), got {e!r}")
    inc = t.number("i_deg", required=True, minimum=0.0, maximum=180.0)
    angles = [t.number(k, required=True, **_ANGLE) for k in ("raan_deg", "argp_deg", "M_deg")]
    mu = t.number("mu_m3_s2", minimum=1.0, maximum=1e21)
    if mu is None:
        mu = MU_EARTH
        if a * (1.0 - e) < R_EARTH:
            raise t.error("a_m", f"gives a periapsis radius a (1 - e) = {a * (1 - e):.6g} m inside the Earth "
                                 f"(radius {R_EARTH:g} m)")
    return (a, e, math.radians(inc), *(math.radians(x) for x in angles)), mu


def _study(t, chief):
    if t is None:
        return DeviationStudy()
    eval_M = t.number("eval_M_deg", **_ANGLE)
    with context(t, _STUDY):
        return DeviationStudy(
            max_separation=t.number("max_separation_m", default=1000.0, positive=True, maximum=0.01 * chief[0]),
            steps=t.integer("steps", default=10, minimum=1, maximum=MAX_STEPS),
            sizing=t.string("sizing", default="paper", choices=SIZING_RULES),
            eval_M=None if eval_M is None else math.radians(eval_M))


def _vectors(t, name, count, limit, required=False):
    value = t.raw(name, required)
    if value is None:
        return None
    if (not isinstance(value, list) or len(value) != count
            or any(not isinstance(row, list) or len(row) != 3 for row in value)):
        raise t.error(name, f"must be a list of {count} [x, y, z] vectors (one per craft)")
    for row in value:
        for c in row:
            if isinstance(c, bool) or not isinstance(c, (int, float)) or not math.isfinite(c) or abs(c) > limit:
                raise t.error(name, f"components must be finite numbers of magnitude at most {limit:g}, got {c!r}")
    return tuple(tuple(float(c) for c in row) for row in value)


def _momentum(t):
    if t is None:
        return None
    masses = t.numbers("masses_kg", required=True, min_count=2, max_count=MAX_CRAFT, minimum=1e-3, maximum=1e9)
    n = len(masses)
    positions = _vectors(t, "positions_m", n, 1e6, required=True)
    velocities = _vectors(t, "velocities_m_s", n, 1e3)
    charges = t.numbers("charges_C", required=True, count=n, minimum=-1.0, maximum=1.0)
    periods = t.numbers("charge_periods_s", required=True, count=n, minimum=1.0, maximum=1e12)
    phases = t.numbers("charge_phases_deg", count=n, **_ANGLE)
    scales = t.numbers("scales", min_count=2, max_count=20, minimum=1e-3, maximum=1e3)
    with context(t, _MOMENTUM):
        return ChargedFormation(
            masses=tuple(masses), positions=positions, velocities=velocities, charge_amplitudes=tuple(charges),
            charge_periods=tuple(periods),
            charge_phases=None if phases is None else tuple(math.radians(p) for p in phases),
            orbits=t.number("orbits", default=1.0, positive=True, maximum=100.0),
            samples=t.integer("samples", default=201, minimum=2, maximum=MAX_SAMPLES),
            j2=t.boolean("j2", False),
            debye_length=t.number("debye_length_m", minimum=1e-3, maximum=1e30),
            scales=(0.5, 1.0, 2.0, 4.0) if scales is None else tuple(scales),
            coulomb_constant=t.number("coulomb_constant", default=COULOMB_CONSTANT, minimum=1e9, maximum=1e11))


def barycenter_from_dict(data, path=None):
    """Validate a parsed barycenter design (a dict with a ``[chief]`` table) into a `BarycenterDesign`.

    Raises
    ------
    lincoulomb.core.errors.DesignFileError
        Naming the offending key (``chief.e: must be below 1 ...``).
    """
    top = Table(data, "", TOP_KEYS)
    name = top.design_name()
    chief_table = top.table("chief", CHIEF_KEYS, required=True)
    chief, mu = _chief(chief_table)
    craft = top.table("craft", ("masses_kg",), required=True)
    masses = craft.numbers("masses_kg", required=True, min_count=2, max_count=MAX_CRAFT, minimum=1e-3, maximum=1e9)
    study_table = top.table("study", STUDY_KEYS)
    study = _study(study_table, chief)
    from .table2_study import check_study

    with context(chief_table, {"chief.e": "e", "chief.a": "a_m"}, study_table,
                 {"study.max_separation": "max_separation_m"}, top, {"study.max_separation": "study"}):
        check_study(chief, masses, study, mu)
    momentum = _momentum(top.table("momentum", MOMENTUM_KEYS))
    return BarycenterDesign(name=name, chief=chief, masses=tuple(masses), study=study, momentum=momentum, mu=mu)




#: The commented template `lincoulomb init barycenter NAME` writes; as written it is Schaub & Kim's
#: Table 1 chief and passes `lincoulomb barycenter`.
TEMPLATE = '''# An orbit-element barycenter study for lincoulomb (written by `lincoulomb init barycenter`).
# Schaub & Kim (2004): the Cartesian barycenter against the orbit-element barycenter of a formation.
# SI units (angles in degrees), the unit in each key. Optional keys are commented out at their defaults.
# Run it with `lincoulomb barycenter {file} --out out/{name}`; report: `lincoulomb report {file}`.
name = "{name}"                  # names the output folders

[chief]                          # the orbit-element barycenter (the chief orbit)
a_m = 6739.6e3                   # semi-major axis [m]
e = 9.0e-4                       # eccentricity, 0 <= e < 1
i_deg = 51.7                     # inclination [deg]
raan_deg = 14.6                  # right ascension of the ascending node [deg]
argp_deg = -33.0                 # argument of periapsis [deg]
M_deg = -19.0                    # mean anomaly at the epoch [deg]
# mu_m3_s2 = 3.986004418e14      # gravitational parameter [m^3/s^2] (Earth's)

[craft]
masses_kg = [1.0, 1.0]           # craft masses [kg] of the deviation study (only their ratios matter)

# [study]
# max_separation_m = 1000.0      # largest craft-to-barycenter separation of the Table 2 sweep [m]
# steps = 10                     # steps of the sweep
# sizing = "paper"               # or "max-separation": how an element difference is sized
# eval_M_deg = -19.0             # epoch where the deviation is evaluated [deg] (default M_deg)

# [momentum]                     # a charged N-craft formation integrated about the chief
# masses_kg = [50.0, 75.0, 100.0]
# positions_m = [[20.0, 0.0, 5.0], [-10.0, 25.0, -5.0], [0.0, -20.0, 10.0]]   # Hill frame [m]
# velocities_m_s = [[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]]      # default: CW no-drift
# charges_C = [4.0e-6, -3.0e-6, 3.6e-6]          # q_i = Q_i cos(2 pi t / P_i + phi_i) [C]
# charge_periods_s = [1800.0, 2700.0, 3600.0]    # P_i [s]
# charge_phases_deg = [0.0, 30.0, 60.0]          # phi_i [deg]
# orbits = 1.0                   # duration [orbits]
# samples = 201                  # output samples
# j2 = false                     # include the Earth's J2
# debye_length_m = 100.0         # Debye shielding [m] (vacuum if absent)
# scales = [0.5, 1.0, 2.0, 4.0]  # separation scales of the OEB-sum study
# coulomb_constant = 8.99e9
'''
