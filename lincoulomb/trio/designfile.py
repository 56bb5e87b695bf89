"""Three-craft tether design files (the ``[trio]`` kind of `lincoulomb.designs`).

::

    name = "trio-geo"
    [trio]                                # three craft on the orbit radial, at rest in the Hill frame
    masses_kg = [150.0, 150.0, 150.0]     # craft 1 (lowest), 2, 3 (highest)
    separations_m = [25.0, 25.0]          # r12, r23
    orbit_rate_rad_s = 7.2915e-5          # or orbit_radius_m
    coulomb_constant = 8.99e9             # optional
    [charge]                              # optional
    max_abs_uC = 3.06                     # default (1 + charge_margin) x the least largest equilibrium charge
    [control]                             # optional, these are the defaults
    law = "lqr"
    max_separation_error_m = 0.5          # Bryson: radial errors of r12, r23
    max_along_track_error_m = 0.5         # Bryson: rotation and in-plane bend of the line
    charge_margin = 0.3
    # or q_diag = [8 values], r_diag = [3 values] (scaled units, see the README)
    control_period_s = 430.8              # default: the orbit period / 200
    [hold]                                # optional: the nonlinear proof
    orbits = 20.0
    separation_errors_m = [0.5, -0.3]
    pitch_rad = 0.1
    bend_rad = 0.01
    tilt_rad = 0.05
    out_of_plane_bend_rad = 0.01
    capture = true
    capture_orbits = 4.0
    [requirements]                        # optional
    hold_max_separation_error_m = 0.5     # and hold_max_pitch_rad, hold_max_bend_m, hold_max_saturated_fraction,
                                          # min_capture_m, max_floquet_multiplier

Every error is a `DesignFileError` naming the key; the bounds are the README's.
"""

import math

from ..core.constants import MU_EARTH, R_EARTH
from ..core.designfile import Table, context
from ..core.text import show
from .params import TrioControl, TrioDesign, TrioHold, TrioLimits, TrioTether

__all__ = ["TEMPLATE", "trio_from_dict"]

#: Largest orbit radius accepted [m].
MAX_ORBIT_RADIUS = 1e12
#: Control steps per orbit a design may ask for, and closed-loop steps of one run.
MIN_STEPS, MAX_STEPS, MAX_RUN_STEPS = 8, 10_000, 1_000_000

TOP_KEYS = ("name", "trio", "charge", "control", "hold", "requirements")
TRIO_KEYS = ("masses_kg", "separations_m", "orbit_rate_rad_s", "orbit_radius_m", "coulomb_constant")
CONTROL_KEYS = ("law", "max_separation_error_m", "max_along_track_error_m", "charge_margin", "q_diag", "r_diag",
                "control_period_s")
HOLD_KEYS = ("orbits", "separation_errors_m", "pitch_rad", "bend_rad", "tilt_rad", "out_of_plane_bend_rad",
             "capture", "capture_orbits")
_LIMITS = {"max_separation_error": "hold_max_separation_error_m", "max_pitch": "hold_max_pitch_rad",
           "max_bend": "hold_max_bend_m", "max_saturated_fraction": "hold_max_saturated_fraction",
           "min_capture": "min_capture_m", "max_floquet_multiplier": "max_floquet_multiplier"}
_TETHER = {"masses": "masses_kg", "separations": "separations_m", "orbit_rate": "orbit_rate_rad_s",
           "coulomb_constant": "coulomb_constant"}
_CONTROL = {"law": "law", "max_separation_error": "max_separation_error_m",
            "max_along_track_error": "max_along_track_error_m", "charge_margin": "charge_margin",
            "q_weights": "q_diag", "r_weights": "r_diag", "steps": "control_period_s"}
_HOLD = {"orbits": "orbits", "separation_errors": "separation_errors_m", "pitch": "pitch_rad", "bend": "bend_rad",
         "tilt": "tilt_rad", "out_of_plane_bend": "out_of_plane_bend_rad", "capture": "capture",
         "capture_orbits": "capture_orbits"}


