"""Invariant-shape design files (the ``[shape]`` kind of `lincoulomb.designs`).

::

    name = "hogan2010-elliptic"
    [formation]
    masses_kg = [100.0, 75.0, 50.0]       # m1, m2, m3; craft 2 flies in the middle
    debye_length_m = 200.0                # optional; no shielding when absent
    coulomb_constant = 8.99e9             # optional
    [shape]
    separations_m = [50.0, 25.0]          # r12, r23 (the apoapsis values of an elliptic shape)
    periapsis_separations_m = [40.0, 20.0]  # optional: elliptic shape, same r23/r12
    period_s = 14400.0
    [charge]                              # optional
    max_abs_uC = 15.0
    [simulation]                          # optional
    periods = 3.0
    samples_per_period = 400
    [requirements]                        # optional
    max_ratio_error = 1e-5
    max_collinearity_error_m = 5e-4       # default 1e-5 r12
    max_separation_error_m = 5e-4         # default 1e-5 r12

A held shape (`lincoulomb.invariant.hold`) adds::

    [control]
    law = "lqr"                           # discrete LQR on the exact sampled in-plane shape model
    max_separation_error_m = 0.05         # Bryson: allowed r12, r23 and line-distance error (1e-3 r12)
    charge_margin = 0.1                   # Bryson: allowed charge change / largest design charge
    # or q_diag = [6 values], r_diag = [3 values] (scaled units, see the README)
    control_period_s = 144.0              # default P / 100; P must be a whole number of periods
    method = "frozen"                     # elliptic: "frozen" (a DARE per phase) or "periodic"
    momentum_feedforward = true
    bending_damper = 0.5                  # fraction of the charge margin for the out-of-plane damper
    [hold]                                # optional: the nonlinear proof
    periods = 20.0
    separation_errors_m = [0.05, -0.03]
    bend_rad = 1e-3
    out_of_plane_bend_rad = 1e-3
    angular_momentum_error = 1e-3
    capture = true
    capture_periods = 5.0
    [requirements]
    hold_max_separation_error_m = 0.05    # and hold_max_ratio_error, hold_max_collinearity_error_m,
                                          # hold_max_saturated_fraction, min_capture_m, max_floquet_multiplier

Every error is a `DesignFileError` naming the key; the bounds are the README's.
"""

from ..core.designfile import Table, context
from .params import ControlSettings, HoldLimits, HoldSettings, InvariantDesign, InvariantShape, VerificationSettings

__all__ = ["TEMPLATE", "HELD_TEMPLATE", "invariant_from_dict"]

#: Largest samples of a verification window (periods x samples_per_period).
MAX_SAMPLES = 1_000_000

TOP_KEYS = ("name", "formation", "shape", "charge", "simulation", "requirements", "control", "hold")
CONTROL_KEYS = ("law", "max_separation_error_m", "charge_margin", "q_diag", "r_diag", "control_period_s", "method",
                "momentum_feedforward", "bending_damper")
HOLD_KEYS = ("periods", "separation_errors_m", "bend_rad", "out_of_plane_bend_rad", "angular_momentum_error",
             "capture", "capture_periods")
#: Control steps per period a design may ask for.
MIN_STEPS, MAX_STEPS = 8, 10_000
#: Largest closed-loop control steps of one run (periods x steps).
MAX_RUN_STEPS = 1_000_000

# constructor argument -> design-file key, so constructor errors name what the user wrote
_FORMATION = {"masses": "masses_kg", "debye_length": "debye_length_m", "coulomb_constant": "coulomb_constant"}
_SHAPE = {"separations": "separations_m", "periapsis_separations": "periapsis_separations_m", "period": "period_s",
          "shape": "separations_m"}
_SETTINGS = {"periods": "periods", "samples_per_period": "samples_per_period"}
_LIMITS = {"max_ratio_error": "max_ratio_error", "max_collinearity_error": "max_collinearity_error_m",
           "max_separation_error": "max_separation_error_m"}
_HOLD_LIMITS = {"max_ratio_error": "hold_max_ratio_error", "max_separation_error": "hold_max_separation_error_m",
                "max_collinearity_error": "hold_max_collinearity_error_m",
                "max_saturated_fraction": "hold_max_saturated_fraction", "min_capture": "min_capture_m",
                "max_floquet_multiplier": "max_floquet_multiplier"}
