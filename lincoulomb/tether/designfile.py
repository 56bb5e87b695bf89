"""The tether tables of two-craft design files (the default kind of the design registry, `lincoulomb.design`).

::

    name = "natarajan2006"
    [formation]
    masses_kg = [150.0, 150.0]
    separation_m = 25.0
    orbit_rate_rad_s = 7.2915e-5      # or orbit_radius_m
    coulomb_constant = 8.99e9         # optional
    debye_length_m = 1000.0           # optional, no shielding by default
    debye_model = "potential-gradient"   # optional: or "paper" (Natarajan & Schaub's Eq. 2)
    [control]
    law = "pd"
    n = 12.0                          # with alpha, or c1 and c2
    alpha = 2.28
    # or: law = "lqr" with q_diag = [4 values] and r, or with max_dL_m, max_psi_rad, max_dQ_C2
    [simulation]
    dL_m = 0.5
    psi_rad = 0.1
    theta_rad = 0.1
    orbits = 3.0                      # optional; also the *_dot keys, samples_per_orbit,
                                      # reference_charge, control_period_s, integrator, rel_tol, abs_tol
    [requirements]                    # optional
    min_phase_margin_deg = 15.0
    [charge]                          # optional
    max_abs_uC = 1.47                 # bound on every craft's |q|
    [report]                          # optional
    alternatives = ["natarajan2006-optimum.toml"]   # compared in the report, relative to this file
    [export]                          # optional
    c = true                          # the report's flight-code section (lincoulomb.flight)
    [uncertainty]                     # optional: the Monte Carlo of `lincoulomb robust`
    samples = 1000                    # keys and distributions: lincoulomb.robust.designfile
    [libration]                       # optional: the separation modulation that damps theta
    enabled = true                    # (lincoulomb.tether.libration); amplitude, on_rad, off_rad, ramp
    [manoeuvre]                       # optional: a reconfiguration, nonlinear MPC against the law
    target_separation_m = 30.0        # (lincoulomb.tether.reconfigure); duration_orbits, and optional keys
    [actuator]                        # optional: the craft hold voltages (lincoulomb.actuator)
    sphere_radii_m = [1.0, 1.0]       # per craft a radius, or a list of radii (multi-sphere craft)
    sphere_offsets_m = [[[0, 0, 0]], [[0, 0, 0]]]   # optional: per craft one [x, y, z] per sphere
    max_abs_voltage_kV = 30.0         # optional
    charging_time_constant_s = 60.0   # optional: first-order charging lag
    max_abs_current_uA = 1.0          # optional: emitter current limit, |dq/dt| <= I_max

Every value has a documented range (`BOUNDS` and the README's design-key
table); a value outside it, or one whose derived quantities would not be
finite, is a `DesignFileError` naming the key.
"""

import math
from pathlib import Path, PurePosixPath

from ..core.constants import MU_EARTH, R_EARTH
from ..core.coulomb import DEBYE_MODELS, DEFAULT_DEBYE_MODEL
from ..core.designfile import context
from ..core.errors import DesignFileError
from ..core.text import show
from .formation import TwoCraftFormation, orbit_rate_from_radius
from .manoeuvre import REFERENCES, Manoeuvre
from .laws.pd import PDLaw
from .params import INTEGRATORS, REFERENCE_CHARGES, InitialState, Requirements, SimulationSettings, TetherDesign

__all__ = ["BOUNDS", "TOP_KEYS", "EXPORT_KEYS", "MAX_CONTROL_STEPS", "TEMPLATE", "tether_from_table", "alternatives"]

#: Largest orbit radius of a design [m].
MAX_ORBIT_RADIUS = 1e12
#: Largest output samples of a run (orbits x samples_per_orbit) and control steps of a run.
MAX_SAMPLES = 1_000_000
MAX_CONTROL_STEPS = 1_000_000
#: Bryson limits are taken relative to the formation's scales; these bound the ratios.
BRYSON_RANGE = (1e-6, 1e6)