def _tether(t):
    masses = t.numbers("masses_kg", required=True, count=3, minimum=1e-3, maximum=1e9)
    which = t.one_of("orbit_rate_rad_s", "orbit_radius_m")
    if which == "orbit_radius_m":
        radius = t.number("orbit_radius_m", required=True, minimum=R_EARTH, maximum=MAX_ORBIT_RADIUS)
        rate = math.sqrt(MU_EARTH / radius**3)
    else:
        fastest, slowest = math.sqrt(MU_EARTH / R_EARTH**3), math.sqrt(MU_EARTH / MAX_ORBIT_RADIUS**3)
        rate = t.number("orbit_rate_rad_s", required=True, positive=True)
        if not slowest <= rate <= fastest:
            raise t.error("orbit_rate_rad_s", f"must be between {slowest:.4g} and {fastest:.4g} rad/s (a circular "
                                              f"Earth orbit above the surface), got {show(rate)}")
        radius = (MU_EARTH / rate**2) ** (1.0 / 3.0)
    separations = t.numbers("separations_m", required=True, count=2, minimum=1e-3, maximum=0.005 * radius)
    k_c = t.number("coulomb_constant", minimum=1e9, maximum=1e11)
    extra = {} if k_c is None else {"coulomb_constant": k_c}
    with context(t, _TETHER):
        return TrioTether(tuple(masses), tuple(separations), rate, **extra)


def _control(c, tether):
    if c is None:
        return TrioControl()
    values = {"law": c.string("law", required=True, choices=("lqr",))}
    r12 = tether.length
    if c.has("q_diag") or c.has("r_diag"):
        for key in ("max_separation_error_m", "max_along_track_error_m"):
            if c.has(key):
                raise c.error(key, "is a Bryson limit; give q_diag and r_diag, or the Bryson limits")
        values["q_weights"] = tuple(c.numbers("q_diag", required=True, count=8, minimum=0.0, maximum=1e12))
        values["r_weights"] = tuple(c.numbers("r_diag", required=True, count=3, minimum=1e-12, maximum=1e12))
    else:
        for field, key in (("max_separation_error", "max_separation_error_m"),
                           ("max_along_track_error", "max_along_track_error_m")):
            value = c.number(key, minimum=1e-6 * r12, maximum=10.0 * r12)
            if value is not None:
                values[field] = value
    values["charge_margin"] = c.number("charge_margin", default=0.3, minimum=1e-3, maximum=10.0)
    period = c.number("control_period_s", positive=True)
    if period is not None:
        steps = tether.orbit_period / period
        if not MIN_STEPS <= steps <= MAX_STEPS:
            raise c.error("control_period_s", f"gives {steps:.6g} control steps per orbit; {MIN_STEPS} to {MAX_STEPS} "
                                              f"(the orbit period is {tether.orbit_period:.6g} s)")
        if abs(steps - round(steps)) > 1e-3:
            raise c.error("control_period_s", f"must divide the orbit period {tether.orbit_period:.6g} s into whole "
                                              f"control steps; {period:g} s gives {steps:.6g}")
        values["steps"] = int(round(steps))
    with context(c, _CONTROL):
        return TrioControl(**values)


def _hold(h, tether, steps):
    if h is None:
        return TrioHold()
    values = {"orbits": h.number("orbits", default=20.0, positive=True, maximum=1000.0)}
    seps = h.numbers("separation_errors_m", count=2, minimum=-0.5 * min(tether.separations),
                     maximum=0.5 * min(tether.separations))
    if seps is not None:
        values["separation_errors"] = tuple(seps)
    for field, key in (("pitch", "pitch_rad"), ("bend", "bend_rad"), ("tilt", "tilt_rad"),
                       ("out_of_plane_bend", "out_of_plane_bend_rad")):
        value = h.number(key, minimum=-1.0, maximum=1.0)
        if value is not None:
            values[field] = value
    values["capture"] = h.boolean("capture", default=True)
    values["capture_orbits"] = h.number("capture_orbits", default=4.0, minimum=1.0, maximum=100.0)
    for key in ("orbits", "capture_orbits"):
        if values[key] * steps > MAX_RUN_STEPS:
            raise h.error(key, f"gives {values[key] * steps:.4g} control steps in one run; at most {MAX_RUN_STEPS:g}")
    with context(h, _HOLD):
        return TrioHold(**values)


