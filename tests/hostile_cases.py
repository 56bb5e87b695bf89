"""Hostile corpus for lincoulomb: bad input exits 2 with one line naming the key, the path or the flag, the gate
never passes what it did not read, and no output lies.

Every design-file case is built by mutating the shipped designs (parsed with tomllib, mutated as a dict and written
back with a small TOML writer), so the corpus follows their content: if a shipped design changes, the
mutations change with it; if a key a mutation needs disappears, `corpus()` fails loudly.

A `Case` is a record

    (id, cls, kind, commands, text | special, expect (allowed exit codes), keys (substrings), ...)

and the helpers below do everything the two drivers (``test_hostile.py``, ``run_corpus.py``) share:
`prepare` lays a case out in a temporary directory, `snapshot` records the directory tree, `judge`
turns (case, command, result, tree before, tree after) into a list of failure labels.

Besides design files, cases lay out hostile surroundings (`Case.special`, `Case.out_state`): folders for
``check DIR`` with entries that cannot be read as designs, an ``--out`` another command wrote, an ``--out``
under a symbolic-link loop, a default destination blocked by a file, names and paths with control
characters or Markdown in them. `judge` holds every run to the rules that do not depend on the case: no
traceback, no exit 3, no raw control character on stdout or stderr, no file outside lincoulomb's own
outputs changed, no message that blames ``--out`` when none was given.

    python hostile_cases.py            # corpus size by class
    python hostile_cases.py --list     # one line per case
    python hostile_cases.py --show ID  # the design text of one case

The designs directory is ``$HOSTILE_DESIGNS`` or the repository's ``designs/``.
"""

import dataclasses
import datetime
import difflib
import hashlib
import math
import os
import re
import shutil
import stat
import sys
import tomllib
from collections import Counter
from pathlib import Path

HERE = Path(__file__).resolve().parent
DESIGNS = Path(os.environ.get("HOSTILE_DESIGNS", HERE.parent / "designs"))

#: The commands beside its own that load a two-craft design (the other kinds have their own command only), in
#: the order the corpus takes them: before ``report``, and after it.
TETHER_COMMANDS = (("simulate", "rootlocus", "compare"), ("robust",))


def _kind_commands():
    """The commands that load each kind of design, from the registry (`lincoulomb.design.KINDS`): the kind's own
    command, the two-craft commands for the tether, ``report`` and ``check``, which take every kind."""
    from lincoulomb.design import KINDS

    def commands(kind):
        before, after = TETHER_COMMANDS if kind.name == "tether" else ((), ())
        return tuple(dict.fromkeys((kind.command, *before, "report", *after, "check")))

    return {kind.name: commands(kind) for kind in KINDS}


#: The commands that load each kind of design.
KIND_COMMANDS = _kind_commands()
ALL_COMMANDS = ("check", "simulate", "rootlocus", "compare", "report", "robust", "invariant", "barycenter", "trio")
#: Commands with an --out option (check has none).
TAKES_OUT = {"simulate", "rootlocus", "compare", "report", "robust", "invariant", "barycenter", "trio"}
#: The base design of each kind (mutations of other shipped designs are used where a key needs them).
BASE = {"tether": "natarajan2006.toml", "invariant": "hogan2010-circular.toml",
        "barycenter": "schaub-kim-table1.toml", "trio": "trio-geo.toml", "tractor": "geo-tractor.toml"}
DESIGN_FILE = "hostile.toml"          # the file name every case is written to
FILE = "{file}"                        # placeholder in `Case.keys`: the design's file name

#: Every valid key of every section, per kind (README "Design files"): the typo cases cover all of them.
SCHEMA = {
    "tether": {
        "": ["name", "formation", "control", "simulation", "requirements", "charge", "report", "libration",
             "manoeuvre", "export"],
        "formation": ["masses_kg", "separation_m", "orbit_rate_rad_s", "orbit_radius_m", "coulomb_constant",
                      "debye_length_m", "debye_model"],
        "control": ["law", "n", "alpha", "c1", "c2", "q_diag", "r", "max_dL_m", "max_psi_rad", "max_dQ_C2",
                    "horizon_steps", "bound_dL_m", "bound_psi_rad"],
        "simulation": ["dL_m", "psi_rad", "theta_rad", "dL_dot_m_s", "psi_dot_rad_s", "theta_dot_rad_s", "orbits",
                       "samples_per_orbit", "reference_charge", "control_period_s", "integrator", "rel_tol",
                       "abs_tol"],
        "requirements": ["min_gain_margin_db", "min_phase_margin_deg", "min_decay_rate_nd", "max_settling_orbits",
                         "min_success_rate", "min_debye_length_m", "min_control_period_s", "max_abs_voltage_kV",
                         "min_lag_margin", "max_libration_rad"],
        "charge": ["max_abs_uC"],
        "report": ["alternatives"],
        "libration": ["enabled", "amplitude", "on_rad", "off_rad", "ramp"],
        "manoeuvre": ["target_separation_m", "duration_orbits", "control_period_s", "horizon_orbits", "settle_orbits",
                      "reference", "max_abs_charge_uC", "weight_separation", "weight_separation_rate", "weight_angle",
                      "weight_angle_rate", "weight_charge", "weight_terminal"],
        "export": ["c"],
        "actuator": ["sphere_radii_m", "sphere_offsets_m", "max_abs_voltage_kV", "charging_time_constant_s",
                     "max_abs_current_uA"],
        "uncertainty": ["samples", "seed", "mass_rel_std", "actuator_gain_std", "charge_bias_std_C2", "noise_L_m",
                        "noise_psi_rad", "noise_L_dot_m_s", "noise_psi_dot_rad_s", "dL_m", "psi_rad", "theta_rad",
                        "dL_dot_m_s", "psi_dot_rad_s", "theta_dot_rad_s", "debye_length_m", "eccentricity",
                        "control_period_s", "settling_band_dL_m", "settling_band_psi_rad"],
    },
    "invariant": {
        "": ["name", "formation", "shape", "charge", "simulation", "requirements", "control", "hold"],
        "formation": ["masses_kg", "debye_length_m", "coulomb_constant"],
        "shape": ["separations_m", "periapsis_separations_m", "period_s"],
        "charge": ["max_abs_uC"],
        "simulation": ["periods", "samples_per_period"],
        "requirements": ["max_ratio_error", "max_collinearity_error_m", "max_separation_error_m",
                         "hold_max_ratio_error", "hold_max_separation_error_m", "hold_max_collinearity_error_m",
                         "hold_max_saturated_fraction", "min_capture_m", "max_floquet_multiplier"],
        "control": ["law", "max_separation_error_m", "charge_margin", "q_diag", "r_diag", "control_period_s",
                    "method", "momentum_feedforward", "bending_damper"],
        "hold": ["periods", "separation_errors_m", "bend_rad", "out_of_plane_bend_rad", "angular_momentum_error",
                 "capture", "capture_periods"],
    },
    "barycenter": {
        "": ["name", "chief", "craft", "study", "momentum"],
        "chief": ["a_m", "e", "i_deg", "raan_deg", "argp_deg", "M_deg", "mu_m3_s2"],
        "craft": ["masses_kg"],
        "study": ["max_separation_m", "steps", "sizing", "eval_M_deg"],
        "momentum": ["masses_kg", "positions_m", "velocities_m_s", "charges_C", "charge_periods_s",
                     "charge_phases_deg", "orbits", "samples", "j2", "debye_length_m", "scales", "coulomb_constant"],
    },
    "trio": {
        "": ["name", "trio", "charge", "control", "hold", "requirements"],
        "trio": ["masses_kg", "separations_m", "orbit_rate_rad_s", "orbit_radius_m", "coulomb_constant"],
        "charge": ["max_abs_uC"],
        "control": ["law", "max_separation_error_m", "max_along_track_error_m", "charge_margin", "q_diag", "r_diag",
                    "control_period_s"],
        "hold": ["orbits", "separation_errors_m", "pitch_rad", "bend_rad", "tilt_rad", "out_of_plane_bend_rad",
                 "capture", "capture_orbits"],
        "requirements": ["hold_max_separation_error_m", "hold_max_pitch_rad", "hold_max_bend_m",
                         "hold_max_saturated_fraction", "min_capture_m", "max_floquet_multiplier"],
    },
    "tractor": {
        "": ["name", "tractor", "simulation", "requirements"],
        "tractor": ["orbit_radius_km", "servicer_mass_kg", "debris_mass_kg", "servicer_radius_m", "debris_radius_m",
                    "separation_m", "servicer_voltage_kV", "debris_voltage_kV", "position", "reorbit_km",
                    "debye_length_m", "servicer_isp_s", "stiffness_gains_per_s2", "damping_gains_per_s",
                    "coulomb_constant"],
        "simulation": ["orbits", "hover_offset_m", "control_period_s"],
        "requirements": ["max_reorbit_days", "max_servicer_thrust_mN", "max_propellant_kg"],
    },
}

#: Plausible values for optional keys no shipped design has (a typo of such a key is added with one).
HINTS = {
    "coulomb_constant": 8.99e9, "debye_length_m": 1000.0, "orbit_radius_m": 4.2164e7, "c1": 12.0, "c2": 4.0,
    "q_diag": [1.0, 0.0, 1.0, 0.0], "r": 1.0, "max_dL_m": 0.5, "max_psi_rad": 0.1, "max_dQ_C2": 6.2e-13,
    "dL_dot_m_s": 0.0, "psi_dot_rad_s": 0.0, "theta_dot_rad_s": 0.0, "samples_per_orbit": 200,
    "reference_charge": "exact", "control_period_s": 600.0, "integrator": "idas", "rel_tol": 1e-10,
    "abs_tol": 1e-12, "min_gain_margin_db": -3.0, "min_phase_margin_deg": 15.0, "max_abs_uC": 1.49,
    "alternatives": ["natarajan2006-optimum.toml"], "periapsis_separations_m": [40.0, 20.0],
    "max_ratio_error": 1e-5, "max_collinearity_error_m": 5e-4, "max_separation_error_m": 5e-4,
    "mu_m3_s2": 3.986004418e14, "eval_M_deg": -19.0, "velocities_m_s": [[0, 0, 0], [0, 0, 0], [0, 0, 0]],
    "debye_length_m_momentum": 100.0, "debye_model": "paper",
}


# ------------------------------------------------------------------------------------------------------------
# TOML writer (tomllib only reads)

_BARE = re.compile(r"^[A-Za-z0-9_-]+$")
_CTRL = re.compile(r'[\x00-\x1f\x7f"\\]')
_ESC = {'"': '\\"', "\\": "\\\\", "\b": "\\b", "\t": "\\t", "\n": "\\n", "\f": "\\f", "\r": "\\r"}


def toml_string(s):
    """A TOML basic string (control characters escaped; fast for long plain strings)."""
    return '"' + _CTRL.sub(lambda m: _ESC.get(m.group(), f"\\u{ord(m.group()):04x}"), s) + '"'


def toml_key(k):
    return k if _BARE.match(k) else toml_string(k)


def toml_value(v):
    if hasattr(v, "__toml__"):            # pre-rendered TOML (e.g. a 1500-deep nesting)
        return v.__toml__()
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        return toml_string(v)
    if isinstance(v, (datetime.datetime, datetime.date, datetime.time)):
        return v.isoformat()
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{toml_key(k)} = {toml_value(x)}" for k, x in v.items()) + "}"
    raise TypeError(f"cannot write {type(v).__name__} as TOML")


def dump_toml(doc):
    """TOML text of a dict: scalars and arrays first, then one [header] per sub-table."""
    lines = []

    def table(d, path):
        for k, v in d.items():
            if not isinstance(v, dict):
                lines.append(f"{toml_key(k)} = {toml_value(v)}")
        for k, v in d.items():
            if isinstance(v, dict):
                sub = path + [k]
                lines.append("")
                lines.append("[" + ".".join(toml_key(p) for p in sub) + "]")
                table(v, sub)

    table(doc, [])
    return "\n".join(lines) + "\n"


# ------------------------------------------------------------------------------------------------------------
# shipped designs and dict mutations

def shipped(name):
    """Parsed shipped design (a fresh deep copy)."""
    with open(DESIGNS / name, "rb") as handle:
        return tomllib.load(handle)


def shipped_names():
    return sorted(p.name for p in DESIGNS.glob("*.toml"))


def _split(path):
    return path.split(".") if path else []


def _parent(doc, path, create=False):
    parts = _split(path)
    d = doc
    for p in parts[:-1]:
        if p not in d:
            if not create:
                raise KeyError(f"{path}: no table {p!r} in the shipped design (has it changed?)")
            d[p] = {}
        d = d[p]
    return d, parts[-1]


def get(doc, path):
    d, k = _parent(doc, path)
    if k not in d:
        raise KeyError(f"{path}: not in the shipped design (has it changed?)")
    return d[k]


def set_(doc, path, value, create=False):
    d, k = _parent(doc, path, create=True)
    if not create and k not in d:
        raise KeyError(f"{path}: not in the shipped design (has it changed?)")
    d[k] = value
    return doc