#: The documented range of every numeric key (inclusive unless noted in the README).
BOUNDS = {
    "formation.masses_kg": (1e-3, 1e9),
    "formation.separation_m": (1e-3, "1 % of the orbit radius"),
    "formation.orbit_radius_m": (R_EARTH, MAX_ORBIT_RADIUS),
    "formation.orbit_rate_rad_s": ("the rate of an orbit radius in range", None),
    "formation.coulomb_constant": (1e9, 1e11),
    "formation.debye_length_m": ("separation_m / 50", None),
    "simulation.orbits": (0, 1000),
    "simulation.samples_per_orbit": (2, 100_000),
    "simulation.rel_tol": (1e-14, 1e-2),
    "simulation.abs_tol": (1e-16, 1e-2),
    "charge.max_abs_uC": (1e-6, 1e6),
    "requirements.min_success_rate": (0.0, 1.0),
    "requirements.min_debye_length_m": (0, 1e12),
    "requirements.min_control_period_s": (0, 1e9),
    "requirements.max_abs_voltage_kV": (0, 1e6),
    "requirements.min_lag_margin": (0, 1e9),
    "requirements.max_libration_rad": (0, "pi/2"),
    "libration.amplitude": (0, 0.2),
    "libration.on_rad": (0, "pi/2"),
    "libration.off_rad": (0, "libration.on_rad"),
    "manoeuvre.target_separation_m": ("separation_m / 3", "3 separation_m"),
    "manoeuvre.duration_orbits": (0, 100),
    "manoeuvre.control_period_s": (0, "duration / 4"),
    "manoeuvre.horizon_orbits": ("a control period", 10),
    "manoeuvre.settle_orbits": (0, 100),
    "manoeuvre.max_abs_charge_uC": (1e-6, 1e6),
    "manoeuvre.weight_*": (0, 1e6),
}

#: The tables of the tether itself (the two-craft design kind adds ``[uncertainty]`` and ``[actuator]``).
TOP_KEYS = ("name", "formation", "control", "simulation", "requirements", "charge", "report", "libration",
            "manoeuvre", "export")
#: The keys of ``[export]``: ``c = true`` gives the report a flight-code section (`lincoulomb.flight`).
EXPORT_KEYS = ("c",)
MANOEUVRE_KEYS = ("target_separation_m", "duration_orbits", "control_period_s", "horizon_orbits", "settle_orbits",
                  "reference", "max_abs_charge_uC", "weight_separation", "weight_separation_rate", "weight_angle",
                  "weight_angle_rate", "weight_charge", "weight_terminal")
LIBRATION_KEYS = ("enabled", "amplitude", "on_rad", "off_rad", "ramp")
_LIBRATION_FIELDS = {"amplitude": "amplitude", "on": "on_rad", "off": "off_rad", "ramp": "ramp",
                     "enabled": "enabled"}
FORMATION_KEYS = ("masses_kg", "separation_m", "orbit_rate_rad_s", "orbit_radius_m", "coulomb_constant",
                  "debye_length_m", "debye_model")
CONTROL_KEYS = ("law", "n", "alpha", "c1", "c2", "q_diag", "r", "max_dL_m", "max_psi_rad", "max_dQ_C2",
                "horizon_steps", "bound_dL_m", "bound_psi_rad")
#: The keys only the model predictive law takes.
MPC_KEYS = ("horizon_steps", "bound_dL_m", "bound_psi_rad")
#: The prediction horizon when a file does not set one [control steps].
DEFAULT_HORIZON = 30
SIMULATION_KEYS = ("dL_m", "psi_rad", "theta_rad", "dL_dot_m_s", "psi_dot_rad_s", "theta_dot_rad_s", "orbits",
                   "samples_per_orbit", "reference_charge", "control_period_s", "integrator", "rel_tol", "abs_tol")
REQUIREMENT_KEYS = ("min_gain_margin_db", "min_phase_margin_deg", "min_decay_rate_nd", "max_settling_orbits",
                    "min_success_rate", "min_debye_length_m", "min_control_period_s", "max_abs_voltage_kV",
                    "min_lag_margin", "max_libration_rad")

