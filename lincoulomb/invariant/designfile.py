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

Every error is a `DesignFileError` naming the key; the bounds are the README's.
"""

from ..core.designfile import DesignKind, Table, context
from .params import InvariantDesign, InvariantShape, VerificationSettings

__all__ = ["KIND", "invariant_from_dict", "load_invariant_design"]

#: Largest samples of a verification window (periods x samples_per_period).
MAX_SAMPLES = 1_000_000

TOP_KEYS = ("name", "formation", "shape", "charge", "simulation", "requirements")

# constructor argument -> design-file key, so constructor errors name what the user wrote
_FORMATION = {"masses": "masses_kg", "debye_length": "debye_length_m", "coulomb_constant": "coulomb_constant"}
_SHAPE = {"separations": "separations_m", "periapsis_separations": "periapsis_separations_m", "period": "period_s",
          "shape": "separations_m"}
_SETTINGS = {"periods": "periods", "samples_per_period": "samples_per_period"}
_LIMITS = {"max_ratio_error": "max_ratio_error", "max_collinearity_error": "max_collinearity_error_m",
           "max_separation_error": "max_separation_error_m"}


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
    req = top.table("requirements", tuple(_LIMITS.values()))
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
    with context(top, {}, c, {"max_abs_charge": "max_abs_uC"}):
        return InvariantDesign(name, shape, bound, verification)


def load_invariant_design(path):
    """Load an invariant-shape design file (TOML) into an `InvariantDesign`."""
    from ..designs import load_design

    return load_design(path, "invariant")


def _is_invariant(data):
    return "shape" in data


KIND = DesignKind("invariant", "three-craft invariant shape", _is_invariant, invariant_from_dict)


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
'''
