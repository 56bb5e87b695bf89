"""Design files: TOML in, validated parameter objects out.

A design file holds SI values with the unit in the key name. Every problem is
reported as a `DesignFileError` naming the key (``formation.masses_kg: must
have 2 values``); unknown keys are errors too, so a typo never goes unnoticed.

Two-craft tether design (`load_tether_design`)::

    name = "natarajan2006"
    [formation]
    masses_kg = [150.0, 150.0]
    separation_m = 25.0
    orbit_rate_rad_s = 7.2915e-5      # or orbit_radius_m
    coulomb_constant = 8.99e9         # optional
    debye_length_m = 1000.0           # optional, no shielding by default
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
"""

import contextlib
import math
import tomllib
from pathlib import Path

from .design import INTEGRATORS, REFERENCE_CHARGES, InitialState, Requirements, SimulationSettings, TetherDesign
from .errors import DesignFileError, ParameterError
from .formation import TwoCraftFormation
from .laws import LQRLaw, PDLaw

__all__ = ["Table", "read_design_file", "design_kind", "load_design", "load_tether_design", "context"]


def read_design_file(path):
    """Parse a TOML design file into a dict; errors name the file."""
    path = Path(path)
    try:
        with path.open("rb") as handle:
            return tomllib.load(handle)
    except FileNotFoundError:
        raise DesignFileError(str(path), "no such design file") from None
    except IsADirectoryError:
        raise DesignFileError(str(path), "is a directory, not a design file") from None
    except PermissionError:
        raise DesignFileError(str(path), "cannot be read (permission denied)") from None
    except UnicodeDecodeError:
        raise DesignFileError(str(path), "is not UTF-8 text") from None
    except tomllib.TOMLDecodeError as exc:
        raise DesignFileError(str(path), f"invalid TOML: {exc}") from None


@contextlib.contextmanager
def context(prefix):
    """Re-raise a `ParameterError` from a constructor as a `DesignFileError` under ``prefix``."""
    try:
        yield
    except DesignFileError:
        raise
    except ParameterError as exc:
        raise DesignFileError(f"{prefix}.{exc.field}" if prefix else exc.field, exc.message) from None