_FORMATION_FIELDS = {"m1": "masses_kg", "m2": "masses_kg", "separation": "separation_m",
                     "orbit_rate": "orbit_rate_rad_s", "orbit_radius": "orbit_radius_m",
                     "coulomb_constant": "coulomb_constant", "debye_length": "debye_length_m",
                     "debye_model": "debye_model"}
_LAW_FIELDS = {"c1": "c1", "c2": "c2", "n": "n", "alpha": "alpha", "q_diag": "q_diag", "r": "r",
               "max_dL": "max_dL_m", "max_psi": "max_psi_rad", "max_dQ": "max_dQ_C2", "horizon_steps": "horizon_steps",
               "box_x": "bound_dL_m", "box_psi": "bound_psi_rad", "control_period": "law"}
_SIMULATION_FIELDS = {"dL": "dL_m", "psi": "psi_rad", "theta": "theta_rad", "dL_dot": "dL_dot_m_s",
                      "psi_dot": "psi_dot_rad_s", "theta_dot": "theta_dot_rad_s", "orbits": "orbits",
                      "samples_per_orbit": "samples_per_orbit", "reference_charge": "reference_charge",
                      "control_period": "control_period_s", "integrator": "integrator", "rel_tol": "rel_tol",
                      "abs_tol": "abs_tol"}


def _formation(t):
    masses = t.numbers("masses_kg", required=True, count=2, minimum=1e-3, maximum=1e9)
    k_c = t.number("coulomb_constant", minimum=1e9, maximum=1e11)
    extra = {} if k_c is None else {"coulomb_constant": k_c}
    which = t.one_of("orbit_rate_rad_s", "orbit_radius_m")
    if which == "orbit_radius_m":
        radius = t.number("orbit_radius_m", required=True, minimum=R_EARTH, maximum=MAX_ORBIT_RADIUS)
        rate = orbit_rate_from_radius(radius)
    else:
        fastest, slowest = orbit_rate_from_radius(R_EARTH), orbit_rate_from_radius(MAX_ORBIT_RADIUS)
        rate = t.number("orbit_rate_rad_s", required=True, positive=True)
        if not slowest <= rate <= fastest:
            raise t.error("orbit_rate_rad_s", f"must be between {slowest:.4g} and {fastest:.4g} rad/s (a circular "
                                              f"Earth orbit above the surface), got {show(rate)}")
        radius = (MU_EARTH / rate**2) ** (1.0 / 3.0)
    separation = t.number("separation_m", required=True, minimum=1e-3, maximum=0.01 * radius)
    debye = t.number("debye_length_m", positive=True)
    if debye is not None:
        if debye < separation / 50.0:
            raise t.error("debye_length_m", f"must be at least separation_m / 50 = {separation / 50:.4g} m (the "
                                            f"shielded force would vanish), got {show(debye)}")
        extra["debye_length"] = debye
    extra["debye_model"] = t.string("debye_model", default=DEFAULT_DEBYE_MODEL, choices=DEBYE_MODELS)
    with context(t, _FORMATION_FIELDS):
        if which == "orbit_rate_rad_s":
            return TwoCraftFormation(masses[0], masses[1], separation, rate, **extra)
        return TwoCraftFormation.from_orbit_radius(masses[0], masses[1], separation, radius, **extra)


def _bryson_weights(t, formation):
    """(q_diag, r) of Bryson's rule from the allowed excursions of the table."""
    lo, hi = BRYSON_RANGE
    scales = {"max_dL_m": (formation.separation, "separation_m"), "max_psi_rad": (1.0, None),
              "max_dQ_C2": (abs(formation.reference_charge_product), "|Q_ref|")}
    values = {}
    for key, (scale, label) in scales.items():
        value = t.number(key, required=True, positive=True)
        if key == "max_psi_rad" and not lo <= value <= math.pi:
            raise t.error(key, f"must be between {lo:g} and pi rad, got {show(value)}")
        if label is not None and not lo <= value / scale <= hi:
            raise t.error(key, f"must be between {lo:g} and {hi:g} times {label} ({lo * scale:.4g} to "
                               f"{hi * scale:.4g}), got {show(value)}")
        values[key] = value
    from .laws.lqr import bryson_weights

    return bryson_weights(formation, values["max_dL_m"], values["max_psi_rad"], values["max_dQ_C2"])


