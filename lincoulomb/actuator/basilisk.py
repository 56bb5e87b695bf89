r"""A two-craft design flown in Basilisk (AVS Lab): the exported scenario script and its comparison.

`scenario_script` writes a self-contained Basilisk scenario of a design's closed loop (the text of
``lincoulomb export basilisk``): two `spacecraft.Spacecraft` under point-mass gravity with the design's
mu, starting from the design's initial state (the inertial states are computed here, by
`lincoulomb.tether.nonlinear.kinematics.initial_state`, and written as numbers), Basilisk's
``msmForceTorque`` with the design's spheres, and a Python module that every control period evaluates
the design's law on the measured states, turns the commanded charges into craft voltages through the
elastance at the current geometry (V = S_c q, `lincoulomb.actuator.elastance`), clips them to the
voltage limit and writes them to msmForceTorque.  Running it writes the CSV columns of
``lincoulomb simulate`` plus the two voltages.

`basilisk_comparison` runs that script (imported from its text, in process) at several dynamics steps
and compares δL with lincoulomb's nonlinear sampled-control result
(`lincoulomb.tether.nonlinear.nonlinear_response`, CVODES at tolerance 1e-12, the same control period).
Basilisk holds each step's MSM force over the step (extForceTorque reads it once per step), so its
error is first order in the step.  Between control instants the craft hold voltages, not charges:
the charges msmForceTorque solves for drift with the separation; the comparison reports that drift.
"""

from __future__ import annotations

import dataclasses
import math
import textwrap
import types
from typing import Any
from dataclasses import dataclass

import numpy as np

from ..core.errors import ParameterError
from ..core.fmt import brief, num
from ..core.history import TimeHistory
from ..core.version import __version__
from .scenario_body import BODY

__all__ = ["MARKER", "DEFAULT_CONTROL_PERIOD_S", "DEFAULT_STEP_S", "ScenarioNumbers", "scenario_numbers",
           "scenario_script", "load_scenario", "actuator_section", "BasiliskRun", "BasiliskComparison", "basilisk_comparison"]

#: The first line of every exported script: lincoulomb replaces a file only if it carries it.
MARKER = b"# written by lincoulomb export basilisk: lincoulomb may replace this file (keep this line)"
#: The control period of a design without ``simulation.control_period_s`` [s].
DEFAULT_CONTROL_PERIOD_S = 60.0
#: The default Basilisk dynamics step [s] (it must divide the control period).
DEFAULT_STEP_S = 10.0
#: CVODES tolerances of lincoulomb's reference run in `basilisk_comparison` (canonical units).
REFERENCE_REL_TOL, REFERENCE_ABS_TOL = 1e-12, 1e-14
#: msmForceTorque.cpp hard-codes k_c.
BASILISK_COULOMB_CONSTANT = 8.99e9


@dataclass(frozen=True)
class ScenarioNumbers:
    """Every number the exported scenario needs (SI units)."""

    design_name: str
    mu: float
    masses_kg: tuple
    separation_m: float
    orbit_rate: float
    orbit_period_s: float
    q_ref_abs: float
    q_equilibrium: float
    gain: tuple
    control_period_s: float
    control_period_stated: bool
    max_abs_charge_c: float | None
    max_abs_voltage_v: float | None
    sphere_radii_m: tuple
    sphere_offsets_m: tuple
    r1: tuple
    v1: tuple
    r2: tuple
    v2: tuple
    duration_s: float
    law: str


def _actuator(design):
    actuator = getattr(design, "actuator", None)
    if actuator is None:
        raise ParameterError("[actuator]", "the Basilisk scenario needs the craft's spheres: add an [actuator] "
                                           "section with sphere_radii_m (and max_abs_voltage_kV)")
    if actuator.n_craft != 2:
        raise ParameterError("actuator.sphere_radii_m", f"a two-craft tether needs 2 craft, got {actuator.n_craft}")
    if not actuator.single_spheres:
        # the scenario holds each craft's attitude inertial, while lincoulomb's body frames turn with the orbit
        # frame: offset spheres would rotate once per orbit relative to the design (a 30 % force change)
        raise ParameterError("actuator.sphere_radii_m", "the Basilisk scenario supports one sphere per craft at its "
                                                        "centre of mass (its attitude is held inertial); craft of "
                                                        "several or offset spheres are not exported yet")
    return actuator