class Table:
    """Typed, tracked access to one TOML table; `finish` rejects keys nobody read."""

    def __init__(self, data, prefix=""):
        if not isinstance(data, dict):
            raise DesignFileError(prefix or "design", "must be a table")
        self.data = data
        self.prefix = prefix
        self.seen = set()

    def key(self, name):
        return f"{self.prefix}.{name}" if self.prefix else name

    def error(self, name, message):
        return DesignFileError(self.key(name), message)

    def has(self, name):
        return name in self.data

    def raw(self, name, required=False, default=None):
        self.seen.add(name)
        if name not in self.data:
            if required:
                raise self.error(name, "missing required key")
            return default
        return self.data[name]

    def table(self, name, required=False):
        """Sub-table ``name`` as a `Table` (None when absent and optional)."""
        value = self.raw(name, required)
        if value is None:
            return None
        if not isinstance(value, dict):
            raise self.error(name, "must be a table ([section])")
        return Table(value, self.key(name))

    def string(self, name, required=False, default=None, choices=None):
        value = self.raw(name, required, default)
        if value is None:
            return None
        if not isinstance(value, str):
            raise self.error(name, f"must be a string, got {value!r}")
        if choices is not None and value not in choices:
            raise self.error(name, f"must be one of {', '.join(repr(c) for c in choices)}, got {value!r}")
        return value

    def _number(self, name, value):
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise self.error(name, f"must be a number, got {value!r}")
        value = float(value)
        if not math.isfinite(value):
            raise self.error(name, f"must be finite, got {value!r}")
        return value

    def number(self, name, required=False, default=None, positive=False, nonnegative=False):
        value = self.raw(name, required, default)
        if value is None:
            return None
        value = self._number(name, value)
        if positive and value <= 0:
            raise self.error(name, f"must be positive, got {value!r}")
        if nonnegative and value < 0:
            raise self.error(name, f"must not be negative, got {value!r}")
        return value

    def integer(self, name, required=False, default=None, minimum=None):
        value = self.raw(name, required, default)
        if value is None:
            return None
        if isinstance(value, bool) or not isinstance(value, int):
            raise self.error(name, f"must be an integer, got {value!r}")
        if minimum is not None and value < minimum:
            raise self.error(name, f"must be at least {minimum}, got {value!r}")
        return value

    def numbers(self, name, required=False, count=None, min_count=None, positive=False):
        value = self.raw(name, required)
        if value is None:
            return None
        if not isinstance(value, list):
            raise self.error(name, f"must be a list of numbers, got {value!r}")
        if count is not None and len(value) != count:
            raise self.error(name, f"must have {count} values, got {len(value)}")
        if min_count is not None and len(value) < min_count:
            raise self.error(name, f"must have at least {min_count} values, got {len(value)}")
        out = [self._number(name, v) for v in value]
        if positive and any(v <= 0 for v in out):
            raise self.error(name, f"values must be positive, got {value!r}")
        return out

    def design_name(self, name="name"):
        """The design's name: it names output folders, so it must be a plain file name."""
        value = self.string(name, required=True)
        if not value.strip() or value in (".", "..") or any(c in value for c in "/\\\0") or value.startswith("."):
            raise self.error(name, f"must be a plain file name (no path separators, not empty or hidden), got {value!r}")
        return value

    def one_of(self, *names):
        """Name of the single key present among ``names``; error if none or several."""
        present = [n for n in names if n in self.data]
        if len(present) != 1:
            listed = " or ".join(self.key(n) for n in names)
            what = "missing" if not present else "conflicting"
            raise DesignFileError(listed, f"{what}: give exactly one of them")
        return present[0]

    def finish(self):
        unknown = sorted(set(self.data) - self.seen)
        if unknown:
            raise self.error(unknown[0], "unknown key")


def design_kind(data):
    """Which capability a parsed design file is for, from its sections.

    ``"invariant"`` (three-craft collinear shape) when it has a ``[shape]`` table,
    ``"barycenter"`` (orbit-element barycenter) when it has a ``[chief]`` table,
    ``"tether"`` (two-craft Coulomb tether) otherwise.
    """
    if "shape" in data:
        return "invariant"
    if "chief" in data:
        return "barycenter"
    return "tether"


def _loader(kind):
    if kind == "invariant":
        from .invariant.designfile import invariant_from_dict
        return invariant_from_dict
    if kind == "barycenter":
        from .barycenter.designfile import barycenter_from_dict
        return barycenter_from_dict
    return _tether_from_dict


def load_design(path, kind=None):
    """Load a design file and return the parameter object of its kind.

    Parameters
    ----------
    path : path-like
    kind : {"tether", "invariant", "barycenter"}, optional
        The kind the caller needs; a file of another kind is a `DesignFileError`.
    """
    data = read_design_file(path)
    found = design_kind(data)
    if kind is not None and found != kind:
        names = {"tether": "two-craft tether", "invariant": "three-craft invariant shape",
                 "barycenter": "orbit-element barycenter"}
        def a(noun):
            return f"{'an' if noun[0] in 'aeiou' else 'a'} {noun}"
        raise DesignFileError(str(path), f"is {a(names[found])} design, not {a(names[kind])} design")
    return _loader(found)(data, Path(path))


def load_tether_design(path):
    """Load a two-craft tether design file into a `lincoulomb.design.TetherDesign`."""
    return load_design(path, "tether")


def _formation(t):
    masses = t.numbers("masses_kg", required=True, count=2, positive=True)
    separation = t.number("separation_m", required=True, positive=True)
    k_c = t.number("coulomb_constant", positive=True)
    extra = {} if k_c is None else {"coulomb_constant": k_c}
    debye = t.number("debye_length_m", positive=True)
    if debye is not None:
        extra["debye_length"] = debye
    which = t.one_of("orbit_rate_rad_s", "orbit_radius_m")
    with context(t.prefix):
        if which == "orbit_rate_rad_s":
            rate = t.number("orbit_rate_rad_s", required=True, positive=True)
            formation = TwoCraftFormation(masses[0], masses[1], separation, rate, **extra)
        else:
            radius = t.number("orbit_radius_m", required=True, positive=True)
            formation = TwoCraftFormation.from_orbit_radius(masses[0], masses[1], separation, radius, **extra)
    t.finish()
    return formation