def _weights(t, formation, law):
    """(q_diag, r) of an LQR or MPC table: the weights themselves or Bryson's rule."""
    weights = [key for key in ("q_diag", "r") if t.has(key)]
    bryson = [key for key in ("max_dL_m", "max_psi_rad", "max_dQ_C2") if t.has(key)]
    if weights and bryson:
        raise t.error(weights[0], "give either the weights q_diag and r or the Bryson limits max_dL_m, "
                                  "max_psi_rad and max_dQ_C2, not both")
    if weights:
        return (tuple(t.numbers("q_diag", required=True, count=4, minimum=0.0, maximum=1e12)),
                t.number("r", required=True, minimum=1e-12, maximum=1e12))
    return _bryson_weights(t, formation)


def _law(t, formation, settings):
    law = t.string("law", required=True, choices=("pd", "lqr", "mpc"))
    if law != "mpc":
        for key in MPC_KEYS:
            if t.has(key):
                raise t.error(key, f"is an MPC key; law = \"{law}\" does not take it")
    with context(t, _LAW_FIELDS):
        if law == "pd":
            for key in ("q_diag", "r", "max_dL_m", "max_psi_rad", "max_dQ_C2"):
                if t.has(key):
                    raise t.error(key, "is an LQR key; law = \"pd\" takes n and alpha, or c1 and c2")
            if t.has("n") or t.has("alpha"):
                if t.has("c1") or t.has("c2"):
                    raise t.error("c1" if t.has("c1") else "c2", "give either n and alpha or c1 and c2, not both")
                return PDLaw.from_n_alpha(t.number("n", required=True), t.number("alpha", required=True))
            return PDLaw(t.number("c1", required=True), t.number("c2", required=True))
        for key in ("n", "alpha", "c1", "c2"):
            if t.has(key):
                raise t.error(key, f"is a PD key; law = \"{law}\" takes q_diag and r, or max_dL_m, max_psi_rad "
                                   "and max_dQ_C2")
        q_diag, r = _weights(t, formation, law)
        if law == "lqr":
            from .laws.lqr import LQRLaw

            return LQRLaw.from_weights(q_diag, r)
        if settings.control_period is None:
            raise t.error("law", "\"mpc\" needs the control period: set [simulation] control_period_s")
        horizon = t.integer("horizon_steps", default=DEFAULT_HORIZON, minimum=1, maximum=500)
        box_dl = t.number("bound_dL_m", positive=True, maximum=10.0 * formation.separation)
        box_psi = t.number("bound_psi_rad", positive=True, maximum=math.pi)
        from .laws.mpc import MPCLaw

        return MPCLaw.from_weights(q_diag, r, settings.control_period * formation.orbit_rate, horizon,
                                   None if box_dl is None else box_dl / formation.separation, box_psi)