def scenario_numbers(design) -> ScenarioNumbers:
    """The numbers of the scenario of a two-craft `TetherDesign` with an ``[actuator]`` section.

    Raises
    ------
    ParameterError
        Without ``[actuator]``, with a Debye length (msmForceTorque has no plasma shielding) or a
        Coulomb constant other than Basilisk's 8.99e9.
    """
    from ..tether.nonlinear.equilibrium import reference_equilibrium
    from ..tether.nonlinear.kinematics import initial_state

    actuator = _actuator(design)
    f, settings = design.formation, design.simulation
    if f.debye_length is not None:
        raise ParameterError("formation.debye_length_m", "Basilisk's msmForceTorque has no plasma shielding; "
                                                         "remove the Debye length to export the design")
    if f.coulomb_constant != BASILISK_COULOMB_CONSTANT:
        raise ParameterError("formation.coulomb_constant", f"Basilisk's msmForceTorque uses k_c = 8.99e9, "
                                                           f"the design {f.coulomb_constant!r}")
    equilibrium = reference_equilibrium(f, settings.reference_charge)
    x0 = initial_state(f, design.initial, equilibrium)
    r_ref, l_ref, w = f.orbit_radius, f.separation, f.orbit_rate
    big_r, big_v = x0[0:3] * r_ref, x0[3:6] * r_ref * w
    rho, rho_dot = x0[6:9] * l_ref, x0[9:12] * l_ref * w
    big_m = f.total_mass
    r1, r2 = big_r + f.m2 / big_m * rho, big_r - f.m1 / big_m * rho
    v1, v2 = big_v + f.m2 / big_m * rho_dot, big_v - f.m1 / big_m * rho_dot
    period = settings.control_period
    return ScenarioNumbers(
        design_name=design.name, mu=f.mu, masses_kg=(f.m1, f.m2), separation_m=l_ref, orbit_rate=w,
        orbit_period_s=f.orbit_period, q_ref_abs=abs(f.reference_charge_product),
        q_equilibrium=equilibrium.charge_product, gain=tuple(float(k) for k in np.ravel(design.law.gain_nd)),
        control_period_s=DEFAULT_CONTROL_PERIOD_S if period is None else float(period),
        control_period_stated=period is not None, max_abs_charge_c=design.max_abs_charge,
        max_abs_voltage_v=actuator.max_abs_voltage_V, sphere_radii_m=actuator.sphere_radii_m,
        sphere_offsets_m=actuator.sphere_offsets_m, r1=tuple(map(float, r1)), v1=tuple(map(float, v1)),
        r2=tuple(map(float, r2)), v2=tuple(map(float, v2)), duration_s=settings.orbits * f.orbit_period,
        law=design.law.describe())


def _vec(v):
    return "(" + ", ".join(repr(float(x)) for x in v) + ")"