def _law(t, formation):
    law = t.string("law", required=True, choices=("pd", "lqr"))
    with context(t.prefix):
        if law == "pd":
            if t.has("n") or t.has("alpha"):
                n = t.number("n", required=True)
                alpha = t.number("alpha", required=True)
                if t.has("c1") or t.has("c2"):
                    raise t.error("c1", "give either n and alpha or c1 and c2, not both")
                result = PDLaw.from_n_alpha(n, alpha)
            else:
                result = PDLaw(t.number("c1", required=True), t.number("c2", required=True))
        elif t.has("q_diag") or t.has("r"):
            result = LQRLaw.from_weights(t.numbers("q_diag", required=True, count=4), t.number("r", required=True))
        else:
            result = LQRLaw.from_bryson(formation, t.number("max_dL_m", required=True, positive=True),
                                        t.number("max_psi_rad", required=True, positive=True),
                                        t.number("max_dQ_C2", required=True, positive=True))
    t.finish()
    return result


def _simulation(t):
    initial = InitialState(
        dL=t.number("dL_m", required=True),
        psi=t.number("psi_rad", required=True),
        theta=t.number("theta_rad", required=True),
        dL_dot=t.number("dL_dot_m_s", default=0.0),
        psi_dot=t.number("psi_dot_rad_s", default=0.0),
        theta_dot=t.number("theta_dot_rad_s", default=0.0),
    )
    with context(t.prefix):
        settings = SimulationSettings(
            orbits=t.number("orbits", default=3.0, positive=True),
            samples_per_orbit=t.integer("samples_per_orbit", default=200, minimum=2),
            reference_charge=t.string("reference_charge", default="linearized", choices=REFERENCE_CHARGES),
            control_period=t.number("control_period_s", positive=True),
            integrator=t.string("integrator", default="cvodes", choices=INTEGRATORS),
            rel_tol=t.number("rel_tol", default=1e-10, positive=True),
            abs_tol=t.number("abs_tol", default=1e-12, positive=True),
        )
    t.finish()
    return initial, settings


def _requirements(t):
    if t is None:
        return Requirements()
    req = Requirements(
        min_gain_margin_db=t.number("min_gain_margin_db"),
        min_phase_margin_deg=t.number("min_phase_margin_deg"),
        min_decay_rate_nd=t.number("min_decay_rate_nd"),
        max_settling_orbits=t.number("max_settling_orbits", positive=True),
    )
    t.finish()
    return req


def _tether_from_dict(data, path):
    top = Table(data)
    name = top.design_name()
    formation = _formation(top.table("formation", required=True))
    law = _law(top.table("control", required=True), formation)
    initial, settings = _simulation(top.table("simulation", required=True))
    requirements = _requirements(top.table("requirements"))
    charge = top.table("charge")
    bound = None
    if charge is not None:
        bound = charge.number("max_abs_uC", required=True, positive=True) * 1e-6
        charge.finish()
    alternatives = _alternatives(top.table("report"), path)
    top.finish()
    return TetherDesign(name=name, formation=formation, law=law, initial=initial, simulation=settings,
                        requirements=requirements, max_abs_charge=bound, alternatives=alternatives)


def _alternatives(t, path):
    if t is None:
        return ()
    names = t.raw("alternatives", default=[])
    if not isinstance(names, list) or not all(isinstance(n, str) for n in names):
        raise t.error("alternatives", f"must be a list of design file paths, got {names!r}")
    t.finish()
    # read when a report needs them, so a design file copied elsewhere still checks
    return tuple(str(Path(n) if Path(n).is_absolute() else path.parent / n) for n in names)