def _simulation(t, formation):
    length = formation.separation
    dL = t.number("dL_m", required=True, maximum=10.0 * length)
    if length + dL <= 0.0:
        raise t.error("dL_m", f"gives the initial separation separation_m + dL_m = {length + dL:.4g} m; it must be "
                              "positive")
    half_pi = 0.5 * math.pi
    theta = t.number("theta_rad", required=True, minimum=-half_pi, maximum=half_pi)
    if abs(theta) == half_pi:
        raise t.error("theta_rad", "must be strictly between -pi/2 and pi/2 (the 3-2-1 angles are singular there)")
    with context(t, _SIMULATION_FIELDS):
        initial = InitialState(
            dL=dL, psi=t.number("psi_rad", required=True, minimum=-math.pi, maximum=math.pi), theta=theta,
            dL_dot=t.number("dL_dot_m_s", default=0.0, minimum=-1e3, maximum=1e3),
            psi_dot=t.number("psi_dot_rad_s", default=0.0, minimum=-1.0, maximum=1.0),
            theta_dot=t.number("theta_dot_rad_s", default=0.0, minimum=-1.0, maximum=1.0),
        )
    orbits = t.number("orbits", default=3.0, positive=True, maximum=1000.0)
    samples = t.integer("samples_per_orbit", default=200, minimum=2, maximum=100_000)
    if orbits * samples > MAX_SAMPLES:
        raise t.error("samples_per_orbit", f"gives orbits x samples_per_orbit = {orbits * samples:.4g} output "
                                           f"samples; at most {MAX_SAMPLES:g}")
    period = t.number("control_period_s", positive=True, maximum=1e9)
    if period is not None and orbits * formation.orbit_period / period > MAX_CONTROL_STEPS:
        raise t.error("control_period_s", f"gives {orbits * formation.orbit_period / period:.4g} control steps over "
                                          f"the run; at most {MAX_CONTROL_STEPS:g} (a period of at least "
                                          f"{orbits * formation.orbit_period / MAX_CONTROL_STEPS:.4g} s)")
    with context(t, _SIMULATION_FIELDS):
        settings = SimulationSettings(
            orbits=orbits, samples_per_orbit=samples,
            reference_charge=t.string("reference_charge", default="linearized", choices=REFERENCE_CHARGES),
            control_period=period,
            integrator=t.string("integrator", default="cvodes", choices=INTEGRATORS),
            rel_tol=t.number("rel_tol", default=1e-10, minimum=1e-14, maximum=1e-2),
            abs_tol=t.number("abs_tol", default=1e-12, minimum=1e-16, maximum=1e-2),
        )
    return initial, settings


def _requirements(t):
    if t is None:
        return Requirements()
    return Requirements(
        min_gain_margin_db=t.number("min_gain_margin_db", minimum=-200.0, maximum=200.0),
        min_phase_margin_deg=t.number("min_phase_margin_deg", minimum=-180.0, maximum=180.0),
        min_decay_rate_nd=t.number("min_decay_rate_nd", minimum=-1e6, maximum=1e6),
        max_settling_orbits=t.number("max_settling_orbits", positive=True, maximum=1e6),
        min_success_rate=t.number("min_success_rate", minimum=0.0, maximum=1.0),
        min_debye_length_m=t.number("min_debye_length_m", positive=True, maximum=1e12),
        min_control_period_s=t.number("min_control_period_s", positive=True, maximum=1e9),
        max_abs_voltage_kV=t.number("max_abs_voltage_kV", positive=True, maximum=1e6),
        min_lag_margin=t.number("min_lag_margin", positive=True, maximum=1e9),
        max_libration_rad=t.number("max_libration_rad", positive=True, maximum=0.5 * math.pi),
    )


def _libration(t):
    """The separation modulation of a ``[libration]`` table (None without one, or with enabled = false)."""
    if t is None:
        return None
    from .laws.modulation import RAMPS, LibrationLaw

    if not t.boolean("enabled", default=True):
        return None
    defaults = LibrationLaw()
    with context(t, _LIBRATION_FIELDS):
        return LibrationLaw(amplitude=t.number("amplitude", default=defaults.amplitude, minimum=0.0, maximum=0.2),
                            on=t.number("on_rad", default=defaults.on, minimum=0.0, maximum=0.5 * math.pi),
                            off=t.number("off_rad", default=defaults.off, minimum=0.0, maximum=0.5 * math.pi),
                            ramp=t.string("ramp", default=defaults.ramp, choices=RAMPS))


def _manoeuvre(t):
    """The `Manoeuvre` of a ``[manoeuvre]`` table (None without one); checked against the design later."""
    if t is None:
        return None
    values = {"target_separation_m": t.number("target_separation_m", required=True, positive=True, maximum=1e9),
              "duration_orbits": t.number("duration_orbits", required=True, positive=True, maximum=100.0)}
    for key, bounds in (("control_period_s", {"positive": True, "maximum": 1e9}),
                        ("horizon_orbits", {"positive": True, "maximum": 10.0}),
                        ("settle_orbits", {"minimum": 0.0, "maximum": 100.0}),
                        ("max_abs_charge_uC", {"minimum": 1e-6, "maximum": 1e6})):
        if t.has(key):
            values[key] = t.number(key, **bounds)
    for key in MANOEUVRE_KEYS:
        if key.startswith("weight_") and t.has(key):
            values[key] = t.number(key, minimum=0.0, maximum=1e6)
    if t.has("reference"):
        values["reference"] = t.string("reference", choices=REFERENCES)
    with context(t, {key: key for key in MANOEUVRE_KEYS}):
        return Manoeuvre(**values)