def delete(doc, path):
    d, k = _parent(doc, path)
    del d[k]
    return doc


def rename(doc, path, new):
    """Rename the key at ``path`` to ``new``, keeping its place and value."""
    d, k = _parent(doc, path)
    if k not in d:
        raise KeyError(f"{path}: not in the shipped design (has it changed?)")
    items = [(new if kk == k else kk, vv) for kk, vv in d.items()]
    d.clear()
    d.update(items)
    return doc


def mutate(base, *ops):
    """Deep copy of shipped design ``base`` with ``ops`` applied: (fn, path, arg...) tuples."""
    doc = shipped(base)
    for op in ops:
        fn, *args = op
        fn(doc, *args)
    return doc


# ------------------------------------------------------------------------------------------------------------
# the case record

@dataclasses.dataclass(frozen=True)
class Case:
    id: str
    cls: str                      # class of hostility (see CLASSES)
    kind: str                     # tether, invariant, barycenter or "any"
    commands: tuple               # the commands this case is run with
    text: object = None           # str or bytes of the design file (None for a special)
    special: str = None           # fifo, devzero, devnull, urandom, directory, missing, symlink-loop, bigname
    expect: tuple = (2,)          # allowed exit codes
    keys: tuple = ()              # substrings the stderr line must hold; "a|b" means either; {file} = file name
    suggest: str = None           # for unknown keys: the valid key the message must suggest
    args: tuple = ()              # extra command-line arguments
    designs: tuple = ()           # extra design files (name, text) beside the case's (compare/report several)
    argv: tuple = None            # full argv override ({design}, {out}, {work} placeholders)
    out_state: str = "absent"     # absent, file (a file where --out points), foreign (a non-report directory)
    isolate: bool = False         # run in a forked/child process with a timeout and a memory limit
    legal: bool = False           # a legal design: must not exit 2 and must write its outputs
    slow: bool = False            # takes over 10 s even on a fixed tool (left to -m slow in test_hostile)
    check_html: bool = False      # legal name with HTML in it: report.md/html must escape it
    base: str = None              # the shipped design it was made from
    note: str = ""
    stdout_keys: tuple = ()       # substrings stdout must hold ("a|b" either; {file}, {out}, {work} as in keys)
    out_name: str = "out"         # the --out directory's name under the case's root
    design_file: str = DESIGN_FILE    # the design's file name
    unprivileged: bool = False    # run without capabilities (root's permission checks apply): by subprocess

    def design_bytes(self):
        if isinstance(self.text, bytes):
            return self.text
        if self.text is not None:
            return self.text.encode("utf-8")
        if self.special == "bigname":
            doc = shipped(self.base)
            doc["name"] = "BIGNAME"
            # a TOML literal string: tomllib parses it in about 1 s (a basic string takes 7 s)
            text = dump_toml(doc).replace('"BIGNAME"', "'" + "x" * (50 * 1024 * 1024) + "'", 1)
            return text.encode("utf-8")
        return None


CLASSES = {
    "overflow": "overflow/underflow of derived quantities (extreme values that pass a plain finiteness check)",
    "size": "size keys without bounds (runs that would never end or exhaust memory)",
    "size-extra": "further size keys (beyond the brief's list): list lengths, tolerances",
    "parser": "parser abuse: nesting, special files, encodings, junk, big files",
    "name": "design names that must be refused (control characters, separators, dot names, empty, wrong type)",
    "key": "unknown keys: typos of every key of every section, newline/CR/unicode keys, stray sections",
    "type": "wrong types: strings, booleans, arrays, tables, dates for numbers and the reverse; inf/nan",
    "range": "negative, zero or physically impossible values (L <= 0, orbit inside the Earth, e >= 1, ...)",
    "alternatives": "[report] alternatives escaping the design's directory or of the wrong type",
    "kind": "a design of one kind given to a command of another",
    "flags": "bad command-line flags",
    "multi": "several designs, one bad: nothing may be written",
    "legal-name": "legal but awkward names (mathtext, HTML): must work, be shown literally/escaped",
    "missing-alternative": "a missing alternative: warn and still write the report",
    "exit1": "simulations that fail (exit 1): one reason line, no CasADi WARNING lines",
    "gate-walk": "check DIR over what it cannot read (dangling, device and loop links, pipes, a folder that cannot "
                 "be listed), a link to a folder with a failing design, a link back to the folder, 1000 levels",
    "shared-out": "an --out another command wrote (a report's figures and metrics.json): refused, naming the file",
    "out-path": "--out under a symbolic-link loop; a default destination blocked by a file (named as the default)",
    "init": "init with quotes in the name, a newline in --out, a missing folder: the file loads or nothing is "
            "written",
    "terminal": "control characters in file names and --out paths: no raw escape reaches the terminal, JUnit "
                "stays well-formed XML",
    "markdown": "names that are Markdown (a link, an image, emphasis, a heading): literal in report.md and "
                "compare.md",
    "alternatives-dedup": "[report] alternatives naming one file twice (hostile.toml, ./hostile.toml): one row",
}

#: Classes run by their own tests in test_hostile.py (a signal at a moment, a write that fails, a file changed
#: while it is read): the class and the test that holds it.
SCENARIOS = {
    "provenance": ("a design file changed during the run: the report's SHA-256 is of the bytes it read",
                   "test_a_design_changed_during_the_report_keeps_the_hash_of_what_was_read"),
    "write-failure": ("a full disk, a file too large, stdout or stderr that cannot be written, a folder that "
                      "cannot be written: exit 4 naming the path", "test_a_refused_write_exits_4_naming_the_path"),
    "signal-after-publish": ("SIGTERM just after the new results are in place: the line says they are",
                             "test_a_signal_after_publishing_says_the_new_results_stand"),
    "sighup": ("SIGHUP ends a run like SIGTERM (129, one line, no temporary folder left)",
               "test_sighup_ends_the_run_like_sigterm"),
    "stale-lock": ("the lock a SIGKILLed run left is taken over and removed",
                   "test_a_lock_left_by_a_killed_run_is_taken_over"),
    "early-signal": ("Ctrl-C in the first milliseconds: one line, no traceback from lincoulomb's code",
                     "test_an_early_ctrl_c_prints_no_traceback"),
    "library-warning": ("a library's warning (matplotlib's tight layout): one line, no site-packages path",
                        "test_a_library_warning_is_one_line"),
}


def _case(cases, **kw):
    kind = kw.get("kind")
    kw.setdefault("commands", KIND_COMMANDS.get(kind, ALL_COMMANDS))
    doc = kw.pop("doc", None)
    if doc is not None:
        kw["text"] = dump_toml(doc)
    for k in ("keys", "commands", "expect", "args", "designs"):
        if k in kw and isinstance(kw[k], (str, int)):
            kw[k] = (kw[k],)
    cases.append(Case(**kw))


# ------------------------------------------------------------------------------------------------------------
# typo machinery

def levenshtein(a, b):
    prev = list(range(len(b) + 1))
    for i, ca in enumerate(a, 1):
        cur = [i]
        for j, cb in enumerate(b, 1):
            cur.append(min(prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (ca != cb)))
        prev = cur
    return prev[-1]


def typo(key, valid):
    """A deterministic misspelling of ``key``: two adjacent letters swapped (or a letter dropped)."""
    letters = [i for i in range(len(key) - 1) if key[i].isalpha() and key[i + 1].isalpha() and key[i] != key[i + 1]]
    if len(key) >= 4 and letters:
        mid = len(key) // 2
        i = min(letters, key=lambda i: (abs(i - mid), i))
        t = key[:i] + key[i + 1] + key[i] + key[i + 2:]
    elif len(key) >= 2:
        t = key[:-1] + key[-1].upper() * 2 if key[-1].isalpha() else key + key[-1]
    else:
        t = key.upper() + key.upper()
    assert t != key and t not in valid, (key, t)
    return t


def unique_nearest(wrong, valid, expected):
    """True when ``expected`` is the unambiguous nearest of ``valid`` to ``wrong`` (Levenshtein and difflib)
    and the suggestion can be told from the echo of the wrong key (not a substring of it)."""
    if expected in wrong or len(expected) < 3:
        return False
    dist = sorted((levenshtein(wrong, v), v) for v in valid)
    if dist[0][1] != expected or (len(dist) > 1 and dist[1][0] == dist[0][0]):
        return False
    close = difflib.get_close_matches(wrong, valid, n=1, cutoff=0.6)
    return close == [expected]


def _base_with(kind, section, key):
    """A shipped design of ``kind`` that has ``section.key`` (None if none has it)."""
    names = [BASE[kind]] + [n for n in shipped_names() if n != BASE[kind]]
    for n in names:
        doc = shipped(n)
        if _kind_of(doc) != kind:
            continue
        d = doc.get(section) if section else doc
        if isinstance(d, dict) and key in d:
            return n
    return None


def _kind_of(doc):
    """The kind of a parsed design as the registry detects it (a held shape counts as an invariant one here)."""
    from lincoulomb.design.registry import detect

    kind = detect(doc).name
    return "invariant" if kind == "held" else kind


# ------------------------------------------------------------------------------------------------------------
# the corpus

def corpus():
    cases = []
    _overflow(cases)
    _size(cases)
    _parser(cases)
    _names(cases)
    _keys(cases)
    _types(cases)
    _ranges(cases)
    _alternatives(cases)
    _kinds(cases)
    _flags(cases)
    _multi(cases)
    _legal(cases)
    _exit1(cases)
    _gate(cases)
    _outputs(cases)
    _init(cases)
    _terminal(cases)
    _markdown(cases)
    _dedup(cases)
    ids = Counter(c.id for c in cases)
    dup = [i for i, n in ids.items() if n > 1]
    assert not dup, f"duplicate case ids: {dup}"
    return cases


T, I, B = BASE["tether"], BASE["invariant"], BASE["barycenter"]
LQR, OPT, SAT, ELL = "natarajan2006-lqr.toml", "natarajan2006-optimum.toml", "natarajan2006-saturated.toml", \
    "hogan2010-elliptic.toml"


def _radius(base, value):
    """The formation of ``base`` given by an orbit radius instead of the rate."""
    return ((rename, "formation.orbit_rate_rad_s", "orbit_radius_m"), (set_, "formation.orbit_radius_m", value))