_CONTROL = {"law": "law", "max_separation_error": "max_separation_error_m", "charge_margin": "charge_margin",
            "q_weights": "q_diag", "r_weights": "r_diag", "steps": "control_period_s", "method": "method",
            "momentum_feedforward": "momentum_feedforward", "bending_damper": "bending_damper"}
_HOLD = {"periods": "periods", "separation_errors": "separation_errors_m", "bend": "bend_rad",
         "out_of_plane_bend": "out_of_plane_bend_rad", "angular_momentum_error": "angular_momentum_error",
         "capture": "capture", "capture_periods": "capture_periods"}


def invariant_from_dict(data, path=None):
    """Validate a parsed invariant-shape design file and return its `InvariantDesign`."""
    top = Table(data, "", TOP_KEYS)
    name = top.design_name()

    f = top.table("formation", ("masses_kg", "debye_length_m", "coulomb_constant"), required=True)
    masses = f.numbers("masses_kg", required=True, count=3, minimum=1e-3, maximum=1e9)
    k_c = f.number("coulomb_constant", minimum=1e9, maximum=1e11)

    s = top.table("shape", ("separations_m", "periapsis_separations_m", "period_s"), required=True)
    separations = s.numbers("separations_m", required=True, count=2, minimum=1e-3, maximum=1e7)
    periapsis = s.numbers("periapsis_separations_m", count=2, minimum=1e-3, maximum=1e7)
    period = s.number("period_s", required=True, minimum=1.0, maximum=1e12)
    debye = f.number("debye_length_m", positive=True)
    if debye is not None and debye < sum(separations) / 50.0:
        raise f.error("debye_length_m", f"must be at least (r12 + r23) / 50 = {sum(separations) / 50:.4g} m (the "
                                        f"shielded forces would vanish), got {debye!r}")

    bound = None
    c = top.table("charge", ("max_abs_uC",))
    if c is not None:
        uc = c.number("max_abs_uC", minimum=1e-6, maximum=1e6)
        bound = None if uc is None else uc * 1e-6

    settings = {}
    sim = top.table("simulation", ("periods", "samples_per_period"))
    if sim is not None:
        settings["periods"] = sim.number("periods", default=3.0, positive=True, maximum=100.0)
        settings["samples_per_period"] = sim.integer("samples_per_period", default=400, minimum=8, maximum=100_000)
        if settings["periods"] * settings["samples_per_period"] > MAX_SAMPLES:
            raise sim.error("samples_per_period", f"gives periods x samples_per_period = "
                                                  f"{settings['periods'] * settings['samples_per_period']:.4g} "
                                                  f"samples; at most {MAX_SAMPLES:g}")
    req = top.table("requirements", tuple(_LIMITS.values()) + tuple(_HOLD_LIMITS.values()))
    if req is not None:
        for field, key in _LIMITS.items():
            value = req.number(key, positive=True, maximum=1e6)
            if value is not None:
                settings[field] = value

    extra = {} if k_c is None else {"coulomb_constant": k_c}
    with context(s, _SHAPE, f, _FORMATION):
        shape = InvariantShape(tuple(masses), tuple(separations), period,
                               None if periapsis is None else tuple(periapsis), debye, **extra)
    with context(top, {}, sim, _SETTINGS, req, _LIMITS):
        verification = VerificationSettings(**settings)
    held = _control(top, req, shape)
    with context(top, {}, c, {"max_abs_charge": "max_abs_uC"}):
        return InvariantDesign(name, shape, bound, verification, *held)