def _export_c(t):
    """``[export] c``: whether the report states the design's C flight code (default false)."""
    return False if t is None else t.boolean("c", default=False)


def alternatives(t, path):
    """Design files named by ``[report] alternatives``: relative to the design file and inside its folder."""
    if t is None:
        return ()
    names = t.raw("alternatives", default=[])
    if not isinstance(names, list) or not all(isinstance(n, str) for n in names):
        raise t.error("alternatives", f"must be a list of design file paths, got {show(names)}")
    if len(names) > 20:
        raise t.error("alternatives", f"must name at most 20 designs, got {len(names)}")
    folder = Path(path).parent
    out = []
    for name in names:
        pure = PurePosixPath(name.replace("\\", "/"))
        if not name or pure.is_absolute() or Path(name).is_absolute() or ".." in pure.parts:
            raise t.error("alternatives", f"must be paths relative to the design file that stay in its folder, "
                                          f"got {show(name)}")
        if not name.isprintable() or len(name) > 4096:
            raise t.error("alternatives", f"must be printable one-line paths, got {show(name)}")
        out.append(str(folder / pure))
    # read when a report needs them, so a design file copied elsewhere still checks
    return tuple(out)


def tether_from_table(top, path):
    """Validate the tether tables of a parsed two-craft design file (``top``, a `Table` of the whole file) into
    a `TetherDesign` (without ``uncertainty`` and ``actuator``, which the two-craft design kind reads)."""
    name = top.design_name()
    formation = _formation(top.table("formation", FORMATION_KEYS, required=True))
    control = top.table("control", CONTROL_KEYS, required=True)
    initial, settings = _simulation(top.table("simulation", SIMULATION_KEYS, required=True), formation)
    law = _law(control, formation, settings)
    requirements = _requirements(top.table("requirements", REQUIREMENT_KEYS))
    charge = top.table("charge", ("max_abs_uC",))
    bound = None
    if charge is not None:
        bound = charge.number("max_abs_uC", required=True, minimum=1e-6, maximum=1e6) * 1e-6
    libration = _libration(top.table("libration", LIBRATION_KEYS))
    if libration is not None and law.name == "mpc":
        raise top.error("libration", "is flown by the PD and LQR laws only, not by law = \"mpc\"")
    if requirements.max_libration_rad is not None and libration is None:
        raise DesignFileError("requirements.max_libration_rad", "needs a [libration] section that is enabled")
    manoeuvre_table = top.table("manoeuvre", MANOEUVRE_KEYS)
    manoeuvre = _manoeuvre(manoeuvre_table)
    if manoeuvre is not None and law.name == "mpc":
        raise top.error("manoeuvre", "is flown against the PD and LQR laws only, not law = \"mpc\"")
    design = TetherDesign(name=name, formation=formation, law=law, initial=initial, simulation=settings,
                          requirements=requirements, max_abs_charge=bound,
                          alternatives=alternatives(top.table("report", ("alternatives",)), path), libration=libration,
                          manoeuvre=manoeuvre, export_c=_export_c(top.table("export", EXPORT_KEYS)))
    if manoeuvre is not None:
        with context(manoeuvre_table, {key: key for key in MANOEUVRE_KEYS}):
            from .reconfigure import check_manoeuvre

            check_manoeuvre(design, manoeuvre)
    return design


