"""Electrostatic tractor design files (the ``[tractor]`` kind of `lincoulomb.designs`).

::

    name = "geo-tractor"
    [tractor]
    orbit_radius_km = 42164.0          # circular GEO
    servicer_mass_kg = 500.0
    debris_mass_kg = 1000.0
    servicer_radius_m = 1.5            # sphere model of each craft
    debris_radius_m = 2.0
    separation_m = 15.0                # centre to centre
    servicer_voltage_kV = 20.0
    debris_voltage_kV = -20.0
    position = "leading"               # or "trailing" (lowers the orbit)
    reorbit_km = 300.0
    debye_length_m = 180.0             # optional; vacuum when absent
    servicer_isp_s = 3000.0            # optional: the propellant
    stiffness_gains_per_s2 = [4e-7, 4e-7, 4e-7]    # optional: Hogan & Schaub's K on (L, theta, phi)
    damping_gains_per_s = [1.17e-3, 1.17e-3, 1.17e-3]   # optional: P
    [simulation]                       # optional: the nonlinear check
    orbits = 3.0
    hover_offset_m = [1.0, 2.0, 0.5]
    control_period_s = 60.0            # the sampled law and the Basilisk scenario
    [requirements]
    max_reorbit_days = 200.0

Every error is a `DesignFileError` naming the key.
"""

from ..core.constants import R_EARTH
from ..core.designfile import Table, context
from .params import POSITIONS, TractorDesign, TractorLimits, TractorSimulation

__all__ = ["TEMPLATE", "tractor_from_dict"]

TOP_KEYS = ("name", "tractor", "simulation", "requirements")
TRACTOR_KEYS = ("orbit_radius_km", "servicer_mass_kg", "debris_mass_kg", "servicer_radius_m", "debris_radius_m",
                "separation_m", "servicer_voltage_kV", "debris_voltage_kV", "position", "reorbit_km",
                "debye_length_m", "servicer_isp_s", "stiffness_gains_per_s2", "damping_gains_per_s",
                "coulomb_constant")
SIMULATION_KEYS = ("orbits", "hover_offset_m", "control_period_s")
_LIMITS = {"max_reorbit_days": "max_reorbit_days", "max_servicer_thrust_mN": "max_servicer_thrust_mN",
           "max_propellant_kg": "max_propellant_kg"}
_FIELDS = {"orbit_radius": "orbit_radius_km", "servicer_mass": "servicer_mass_kg", "debris_mass": "debris_mass_kg",
           "servicer_radius": "servicer_radius_m", "debris_radius": "debris_radius_m", "separation": "separation_m",
           "servicer_voltage": "servicer_voltage_kV", "debris_voltage": "debris_voltage_kV", "position": "position",
           "reorbit": "reorbit_km", "debye_length": "debye_length_m", "servicer_isp": "servicer_isp_s",
           "stiffness_gains": "stiffness_gains_per_s2", "damping_gains": "damping_gains_per_s",
           "coulomb_constant": "coulomb_constant"}
#: Largest orbit radius [km], voltage magnitude [kV], mass [kg] and radius [m] accepted.
MAX_ORBIT_KM, MAX_KV, MAX_MASS, MAX_RADIUS = 1e6, 1e3, 1e7, 100.0


def _gains(t, key, lo, hi):
    values = t.numbers(key, count=3, minimum=lo, maximum=hi)
    return None if values is None else tuple(values)