def _control(top, req, shape):
    """(ControlSettings, HoldSettings, HoldLimits) of the ``[control]``, ``[hold]`` and hold requirements."""
    ctl = top.table("control", CONTROL_KEYS)
    hold = top.table("hold", HOLD_KEYS)
    hold_req = [k for k in _HOLD_LIMITS.values() if req is not None and req.has(k)]
    if ctl is None:
        if hold is not None:
            raise top.error("hold", "the nonlinear proof of a held shape needs a [control] section")
        if hold_req:
            raise req.error(hold_req[0], "is a requirement of a held shape; add a [control] section")
        return None, HoldSettings(), HoldLimits()
    if shape.elliptic and shape.debye_length is not None:
        raise ctl.error("law", "an elliptic shape under Debye shielding is not an invariant shape (its charges are "
                               "designed for vacuum), so there is no design orbit to hold; remove debye_length_m")
    values = {"law": ctl.string("law", required=True, choices=("lqr",)),
              "method": ctl.string("method", default="frozen", choices=("frozen", "periodic")),
              "momentum_feedforward": ctl.boolean("momentum_feedforward", default=True),
              "bending_damper": ctl.number("bending_damper", default=0.0, minimum=0.0, maximum=0.95)}
    weights = [ctl.has("q_diag"), ctl.has("r_diag")]
    bryson = [ctl.has("max_separation_error_m"), ctl.has("charge_margin")]
    if any(weights):
        if ctl.has("max_separation_error_m"):
            raise ctl.error("max_separation_error_m", "is a Bryson limit; give q_diag and r_diag, or "
                                                      "max_separation_error_m and charge_margin")
        values["q_weights"] = tuple(ctl.numbers("q_diag", required=True, count=6, minimum=0.0, maximum=1e12))
        values["r_weights"] = tuple(ctl.numbers("r_diag", required=True, count=3, minimum=1e-12, maximum=1e12))
    r12 = shape.separations[0]
    if bryson[0] or not any(weights):
        values["max_separation_error"] = ctl.number("max_separation_error_m", minimum=1e-6 * r12, maximum=r12)
    values["charge_margin"] = ctl.number("charge_margin", default=0.1, minimum=1e-3, maximum=10.0)
    period = ctl.number("control_period_s", positive=True)
    if period is not None:
        steps = shape.period / period
        if not MIN_STEPS <= steps <= MAX_STEPS:
            raise ctl.error("control_period_s", f"gives {steps:.6g} control steps per period; {MIN_STEPS} to "
                                                f"{MAX_STEPS} (the period is {shape.period:g} s)")
        if abs(steps - round(steps)) > 1e-6 * steps:
            raise ctl.error("control_period_s", f"must divide the period {shape.period:g} s into whole control "
                                                f"steps; {period:g} s gives {steps:.6g}")
        values["steps"] = int(round(steps))
    h = {}
    if hold is not None:
        h["periods"] = hold.number("periods", default=20.0, positive=True, maximum=1000.0)
        seps = hold.numbers("separation_errors_m", count=2, minimum=-0.5 * min(shape.periapsis),
                            maximum=0.5 * min(shape.periapsis))
        if seps is not None:
            h["separation_errors"] = tuple(seps)
        for field, key, limit in (("bend", "bend_rad", 1.0), ("out_of_plane_bend", "out_of_plane_bend_rad", 1.0),
                                  ("angular_momentum_error", "angular_momentum_error", 0.5)):
            value = hold.number(key, minimum=-limit, maximum=limit)
            if value is not None:
                h[field] = value
        h["capture"] = hold.boolean("capture", default=True)
        h["capture_periods"] = hold.number("capture_periods", default=5.0, minimum=1.0, maximum=100.0)
    steps = values.get("steps", 100)
    for field, length in (("periods", h.get("periods", 20.0)), ("capture_periods", h.get("capture_periods", 5.0))):
        if length * steps > MAX_RUN_STEPS:
            raise hold.error(field, f"gives {length * steps:.4g} control steps in one run; at most {MAX_RUN_STEPS:g}")
    limits = {}
    for field, key in _HOLD_LIMITS.items():
        if key in hold_req:
            if field == "max_saturated_fraction":
                limits[field] = req.number(key, minimum=0.0, maximum=1.0)
            elif field == "max_floquet_multiplier":
                limits[field] = req.number(key, positive=True, maximum=1.0)
            else:
                limits[field] = req.number(key, positive=True, maximum=1e6)
    with context(ctl, _CONTROL):
        control = ControlSettings(**values)
    with context(top, {}, hold, _HOLD):
        settings = HoldSettings(**h)
    with context(top, {}, req, _HOLD_LIMITS):
        return control, settings, HoldLimits(**limits)


