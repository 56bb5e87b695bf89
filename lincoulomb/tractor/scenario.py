r"""The tractor as a runnable Basilisk scenario (``lincoulomb export basilisk``), and its reorbit drift.

`scenario_script` writes a self-contained script, built as Basilisk's own
``examples/scenarioDebrisReorbitET.py``: the servicer and the debris as ``spacecraft`` under point-mass
gravity (the design's mu), each craft's sphere in ``msmForceTorque`` at its constant voltage, the
electrostatic force applied to both by ``extForceTorque``, ``simpleNav`` (no noise) feeding
``etSphericalControl`` with the design's gains and hover, whose inertial force command is the servicer's
thrust.  It starts from `lincoulomb.tractor.nonlinear.initial_state` and writes the debris's osculating
semi-major axis.  `basilisk_reorbit` runs it and fits the drift, to compare with the Gauss rate.

``msmForceTorque`` has no plasma: the scenario is in vacuum whatever the design's Debye length, and
`basilisk_reorbit` compares it with the Gauss rate of the same design in vacuum.
"""

from __future__ import annotations

import dataclasses
import math
import textwrap
from dataclasses import dataclass

import numpy as np

from ..actuator.basilisk import MARKER, load_scenario
from ..core.version import __version__
from .nonlinear import initial_state
from .physics import gauss_rate

__all__ = ["scenario_script", "basilisk_reorbit", "BasiliskReorbit", "DEFAULT_CONTROL_PERIOD_S", "DEFAULT_STEP_S"]

#: The flight software's period [s] (``[simulation] control_period_s`` by default) and the largest dynamics step [s].
DEFAULT_CONTROL_PERIOD_S = 60.0
DEFAULT_STEP_S = 10.0


def _step(design):
    """The dynamics step [s]: at most `DEFAULT_STEP_S`, dividing the control period."""
    period = design.simulation.control_period
    return period / math.ceil(period / DEFAULT_STEP_S - 1e-9)


def _vec(v):
    return "(" + ", ".join(repr(float(x)) for x in v) + ")"


def scenario_script(design, source: str | None = None) -> str:
    """The Basilisk scenario script of a `TractorDesign` (Python source text; module notes)."""
    x0 = initial_state(design)
    title = f"Basilisk scenario of the lincoulomb tractor design {design.name!r}{f' ({source})' if source else ''}."
    summary = textwrap.fill(
        f"Written by lincoulomb {__version__} (`lincoulomb export basilisk`). The servicer hovers "
        f"{design.separation:g} m {'ahead of' if design.direction > 0 else 'behind'} the debris on a circular orbit "
        "of the design's radius; msmForceTorque turns the craft voltages into forces on both; etSphericalControl "
        "(Hogan & Schaub) commands the servicer's thrust every control period from simpleNav states. In vacuum: "
        "msmForceTorque has no Debye shielding." + (
            " Warning: etSphericalControl subtracts theta - theta_r without wrapping it, so this trailing hover "
            "(theta_r = pi) sees an error of 2 pi as soon as the debris drifts below the servicer, and the hover "
            "is lost; lincoulomb's law wraps the error." if design.direction < 0 else ""), width=104)
    title, summary = (t.replace("\\", "\\\\").replace('"""', '\\"\\"\\"') for t in (title, summary))
    head = f'''#!/usr/bin/env python3
{MARKER.decode()}
"""{title}

{summary}

    python THIS_SCRIPT.py [--step S] [--orbits N] [--csv FILE]

writes t_s, the debris's and the servicer's osculating semi-major axes a_debris_m, a_servicer_m (vis-viva)
and the separation L_m.  Needs Basilisk (pip install bsk) and NumPy only.
"""

import argparse
import math
import sys

import numpy as np
from Basilisk.architecture import messaging
from Basilisk.fswAlgorithms import etSphericalControl
from Basilisk.simulation import extForceTorque, msmForceTorque, simpleNav, spacecraft
from Basilisk.utilities import SimulationBaseClass, simHelpers, simIncludeGravBody

DESIGN_NAME = {design.name!r}
MU = {design.mu!r}                          # gravitational parameter [m^3/s^2]
MASSES_KG = {_vec((design.servicer_mass, design.debris_mass))}     # servicer, debris
RADII_M = {_vec((design.servicer_radius, design.debris_radius))}
VOLTAGES_V = {_vec((design.servicer_voltage, design.debris_voltage))}
L_REF = {design.separation!r}                       # hover separation [m]
THETA_REF = {design.reference_theta!r}                  # 0: the servicer leads; pi: it trails
K_GAINS = {_vec(design.stiffness_gains)}
P_GAINS = {_vec(design.damping_gains)}
ORBIT_PERIOD_S = {design.orbit_period!r}
R_SERVICER_0 = {_vec(x0[0:3])}
V_SERVICER_0 = {_vec(x0[3:6])}
R_DEBRIS_0 = {_vec(x0[6:9])}
V_DEBRIS_0 = {_vec(x0[9:12])}
CONTROL_PERIOD_S = {design.simulation.control_period!r}          # [simulation] control_period_s
DEFAULT_STEP_S = {_step(design)!r}
'''
    return head + BODY