def scenario_script(design, source: str | None = None) -> str:
    """The Basilisk scenario script of ``design`` (Python source text); ``source`` names the design file."""
    n = scenario_numbers(design)
    offsets = "(" + ", ".join("(" + ", ".join(_vec(o) for o in craft) + ",)" for craft in n.sphere_offsets_m) + ")"
    radii = "(" + ", ".join(_vec(r)[:-1] + ",)" for r in n.sphere_radii_m) + ")"
    period_note = ("simulation.control_period_s of the design" if n.control_period_stated else
                   f"the design sets no simulation.control_period_s: lincoulomb's default {DEFAULT_CONTROL_PERIOD_S} s")
    summary = textwrap.fill(
        f"Written by lincoulomb {__version__} (`lincoulomb export basilisk`).  Two point-mass craft on the "
        "design's circular orbit under point-mass gravity, starting from the design's initial state; "
        "Basilisk's msmForceTorque with the design's spheres turns the craft voltages into forces; every "
        f"control period a Python module evaluates the design's law ({n.law}) on the measured states and "
        "writes the voltages that hold the commanded charges at the current geometry, clipped to the voltage "
        "limit.", width=104)
    title = f"Basilisk scenario of the lincoulomb design {n.design_name!r}{f' ({source})' if source else ''}."
    # user text inside the docstring: no backslash escapes, no closing quotes
    title, summary = (text.replace("\\", "\\\\").replace('"""', '\\"\\"\\"') for text in (title, summary))
    head = f'''#!/usr/bin/env python3
{MARKER.decode()}
"""{title}

{summary}

    python THIS_SCRIPT.py [--step S] [--csv FILE] [--orbits N] [--output-step S] [--hold voltage|charge]

writes the columns of `lincoulomb simulate` (t_s, t_orbits, dL_m, psi_rad, theta_rad, the rates, q1_uC,
q2_uC, Q_uC2) plus V1_kV and V2_kV.  q1_uC and q2_uC are the charges msmForceTorque solves for at each row: equal to
the commanded ones at the control instants, drifting with the separation in between (the voltages are
held, not the charges).  Needs Basilisk (pip install bsk) and NumPy only.
"""

import argparse
import math
import sys

import numpy as np
from Basilisk.architecture import messaging, sysModel
from Basilisk.simulation import extForceTorque, msmForceTorque, spacecraft
from Basilisk.utilities import SimulationBaseClass, simHelpers, simIncludeGravBody

# ---------------------------------------------------------------------------------------------------
# The design's numbers (SI units), computed by lincoulomb at export time.
# ---------------------------------------------------------------------------------------------------
DESIGN_NAME = {n.design_name!r}
MU = {n.mu!r}                          # gravitational parameter [m^3/s^2]
MASSES_KG = {_vec(n.masses_kg)}
L_REF = {n.separation_m!r}                        # reference separation [m]
ORBIT_RATE = {n.orbit_rate!r}               # Omega [rad/s]; the orbit period is {n.orbit_period_s:.6g} s
COULOMB_CONSTANT = {BASILISK_COULOMB_CONSTANT!r}             # k_c [N m^2/C^2], msmForceTorque's value
Q_REF_ABS = {n.q_ref_abs!r}         # |Q_ref| = 3 Omega^2 L^3 m1 m2 / (k_c (m1 + m2)) [C^2] (Eq. 7)
Q_EQUILIBRIUM = {n.q_equilibrium!r}    # the charge product the loop runs about [C^2]
# the law: Q = Q_EQUILIBRIUM - Q_REF_ABS * GAIN . (psi, psi', dL/L_REF, dL'/L_REF), ' = d/d(ORBIT_RATE t)
GAIN = {_vec(n.gain)}
CONTROL_PERIOD_S = {n.control_period_s!r}            # {period_note}
MAX_ABS_CHARGE_C = {n.max_abs_charge_c!r}           # [charge] max_abs_uC (None: unbounded)
MAX_ABS_VOLTAGE_V = {n.max_abs_voltage_v!r}          # [actuator] max_abs_voltage_kV (None: unbounded)
SPHERE_RADII_M = {radii}        # per craft its spheres' radii
SPHERE_OFFSETS_M = {offsets}  # body-frame centres
# inertial initial states [m, m/s]: the centre of mass on its circular orbit on the x axis, moving along y
R1_0 = {_vec(n.r1)}
V1_0 = {_vec(n.v1)}
R2_0 = {_vec(n.r2)}
V2_0 = {_vec(n.v2)}
DURATION_S = {n.duration_s!r}          # simulation.orbits of the design
DEFAULT_STEP_S = {DEFAULT_STEP_S!r}
'''
    return head + BODY


def load_scenario(script: str, name: str = "lincoulomb_basilisk_scenario") -> types.ModuleType:
    """The scenario script as a module (executed from its text; Basilisk is imported).

    Importing Basilisk sets matplotlib's global settings (``figure.autolayout``, sizes, fonts): they are
    restored, so that a report drawn after a Basilisk comparison looks as it does alone, and its `run`
    restores them too.
    """
    import matplotlib

    module = types.ModuleType(name)
    module.__file__ = f"<{name}>"
    with matplotlib.rc_context():
        exec(compile(script, module.__file__, "exec"), module.__dict__)
    run = getattr(module, "run")

    def restoring(*args: Any, **kwargs: Any) -> Any:
        with matplotlib.rc_context():
            return run(*args, **kwargs)

    setattr(module, "run", restoring)
    return module


@dataclass(frozen=True)
class BasiliskRun:
    """One Basilisk run of the scenario at one dynamics step."""

    step_s: float
    history: TimeHistory          # Basilisk's δL [m] at every control instant
    max_abs_diff_dL_m: float      # against lincoulomb at the same instants
    max_abs_voltage_V: float
    max_charge_drift: float       # largest |q(t) / q(t_k) - 1| of craft 1 within a control period (every step)

    def __repr__(self) -> str:
        return brief(self, f"step {self.step_s:g} s", f"max |ΔδL| {self.max_abs_diff_dL_m:.3g} m against lincoulomb")