def _overflow(cases):
    def c(id, base, ops, key, kind="tether", **kw):
        _case(cases, id=f"overflow-{id}", cls="overflow", kind=kind, base=base, doc=mutate(base, *ops),
              keys=key, **kw)

    c("orbit-radius-1e308", T, _radius(T, 1e308), "formation.orbit_radius_m")
    c("orbit-radius-1e-200", T, _radius(T, 1e-200), "formation.orbit_radius_m")
    c("orbit-radius-5e-324", T, _radius(T, 5e-324), "formation.orbit_radius_m")
    c("orbit-radius-1e308-lqr", LQR, _radius(LQR, 1e308), "formation.orbit_radius_m")
    c("orbit-rate-1e103-lqr", LQR, [(set_, "formation.orbit_rate_rad_s", 1e103)], "formation.orbit_rate_rad_s")
    c("orbit-rate-1e103-pd", T, [(set_, "formation.orbit_rate_rad_s", 1e103)], "formation.orbit_rate_rad_s")
    c("orbit-rate-1e-300", T, [(set_, "formation.orbit_rate_rad_s", 1e-300)], "formation.orbit_rate_rad_s")
    c("orbit-rate-5e-324-lqr", LQR, [(set_, "formation.orbit_rate_rad_s", 5e-324)], "formation.orbit_rate_rad_s")
    c("bryson-max-dQ-1e154", LQR, [(set_, "control.max_dQ_C2", 1e154)], "control.max_dQ_C2")
    c("bryson-max-dQ-5e-324", LQR, [(set_, "control.max_dQ_C2", 5e-324)], "control.max_dQ_C2")
    c("bryson-max-psi-5e-324", LQR, [(set_, "control.max_psi_rad", 5e-324)], "control.max_psi_rad")
    c("bryson-max-psi-1e308", LQR, [(set_, "control.max_psi_rad", 1e308)], "control.max_psi_rad")
    c("bryson-max-dL-5e-324", LQR, [(set_, "control.max_dL_m", 5e-324)], "control.max_dL_m")
    c("bryson-max-dL-1e308", LQR, [(set_, "control.max_dL_m", 1e308)], "control.max_dL_m")
    weights = [(delete, "control.max_dL_m"), (delete, "control.max_psi_rad"), (delete, "control.max_dQ_C2")]
    c("lqr-q-diag-1e308", LQR, weights + [(set_, "control.q_diag", [1e308, 0.0, 1e308, 0.0], True),
                                          (set_, "control.r", 1.0, True)], "control.q_diag")
    c("lqr-r-5e-324", LQR, weights + [(set_, "control.q_diag", [1.0, 0.0, 1.0, 0.0], True),
                                      (set_, "control.r", 5e-324, True)], "control.r")
    c("pd-n-1e308", T, [(set_, "control.n", 1e308)], "control.n")
    c("pd-alpha-1e308", T, [(set_, "control.alpha", 1e308)], "control.alpha")
    c("pd-c1-1e308", OPT, [(set_, "control.c1", 1e308)], "control.c1")
    c("dL-1e308", T, [(set_, "simulation.dL_m", 1e308)], "simulation.dL_m",
      note="brief: simulation.dL_m = 1e308 in compare (OverflowError today); run with every tether command")
    c("dL-dot-1e308", T, [(set_, "simulation.dL_dot_m_s", 1e308, True)], "simulation.dL_dot_m_s")
    c("psi-dot-1e308", T, [(set_, "simulation.psi_dot_rad_s", 1e308, True)], "simulation.psi_dot_rad_s")
    c("masses-1e308", T, [(set_, "formation.masses_kg", [1e308, 1e308])], "formation.masses_kg")
    c("masses-1e-300", T, [(set_, "formation.masses_kg", [1e-300, 150.0])], "formation.masses_kg")
    c("separation-1e308", T, [(set_, "formation.separation_m", 1e308)], "formation.separation_m")
    c("separation-1e-300", T, [(set_, "formation.separation_m", 1e-300)], "formation.separation_m")
    c("coulomb-constant-1e-308", T, [(set_, "formation.coulomb_constant", 1e-308, True)],
      "formation.coulomb_constant")
    c("coulomb-constant-1e308", T, [(set_, "formation.coulomb_constant", 1e308, True)], "formation.coulomb_constant")
    sep = get(shipped(T), "formation.separation_m")
    c("debye-underflow", T, [(set_, "formation.debye_length_m", sep / 2500.0, True)], "formation.debye_length_m",
      note="shielding factor (1 + L/lambda) exp(-L/lambda) underflows to 0: infinite equilibrium charge")
    c("max-abs-uC-1e200", SAT, [(set_, "charge.max_abs_uC", 1e200)], "charge.max_abs_uC")
    # barycenter
    c("chief-a-1e308", B, [(set_, "chief.a_m", 1e308)], "chief.a_m", kind="barycenter")
    c("chief-a-1e-300", B, [(set_, "chief.a_m", 1e-300)], "chief.a_m", kind="barycenter")
    c("chief-mu-1e308", B, [(set_, "chief.mu_m3_s2", 1e308, True)], "chief.mu_m3_s2", kind="barycenter")
    c("chief-mu-5e-324", B, [(set_, "chief.mu_m3_s2", 5e-324, True)], "chief.mu_m3_s2", kind="barycenter")
    c("craft-masses-1e308", B, [(set_, "craft.masses_kg", [1e308, 1e308])], "craft.masses_kg", kind="barycenter")
    c("study-max-separation-1e308", B, [(set_, "study.max_separation_m", 1e308)], "study.max_separation_m",
      kind="barycenter")
    c("momentum-charges-1e200", B, [(set_, "momentum.charges_C", [1e200, -1e200, 1e200])], "momentum.charges_C",
      kind="barycenter")
    c("momentum-masses-1e308", B, [(set_, "momentum.masses_kg", [1e308, 1e308, 1e308])], "momentum.masses_kg",
      kind="barycenter")
    c("momentum-positions-1e300", B, [(set_, "momentum.positions_m",
                                       [[1e300, 0.0, 0.0], [-1e300, 0.0, 0.0], [0.0, 1e300, 0.0]])],
      "momentum.positions_m", kind="barycenter")
    c("momentum-charge-periods-5e-324", B, [(set_, "momentum.charge_periods_s", [5e-324, 2700.0, 3600.0])],
      "momentum.charge_periods_s", kind="barycenter")
    c("momentum-coulomb-constant-1e308", B, [(set_, "momentum.coulomb_constant", 1e308, True)],
      "momentum.coulomb_constant", kind="barycenter")
    # invariant (extreme designs at 1e+-300)
    for exp in (300, -300):
        v = 10.0 ** exp
        c(f"invariant-masses-1e{exp}", I, [(set_, "formation.masses_kg", [v, v, v])], "formation.masses_kg",
          kind="invariant")
        c(f"invariant-separations-1e{exp}", I, [(set_, "shape.separations_m", [v, v / 2])], "shape.separations_m",
          kind="invariant")
        c(f"invariant-period-1e{exp}", I, [(set_, "shape.period_s", v)], "shape.period_s", kind="invariant")
    c("invariant-periapsis-1e-300", ELL, [(set_, "shape.periapsis_separations_m", [2e-300, 1e-300])],
      "shape.periapsis_separations_m", kind="invariant")
    c("invariant-coulomb-constant-1e-300", I, [(set_, "formation.coulomb_constant", 1e-300, True)],
      "formation.coulomb_constant", kind="invariant")
    c("invariant-debye-1e-300", I, [(set_, "formation.debye_length_m", 1e-300, True)], "formation.debye_length_m",
      kind="invariant")
    c("invariant-max-abs-uC-5e-324", I, [(set_, "charge.max_abs_uC", 5e-324, True)], "charge.max_abs_uC",
      kind="invariant")


def _size(cases):
    def c(id, base, ops, key, kind="tether", cls="size", **kw):
        _case(cases, id=f"{cls}-{id}", cls=cls, kind=kind, base=base, doc=mutate(base, *ops), keys=key,
              isolate=True, **kw)

    c("orbits-1e6", T, [(set_, "simulation.orbits", 1e6)], "simulation.orbits")
    c("orbits-1e300", T, [(set_, "simulation.orbits", 1e300)], "simulation.orbits")
    c("samples-per-orbit-1e9", T, [(set_, "simulation.samples_per_orbit", 10**9, True)],
      "simulation.samples_per_orbit")
    c("samples-per-orbit-1e23", T, [(set_, "simulation.samples_per_orbit", 10**23, True)],
      "simulation.samples_per_orbit", note="beyond TOML's 64-bit integers; tomllib accepts it")
    c("control-period-1e-9", T, [(set_, "simulation.control_period_s", 1e-9, True)], "simulation.control_period_s")
    c("control-period-5e-324", T, [(set_, "simulation.control_period_s", 5e-324, True)],
      "simulation.control_period_s")
    c("control-period-1e-9-saturated", SAT, [(set_, "simulation.control_period_s", 1e-9, True)],
      "simulation.control_period_s")
    c("study-steps-1e8", B, [(set_, "study.steps", 10**8)], "study.steps", kind="barycenter")
    c("momentum-samples-1e8", B, [(set_, "momentum.samples", 10**8)], "momentum.samples", kind="barycenter")
    c("momentum-orbits-1e6", B, [(set_, "momentum.orbits", 1e6)], "momentum.orbits", kind="barycenter")
    c("invariant-periods-1e6", I, [(set_, "simulation.periods", 1e6)], "simulation.periods", kind="invariant")
    c("invariant-samples-per-period-1e9", I, [(set_, "simulation.samples_per_period", 10**9)],
      "simulation.samples_per_period", kind="invariant")
    for kind in ("tether", "invariant", "barycenter"):
        _case(cases, id=f"size-name-50MB-{kind}", cls="size", kind=kind, base=BASE[kind], special="bigname",
              keys=("name|" + FILE,), isolate=True,
              note="a 50 MB name (generated at run time); the file is also over 1 MiB, so naming the file is "
                   "accepted too (contract ambiguity)")
    # beyond the brief's list
    c("momentum-scales-5000", B, [(set_, "momentum.scales", [1.0 + k / 1000 for k in range(5000)], True)],
      "momentum.scales", kind="barycenter", cls="size-extra")
    c("craft-masses-200000", B, [(set_, "craft.masses_kg", [1.0] * 200000)], "craft.masses_kg", kind="barycenter",
      cls="size-extra")
    c("rel-tol-1e-18-idas", T, [(set_, "simulation.rel_tol", 1e-18, True), (set_, "simulation.abs_tol", 1e-300, True),
                                (set_, "simulation.integrator", "idas", True)], "simulation.rel_tol|simulation.abs_tol",
      cls="size-extra", expect=(1, 2), note="hangs today (IDAS with a tolerance below machine precision)")