#: The commented template `lincoulomb init tether NAME` writes (``{name}`` is filled in); as written it is
#: the paper's Table 1 design and passes `lincoulomb check`.
TEMPLATE = '''# A two-craft Coulomb tether design for lincoulomb (written by `lincoulomb init tether`).
# SI units, the unit in each key. Optional keys are commented out at their defaults.
# Check it with `lincoulomb check {file}`, simulate it with `lincoulomb simulate {file}`,
# and write its report with `lincoulomb report {file}`.
name = "{name}"                  # names the output folders: printable, one line, no path separators

[formation]
masses_kg = [150.0, 150.0]       # m1 (outward, away from Earth) and m2 [kg], 1e-3 to 1e9 each
separation_m = 25.0              # reference separation L_ref [m], 1e-3 m to 1 % of the orbit radius
orbit_rate_rad_s = 7.2915e-5     # orbit rate Omega [rad/s] (GEO); or give orbit_radius_m instead:
# orbit_radius_m = 42164e3       # circular orbit radius [m] about the Earth, above 6378137 m
# coulomb_constant = 8.99e9      # k_c [N m^2/C^2], the paper's value
# debye_length_m = 1000.0        # plasma Debye length [m] (vacuum if absent), at least L_ref / 50
# debye_model = "potential-gradient"  # how a plasma shields the force, wherever a Debye length applies
#                                # (this one, [uncertainty] debye_length_m, the robust study):
#                                # "potential-gradient", (1 + L/lambda) e^(-L/lambda), the force of a
#                                # shielded charge; or "paper", e^(-L/lambda) (Natarajan & Schaub Eq. 2)

[control]
law = "pd"                       # "pd" (Natarajan & Schaub Eq. 18) or "lqr"
n = 12.0                         # PD gains as the paper's n > 9 and alpha: C~1 = n, C~2 = alpha sqrt(n - 9)
alpha = 2.28
# c1 = 12.0                      # or the nondimensional gains C~1, C~2 themselves (any real values,
# c2 = 3.949                     # unstable ones included): use c1/c2 instead of n/alpha
# law = "lqr" takes q_diag = [q_psi, q_psi', q_x, q_x'] and r (weights on the canonical states and
# u = dQ/|Q_ref|), or Bryson's rule from the allowed excursions:
# max_dL_m = 0.5                 # allowed |dL| [m]
# max_psi_rad = 0.1              # allowed |psi| [rad]
# max_dQ_C2 = 6.2e-13            # allowed |dQ| [C^2]
# law = "mpc" (model predictive control, OSQP: the [charge] bound a hard constraint) takes the LQR's
# weight keys and needs [simulation] control_period_s:
# horizon_steps = 30             # prediction horizon [control steps]
# bound_dL_m = 0.5               # optional soft bound on |dL| [m]
# bound_psi_rad = 0.2            # optional soft bound on |psi| [rad]

[simulation]
dL_m = 0.5                       # initial separation error [m]: L_ref + dL > 0, at most 10 L_ref
psi_rad = 0.1                    # initial in-plane angle [rad], |psi| <= pi
theta_rad = 0.1                  # initial out-of-plane angle [rad], |theta| < pi/2
# dL_dot_m_s = 0.0               # initial rates [m/s, rad/s]
# psi_dot_rad_s = 0.0
# theta_dot_rad_s = 0.0
orbits = 3.0                     # simulated time [orbits], at most 1000
# samples_per_orbit = 200        # output samples per orbit
# reference_charge = "linearized"  # Q_ref of Eq. (7), or "exact" (the exact nonlinear nadir equilibrium)
# control_period_s = 60.0        # sample-and-hold period of the charge law [s] (continuous if absent)
# integrator = "cvodes"          # or "idas"
# rel_tol = 1e-10                # integrator tolerances on the canonical state
# abs_tol = 1e-12

[requirements]                   # what `lincoulomb check` gates on; asymptotic stability always
min_decay_rate_nd = 0.5          # slowest decay rate of the coupled modes [Omega]
max_settling_orbits = 1.5        # 2 % settling of dL and psi, linear model [orbits]
# min_gain_margin_db = 2.0       # |gain margin| to the nearest destabilizing loop gain [dB]
# min_phase_margin_deg = 15.0    # phase margin, loop broken at the charge input [deg]
# min_success_rate = 0.9         # Monte Carlo success rate, lower end of its 95 % interval (needs [uncertainty])
# min_debye_length_m = 100.0     # must stay stable down to this Debye length [m]
# min_control_period_s = 1800.0  # must stay stable with charges updated this seldom [s]
# max_libration_rad = 0.03       # largest theta amplitude after 20 orbits (needs [libration])

# [charge]
# max_abs_uC = 1.49              # bound on every craft's |q| [uC]

# [uncertainty]                  # the Monte Carlo of `lincoulomb robust` (every key optional)
# samples = 1000
# seed = 2006
# mass_rel_std = [0.05, 0.05]    # normal, relative standard deviation of m1, m2
# actuator_gain_std = 0.02       # normal: the craft realise k Q + b, k ~ N(1, std)
# charge_bias_std_C2 = 0.0       # normal: b ~ N(0, std) [C^2]
# noise_L_m = 0.01               # normal measurement noise per control sample (needs control_period_s)
# noise_psi_rad = 0.0
# noise_L_dot_m_s = 2e-5
# noise_psi_dot_rad_s = 0.0
# dL_m = [0.3, 0.7]              # uniform ranges of the initial state; likewise psi_rad, theta_rad, the rates
# psi_rad = [0.05, 0.15]
# theta_rad = [0.05, 0.15]
# dL_dot_m_s = [0.0, 0.0]
# psi_dot_rad_s = [0.0, 0.0]
# theta_dot_rad_s = [0.0, 0.0]
# debye_length_m = [100.0, 1400.0]   # log-uniform [m]
# eccentricity = [0.0, 0.001]    # uniform; the chief starts at periapsis
# control_period_s = [300.0, 900.0]  # uniform [s]
# settling_band_dL_m = 0.25      # success: |dL| and |psi| settle within these bands
# settling_band_psi_rad = 0.02

# [report]
# alternatives = ["other-design.toml"]   # designs compared in the report, relative to this file

# [export]
# c = true                       # the report gains a flight-code section: the law exported as C99
#                                # (`lincoulomb export c`), compiled, and its measured agreement with the
#                                # Python law; PD, LQR and MPC laws without [actuator] or [libration]

# [actuator]                     # the craft hold voltages, not charges (check then reports voltages and the lag)
# sphere_radii_m = [1.0, 1.0]    # per craft a sphere radius [m], or a list of radii (multi-sphere craft)
# sphere_offsets_m = [[[0.0, 0.0, 0.0]], [[0.0, 0.0, 0.0]]]  # per craft one [x, y, z] per sphere [m], orbit frame
# max_abs_voltage_kV = 30.0      # largest |potential| a craft holds [kV]; commands are clipped to it
# charging_time_constant_s = 60.0  # first-order lag of the realised charge [s]
# max_abs_current_uA = 1.0       # emitter current limit [uA]: |dq/dt| <= I_max
# (and in [requirements]: max_abs_voltage_kV = 30.0, min_lag_margin = 2.0)

# [libration]                    # damp the out-of-plane libration by modulating the separation (PD, LQR)
# enabled = true
# amplitude = 0.008              # peak separation reference dL_ref/L_ref at full gain
# on_rad = 0.025                 # full gain above this libration amplitude [rad]
# off_rad = 0.02                 # no modulation below it [rad]
# ramp = "linear"                # or "smoothstep"

# [manoeuvre]                    # a reconfiguration: nonlinear MPC against the law tracking a reference
# target_separation_m = 30.0     # the new separation [m], within a factor 3 of separation_m
# duration_orbits = 2.0
# control_period_s = 600.0       # charges held this long [s]
# horizon_orbits = 0.5           # the NMPC's prediction horizon [orbits]
# settle_orbits = 0.5            # flown after the manoeuvre [orbits]
# reference = "minimum-jerk"     # or "cosine": the tracked reference
# max_abs_charge_uC = 2.0        # bound on |q| [uC] (else [charge], else 1.5 x the reference's peak)
# weight_separation = 1.0        # cost weights; weight_separation_rate, weight_angle, weight_angle_rate,
# weight_charge = 0.1            # weight_terminal likewise (1, 1, 1, 1)
'''