@dataclass(frozen=True)
class BasiliskComparison:
    """lincoulomb's nonlinear sampled loop against the exported Basilisk scenario at several steps.

    Attributes
    ----------
    t, dL : lincoulomb's δL [m] at the control instants (the Basilisk rows).
    runs : one `BasiliskRun` per step, in the order given.
    order : slope of log max|ΔδL| against log step (1 for a first-order error), None with one step.
    extrapolated_diff_dL_m : max|δL_0 - δL_lincoulomb| with δL_0 the Richardson extrapolation to a zero step
        of the two finest runs (first order: δL_0 = (r δL_fine - δL_coarse)/(r - 1), r the step ratio):
        what remains once the step's error is removed (the charge drift of the held voltages, the
        integrators' tolerances); None with one step.
    drift_effect_dL_m : max|δL(voltages held) - δL(charges held)| of two Basilisk runs at the finest step:
        what the drift of the charges under held voltages does to δL (None unless asked for).
    """

    design: str
    control_period_s: float
    orbit_rate: float
    orbits: float
    t: np.ndarray
    dL: np.ndarray
    runs: tuple
    order: float | None
    extrapolated_diff_dL_m: float | None
    hold: str = "voltage"
    drift_effect_dL_m: float | None = None

    def __repr__(self) -> str:
        return brief(self, "max |ΔδL| per step: " + ", ".join(f"{r.step_s:g} s -> {r.max_abs_diff_dL_m:.3g} m"
                                                              for r in self.runs),
                     f"order {num(self.order, '.3g')}, extrapolated {num(self.extrapolated_diff_dL_m, '.3g', ' m')}",
                     title=self.design)

    def to_dict(self):
        return {"design": self.design, "control_period_s": self.control_period_s, "orbits": self.orbits,
                "order": self.order, "extrapolated_diff_dL_m": self.extrapolated_diff_dL_m, "hold": self.hold,
                "drift_effect_dL_m": self.drift_effect_dL_m,
                "runs": [{"step_s": r.step_s, "max_abs_diff_dL_m": r.max_abs_diff_dL_m,
                          "max_abs_voltage_V": r.max_abs_voltage_V, "max_charge_drift": r.max_charge_drift}
                         for r in self.runs]}


def basilisk_comparison(design, steps_s=(20.0, 10.0, 5.0), orbits: float | None = None, hold: str = "voltage",
                        drift_effect: bool = False) -> BasiliskComparison:
    """Run the exported scenario of ``design`` at each Basilisk step and compare δL with lincoulomb.

    ``hold`` is what the craft hold between control instants in Basilisk: "voltage" (a power supply, the
    exported scenario's default) or "charge" (voltages re-solved every step: lincoulomb's sampled model).
    ``drift_effect`` adds a run at the finest step with the other hold, to measure what the charge drift
    does to δL.

    lincoulomb's side is `nonlinear_response` with the scenario's control period (the design's, or
    `DEFAULT_CONTROL_PERIOD_S`) and CVODES tolerances of at most `REFERENCE_REL_TOL`, `REFERENCE_ABS_TOL`, sampled at the control instants by interpolating its output (a cubic
    spline through ``samples_per_orbit`` raised so that the samples are at most a control period apart).
    """
    from scipy.interpolate import CubicSpline

    from ..tether.nonlinear.simulate import nonlinear_response

    numbers = scenario_numbers(design)
    orbits = design.simulation.orbits if orbits is None else float(orbits)
    if not (math.isfinite(orbits) and orbits > 0):
        raise ParameterError("orbits", f"must be positive, got {orbits!r}")
    period = numbers.control_period_s
    per_orbit = max(design.simulation.samples_per_orbit, int(math.ceil(numbers.orbit_period_s / period)) * 4)
    # CVODES at lincoulomb's default 1e-10 leaves ~1e-4 m in dL over 3 orbits: tighter, so that it is not
    # mistaken for Basilisk's error (measured: the zero-step residual falls from 1.9e-4 m to 4.4e-6 m)
    settings = dataclasses.replace(design.simulation, control_period=period, samples_per_orbit=per_orbit,
                                   rel_tol=min(design.simulation.rel_tol, REFERENCE_REL_TOL),
                                   abs_tol=min(design.simulation.abs_tol, REFERENCE_ABS_TOL))
    reference = nonlinear_response(dataclasses.replace(design, simulation=settings), orbits=orbits)
    spline = CubicSpline(reference.t, reference.dL)
    module = load_scenario(scenario_script(design))
    if not steps_s:
        raise ParameterError("steps_s", "needs at least one Basilisk step")
    runs = []
    t_ref = dl_ref = np.empty(0)
    for step in steps_s:
        # a row every step, for the charge drift; δL is compared at the control instants
        dense = module.run(float(step), orbits * numbers.orbit_period_s, float(step), hold)
        index = np.floor(dense["t_s"] / period + 1e-9).astype(int)
        instant = np.isclose(dense["t_s"], index * period, rtol=0.0, atol=1e-6) & (dense["t_s"] <= reference.t[-1])
        t, dl = dense["t_s"][instant], dense["dL_m"][instant]
        if not t_ref.size:
            t_ref, dl_ref = t, spline(t)
        history = TimeHistory(t, {"dL": dl}, {"dL": "m"}, state_names=("dL",), labels={"dL": "δL"},
                              period=numbers.orbit_period_s, title=f"Basilisk, step {step:g} s")
        runs.append(BasiliskRun(step_s=float(step), history=history,
                                max_abs_diff_dL_m=float(np.max(np.abs(dl - spline(t)))),
                                max_abs_voltage_V=float(np.max(np.abs([dense["V1_kV"], dense["V2_kV"]]))) * 1e3,
                                max_charge_drift=_charge_drift(dense["q1_uC"], index)))
    order = extrapolated = None
    if len(runs) > 1:
        errs = np.array([r.max_abs_diff_dL_m for r in runs])
        steps = np.array([r.step_s for r in runs])
        order = float(np.polyfit(np.log(steps), np.log(errs), 1)[0])
        fine, coarse = sorted(runs, key=lambda r: r.step_s)[:2]
        ratio = coarse.step_s / fine.step_s
        f, c = fine.history, coarse.history
        n = min(f.t.size, c.t.size)
        zero_step = (ratio * f.dL[:n] - c.dL[:n]) / (ratio - 1.0)
        extrapolated = float(np.max(np.abs(zero_step - spline(f.t[:n]))))
    drift = None
    if drift_effect:
        finest = min(runs, key=lambda r: r.step_s)
        other = module.run(finest.step_s, orbits * numbers.orbit_period_s, period,
                           "charge" if hold == "voltage" else "voltage")["dL_m"][:finest.history.t.size]
        drift = float(np.max(np.abs(other - finest.history.dL[:other.size])))
    return BasiliskComparison(design=design.name, control_period_s=period, orbit_rate=numbers.orbit_rate,
                              orbits=orbits, t=t_ref, dL=dl_ref,
                              runs=tuple(runs), order=order, extrapolated_diff_dL_m=extrapolated,
                              hold=hold, drift_effect_dL_m=drift)


