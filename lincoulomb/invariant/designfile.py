"""Invariant-shape design files (the ``[shape]`` kind of `lincoulomb.designfile`).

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

Every error is a `DesignFileError` naming the key.
"""

from ..designfile import Table, load_design
from ..errors import DesignFileError, ParameterError
from .design import InvariantDesign, InvariantShape, VerificationSettings

__all__ = ["invariant_from_dict", "load_invariant_design"]

# dataclass field -> design-file key, so constructor errors name what the user wrote
_KEYS = {
    "masses": "formation.masses_kg",
    "debye_length": "formation.debye_length_m",
    "coulomb_constant": "formation.coulomb_constant",
    "separations": "shape.separations_m",
    "periapsis_separations": "shape.periapsis_separations_m",
    "period": "shape.period_s",
    "max_abs_charge": "charge.max_abs_uC",
    "periods": "simulation.periods",
    "samples_per_period": "simulation.samples_per_period",
    "max_ratio_error": "requirements.max_ratio_error",
    "max_collinearity_error": "requirements.max_collinearity_error_m",
    "max_separation_error": "requirements.max_separation_error_m",
}


def _build(cls, *args, **kwargs):
    try:
        return cls(*args, **kwargs)
    except DesignFileError:
        raise
    except ParameterError as exc:
        raise DesignFileError(_KEYS.get(exc.field, exc.field), exc.message) from None


def invariant_from_dict(data, path=None):
    """Validate a parsed invariant-shape design file and return its `InvariantDesign`."""
    top = Table(data)
    name = top.design_name()

    f = top.table("formation", required=True)
    masses = f.numbers("masses_kg", required=True, count=3, positive=True)
    debye = f.number("debye_length_m", positive=True)
    k_c = f.number("coulomb_constant", positive=True)
    f.finish()

    s = top.table("shape", required=True)
    separations = s.numbers("separations_m", required=True, count=2, positive=True)
    periapsis = s.numbers("periapsis_separations_m", count=2, positive=True)
    period = s.number("period_s", required=True, positive=True)
    s.finish()

    bound = None
    c = top.table("charge")
    if c is not None:
        uc = c.number("max_abs_uC", positive=True)
        bound = None if uc is None else uc * 1e-6
        c.finish()

    settings = {}
    sim = top.table("simulation")
    if sim is not None:
        settings["periods"] = sim.number("periods", default=3.0, positive=True)
        if settings["periods"] > 100:
            raise sim.error("periods", f"must be at most 100 (the open-loop instability makes longer windows "
                                       f"meaningless), got {settings['periods']!r}")
        settings["samples_per_period"] = sim.integer("samples_per_period", default=400, minimum=8)
        if settings["samples_per_period"] > 100000:
            raise sim.error("samples_per_period", f"must be at most 100000, got {settings['samples_per_period']!r}")
        sim.finish()
    req = top.table("requirements")
    if req is not None:
        for key, field in (("max_ratio_error", "max_ratio_error"),
                           ("max_collinearity_error_m", "max_collinearity_error"),
                           ("max_separation_error_m", "max_separation_error")):
            value = req.number(key, positive=True)
            if value is not None:
                settings[field] = value
        req.finish()
    top.finish()

    extra = {} if k_c is None else {"coulomb_constant": k_c}
    shape = _build(InvariantShape, tuple(masses), tuple(separations), period,
                   None if periapsis is None else tuple(periapsis), debye, **extra)
    verification = _build(VerificationSettings, **settings)
    return _build(InvariantDesign, name, shape, bound, verification)


def load_invariant_design(path):
    """Load an invariant-shape design file (TOML) into an `InvariantDesign`."""
    return load_design(path, "invariant")