def _parser(cases):
    for kind, path in (("tether", "simulation.dL_m"), ("invariant", "shape.period_s"),
                       ("barycenter", "chief.e")):
        doc = shipped(BASE[kind])
        text = dump_toml(doc)
        section, key = path.split(".")
        line = re.compile(rf"^{re.escape(key)} = .*$", re.M)
        assert len(line.findall(text)) == 1, path

        def nest(value, line=line, key=key):
            return line.sub(lambda m: f"{key} = {value}", text, count=1)

        _case(cases, id=f"parser-nested-array-3000-{kind}", cls="parser", kind=kind, base=BASE[kind],
              text=nest("[" * 3000 + "1.0" + "]" * 3000), keys=(f"{path}|{FILE}",))
        _case(cases, id=f"parser-nested-inline-table-3000-{kind}", cls="parser", kind=kind, base=BASE[kind],
              text=nest("{a = " * 3000 + "1.0" + "}" * 3000), keys=(f"{path}|{FILE}",))
        header = "[" + ".".join(["zz"] * 3000) + "]\nx = 1\n"
        _case(cases, id=f"parser-nested-tables-3000-{kind}", cls="parser", kind=kind, base=BASE[kind],
              text=text + header, keys=(f"zz|{FILE}",))
    text = dump_toml(shipped(T))
    _case(cases, id="parser-nested-array-3000-name", cls="parser", kind="tether", base=T,
          text=re.sub(r'^name = .*$', "name = " + "[" * 3000 + "]" * 3000, text, count=1, flags=re.M),
          keys=("name|" + FILE,))
    for special, key in (("fifo", FILE), ("devzero", "/dev/zero"), ("devnull", "/dev/null|name"),
                         ("urandom", "/dev/urandom"), ("directory", "designs"), ("missing", FILE),
                         ("symlink-loop", FILE), ("symlink-devzero", FILE + "|/dev/zero")):
        # `check DIR` is the gate over every design below DIR: a legal use, not a parser abuse
        commands = tuple(c for c in ALL_COMMANDS if c != "check") if special == "directory" else ALL_COMMANDS
        _case(cases, id=f"parser-{special}", cls="parser", kind="any", commands=commands, special=special,
              keys=(key,), isolate=special in ("fifo", "devzero", "urandom", "symlink-devzero"))
    for kind in ("tether", "invariant", "barycenter"):
        text = dump_toml(shipped(BASE[kind]))
        pad = "# " + "x" * 98 + "\n"
        _case(cases, id=f"parser-over-1MiB-{kind}", cls="parser", kind=kind, base=BASE[kind],
              text=text + pad * (1024 * 1024 // len(pad) + 100), keys=(FILE,),
              note="a valid design padded with comments past 1 MiB")
        _case(cases, id=f"parser-bom-{kind}", cls="parser", kind=kind, base=BASE[kind],
              text="\ufeff" + dump_toml(_settle_free(_fast(BASE[kind]))),
              keys=(FILE,), expect=(0, 1, 2), note="BOM: refusing (2, naming the file) or accepting are both legal")
    text = dump_toml(shipped(T))
    b = text.encode()
    _case(cases, id="parser-non-utf8-in-string", cls="parser", kind="tether", base=T,
          text=b.replace(b'name = "natarajan2006"', b'name = "nat\xffarajan"'), keys=(FILE,))
    _case(cases, id="parser-non-utf8-in-comment", cls="parser", kind="tether", base=T,
          text=b"# \xfe\xff latin-1: \xe9\n" + b, keys=(FILE,))
    _case(cases, id="parser-latin1-key", cls="parser", kind="tether", base=T,
          text=b.replace(b"[formation]\n", b"[formation]\ns\xe9paration_m = 25.0\n"), keys=(FILE,))
    _case(cases, id="parser-utf16", cls="parser", kind="tether", base=T, text=text.encode("utf-16"), keys=(FILE,))
    _case(cases, id="parser-nul-bytes", cls="parser", kind="tether", base=T, text=b + b"\x00" * 64, keys=(FILE,))
    _case(cases, id="parser-invalid-unclosed-string", cls="parser", kind="tether", base=T,
          text=text.replace('name = "natarajan2006"', 'name = "natarajan2006'), keys=(FILE,))
    _case(cases, id="parser-invalid-duplicate-key", cls="parser", kind="tether", base=T,
          text=text.replace("[formation]\n", "[formation]\nseparation_m = 30.0\n"), keys=(FILE,))
    _case(cases, id="parser-invalid-duplicate-table", cls="parser", kind="tether", base=T,
          text=text + "\n[formation]\nseparation_m = 30.0\n", keys=(FILE,))
    _case(cases, id="parser-invalid-missing-equals", cls="parser", kind="tether", base=T,
          text=text.replace("separation_m = ", "separation_m "), keys=(FILE,))
    _case(cases, id="parser-invalid-bare-value", cls="parser", kind="tether", base=T,
          text=text.replace("[formation]\n", "[formation]\n25.0\n"), keys=(FILE,))
    _case(cases, id="parser-invalid-python-syntax", cls="parser", kind="tether", base=T,
          text=text.replace("separation_m = 25.0", "separation_m = 2.5e1 * 1"), keys=(FILE,))
    rng = __import__("random").Random(2006)
    _case(cases, id="parser-binary-junk", cls="parser", kind="any", commands=ALL_COMMANDS,
          text=bytes(rng.randrange(256) for _ in range(4096)), keys=(FILE,))
    _case(cases, id="parser-png-as-design", cls="parser", kind="any", commands=("check", "invariant"),
          text=b"\x89PNG\r\n\x1a\n" + bytes(rng.randrange(256) for _ in range(512)), keys=(FILE,))
    _case(cases, id="parser-empty-file", cls="parser", kind="any", commands=ALL_COMMANDS, text="",
          keys=("name|" + FILE,))
    _case(cases, id="parser-whitespace-only", cls="parser", kind="any", commands=("check", "barycenter"),
          text="\n \t\n# only a comment\n", keys=("name|" + FILE,))
    _case(cases, id="parser-toml-array-top", cls="parser", kind="tether", base=T,
          text=text.replace("[formation]", "[[formation]]"), keys=("formation",))


NAMES_REFUSED = {
    "newline": "a\nb", "cr": "a\rb", "crlf": "a\r\nb", "tab": "a\tb", "bell": "a\u0007b", "escape": "\u001b[31mred",
    "nul": "a\u0000b", "del": "a\u007fb", "nel": "a\u0085b", "line-separator": "a\u2028b", "slash": "a/b",
    "backslash": "a\\b", "dotdot": "..", "dot": ".", "leading-dot": ".hidden", "dotdot-slash": "../escape",
    "empty": "", "spaces": "   ", "absolute": "/tmp/x",
}


def _names(cases):
    for label, value in NAMES_REFUSED.items():
        _case(cases, id=f"name-{label}", cls="name", kind="tether", base=T, doc=mutate(T, (set_, "name", value)),
              keys="name")
    for kind in ("invariant", "barycenter"):
        for label in ("newline", "dotdot", "empty", "escape"):
            _case(cases, id=f"name-{label}-{kind}", cls="name", kind=kind, base=BASE[kind],
                  doc=mutate(BASE[kind], (set_, "name", NAMES_REFUSED[label])), keys="name")
    for label, value in (("integer", 5), ("bool", True), ("array", ["a"]), ("table", {"a": "b"})):
        _case(cases, id=f"name-type-{label}", cls="name", kind="tether", base=T, doc=mutate(T, (set_, "name", value)),
              keys="name")
    _case(cases, id="name-missing", cls="name", kind="tether", base=T, doc=mutate(T, (delete, "name")), keys="name")
    _case(cases, id="name-missing-barycenter", cls="name", kind="barycenter", base=B, doc=mutate(B, (delete, "name")),
          keys="name")


def _keys(cases):
    # the brief's examples, with the suggestion they must carry
    explicit = [
        ("tether", T, "formation", "separation_m", "seperation_m"),
        ("tether", T, "formation", "masses_kg", "masess_kg"),
        ("tether", T, "formation", "orbit_rate_rad_s", "orbit_rate"),
        ("tether", T, "simulation", "dL_m", "dl_m"),
        ("tether", T, "simulation", "orbits", "orbit"),
        ("tether", T, "control", "alpha", "alfa"),
        ("invariant", I, "shape", "separations_m", "seperations_m"),
        ("invariant", I, "shape", "period_s", "peroid_s"),
        ("barycenter", B, "chief", "raan_deg", "ran_deg"),
        ("barycenter", B, "momentum", "charges_C", "charges_c"),
    ]
    for kind, base, section, key, wrong in explicit:
        _case(cases, id=f"key-brief-{kind}-{section}-{wrong}", cls="key", kind=kind, base=base,
              doc=mutate(base, (rename, f"{section}.{key}", wrong)), keys=f"{section}.{wrong}", suggest=key)
    # a typo of every key of every section
    for kind, sections in SCHEMA.items():
        for section, keys in sections.items():
            for key in keys:
                wrong = typo(key, keys)
                where = f"{section}.{wrong}" if section else wrong
                base = _base_with(kind, section, key)
                if base is not None:
                    doc = mutate(base, (rename, f"{section}.{key}" if section else key, wrong))
                else:               # an optional key no shipped design has: add its typo to the base
                    base = BASE[kind]
                    hint = HINTS.get(f"{key}_momentum" if section == "momentum" else key, HINTS.get(key, 1.0))
                    doc = mutate(base, (set_, where, hint, True))
                suggest = key if unique_nearest(wrong, keys, key) else None
                note = ""
                if section == "" and key in ("shape", "chief", "trio", "tractor"):     # the section deciding the kind
                    where, suggest = f"{where}|{FILE}", None
                    note = ("renaming the kind-defining table turns the file into a tether design: naming the file "
                            "(wrong kind) is accepted too, and no suggestion is required (contract ambiguity)")
                _case(cases, id=f"key-typo-{kind}-{section or 'top'}-{key}", cls="key", kind=kind, base=base,
                      doc=doc, keys=where, suggest=suggest, note=note)
    # newline / CR / unicode keys
    # (label, key, written key, fragments the message must hold: "~" = anywhere, "|" = either);
    # a raw newline/CR/U+2028 would break the one-line rule, so those must come escaped (repr/JSON style)
    weird = [
        ("newline", "separation_m", "seper\nation_m", ("~formation.", "~seper\\nation_m")),
        ("cr", "separation_m", "separation_m\r", ("~formation.", "~separation_m\\r")),
        ("crlf", "masses_kg", "masses\r\nkg", ("~formation.", "~masses\\r\\nkg")),
        ("line-separator", "separation_m", "separation\u2028m", ("~formation.", "~separation\\u2028m")),
        ("nul", "separation_m", "separation\u0000m", ("~formation.",
                                                        "~separation\\x00m|~separation\\u0000m|~separation\\0m")),
        ("accent", "separation_m", "s\u00e9paration_m", ("~formation.s\u00e9paration_m",)),
        ("cyrillic", "separation_m", "separation_\u043c", ("~separation_\u043c|~separation_\\u043c",)),
        ("fullwidth", "masses_kg", "\uff4d\uff41\uff53\uff53\uff45\uff53_kg",
         ("~formation.", "~\uff4d\uff41\uff53\uff53\uff45\uff53_kg|~\\uff4d")),
        ("zero-width", "masses_kg", "masses_kg\u200b", ("~formation.masses_kg", "~\u200b|~\\u200b")),
        ("rtl-override", "separation_m", "\u202eseparation_m", ("~formation.", "~\u202e|~\\u202e")),
        ("escape", "separation_m", "\u001b[2Jseparation_m", ("~formation.", "~[2Jseparation_m")),
        ("emoji", "separation_m", "separation_\U0001F680", ("~\U0001F680|~\\U0001f680|~\\ud83d",)),
    ]
    for label, key, wrong, keys in weird:
        suggest = key if label in ("accent", "cyrillic") else None
        _case(cases, id=f"key-weird-{label}", cls="key", kind="tether", base=T,
              doc=mutate(T, (rename, f"formation.{key}", wrong)), keys=keys, suggest=suggest,
              note="the message must stay on one line (newline/CR keys quoted)")
    _case(cases, id="key-weird-newline-top", cls="key", kind="tether", base=T,
          doc=mutate(T, (set_, "na\nme", "x", True)), keys=("~na\\nme",))
    _case(cases, id="key-weird-newline-invariant", cls="key", kind="invariant", base=I,
          doc=mutate(I, (rename, "shape.period_s", "period\n_s")), keys=("~shape.", "~period\\n_s"))
    _case(cases, id="key-weird-cr-barycenter", cls="key", kind="barycenter", base=B,
          doc=mutate(B, (rename, "chief.a_m", "a_m\r")), keys=("~chief.", "~a_m\\r"))
    # stray keys and sections
    for kind in ("tether", "invariant", "barycenter"):
        _case(cases, id=f"key-unknown-top-{kind}", cls="key", kind=kind, base=BASE[kind],
              doc=mutate(BASE[kind], (set_, "version", 2, True)), keys="version")
        _case(cases, id=f"key-unknown-section-{kind}", cls="key", kind=kind, base=BASE[kind],
              doc=mutate(BASE[kind], (set_, "extra.x", 1.0, True)), keys="extra")
        _case(cases, id=f"key-unknown-subtable-{kind}", cls="key", kind=kind, base=BASE[kind],
              doc=mutate(BASE[kind], (set_, f"{list(SCHEMA[kind])[1]}.sub.x", 1.0, True)),
              keys=f"{list(SCHEMA[kind])[1]}.sub")
    _case(cases, id="key-wrong-section", cls="key", kind="tether", base=T,
          doc=mutate(T, (set_, "formation.dL_m", 0.5, True)), keys="formation.dL_m")
    _case(cases, id="key-rate-and-radius", cls="key", kind="tether", base=T,
          doc=mutate(T, (set_, "formation.orbit_radius_m", 4.2164e7, True)),
          keys="formation.orbit_rate_rad_s|formation.orbit_radius_m")
    _case(cases, id="key-n-alpha-and-c1-c2", cls="key", kind="tether", base=T,
          doc=mutate(T, (set_, "control.c1", 12.0, True), (set_, "control.c2", 4.0, True)),
          keys="control.c1|control.c2|control.n")
    _case(cases, id="key-debye-model-unknown", cls="key", kind="tether", base=T,
          doc=mutate(T, (set_, "formation.debye_model", "debye-hueckel", True)),
          keys=("formation.debye_model", "'potential-gradient'", "'paper'", "debye-hueckel"))
    _case(cases, id="key-lqr-weights-and-bryson", cls="key", kind="tether", base=LQR,
          doc=mutate(LQR, (set_, "control.q_diag", [1.0, 0.0, 1.0, 0.0], True), (set_, "control.r", 1.0, True)),
          keys=("control.q_diag", "max_dL_m", "max_psi_rad", "max_dQ_C2", "not both"))


# wrong-type variants: (label, value factory)
_WRONG = [
    ("string", lambda v: str(v)), ("bool", lambda v: True), ("array", lambda v: [v]), ("table", lambda v: {"value": v}),
    ("inf", lambda v: math.inf), ("nan", lambda v: math.nan), ("-inf", lambda v: -math.inf),
    ("date", lambda v: datetime.date(1979, 5, 27)), ("overflowing-literal", lambda v: "1e400"),
]


def _types(cases):
    def c(id, base, path, value, kind="tether", key=None):
        _case(cases, id=f"type-{id}", cls="type", kind=kind, base=base,
              doc=mutate(base, (set_, path, value, True)), keys=key or path)

    numeric = {
        "tether": (T, ["formation.separation_m", "formation.orbit_rate_rad_s", "control.n", "control.alpha",
                       "simulation.dL_m", "simulation.psi_rad", "simulation.theta_rad", "simulation.orbits",
                       "requirements.min_decay_rate_nd", "requirements.max_settling_orbits"]),
        "invariant": (I, ["shape.period_s", "simulation.periods", "simulation.samples_per_period"]),
        "barycenter": (B, ["chief.a_m", "chief.e", "chief.i_deg", "chief.M_deg", "study.max_separation_m",
                           "study.steps", "momentum.orbits", "momentum.samples"]),
    }
    k = 0
    for kind, (base, paths) in numeric.items():
        doc = shipped(base)
        for path in paths:
            for _ in range(3):          # three variants per key, rotating through the kinds of wrongness
                label, make = _WRONG[k % len(_WRONG)]
                k += 1
                value = make(get(doc, path))
                if label == "overflowing-literal":       # 1e400 parses to inf: write the literal itself
                    text = dump_toml(mutate(base, (set_, path, 12345.678)))
                    text = text.replace("= 12345.678", "= 1e400")
                    _case(cases, id=f"type-{kind}-{path}-{label}", cls="type", kind=kind, base=base, text=text,
                          keys=path)
                else:
                    c(f"{kind}-{path}-{label}", base, path, value, kind)
    # arrays
    for kind, base, path, n in (("tether", T, "formation.masses_kg", 2), ("invariant", I, "formation.masses_kg", 3),
                                ("invariant", I, "shape.separations_m", 2), ("barycenter", B, "craft.masses_kg", 2),
                                ("barycenter", B, "momentum.charges_C", 3)):
        v = get(shipped(base), path)
        c(f"{kind}-{path}-short", base, path, v[:-1], kind)
        if path != "craft.masses_kg":          # any number (at least two) of craft is legal there
            c(f"{kind}-{path}-long", base, path, v + [v[-1]], kind)
        c(f"{kind}-{path}-nested", base, path, [v], kind)
        c(f"{kind}-{path}-string-item", base, path, v[:-1] + [str(v[-1])], kind)
        c(f"{kind}-{path}-empty", base, path, [], kind)
    v = get(shipped(B), "momentum.positions_m")
    c("barycenter-positions-2d", B, "momentum.positions_m", [row[:2] for row in v], "barycenter")
    c("barycenter-positions-flat", B, "momentum.positions_m", [x for row in v for x in row], "barycenter")
    c("barycenter-positions-nan", B, "momentum.positions_m", [v[0], [math.nan, 0.0, 0.0], v[2]], "barycenter")
    c("barycenter-positions-bool", B, "momentum.positions_m", [v[0], [True, 0.0, 0.0], v[2]], "barycenter")
    # strings and booleans where they belong
    c("tether-law-number", T, "control.law", 5)
    c("tether-law-case", T, "control.law", "PD")
    c("tether-law-unknown", T, "control.law", "h-infinity")
    c("tether-reference-charge-case", T, "simulation.reference_charge", "Exact")
    c("tether-integrator-unknown", T, "simulation.integrator", "rk4")
    c("tether-samples-per-orbit-float", T, "simulation.samples_per_orbit", 200.5)
    c("tether-samples-per-orbit-float-1e9", T, "simulation.samples_per_orbit", 1e9)
    c("tether-q-diag-three", LQR, "control.q_diag", [1.0, 0.0, 1.0])
    c("barycenter-j2-string", B, "momentum.j2", "yes", "barycenter")
    c("barycenter-j2-int", B, "momentum.j2", 1, "barycenter")
    c("barycenter-sizing-number", B, "study.sizing", 3, "barycenter")
    c("barycenter-sizing-unknown", B, "study.sizing", "bogus", "barycenter")
    c("barycenter-steps-float", B, "study.steps", 10.0, "barycenter")
    for kind in ("tether", "invariant", "barycenter"):
        section = list(SCHEMA[kind])[1]
        c(f"{kind}-section-scalar", BASE[kind], section, 5, kind)
        c(f"{kind}-section-array", BASE[kind], section, [1, 2], kind)


def _ranges(cases):
    def c(id, base, ops, key, kind="tether", **kw):
        _case(cases, id=f"range-{id}", cls="range", kind=kind, base=base, doc=mutate(base, *ops), keys=key, **kw)

    sep = get(shipped(T), "formation.separation_m")
    c("dL-minus-30", T, [(set_, "simulation.dL_m", -(sep + 5.0))], "simulation.dL_m",
      note="initial L = separation_m + dL_m <= 0: today the craft are silently flipped")
    c("dL-minus-separation", T, [(set_, "simulation.dL_m", -sep)], "simulation.dL_m")
    c("dL-minus-30-lqr", LQR, [(set_, "simulation.dL_m", -(sep + 5.0))], "simulation.dL_m")
    c("orbit-radius-1", T, _radius(T, 1.0), "formation.orbit_radius_m",
      note="inside the Earth (radius below 6378137 m)")
    c("orbit-radius-just-inside-earth", T, _radius(T, 6378136.0), "formation.orbit_radius_m")
    c("orbit-radius-negative", T, _radius(T, -4.2e7), "formation.orbit_radius_m")
    c("orbit-rate-zero", T, [(set_, "formation.orbit_rate_rad_s", 0.0)], "formation.orbit_rate_rad_s")
    c("orbit-rate-negative", T, [(set_, "formation.orbit_rate_rad_s", -7.2915e-5)], "formation.orbit_rate_rad_s")
    c("orbit-rate-inside-earth", T, [(set_, "formation.orbit_rate_rad_s", 1e-2)], "formation.orbit_rate_rad_s",
      note="rate 1e-2 rad/s: the circular orbit radius is about 3400 km, inside the Earth")
    c("masses-zero", T, [(set_, "formation.masses_kg", [0.0, 150.0])], "formation.masses_kg")
    c("masses-negative", T, [(set_, "formation.masses_kg", [150.0, -150.0])], "formation.masses_kg")
    c("separation-zero", T, [(set_, "formation.separation_m", 0.0)], "formation.separation_m")
    c("separation-negative", T, [(set_, "formation.separation_m", -sep)], "formation.separation_m")
    c("coulomb-constant-zero", T, [(set_, "formation.coulomb_constant", 0.0, True)], "formation.coulomb_constant")
    c("debye-zero", T, [(set_, "formation.debye_length_m", 0.0, True)], "formation.debye_length_m")
    c("debye-negative", T, [(set_, "formation.debye_length_m", -10.0, True)], "formation.debye_length_m")
    c("n-9", T, [(set_, "control.n", 9.0)], "control.n")
    c("n-negative", T, [(set_, "control.n", -1.0)], "control.n")
    c("max-abs-uC-5e-324", SAT, [(set_, "charge.max_abs_uC", 5e-324)], "charge.max_abs_uC",
      note="today blames the internal name max_abs_charge")
    c("max-abs-uC-zero", SAT, [(set_, "charge.max_abs_uC", 0.0)], "charge.max_abs_uC")
    c("max-abs-uC-negative", SAT, [(set_, "charge.max_abs_uC", -1.49)], "charge.max_abs_uC")
    c("orbits-zero", T, [(set_, "simulation.orbits", 0.0)], "simulation.orbits")
    c("orbits-negative", T, [(set_, "simulation.orbits", -3.0)], "simulation.orbits")
    c("samples-per-orbit-1", T, [(set_, "simulation.samples_per_orbit", 1, True)], "simulation.samples_per_orbit")
    c("samples-per-orbit-negative", T, [(set_, "simulation.samples_per_orbit", -200, True)],
      "simulation.samples_per_orbit")
    c("control-period-zero", T, [(set_, "simulation.control_period_s", 0.0, True)], "simulation.control_period_s")
    c("rel-tol-zero", T, [(set_, "simulation.rel_tol", 0.0, True)], "simulation.rel_tol")
    c("rel-tol-2", T, [(set_, "simulation.rel_tol", 2.0, True)], "simulation.rel_tol")
    c("abs-tol-negative", T, [(set_, "simulation.abs_tol", -1e-12, True)], "simulation.abs_tol")
    c("max-settling-zero", T, [(set_, "requirements.max_settling_orbits", 0.0)], "requirements.max_settling_orbits")
    c("bryson-max-dL-zero", LQR, [(set_, "control.max_dL_m", 0.0)], "control.max_dL_m")
    c("bryson-max-dQ-negative", LQR, [(set_, "control.max_dQ_C2", -6.2e-13)], "control.max_dQ_C2")
    # invariant
    c("invariant-masses-zero", I, [(set_, "formation.masses_kg", [0.0, 75.0, 50.0])], "formation.masses_kg",
      kind="invariant")
    c("invariant-separations-zero", I, [(set_, "shape.separations_m", [0.0, 25.0])], "shape.separations_m",
      kind="invariant")
    c("invariant-separations-negative", I, [(set_, "shape.separations_m", [-50.0, 25.0])], "shape.separations_m",
      kind="invariant")
    c("invariant-period-zero", I, [(set_, "shape.period_s", 0.0)], "shape.period_s", kind="invariant")
    c("invariant-periapsis-above-apoapsis", ELL, [(set_, "shape.periapsis_separations_m", [60.0, 30.0])],
      "shape.periapsis_separations_m", kind="invariant")
    c("invariant-periapsis-other-ratio", ELL, [(set_, "shape.periapsis_separations_m", [40.0, 25.0])],
      "shape.periapsis_separations_m", kind="invariant")
    c("invariant-max-abs-uC-zero", I, [(set_, "charge.max_abs_uC", 0.0, True)], "charge.max_abs_uC",
      kind="invariant")
    c("invariant-periods-zero", I, [(set_, "simulation.periods", 0.0)], "simulation.periods", kind="invariant")
    c("invariant-samples-per-period-7", I, [(set_, "simulation.samples_per_period", 7)],
      "simulation.samples_per_period", kind="invariant")
    c("invariant-max-ratio-error-negative", I, [(set_, "requirements.max_ratio_error", -1e-5, True)],
      "requirements.max_ratio_error", kind="invariant")
    # barycenter
    c("chief-e-1", B, [(set_, "chief.e", 1.0)], "chief.e", kind="barycenter")
    c("chief-e-1.5", B, [(set_, "chief.e", 1.5)], "chief.e", kind="barycenter")
    c("chief-e-negative", B, [(set_, "chief.e", -0.1)], "chief.e", kind="barycenter")
    c("chief-a-zero", B, [(set_, "chief.a_m", 0.0)], "chief.a_m", kind="barycenter")
    c("chief-a-negative", B, [(set_, "chief.a_m", -6739.6e3)], "chief.a_m", kind="barycenter")
    c("chief-i-200", B, [(set_, "chief.i_deg", 200.0)], "chief.i_deg", kind="barycenter")
    c("craft-one", B, [(set_, "craft.masses_kg", [1.0])], "craft.masses_kg", kind="barycenter")
    c("craft-zero-mass", B, [(set_, "craft.masses_kg", [0.0, 1.0])], "craft.masses_kg", kind="barycenter")
    c("study-steps-zero", B, [(set_, "study.steps", 0)], "study.steps", kind="barycenter")
    c("study-max-separation-zero", B, [(set_, "study.max_separation_m", 0.0)], "study.max_separation_m",
      kind="barycenter")
    c("momentum-samples-1", B, [(set_, "momentum.samples", 1)], "momentum.samples", kind="barycenter")
    c("momentum-orbits-zero", B, [(set_, "momentum.orbits", 0.0)], "momentum.orbits", kind="barycenter")
    p = get(shipped(B), "momentum.positions_m")
    c("momentum-same-position", B, [(set_, "momentum.positions_m", [p[0], p[0], p[2]])], "momentum.positions_m",
      kind="barycenter")
    c("momentum-charge-period-zero", B, [(set_, "momentum.charge_periods_s", [0.0, 2700.0, 3600.0])],
      "momentum.charge_periods_s", kind="barycenter")
    c("momentum-scales-one", B, [(set_, "momentum.scales", [1.0])], "momentum.scales", kind="barycenter")
    c("momentum-scales-equal", B, [(set_, "momentum.scales", [1.0, 1.0])], "momentum.scales", kind="barycenter")
    c("momentum-debye-zero", B, [(set_, "momentum.debye_length_m", 0.0, True)], "momentum.debye_length_m",
      kind="barycenter")
    c("momentum-positions-count", B, [(set_, "momentum.positions_m", p[:2])], "momentum.positions_m",
      kind="barycenter")


def _alternatives(cases):
    for label, value in (("absolute-etc-passwd", ["/etc/passwd"]), ("escape-etc-passwd", ["../../etc/passwd"]),
                         ("escape-parent", ["../natarajan2006-optimum.toml"]),
                         ("escape-via-subdir", ["sub/../../natarajan2006-optimum.toml"]),
                         ("absolute-real-design", [str(DESIGNS / OPT)]),
                         ("string", "natarajan2006-optimum.toml"), ("number", [1]), ("nested", [["a.toml"]]),
                         ("nul", ["a\u0000.toml"]), ("newline", ["a\n.toml"])):
        _case(cases, id=f"alternatives-{label}", cls="alternatives", kind="tether", base=T,
              doc=mutate(T, (set_, "report.alternatives", value)), keys="report.alternatives",
              note="refused at load, so by every tether command (the brief names the report; contract ambiguity)")


def _kinds(cases):
    # `check` takes every kind (it is the gate), so it is no wrong-kind command
    for kind, commands in (("tether", ("invariant", "barycenter", "trio")), ("invariant", ("simulate", "barycenter")),
                           ("barycenter", ("invariant", "robust"))):
        _case(cases, id=f"kind-{kind}-to-others", cls="kind", kind=kind, base=BASE[kind], commands=commands,
              doc=shipped(BASE[kind]), keys=FILE)


def _flags(cases):
    t = dump_toml(mutate(T, (set_, "simulation.orbits", 1.0)))

    def c(id, cmd, args, key, text=t, kind="tether", **kw):
        _case(cases, id=f"flags-{id}", cls="flags", kind=kind, commands=(cmd,), text=text, args=args, keys=key,
              base=T, **kw)

    c("orbits-1e6", "simulate", ("--orbits", "1e6"), "--orbits")
    c("orbits-nan", "simulate", ("--orbits", "nan"), "--orbits")
    c("orbits-negative", "simulate", ("--orbits=-1",), "--orbits")
    c("orbits-word", "simulate", ("--orbits", "three"), "--orbits")
    c("model-unknown", "simulate", ("--model", "quantum"), "--model")
    c("alpha-inf", "rootlocus", ("--alpha", "inf"), "--alpha")
    c("alpha-1e308", "rootlocus", ("--alpha", "1e308"), "--alpha")
    c("unknown-flag", "check", ("--frobnicate",), "--frobnicate")
    for cmd in ("simulate", "rootlocus", "compare", "report"):
        c(f"out-is-a-file-{cmd}", cmd, (), "--out|{out}", out_state="file")
    c("out-is-a-file-invariant", "invariant", (), "--out|{out}", text=dump_toml(shipped(I)), kind="invariant",
      out_state="file")
    c("out-is-a-file-barycenter", "barycenter", (), "--out|{out}", text=dump_toml(shipped(B)), kind="barycenter",
      out_state="file")
    c("out-foreign-directory-report", "report", (), "--out", out_state="foreign")
    _case(cases, id="flags-report-out-two-designs", cls="flags", kind="tether", commands=("report",), text=t,
          base=T, designs=(("second.toml", t),), keys="--out",
          argv=("report", "{design}", "{work}/designs/second.toml", "--out", "{out}", "--quiet"))
    _case(cases, id="flags-missing-design", cls="flags", kind="tether", commands=("simulate",), text=t, base=T,
          argv=("simulate",), keys="design")
    _case(cases, id="flags-unknown-command", cls="flags", kind="tether", commands=("frobnicate",), text=t, base=T,
          argv=("frobnicate", "{design}"), keys="frobnicate")
    _case(cases, id="flags-no-command", cls="flags", kind="tether", commands=("(none)",), text=t, base=T, argv=(),
          keys="command", note="no command: the help on stdout, one line on stderr saying a command is missing")


def _multi(cases):
    good = dump_toml(mutate(T, (set_, "simulation.orbits", 1.0)))
    bad = dump_toml(mutate(T, (set_, "simulation.dL_m", -(get(shipped(T), "formation.separation_m") + 5.0))))
    _case(cases, id="multi-compare-good-then-bad", cls="multi", kind="tether", commands=("compare",), text=bad,
          base=T, designs=(("good.toml", good),), keys="simulation.dL_m",
          argv=("compare", "{work}/designs/good.toml", "{design}", "--out", "{out}"))
    _case(cases, id="multi-report-good-then-bad", cls="multi", kind="tether", commands=("report",), text=bad,
          base=T, designs=(("good.toml", good.replace('name = "natarajan2006"', 'name = "good"')),),
          keys="simulation.dL_m", argv=("report", "{work}/designs/good.toml", "{design}", "--quiet"),
          note="two designs (no --out): today the first report is written into reports/ before the second fails")


def _fast(base, *ops):
    """A cheap legal variant of a shipped design (short runs), for the cases that must compute."""
    doc = mutate(base, *ops)
    sim = doc.get("simulation")
    if isinstance(sim, dict) and "orbits" in sim:            # tether
        sim["orbits"] = 1.0
        sim["samples_per_orbit"] = 60
    if isinstance(sim, dict) and "periods" in sim:           # invariant
        sim["periods"] = 1.0
        sim["samples_per_period"] = 60
    if "momentum" in doc:                                    # barycenter
        doc["momentum"].update(orbits=0.1, samples=21, scales=[1.0, 2.0])
        doc.setdefault("study", {})["steps"] = 3
    return doc


def _settle_free(doc):
    """``doc`` without the settling requirement, which a `_fast` run is too short to meet."""
    doc.get("requirements", {}).pop("max_settling_orbits", None)
    return doc


def _legal(cases):
    for label, name in (("mathtext", "x$^$"), ("mathtext-unbalanced", "$x_{$"), ("dollars", "a$b$c")):
        for kind, commands in (("tether", ("simulate", "report")), ("invariant", ("invariant", "report")),
                               ("barycenter", ("barycenter",))):
            if label != "mathtext" and kind != "tether":
                continue
            if label != "mathtext":
                commands = ("simulate",)
            _case(cases, id=f"legal-name-{label}-{kind}", cls="legal-name", kind=kind, base=BASE[kind],
                  commands=commands, doc=_fast(BASE[kind], (set_, "name", name)), expect=(0, 1), legal=True,
                  note="a legal name: must work (no mathtext crash) and show literally")
    html_name = "<img onerror=alert(1)>"
    for kind in ("tether", "invariant", "barycenter"):
        _case(cases, id=f"legal-name-html-{kind}", cls="legal-name", kind=kind, base=BASE[kind], commands=("report",),
              doc=_fast(BASE[kind], (set_, "name", html_name)), expect=(0, 1), legal=True, check_html=True,
              note="accepted, but escaped in report.md (no raw <img) as in report.html")
    doc = _fast(T, (set_, "report.alternatives", [OPT, "does-not-exist.toml"]))
    _case(cases, id="missing-alternative-report", cls="missing-alternative", kind="tether", base=T,
          commands=("report", "check"), doc=doc, expect=(0, 1), legal=True, keys=("does-not-exist.toml",),
          note="a missing alternative: warn (naming it) and still write the report")


def _exit1(cases):
    # open loop (no feedback) from dL < 0: the craft fall together and collide in the first orbit
    ops = [(delete, "control.n"), (delete, "control.alpha"), (set_, "control.c1", 0.0, True),
           (set_, "control.c2", 0.0, True), (set_, "simulation.dL_m", -1.0), (set_, "simulation.orbits", 2.0)]
    _case(cases, id="exit1-collision", cls="exit1", kind="tether", base=T, commands=("simulate",),
          doc=mutate(T, *ops), expect=(1,), isolate=True, note="craft collide at about 0.8 orbits")
    _case(cases, id="exit1-collision-sampled", cls="exit1", kind="tether", base=T, commands=("simulate",),
          doc=mutate(T, *ops, (set_, "simulation.control_period_s", 600.0, True)), expect=(1,), isolate=True)
    _case(cases, id="exit1-collision-between-samples", cls="exit1", kind="tether", base=T, commands=("simulate",),
          doc=mutate(T, (set_, "simulation.dL_m", 0.0), (set_, "simulation.dL_dot_m_s", -1.0, True),
                     (set_, "simulation.psi_rad", 0.0), (set_, "simulation.theta_rad", 0.0),
                     (set_, "simulation.orbits", 1.0)), expect=(1,), isolate=True,
          note="closing at 1 m/s from 25 m: the craft meet within 25 s, between two output samples (430 s apart); "
               "today they pass through each other (psi jumps by pi) and the run exits 0")
    p = get(shipped(B), "momentum.positions_m")
    _case(cases, id="exit1-barycenter-collision", cls="exit1", kind="barycenter", base=B, commands=("barycenter",),
          doc=mutate(B, (set_, "momentum.positions_m", [[0.5, 0.0, 0.0], [-0.5, 0.0, 0.0], p[2]]),
                     (set_, "momentum.charges_C", [4.0e-4, -3.0e-4, 3.6e-6]), (set_, "momentum.scales", [1.0, 2.0]),
                     (set_, "momentum.orbits", 0.1), (set_, "study.steps", 2)), expect=(1,), isolate=True,
          slow=True, note="CVODES grinds for about 15 s before it gives up")
    sep = get(shipped(T), "formation.separation_m")
    _case(cases, id="exit1-nan-debye", cls="exit1", kind="tether", base=T, commands=("simulate", "compare"),
          doc=mutate(T, (set_, "formation.debye_length_m", sep / 2500.0, True),
                     (set_, "simulation.orbits", 1.0)), expect=(1, 2), keys=("formation.debye_length_m",),
          isolate=True, note="NaN in the ODE: today a CasADi WARNING(...) line per run; 2 is fine too if it "
                             "names formation.debye_length_m")


GATE = "gate"              # the folder `check` is given in the gate-walk cases, under the work directory
#: Names with control characters that clear the screen, recolour it, retitle the window or ring the bell.
CONTROL_NAMES = ("bad\x1b[2J\x1b[31mRED\x07.toml", "title\x1b]0;pwned\x07.toml", "soh\x01.toml")
#: Design names that are Markdown: a link, an image, emphasis and a heading.
MARKDOWN_NAMES = {"link": "[click](javascript:alert(1))", "image": "![t](x.png)", "emphasis": "**bold** _x_ #h"}


def _passing():
    """A fast two-craft design that passes `check`."""
    return dump_toml(_settle_free(_fast(T)))


def _failing():
    """A fast two-craft design that fails `check` (gains outside the Routh-Hurwitz region)."""
    doc = _settle_free(_fast(T, (delete, "control.n"), (delete, "control.alpha"), (set_, "control.c1", 8.0, True),
                             (set_, "control.c2", 3.0, True)))
    doc["name"] = "failing"
    return dump_toml(doc)


def _gate(cases):
    def c(id, special, expect, stdout_keys, **kw):
        kw.setdefault("keys", ("design(s)",))
        _case(cases, id=f"gate-{id}", cls="gate-walk", kind="tether", commands=("check",), special=special,
              text=_passing(), expect=expect, stdout_keys=stdout_keys, base=T, **kw)

    c("dangling-link", "gate-dangling", (2,), ("ERROR", "missing.toml", "dangling"),
      note="a *.toml link to nothing: an ERROR line, not silence")
    c("device-link", "gate-device", (2,), ("ERROR", "zero.toml", "not a regular file"))
    c("fifo", "gate-fifo", (2,), ("ERROR", "pipe.toml", "not a regular file"), note="never opened: no hang")
    c("link-loop", "gate-link-loop", (2,), ("ERROR", "loop.toml", "loop"))
    c("linked-folder-failing", "gate-linked-folder", (1,), ("FAILED  failing", "asymptotic_stability"),
      note="a link to a folder outside DIR holding a failing design: followed, so the gate fails")
    c("folder-loop", "gate-folder-loop", (0,), ("PASSED", "SKIPPED", "again", "walked already"),
      note="a link back to DIR: walked once, said in a SKIPPED line")
    c("deep-1000", "gate-deep", (1,), ("FAILED  failing",), note="1000 folders deep: walked without recursion")
    c("unreadable-folder", "gate-unreadable", (2,), ("ERROR", "locked", "cannot be read"), unprivileged=True,
      note="chmod 000, run without capabilities so that root's permission checks apply")
    c("not-a-design", "gate-pyproject", (0,), ("PASSED", "SKIPPED", "pyproject.toml", "not a design"),
      note="a pyproject.toml, a hidden folder and a virtualenv beside the design: skipped, said, not failed")


def _outputs(cases):
    fast = dump_toml(_settle_free(_fast(T)))
    for cmd, key in (("rootlocus", "rootlocus.png"), ("simulate", "metrics.json")):
        _case(cases, id=f"shared-out-report-then-{cmd}", cls="shared-out", kind="tether", commands=(cmd,),
              text=fast, base=T, out_state="report-wrote", keys=("--out", key, "~lincoulomb report"),
              note="report, then rootlocus and simulate of another design, into one folder")
    _case(cases, id="shared-out-invariant-then-trio", cls="shared-out", kind="trio", commands=("trio",),
          text=dump_toml(shipped("trio-geo.toml")), base="trio-geo.toml", out_state="invariant-wrote",
          keys=("--out", "result.json", "~lincoulomb invariant"))
    for kind, commands in (("tether", ("simulate", "rootlocus", "compare", "report", "robust")),
                           ("invariant", ("invariant",)), ("barycenter", ("barycenter",)), ("trio", ("trio",))):
        _case(cases, id=f"out-under-loop-{kind}", cls="out-path", kind=kind, commands=commands,
              text=dump_toml(shipped(BASE[kind])), base=BASE[kind], out_state="under-loop",
              keys=("--out", "~symbolic link loop"))
    for cmd, folder, extra in (("simulate", "out", ()), ("report", "reports", ("--quiet",)),
                               ("rootlocus", "out", ()), ("compare", "out", ())):
        _case(cases, id=f"out-default-blocked-{cmd}", cls="out-path", kind="tether", commands=(cmd,), text=fast,
              base=T, out_state="default-blocked", argv=(cmd, "{design}", *extra),
              keys=("~output directory", f"~{{work}}/{folder} is not a directory", "~--out DIR"),
              note="no --out given: the message names the default destination and how to choose another")


def _init(cases):
    def c(id, name, out, expect=(0,), keys=(), legal=True, **kw):
        _case(cases, id=f"init-{id}", cls="init", kind="tether", commands=("init",), text=_passing(), base=T,
              argv=("init", "tether", name, "--out", out), expect=expect, keys=keys, legal=legal, **kw)

    c("name-with-quote", 'a"b', "{work}/q.toml", note="written as a TOML string: the file loads, name a\"b")
    c("out-with-newline", "x", '{work}/evil\nname = "hijack".toml',
      note="the file name in the template's comments stays on its line")
    c("out-with-escape", "x", "{work}/esc\x1b[2J.toml")
    c("out-in-missing-folder", "x", "{work}/nodir/x.toml", expect=(2,), keys=("--out", "nodir"), legal=False)


def _terminal(cases):
    _case(cases, id="terminal-control-file-names-check", cls="terminal", kind="tether", commands=("check",),
          special="gate-control-names", text=_passing(), base=T, expect=(0,), legal=True,
          argv=("check", "{design}", "--junit", "{work}/results.xml"), stdout_keys=("PASSED",),
          note="check DIR over files named with ESC, BEL, OSC and SOH; JUnit parsed by a strict parser")
    _case(cases, id="terminal-control-file-name-error", cls="terminal", kind="tether", commands=("check", "simulate"),
          text=dump_toml(mutate(T, (rename, "formation.separation_m", "seperation_m"))), base=T,
          design_file=CONTROL_NAMES[0], keys=("formation.seperation_m",))
    _case(cases, id="terminal-out-with-escapes", cls="terminal", kind="tether", commands=("simulate", "rootlocus"),
          text=_passing(), base=T, expect=(0, 1), legal=True, out_name="out\x1b]0;pwned\x07\x1b[2J\nx",
          note="the wrote ... to DIR line escapes the --out path")


def _markdown(cases):
    for label, name in MARKDOWN_NAMES.items():
        for kind, command in (("tether", "report"), ("tether", "compare"), ("barycenter", "report")):
            _case(cases, id=f"markdown-name-{label}-{kind}-{command}", cls="markdown", kind=kind,
                  commands=(command,), doc=_settle_free(_fast(BASE[kind], (set_, "name", name))), base=BASE[kind],
                  expect=(0, 1), legal=True, slow=(kind, command) == ("tether", "report") or label == "image",
                  note="accepted (a plain file name), written to Markdown as literal text (the tether report "
                       "under -m slow: the barycenter's is the quickest report)")


def _dedup(cases):
    _case(cases, id="alternatives-dedup-self-twice", cls="alternatives-dedup", kind="tether", commands=("report",),
          doc=_settle_free(_fast(T, (set_, "report.alternatives", [DESIGN_FILE, f"./{DESIGN_FILE}"]))), base=T,
          expect=(0, 1), legal=True, slow=True,
          note="the design's own row and one row for the file listed twice (a report: under -m slow; "
               "test_hostile's load_alternatives test is the default suite's case)")


# ------------------------------------------------------------------------------------------------------------
# laying a case out, snapshotting, judging

@dataclasses.dataclass
class Prepared:
    root: Path          # the temporary directory (everything the run may touch)
    work: Path          # the working directory of the run
    design: str         # the design path as given on the command line
    out: Path           # the --out directory
    argv: list          # the command line after "lincoulomb"
    file: str           # the design's file name (for {file} in keys)


def prepare(case, command, root, out_state=None):
    """Lay ``case`` out under ``root`` for ``command``; return a `Prepared`.

    ``out_state`` overrides the case's: "earlier" fills --out with an earlier run's results first.
    """
    root = Path(root)
    work = root / "work"
    designs = work / "designs"
    designs.mkdir(parents=True, exist_ok=True)
    for name in shipped_names():                 # siblings, so [report] alternatives resolve
        shutil.copyfile(DESIGNS / name, designs / name)
    design = designs / case.design_file
    sp = case.special
    if sp is not None and sp.startswith("gate-"):
        design = _lay_gate(case, work)
    elif sp is None or sp == "bigname":
        design.write_bytes(case.design_bytes())
    elif sp == "fifo":
        os.mkfifo(design)
    elif sp == "devzero":
        design = Path("/dev/zero")
    elif sp == "devnull":
        design = Path("/dev/null")
    elif sp == "urandom":
        design = Path("/dev/urandom")
    elif sp == "directory":
        design = designs
    elif sp == "missing":
        pass
    elif sp == "symlink-loop":
        os.symlink(DESIGN_FILE, design)
    elif sp == "symlink-devzero":
        os.symlink("/dev/zero", design)
    else:
        raise ValueError(sp)
    for name, text in case.designs:
        (designs / name).write_text(text)
    out = root / case.out_name
    out_state = out_state or case.out_state
    if out_state == "under-loop":           # --out below a link to itself
        os.symlink("loop", root / "loop")
        out = root / "loop" / "x"
    elif out_state == "default-blocked":    # the default destinations' parents are files
        (work / "out").write_text("not a folder\n")
        (work / "reports").write_text("not a folder\n")
    elif out_state in ("report-wrote", "invariant-wrote"):
        _lay_other_command(out, out_state.split("-")[0])
    elif out_state == "file":
        out.write_text("not a directory\n")
    elif out_state == "foreign":
        out.mkdir()
        (out / "thesis.tex").write_text("precious\n")
    elif out_state == "earlier":            # what an earlier simulate/report/... run left there
        out.mkdir()
        for name in ("metrics.json", "linear.csv", "nonlinear.csv", "response.png", "saturation.png", "report.md",
                     "report.html", "rootlocus.png", "rootlocus.json", "compare.md", "compare.csv", "result.json",
                     "gamma.png", "barycenter.json", "fig1_deviations.png"):
            (out / name).write_text(f"earlier {name}\n" if not name.endswith(".json") else '{"design": "earlier"}\n')
    subst = {"design": str(design), "out": str(out), "work": str(work)}
    if case.argv is not None:
        argv = [a.format(**subst) for a in case.argv]
    else:
        argv = [command, str(design)]
        if command in TAKES_OUT:
            argv += ["--out", str(out)]
        if command == "report":
            argv.append("--quiet")
        argv += list(case.args)
    return Prepared(root=root, work=work, design=str(design), out=out, argv=argv, file=Path(design).name)


#: What an earlier run of another command left in a shared --out (its manifest lists them).
OTHER_COMMAND_FILES = {"report": ("report.md", "report.html", "metrics.json", "response.png", "rootlocus.png"),
                       "invariant": ("result.json", "gamma.png")}


def _lay_other_command(out, command):
    """``out`` as ``command`` (of another design) left it, through lincoulomb's own output directory."""
    from lincoulomb.core.output import OutputDirectory

    with OutputDirectory(out, command) as folder:
        folder.publish({name: f"{command}'s {name}\n".encode() for name in OTHER_COMMAND_FILES[command]})


def _lay_gate(case, work):
    """The folder a gate-walk or terminal case gives to ``check``: a passing design and the hostile entry."""
    gate = work / GATE
    gate.mkdir()
    sp = case.special
    if sp != "gate-control-names":
        (gate / "ok.toml").write_text(case.text)
    if sp == "gate-dangling":
        os.symlink("nowhere.toml", gate / "missing.toml")
    elif sp == "gate-device":
        os.symlink("/dev/zero", gate / "zero.toml")
    elif sp == "gate-fifo":
        os.mkfifo(gate / "pipe.toml")
    elif sp == "gate-link-loop":
        os.symlink("loop.toml", gate / "loop.toml")
    elif sp == "gate-linked-folder":
        (work / "elsewhere").mkdir()
        (work / "elsewhere" / "failing.toml").write_text(_failing())
        os.symlink("../elsewhere", gate / "shared")
    elif sp == "gate-folder-loop":
        os.symlink(".", gate / "again")
    elif sp == "gate-deep":
        deep = gate
        for _ in range(1000):                      # one at a time: Path.mkdir(parents=True) recurses
            deep = deep / "d"
            deep.mkdir()
        (deep / "failing.toml").write_text(_failing())
    elif sp == "gate-unreadable":
        (gate / "locked").mkdir()
        (gate / "locked" / "failing.toml").write_text(_failing())
        os.chmod(gate / "locked", 0)
    elif sp == "gate-pyproject":
        (gate / "pyproject.toml").write_text('[project]\nname = "mine"\n\n[tool.ruff]\nline-length = 120\n')
        for hidden in (".hidden", "venv"):
            (gate / hidden).mkdir()
            (gate / hidden / "failing.toml").write_text(_failing())
        (gate / "venv" / "pyvenv.cfg").write_text("home = /usr/bin\n")
    elif sp == "gate-control-names":
        for name in CONTROL_NAMES:
            (gate / name).write_text(case.text)
    else:
        raise ValueError(sp)
    return gate


def remove_tree(root):
    """Remove ``root`` without recursion (a 1000-level tree defeats shutil.rmtree's), permissions restored."""
    root = Path(root)
    if not root.exists():
        return
    stack, folders = [root], []
    while stack:
        folder = stack.pop()
        os.chmod(folder, 0o755)
        folders.append(folder)
        with os.scandir(folder) as listing:
            for entry in listing:
                if entry.is_dir(follow_symlinks=False):
                    stack.append(Path(entry.path))
                else:
                    os.unlink(entry.path)
    for folder in reversed(folders):
        os.rmdir(folder)


def _entries(root):
    """Every path below ``root`` (links not followed), walked without recursion."""
    stack = [Path(root)]
    while stack:
        folder = stack.pop()
        with os.scandir(folder) as listing:
            for entry in listing:
                yield Path(entry.path)
                if entry.is_dir(follow_symlinks=False):
                    stack.append(Path(entry.path))


def snapshot(root):
    """{relative path: (type, size, sha256/target)} of every entry under ``root`` (special files not opened)."""
    root = Path(root)
    tree = {}
    for p in _entries(root):
        rel = str(p.relative_to(root))
        st = os.lstat(p)
        if stat.S_ISLNK(st.st_mode):
            tree[rel] = ("link", os.readlink(p))
        elif stat.S_ISDIR(st.st_mode):
            tree[rel] = ("dir", stat.S_IMODE(st.st_mode))
        elif stat.S_ISREG(st.st_mode):
            h = hashlib.sha256()
            with open(p, "rb") as f:
                for chunk in iter(lambda: f.read(1 << 20), b""):
                    h.update(chunk)
            tree[rel] = ("file", st.st_size, h.hexdigest())
        else:
            tree[rel] = ("special", stat.S_IFMT(st.st_mode))
    return tree


@dataclasses.dataclass
class Result:
    code: object            # int, or None on a hang
    stderr: str
    elapsed: float
    timed_out: bool = False
    crashed: str = ""       # an exception that escaped main() (in process), or a signal
    stdout: str = ""


def child_env():
    """Environment of a child run: no debug tracebacks, one BLAS thread, no display."""
    env = dict(os.environ)
    env.pop("LINCOULOMB_DEBUG", None)
    env.update(OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1", MKL_NUM_THREADS="1", MPLBACKEND="Agg")
    return env


#: Address-space limit of a child run: a memory blow-up becomes a MemoryError, not a swamped machine.
SUBPROCESS_MEMORY = 3 << 30


#: A command-line prefix that runs a program without capabilities (root's permission checks then apply).
UNPRIVILEGED = ("setpriv", "--bounding-set=-all", "--inh-caps=-all", "--")


def unprivileged_prefix():
    """`UNPRIVILEGED` if it works here (setpriv present, allowed to drop capabilities), else None."""
    import subprocess

    if shutil.which("setpriv") is None:
        return None
    probe = subprocess.run([*UNPRIVILEGED, sys.executable, "-c", "import os; os.listdir('/proc/self')"],
                           capture_output=True)
    return UNPRIVILEGED if probe.returncode == 0 else None


def run_subprocess(python, prep, timeout=30.0, memory=SUBPROCESS_MEMORY, prefix=()):
    """``python -m lincoulomb ARGV`` in ``prep.work`` with a timeout and a memory limit (after ``prefix``, such
    as `UNPRIVILEGED`); a `Result`."""
    import resource
    import signal
    import subprocess
    import time

    def limit():
        resource.setrlimit(resource.RLIMIT_AS, (memory, memory))

    start = time.monotonic()
    proc = subprocess.Popen([*prefix, python, "-m", "lincoulomb", *prep.argv], cwd=prep.work, env=child_env(),
                            stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            start_new_session=True, preexec_fn=limit)
    timed_out = False
    try:
        out, err = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        timed_out = True
        os.killpg(proc.pid, signal.SIGKILL)
        out, err = proc.communicate()
    elapsed = time.monotonic() - start
    code = None if timed_out else proc.returncode
    crashed = ""
    if code is not None and code < 0:                # killed by a signal: a crash, not an exit code
        crashed = f"killed by signal {-code} ({signal.Signals(-code).name})"
        code = None
    return Result(code=code, stderr=err.decode("utf-8", "replace"), elapsed=elapsed, timed_out=timed_out,
                  crashed=crashed, stdout=out.decode("utf-8", "replace"))


def _vm_size():
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmSize:"):
                return int(line.split()[1]) * 1024
    return 0


def show_warning(message, category, filename, lineno, file=None, line=None):
    """Print a warning to sys.stderr as the interpreter does outside pytest."""
    sys.stderr.write(__import__("warnings").formatwarning(message, category, filename, lineno, line))


def run_forked(prep, timeout=15.0, memory_extra=5 << 29):
    """``lincoulomb.cli.main(ARGV)`` in a forked copy of this process (already imported: fast), in
    ``prep.work``, with fd 2 captured, a timeout and an address-space limit; a `Result`."""
    import resource
    import signal
    import tempfile
    import time
    import traceback
    import warnings

    err = tempfile.TemporaryFile()
    out = tempfile.TemporaryFile()
    r, w = os.pipe()
    start = time.monotonic()
    sys.stdout.flush()
    sys.stderr.flush()
    pid = os.fork()
    if pid == 0:                                    # the child: never returns
        status = b"exc"
        try:
            os.close(r)
            os.setsid()
            os.chdir(prep.work)
            null = os.open(os.devnull, os.O_RDWR)
            os.dup2(null, 0)
            os.dup2(out.fileno(), 1)
            os.dup2(err.fileno(), 2)
            sys.stdin = open(0, closefd=False)
            sys.stdout = open(1, "w", closefd=False)
            sys.stderr = open(2, "w", closefd=False, buffering=1)
            import faulthandler
            faulthandler.disable()                  # a crash is reported by the parent, not dumped
            for sig in (signal.SIGALRM, signal.SIGINT, signal.SIGTERM):
                signal.signal(sig, signal.SIG_DFL)
            signal.setitimer(signal.ITIMER_REAL, 0)
            limit = _vm_size() + memory_extra
            resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
            warnings.resetwarnings()
            warnings.simplefilter("default")
            warnings.showwarning = show_warning
            os.environ.pop("LINCOULOMB_DEBUG", None)
            from lincoulomb.cli import main
            code = main(list(prep.argv))
            status = str(code).encode()
        except BaseException:
            traceback.print_exc()
        finally:
            try:
                sys.stderr.flush()
                sys.stdout.flush()
                os.write(w, status)
            finally:
                os._exit(0)
    os.close(w)
    timed_out = False
    deadline = start + timeout
    wstatus = 0
    while True:
        done, wstatus = os.waitpid(pid, os.WNOHANG)
        if done:
            break
        if time.monotonic() > deadline:
            timed_out = True
            os.kill(pid, signal.SIGKILL)
            os.waitpid(pid, 0)
            break
        time.sleep(0.01)
    elapsed = time.monotonic() - start
    status = os.read(r, 64).decode()
    os.close(r)
    err.seek(0)
    text = err.read().decode("utf-8", "replace")
    err.close()
    out.seek(0)
    printed = out.read().decode("utf-8", "replace")
    out.close()
    code, crashed = None, ""
    if not timed_out:
        if status.lstrip("-").isdigit():
            code = int(status)
        elif os.WIFSIGNALED(wstatus):
            crashed = f"killed by signal {os.WTERMSIG(wstatus)} ({signal.Signals(os.WTERMSIG(wstatus)).name})"
        else:
            crashed = "exception escaped main()" if status == "exc" else "child died"
    return Result(code=code, stderr=text, elapsed=elapsed, timed_out=timed_out, crashed=crashed, stdout=printed)


#: Failure labels, in the order of the findings table.
LABELS = {
    "exit-3": "exit 3 (internal error)",
    "traceback": "traceback on stderr",
    "uncaught-exception": "crash: exception escaped main(), or killed by a signal (segfault)",
    "hang": "hang (killed at the timeout)",
    "slow": "refused, but slower than 10 s",
    "wrong-exit-0": "wrong exit 0 (bad input accepted, or a failed simulation not noticed)",
    "wrong-exit-1": "wrong exit 1 (bad input reported as a failed design)",
    "wrong-exit-other": "other wrong exit code",
    "refused-legal": "legal input refused (exit 2)",
    "multi-line-stderr": "more than one stderr line",
    "no-stderr-line": "exit 2 with nothing on stderr",
    "stderr-over-4KiB": "stderr line over 4 KiB (echoes a huge value)",
    "key-not-named": "message does not name the key",
    "no-suggestion": "unknown key: nearest valid key not suggested",
    "casadi-warnings": "CasADi WARNING(...) lines on stderr",
    "files-written": "files or directories created",
    "files-lost": "files removed or changed",
    "dotfile-leftover": "temporary dot-file left behind",
    "outputs-missing": "legal design: expected outputs not written",
    "name-not-literal": "legal name not shown literally",
    "raw-html": "HTML in the name not escaped in report.md/html",
    "no-warning": "missing alternative: no warning naming it",
    "raw-control": "a raw control character (escape, bell, carriage return, ...) on stdout or stderr",
    "stdout-key-missing": "stdout does not name the entry (the ERROR, FAILED or SKIPPED line)",
    "blames-out": "no --out was given, yet the message blames --out",
    "junit-not-xml": "the JUnit file is not well-formed XML",
    "markdown-live": "report.md or compare.md turns user text into a link, an image or raw HTML",
    "init-not-loaded": "init: the written file does not load, or not with the name given",
    "rows-repeated": "an alternative listed twice makes two comparison rows",
}

EXPECTED_OUTPUTS = {
    "simulate": ("response.png", "metrics.json"), "rootlocus": ("rootlocus.png", "rootlocus.json"),
    "compare": ("compare.md", "compare.csv"), "report": ("report.md", "report.html", "metrics.json"),
    "invariant": ("gamma.png", "result.json"), "barycenter": ("fig1_deviations.png", "barycenter.json"),
}


def _stderr_lines(text):
    # strict: every Unicode line boundary counts (\n, \r, \v, \f, \x1c-\x1e, \x85, \u2028, \u2029)
    return [ln for ln in text.splitlines() if ln.strip()] if text.strip() else []


_FULL_KEY = re.compile(r"^[\w.-]*\w$")


def _named(key, text):
    """``key`` occurs in ``text`` as a whole key (not inside a longer one); a fragment (``~frag``) anywhere."""
    if key.startswith("~"):
        return key[1:] in text
    if key == "name":       # "must be a plain file name" is not naming the key `name`
        text = text.replace("file name", "")
    if not _FULL_KEY.match(key):
        return key in text
    lead = "" if not key[0].isalnum() and key[0] != "_" else r"(?<![\w.])"
    return re.search(lead + re.escape(key) + r"(?![\w])", text) is not None


_PREFIX = re.compile(r"^lincoulomb(?: [\w()-]+)?: (?:error: )?", re.M)


def _message(stderr):
    """stderr without the ``lincoulomb <command>: error:`` prefixes (the command name is not a key)."""
    return _PREFIX.sub("", stderr)


def _key_named(spec, stderr, prep):
    subst = {"{file}": prep.file, "{out}": str(prep.out), "{work}": str(prep.work)}
    unquoted = stderr.replace('"', "")     # a key outside TOML's bare-key letters is quoted as TOML writes it
    for o in spec.split("|"):
        for k, v in subst.items():
            o = o.replace(k, v)
        if _named(o, stderr) or _named(o, unquoted):
            return True
    return False


def judge(case, command, result, before, after, prep):
    """Failure labels of one run (empty when it meets the contract)."""
    problems = []
    err = result.stderr
    lines = _stderr_lines(err)
    if result.crashed:
        problems.append("uncaught-exception")
    if result.timed_out:
        problems.append("hang")
    code = result.code
    if "Traceback (most recent call last)" in err:
        problems.append("traceback")
    if code == 3:
        problems.append("exit-3")
    if code is not None and code not in case.expect and code != 3:
        if case.legal and code == 2:
            problems.append("refused-legal")
        elif code in (0, 1):
            problems.append(f"wrong-exit-{code}")
        else:
            problems.append("wrong-exit-other")
    if code == 2 and 2 in case.expect:
        if not lines:
            problems.append("no-stderr-line")
        elif len(lines) > 1:
            problems.append("multi-line-stderr")
        if any(len(ln) > 4096 for ln in lines):
            problems.append("stderr-over-4KiB")
        msg = _message(err)
        if lines and not all(_key_named(k, msg, prep) for k in case.keys):
            problems.append("key-not-named")
        echo = case.keys[0].split("|")[0].lstrip("~") if case.keys else ""
        if lines and case.suggest and not _named(case.suggest, msg.replace(echo, "", 1)):
            problems.append("no-suggestion")
        if result.elapsed > 10:
            problems.append("slow")
    elif not case.legal and len(lines) > 1 and "multi-line-stderr" not in problems:
        if case.cls != "exit1" or len(lines) > 2:
            problems.append("multi-line-stderr")
    if "WARNING(" in err:
        problems.append("casadi-warnings")
    if _raw_control(err) or _raw_control(result.stdout):
        problems.append("raw-control")
    if not all(_key_named(k, result.stdout, prep) for k in case.stdout_keys):
        problems.append("stdout-key-missing")
    if "--out" not in prep.argv and "--out:" in err:
        problems.append("blames-out")
    # the tree
    added = sorted(set(after) - set(before))
    removed = sorted(set(before) - set(after))
    changed = sorted(k for k in set(before) & set(after) if before[k] != after[k])
    if any(Path(p).name.startswith(".") for p in added):
        problems.append("dotfile-leftover")
    if removed or changed:
        problems.append("files-lost")
    if case.legal:
        if code in (0, 1):
            problems += _judge_outputs(case, command, prep, result)
        if case.cls == "missing-alternative" and command == "report" and code in (0, 1):
            report = prep.out / "report.md"
            text = err + (report.read_text() if report.is_file() else "")
            if not all(_key_named(k, text, prep) for k in case.keys):
                problems.append("no-warning")
    elif added and not (case.cls == "exit1" and code == 1 and command != "simulate") and not (code == 0 in case.expect):
        problems.append("files-written")
    return problems


def _raw_control(text):
    """Whether ``text`` holds a character that drives a terminal (anything but line breaks and tabs)."""
    import unicodedata

    return any(c not in "\n\t" and unicodedata.category(c) in ("Cc", "Cf", "Zl", "Zp") for c in text)


def _markdown_inline(md):
    """(type, text, attributes) of every inline token of a Markdown text as GitHub-flavoured Markdown parses it,
    each run of inline text first as ("inline", its plain text, {}); None without markdown-it."""
    try:
        from markdown_it import MarkdownIt
    except ImportError:
        return None
    out = []
    for token in MarkdownIt("commonmark").enable("table").enable("strikethrough").parse(md):
        if token.type == "html_block":
            out.append(("html_block", token.content, {}))
        if token.type != "inline":
            continue
        children = token.children or []
        out.append(("inline", "".join(c.content for c in children if c.type in ("text", "code_inline")), {}))
        out += [(c.type, c.content, dict(c.attrs)) for c in children]
    return out


def _judge_markdown(md, name, local):
    """Labels for a Markdown file whose user text (``name``) is live or not shown literally."""
    inline = _markdown_inline(md)
    if inline is None:                      # no parser here: the raw text at least
        return [] if name in md else ["name-not-literal"]
    problems = []
    if any(kind in ("link_open", "html_inline", "html_block") or (kind == "image" and attrs.get("src") not in local)
           for kind, _, attrs in inline):
        problems.append("markdown-live")
    if not any(kind == "inline" and name in text for kind, text, _ in inline):
        problems.append("name-not-literal")
    return problems


def _judge_init(prep, result):
    argv = prep.argv
    target = Path(argv[argv.index("--out") + 1])
    try:
        data = tomllib.loads(target.read_text(encoding="utf-8"))
    except (OSError, tomllib.TOMLDecodeError):
        return ["init-not-loaded"]
    problems = [] if data.get("name") == argv[2] else ["init-not-loaded"]
    if len(result.stdout.splitlines()) != 1:
        problems.append("raw-control")
    return problems


def _judge_junit(prep):
    import xml.dom.minidom

    argv = prep.argv
    try:
        xml.dom.minidom.parse(argv[argv.index("--junit") + 1])
    except Exception:                                   # noqa: BLE001 - whatever the parser objects to
        return ["junit-not-xml"]
    return []


def _judge_outputs(case, command, prep, result):
    problems = []
    out = prep.out
    if case.cls == "init":
        return _judge_init(prep, result)
    if "--junit" in prep.argv:
        return _judge_junit(prep)
    if case.cls == "alternatives-dedup":
        import json
        rows = json.loads((out / "metrics.json").read_text())["comparison"]
        name = tomllib.loads(case.text)["name"]
        return [] if [r["name"] for r in rows].count(name) == 2 else ["rows-repeated"]
    if case.cls == "missing-alternative":
        if command == "report":
            if not (out / "report.md").is_file():
                problems.append("outputs-missing")
        return problems
    want = EXPECTED_OUTPUTS.get(command, ())
    if not all((out / f).is_file() for f in want):
        return ["outputs-missing"]
    name = tomllib.loads(case.text)["name"]
    for meta in ("metrics.json", "result.json", "barycenter.json"):
        if (out / meta).is_file():
            import json
            data = json.loads((out / meta).read_text())
            if isinstance(data, dict) and data.get("design") not in (None, name):
                problems.append("name-not-literal")
    if command == "report":
        md = (out / "report.md").read_text()
        html = (out / "report.html").read_text()
        if case.check_html and ("<img" in md.lower() or "<img onerror" in html.lower()):
            problems.append("raw-html")
        problems += _judge_markdown(md, f"Design report: {name}", {p.name for p in out.glob("*.png")})
        if not any(out.glob("*.png")):
            problems.append("outputs-missing")
    if command == "compare":
        problems += _judge_markdown((out / "compare.md").read_text(), name, set())
    return problems


def describe(problems):
    return ", ".join(LABELS.get(p, p) for p in problems)


def main(argv=None):
    import argparse
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--list", action="store_true")
    p.add_argument("--show", metavar="ID")
    args = p.parse_args(argv)
    cases = corpus()
    if args.show:
        case = next(c for c in cases if c.id == args.show)
        print(case)
        data = case.design_bytes()
        if data is not None:
            sys.stdout.write(data[:4000].decode("utf-8", "replace"))
        return 0
    if args.list:
        for c in cases:
            print(f"{c.id:<60} {c.cls:<20} {','.join(c.commands):<40} expect {c.expect} keys {c.keys}")
        return 0
    by = Counter(c.cls for c in cases)
    runs = Counter()
    for c in cases:
        runs[c.cls] += len(c.commands)
    print(f"{'class':<20} {'files':>5} {'runs':>5}  description")
    for cls, desc in CLASSES.items():
        print(f"{cls:<20} {by[cls]:>5} {runs[cls]:>5}  {desc}")
    print(f"{'total':<20} {sum(by.values()):>5} {sum(runs.values()):>5}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