def _charge_drift(q, period_index):
    """Largest |q(t)/q(t_k) - 1| over the rows, t_k the start of each row's control period."""
    start = np.searchsorted(period_index, period_index, side="left")      # rows are in time order
    return float(np.max(np.abs(q / q[start] - 1.0)))


def actuator_section(radii, offsets=None, max_abs_voltage_kV=None, charging_time_constant_s=None,
                     max_abs_current_uA=None) -> str:
    """The ``[actuator]`` section of a design file for a Basilisk multi-sphere set-up (TOML text).

    ``radii`` and ``offsets`` are, per craft, what the Basilisk script hands to
    ``MsmForceTorque.addSpacecraftToModel`` (the radii list and the body-frame sphere positions r_SB_B
    [m]); Basilisk's scenarios read them from CSV rows x, y, z, r (``GOESR_bus_80_sphs.csv``).  The
    text is validated as lincoulomb will read it (`ActuatorParams`).

    >>> print(actuator_section([[1.0], [0.5, 0.5]], [[[0, 0, 0]], [[0, 0.8, 0], [0, -0.8, 0]]], 30.0))
    [actuator]
    sphere_radii_m = [[1.0], [0.5, 0.5]]
    sphere_offsets_m = [[[0.0, 0.0, 0.0]], [[0.0, 0.8, 0.0], [0.0, -0.8, 0.0]]]
    max_abs_voltage_kV = 30.0
    <BLANKLINE>
    """
    from .params import ActuatorParams

    params = ActuatorParams(tuple(tuple(r) for r in radii),
                            () if offsets is None else tuple(tuple(tuple(v) for v in o) for o in offsets),
                            max_abs_voltage_kV, charging_time_constant_s, max_abs_current_uA)

    def toml(value):
        if isinstance(value, (list, tuple)):
            return "[" + ", ".join(toml(v) for v in value) + "]"
        return repr(float(value))

    lines = ["[actuator]", f"sphere_radii_m = {toml(params.sphere_radii_m)}"]
    if offsets is not None:
        lines.append(f"sphere_offsets_m = {toml(params.sphere_offsets_m)}")
    for key in ("max_abs_voltage_kV", "charging_time_constant_s", "max_abs_current_uA"):
        if getattr(params, key) is not None:
            lines.append(f"{key} = {toml(getattr(params, key))}")
    return "\n".join(lines) + "\n"