def tractor_from_dict(data, path=None):
    """Validate a parsed tractor design file and return its `TractorDesign` (with ``simulation``)."""
    top = Table(data, "", TOP_KEYS)
    name = top.design_name()
    t = top.table("tractor", TRACTOR_KEYS, required=True)
    values = {
        "orbit_radius": 1e3 * t.number("orbit_radius_km", required=True, minimum=R_EARTH / 1e3 + 1.0,
                                       maximum=MAX_ORBIT_KM),
        "servicer_mass": t.number("servicer_mass_kg", required=True, positive=True, maximum=MAX_MASS),
        "debris_mass": t.number("debris_mass_kg", required=True, positive=True, maximum=MAX_MASS),
        "servicer_radius": t.number("servicer_radius_m", required=True, positive=True, maximum=MAX_RADIUS),
        "debris_radius": t.number("debris_radius_m", required=True, positive=True, maximum=MAX_RADIUS),
        "separation": t.number("separation_m", required=True, positive=True),
        "servicer_voltage": 1e3 * t.number("servicer_voltage_kV", required=True, minimum=-MAX_KV, maximum=MAX_KV),
        "debris_voltage": 1e3 * t.number("debris_voltage_kV", required=True, minimum=-MAX_KV, maximum=MAX_KV),
        "position": t.string("position", default="leading", choices=POSITIONS),
        "reorbit": 1e3 * t.number("reorbit_km", required=True, positive=True, maximum=1e5),
    }
    for field, key, hi in (("debye_length", "debye_length_m", 1e9), ("servicer_isp", "servicer_isp_s", 1e6)):
        value = t.number(key, positive=True, maximum=hi)
        if value is not None:
            values[field] = value
    for field, key, lo, hi in (("stiffness_gains", "stiffness_gains_per_s2", 1e-15, 1.0),
                               ("damping_gains", "damping_gains_per_s", 1e-9, 10.0)):
        gains = _gains(t, key, lo, hi)
        if gains is not None:
            values[field] = gains
    k_c = t.number("coulomb_constant", minimum=1e9, maximum=1e11)
    if k_c is not None:
        values["coulomb_constant"] = k_c
    s = top.table("simulation", SIMULATION_KEYS)
    sim = TractorSimulation()
    if s is not None:
        orbits = s.number("orbits", default=3.0, minimum=0.5, maximum=30.0)
        offset = s.numbers("hover_offset_m", count=3, minimum=-1e3, maximum=1e3)
        period = s.number("control_period_s", default=60.0, minimum=1.0, maximum=3600.0)
        with context(s, {"orbits": "orbits", "hover_offset": "hover_offset_m", "control_period": "control_period_s"}):
            sim = TractorSimulation(orbits, sim.hover_offset if offset is None else tuple(offset), period)
    req = top.table("requirements", tuple(_LIMITS.values()))
    limits = {}
    if req is not None:
        for field, key in _LIMITS.items():
            value = req.number(key, positive=True, maximum=1e9)
            if value is not None:
                limits[field] = value
    with context(top, {}, req, _LIMITS):
        limits_obj = TractorLimits(**limits)
    if limits_obj.max_propellant_kg is not None and "servicer_isp" not in values:
        raise req.error("max_propellant_kg", "needs tractor.servicer_isp_s (the propellant follows from it)")
    with context(t, _FIELDS):
        design = TractorDesign(name, limits=limits_obj, simulation=sim, **values)
    if s is not None and max(abs(v) for v in sim.hover_offset) >= 0.5 * design.separation:
        raise s.error("hover_offset_m", f"must stay below half the separation ({0.5 * design.separation:g} m) "
                                        f"on every axis, got {list(sim.hover_offset)}")
    return design


#: The commented template `lincoulomb init tractor NAME` writes; as written it is ``designs/geo-tractor.toml``.
TEMPLATE = '''# An electrostatic tractor for lincoulomb (written by `lincoulomb init tractor`).
# A servicer hovers by a dead satellite at GEO, charged opposite to it (an electron beam charges the debris),
# and tugs it by the attraction into a graveyard orbit; its thrusters hold the hover (Hogan & Schaub 2013).
# SI units, the unit in each key. Optional keys are commented out at their defaults.
# Check it with `lincoulomb check {file}`; report: `lincoulomb report {file}`.
name = "{name}"                  # names the output folders

[tractor]
orbit_radius_km = 42164.0        # circular orbit of the debris (GEO)
servicer_mass_kg = 500.0
debris_mass_kg = 1000.0
servicer_radius_m = 1.5          # each craft is one conducting sphere
debris_radius_m = 2.0
separation_m = 15.0              # centre to centre [m]; more than the sum of the radii
servicer_voltage_kV = 20.0       # potentials of opposite signs (an attraction)
debris_voltage_kV = -20.0
position = "leading"             # servicer ahead of the debris (raises the orbit); "trailing" lowers it
reorbit_km = 300.0               # change of the debris's semi-major axis to reach [km]
debye_length_m = 180.0           # plasma Debye length [m]; remove the key for vacuum
servicer_isp_s = 3000.0          # specific impulse of the servicer's thrusters [s] (the propellant)
# stiffness_gains_per_s2 = [4e-7, 4e-7, 4e-7]         # Hogan & Schaub's K on (L, theta, phi) [1/s^2]
# damping_gains_per_s = [1.1701e-3, 1.1701e-3, 1.1701e-3]   # P [1/s] (default 1.85 sqrt(K), Basilisk's test)
# coulomb_constant = 8.99e9      # k_c [N m^2/C^2]

# [simulation]                   # the nonlinear check of the reorbit rate and the hover
# orbits = 3.0                   # length of the inertial simulation of both craft [orbits]
# hover_offset_m = [1.0, 2.0, 0.5]   # initial offset of the debris from the hover (radial, along-track, normal)
# control_period_s = 60.0        # the law's period in the sampled hover run and the Basilisk scenario [s]

[requirements]
max_reorbit_days = 200.0         # days to reach reorbit_km (this design needs about 166)
# max_servicer_thrust_mN = 2.0   # thrust that holds the hover [mN]
# max_propellant_kg = 10.0       # servicer propellant over the reorbit [kg] (needs servicer_isp_s)
'''