#: The commented template `lincoulomb init invariant NAME` writes; as written it is Hogan & Schaub's
#: circular example (Tables 1-2) and passes `lincoulomb invariant`.
TEMPLATE = '''# A three-craft collinear invariant shape for lincoulomb (written by `lincoulomb init invariant`).
# Hogan & Schaub (2010): constant charges hold a spinning collinear shape in deep space.
# SI units, the unit in each key. Optional keys are commented out at their defaults.
# Design and verify it with `lincoulomb invariant {file}`; report: `lincoulomb report {file}`.
name = "{name}"                  # names the output folders

[formation]
masses_kg = [100.0, 75.0, 50.0]  # m1, m2, m3 [kg]; craft 2 flies between craft 1 and craft 3
# debye_length_m = 200.0         # plasma Debye length [m] (vacuum if absent); compensated for circular shapes
# coulomb_constant = 8.99e9      # k_c [N m^2/C^2]

[shape]
separations_m = [50.0, 25.0]     # r12, r23 [m]: fixed (circular) or at apoapsis (elliptic)
# periapsis_separations_m = [40.0, 20.0]   # r12, r23 at periapsis for an elliptic shape (same r23/r12)
period_s = 14400.0               # period of the spin [s]

# [charge]
# max_abs_uC = 15.0              # bound on every |q| [uC]; below the optimum the check fails with how far

[simulation]
periods = 3.0                    # verification window, centred on the design state [periods], at most 100
samples_per_period = 400         # output samples per period

# [requirements]
# max_ratio_error = 1e-5         # |r23/r12 - chi| over the window
# max_collinearity_error_m = 5e-4  # distance of craft 2 from the line 1-3 [m] (default 1e-5 r12)
# max_separation_error_m = 5e-4  # departure of r12, r23 from the design [m] (default 1e-5 r12)
# The held shape (needs [control]), over the last 2 periods of every case of the nonlinear proof:
# hold_max_ratio_error = 1e-3    # |r23/r12 - chi| (default: the control's separation error / r12)
# hold_max_separation_error_m = 0.05   # error of r12, r23 [m] (default: max_separation_error_m of [control])
# hold_max_collinearity_error_m = 0.05 # craft 2 from the line 1-3 [m] (default: the same)
# hold_max_saturated_fraction = 0.1    # control steps whose allocation saturates (no limit by default)
# min_capture_m = 1.0            # the capture search must hold at least this initial craft displacement [m]
# max_floquet_multiplier = 0.1   # largest |multiplier| of the sampled closed loop per period (default: below 1)

# Hold the shape by charge feedback (the shape is open-loop unstable): uncomment [control], and [hold]
# for the nonlinear proof (a few seconds; the capture search a minute more).
# [control]
# law = "lqr"                    # discrete LQR on the exact sampled in-plane shape model (the only law)
# max_separation_error_m = 0.05  # Bryson: r12, r23 and craft 2's distance from the line [m] (default 1e-3 r12)
# charge_margin = 0.1            # Bryson: each charge may move by this fraction of the largest
# # q_diag = [6 values], r_diag = [3 values]   # LQR weights instead of Bryson's (scaled units, see the README)
# control_period_s = 144.0       # default P / 100; must divide the period into 8 to 10000 steps
# method = "frozen"              # elliptic shapes: one DARE per phase, or "periodic" (the exact periodic LQR)
# momentum_feedforward = true    # feed the angular-momentum mismatch forward
# bending_damper = 0.5           # fraction of the margin that damps the out-of-plane bending (0: off), below 1
#
# [hold]                         # the nonlinear proof; every key optional
# periods = 20.0                 # length of every closed-loop run [periods]
# separation_errors_m = [0.05, -0.03]  # initial dr12, dr23 of the in-plane case [m]
# bend_rad = 1e-3                # initial in-plane bend [rad]
# out_of_plane_bend_rad = 1e-3   # initial out-of-plane bend [rad] (0 skips the case)
# angular_momentum_error = 1e-3  # relative angular-momentum mismatch (0 skips the case)
# capture = false                # search the largest in-plane error the loop still captures (slow)
# capture_periods = 5.0          # length of each capture run [periods]
'''


def _held_template(template):
    """The invariant template with its ``[control]`` and ``[hold]`` tables switched on."""
    lines = template.replace("lincoulomb init invariant", "lincoulomb init held").splitlines()
    start = next(k for k, line in enumerate(lines) if line.startswith("# [control]"))
    head = [line for line in lines[:start] if not line.startswith("# Hold the shape") and
            not line.startswith("# for the nonlinear proof")]
    body = []
    for line in lines[start:]:
        if line.startswith("# # "):
            body.append(line[2:])
        elif line == "#":
            body.append("")
        elif line.startswith("# "):
            body.append(line[2:])
        else:
            body.append(line)
    return "\n".join(head + ["# The shape is open-loop unstable: a discrete LQR on the charge products holds it."]
                     + body) + "\n"


#: The commented template `lincoulomb init held NAME` writes: Hogan & Schaub's circular shape held by the sampled
#: discrete LQR, with the nonlinear proof (no capture search); it passes `lincoulomb invariant`.
HELD_TEMPLATE = _held_template(TEMPLATE)