BODY = r'''

def semi_major_axis(r, v):
    """Osculating semi-major axis by vis-viva, over rows of states."""
    r, v = np.atleast_2d(r), np.atleast_2d(v)
    return 1.0 / (2.0 / np.linalg.norm(r, axis=1) - np.sum(v * v, axis=1) / MU)


def run(step_s=DEFAULT_STEP_S, orbits=1.0, output_step_s=None):
    """The scenario for ``orbits`` orbits; the columns t_s, a_debris_m, a_servicer_m, L_m."""
    step_ns = int(round(step_s * 1e9))
    period_ns = int(round(CONTROL_PERIOD_S * 1e9))
    output_ns = period_ns if output_step_s is None else int(round(output_step_s * 1e9))
    if step_ns <= 0 or period_ns % step_ns or output_ns % step_ns:
        raise ValueError(f"--step {step_s} s must divide the control period {CONTROL_PERIOD_S} s")
    stop_ns = (int(round(orbits * ORBIT_PERIOD_S * 1e9)) // period_ns) * period_ns
    sim = SimulationBaseClass.SimBaseClass()
    dyn = sim.CreateNewProcess("dynProcess", 2)
    dyn.addTask(sim.CreateNewTask("dynTask", step_ns))
    fsw = sim.CreateNewProcess("fswProcess", 1)
    fsw.addTask(sim.CreateNewTask("fswTask", period_ns))
    gravity = simIncludeGravBody.gravBodyFactory()
    earth = gravity.createCustomGravObject("earth", MU)
    earth.isCentralBody = True
    crafts, navs, keep = [], [], []
    msm = msmForceTorque.MsmForceTorque()
    msm.ModelTag = "msmForceTorque"
    for k, (name, r0, v0) in enumerate((("servicer", R_SERVICER_0, V_SERVICER_0),
                                         ("debris", R_DEBRIS_0, V_DEBRIS_0))):
        sc = spacecraft.Spacecraft()
        sc.ModelTag = name
        sc.hub.mHub = MASSES_KG[k]
        sc.hub.IHubPntBc_B = [[MASSES_KG[k], 0.0, 0.0], [0.0, MASSES_KG[k], 0.0], [0.0, 0.0, MASSES_KG[k]]]
        sc.hub.r_CN_NInit = [[x] for x in r0]
        sc.hub.v_CN_NInit = [[x] for x in v0]
        gravity.addBodiesTo(sc)
        sim.AddModelToTask("dynTask", sc, 100)
        volt = messaging.VoltMsg().write(messaging.VoltMsgPayload(voltage=VOLTAGES_V[k]))
        keep.append(volt)
        msm.addSpacecraftToModel(sc.scStateOutMsg, messaging.DoubleVector([RADII_M[k]]),
                                 simHelpers.npList2EigenXdVector([[0.0, 0.0, 0.0]]))
        msm.voltInMsgs[k].subscribeTo(volt)
        nav = simpleNav.SimpleNav()
        nav.ModelTag = f"nav_{name}"
        nav.scStateInMsg.subscribeTo(sc.scStateOutMsg)
        sim.AddModelToTask("dynTask", nav, 90)
        crafts.append(sc)
        navs.append(nav)
    sim.AddModelToTask("dynTask", msm, 80)
    for k, sc in enumerate(crafts):
        force = extForceTorque.ExtForceTorque()
        force.ModelTag = f"eForce_{sc.ModelTag}"
        force.cmdForceInertialInMsg.subscribeTo(msm.eForceOutMsgs[k])
        sc.addDynamicEffector(force)
        sim.AddModelToTask("dynTask", force, 70)
        keep.append(force)
    configs = [messaging.VehicleConfigMsg().write(messaging.VehicleConfigMsgPayload(massSC=m)) for m in MASSES_KG]
    control = etSphericalControl.etSphericalControl()
    control.ModelTag = "etSphericalControl"
    control.servicerTransInMsg.subscribeTo(navs[0].transOutMsg)
    control.debrisTransInMsg.subscribeTo(navs[1].transOutMsg)
    control.servicerAttInMsg.subscribeTo(navs[0].attOutMsg)
    control.servicerVehicleConfigInMsg.subscribeTo(configs[0])
    control.debrisVehicleConfigInMsg.subscribeTo(configs[1])
    control.eForceInMsg.subscribeTo(msm.eForceOutMsgs[0])
    control.K = [K_GAINS[0], 0.0, 0.0, 0.0, K_GAINS[1], 0.0, 0.0, 0.0, K_GAINS[2]]
    control.P = [P_GAINS[0], 0.0, 0.0, 0.0, P_GAINS[1], 0.0, 0.0, 0.0, P_GAINS[2]]
    control.L_r, control.theta_r, control.phi_r, control.mu = L_REF, THETA_REF, 0.0, MU
    sim.AddModelToTask("fswTask", control)
    thrust = extForceTorque.ExtForceTorque()
    thrust.ModelTag = "thrust_servicer"
    thrust.cmdForceInertialInMsg.subscribeTo(control.forceInertialOutMsg)
    crafts[0].addDynamicEffector(thrust)
    sim.AddModelToTask("dynTask", thrust, 70)
    recorders = [sc.scStateOutMsg.recorder(output_ns) for sc in crafts]
    for rec in recorders:
        sim.AddModelToTask("dynTask", rec, 10)
    sim.InitializeSimulation()
    sim.ConfigureStopTime(stop_ns)
    sim.ExecuteSimulation()
    t = recorders[0].times() * 1e-9
    rs, vs = np.array(recorders[0].r_BN_N), np.array(recorders[0].v_BN_N)
    rd, vd = np.array(recorders[1].r_BN_N), np.array(recorders[1].v_BN_N)
    return {"t_s": t, "a_debris_m": semi_major_axis(rd, vd), "a_servicer_m": semi_major_axis(rs, vs),
            "L_m": np.linalg.norm(rs - rd, axis=1)}


def main(argv=None):
    parser = argparse.ArgumentParser(description=f"Basilisk electrostatic tractor of the lincoulomb design {DESIGN_NAME!r}")
    parser.add_argument("--step", type=float, default=DEFAULT_STEP_S, help="dynamics step [s] (default %(default)s)")
    parser.add_argument("--orbits", type=float, default=1.0, help="simulated orbits (default %(default)s)")
    parser.add_argument("--csv", default=f"{DESIGN_NAME}-basilisk.csv", help="output CSV (default: %(default)s)")
    args = parser.parse_args(argv)
    if not (args.step > 0 and args.orbits > 0):
        parser.error("--step and --orbits must be positive")
    try:
        columns = run(args.step, args.orbits)
    except ValueError as exc:
        parser.error(str(exc))
    names = list(columns)
    with open(args.csv, "w", encoding="utf-8") as handle:
        handle.write(",".join(names) + "\n")
        for row in np.column_stack([columns[n] for n in names]):
            handle.write(",".join(map(repr, row.tolist())) + "\n")
    t, a = columns["t_s"], columns["a_debris_m"]
    rate = np.polyfit(t, a - a[0], 1)[0]
    print(f"{DESIGN_NAME}: {len(t)} rows to {args.csv}; debris da/dt {rate * 86.4:.6g} km/day, "
          f"final separation {columns['L_m'][-1]:.6g} m")
    return 0


if __name__ == "__main__":
    sys.exit(main())
'''