def trio_from_dict(data, path=None):
    """Validate a parsed three-craft tether design file and return its `TrioDesign`."""
    top = Table(data, "", TOP_KEYS)
    name = top.design_name()
    tether = _tether(top.table("trio", TRIO_KEYS, required=True))
    bound = None
    c = top.table("charge", ("max_abs_uC",))
    if c is not None:
        uc = c.number("max_abs_uC", minimum=1e-6, maximum=1e6)
        bound = None if uc is None else uc * 1e-6
    control = _control(top.table("control", CONTROL_KEYS), tether)
    hold = _hold(top.table("hold", HOLD_KEYS), tether, control.steps)
    req = top.table("requirements", tuple(_LIMITS.values()))
    limits = {}
    if req is not None:
        for field, key in _LIMITS.items():
            if field == "max_saturated_fraction":
                value = req.number(key, minimum=0.0, maximum=1.0)
            elif field == "max_floquet_multiplier":
                value = req.number(key, positive=True, maximum=1.0)
            else:
                value = req.number(key, positive=True, maximum=1e6)
            if value is not None:
                limits[field] = value
    with context(top, {}, req, _LIMITS):
        limits = TrioLimits(**limits)
    with context(top, {}, c, {"max_abs_charge": "max_abs_uC"}):
        return TrioDesign(name, tether, bound, control, hold, limits)




#: The commented template `lincoulomb init trio NAME` writes; as written it is ``designs/trio-geo.toml``
#: without the capture search, and passes `lincoulomb trio`.
TEMPLATE = '''# A three-craft Coulomb tether at GEO for lincoulomb (written by `lincoulomb init trio`).
# Three craft on the orbit radial, at rest in the Hill frame, held by their charges and the gravity gradient.
# SI units, the unit in each key. Optional keys are commented out at their defaults.
# Run it with `lincoulomb trio {file}`; report: `lincoulomb report {file}`.
name = "{name}"                  # names the output folders

[trio]
masses_kg = [150.0, 150.0, 150.0]  # craft 1 (lowest), 2, 3 (highest) [kg]
separations_m = [25.0, 25.0]     # r12, r23 [m], at most 0.5 % of the orbit radius
orbit_rate_rad_s = 7.2915e-5     # GEO; or orbit_radius_m (a circular Earth orbit above the surface)
# coulomb_constant = 8.99e9      # k_c [N m^2/C^2]

[charge]
max_abs_uC = 3.061               # bound on every |q| [uC] (default: (1 + charge_margin) x the least largest
                                 # equilibrium charge, here 2.3546 uC)

[control]
law = "lqr"                      # Bryson LQR on the in-plane model, flown as a discrete LQR (the only law)
max_separation_error_m = 0.5     # Bryson: radial errors of r12, r23 [m]
max_along_track_error_m = 0.5    # Bryson: rotation and in-plane bend of the line [m]
charge_margin = 0.3              # Bryson: allowed charge change over the largest equilibrium charge
# q_diag = [8 values], r_diag = [3 values]   # LQR weights instead of Bryson's (scaled units, see the README)
# control_period_s = 430.8       # default: the orbit period / 200; 8 to 10000 whole steps per orbit

[hold]                           # the nonlinear proof (point-mass gravity); every key optional
orbits = 20.0                    # length of every closed-loop run [orbits]
separation_errors_m = [0.5, -0.3]  # initial dr12, dr23 of the in-plane case [m]
pitch_rad = 0.1                  # initial in-plane rotation of the line [rad]
bend_rad = 0.01                  # initial in-plane bend [rad]
tilt_rad = 0.05                  # initial out-of-plane tilt [rad] (uncontrollable: gravity restores it)
out_of_plane_bend_rad = 0.01     # initial out-of-plane bend [rad] (uncontrollable)
capture = false                  # true: search the largest in-plane error still captured (about a minute)
# capture_orbits = 4.0           # length of each capture run [orbits]

# [requirements]                 # over the last 2 orbits of every case of the nonlinear proof
# hold_max_separation_error_m = 0.5   # error of r12, r23 [m]
# hold_max_pitch_rad = 0.1       # rotation of the line [rad]
# hold_max_bend_m = 0.5          # in-plane bend [m]
# hold_max_saturated_fraction = 0.1   # control steps whose allocation saturates
# min_capture_m = 1.0            # the capture search must hold this initial displacement [m] (needs capture)
# max_floquet_multiplier = 0.1   # largest |multiplier| of the sampled closed loop per orbit
'''