@dataclass(frozen=True)
class BasiliskReorbit:
    """The exported scenario's debris drift [m/s] against the Gauss rate of the design in vacuum [m/s]."""

    step_s: float
    orbits: float
    measured_rate: float
    gauss_rate: float
    final_separation_m: float

    @property
    def relative_difference(self) -> float:
        return abs(self.measured_rate - self.gauss_rate) / abs(self.gauss_rate)

    def to_dict(self):
        return {"step_s": self.step_s, "orbits": self.orbits, "measured_da_km_per_day": self.measured_rate * 86.4,
                "gauss_da_km_per_day": self.gauss_rate * 86.4, "relative_difference": self.relative_difference,
                "final_separation_m": self.final_separation_m}


def basilisk_reorbit(design, orbits=1.0, step_s=None) -> BasiliskReorbit:
    """Run the exported scenario (needs Basilisk) and fit the debris's drift (module notes)."""
    step_s = _step(design) if step_s is None else step_s
    module = load_scenario(scenario_script(design), "lincoulomb_tractor_scenario")
    cols = module.run(step_s, orbits)
    t, a = np.asarray(cols["t_s"]), np.asarray(cols["a_debris_m"])
    slope = float(np.polyfit(t, a - a[0], 1)[0])
    vacuum = dataclasses.replace(design, debye_length=None)
    return BasiliskReorbit(step_s, orbits, slope, float(gauss_rate(vacuum, float(np.mean(a)))),
                           float(cols["L_m"][-1]))
