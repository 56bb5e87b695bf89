r"""lincoulomb's tractor law against Basilisk's ``etSphericalControl``, driven by messages.

`basilisk_law` runs the Basilisk module the way its unit test
(``src/fswAlgorithms/formationFlying/etSphericalControl/_UnitTest/test_etSphericalControl.py``) does:
navigation, attitude, vehicle-configuration and electrostatic-force messages in, one process step, the
inertial force command read back.  `compare_with_basilisk` draws random relative states about a design's
hover and returns the largest relative difference of the commands of
`lincoulomb.tractor.law.thrust_command` and Basilisk's.  The states keep
:math:`|\theta - \theta_r| < \pi` (see the ``wrap`` note of `lincoulomb.tractor.law`), the only place the two
differ by design.  Needs Basilisk (``pip install 'lincoulomb[basilisk]'``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .law import thrust_command

__all__ = ["BasiliskLawComparison", "basilisk_law", "random_states", "compare_with_basilisk"]


@dataclass(frozen=True)
class BasiliskLawComparison:
    """Commands of both on ``count`` random states: the largest relative difference, max|dT|/max|T|
    over each state's components, and the largest |T| [N]."""

    count: int
    max_relative_difference: float
    max_thrust: float

    def to_dict(self):
        return {"states": self.count, "max_relative_difference": self.max_relative_difference,
                "max_thrust_N": self.max_thrust}


def basilisk_law(design, states):
    """Basilisk's inertial force command [N] for each (rs, vs, rd, vd, fc) of ``states`` (an (n, 15) array)."""
    from Basilisk.architecture import messaging
    from Basilisk.fswAlgorithms import etSphericalControl
    from Basilisk.utilities import SimulationBaseClass, macros

    sim = SimulationBaseClass.SimBaseClass()
    process = sim.CreateNewProcess("process")
    process.addTask(sim.CreateNewTask("task", macros.sec2nano(1.0)))
    module = etSphericalControl.etSphericalControl()
    module.ModelTag = "etSphericalControl"
    sim.AddModelToTask("task", module)
    k, p = design.stiffness_gains, design.damping_gains
    module.K = [k[0], 0.0, 0.0, 0.0, k[1], 0.0, 0.0, 0.0, k[2]]
    module.P = [p[0], 0.0, 0.0, 0.0, p[1], 0.0, 0.0, 0.0, p[2]]
    module.L_r = design.separation
    module.theta_r = design.reference_theta
    module.phi_r = 0.0
    module.mu = design.mu
    servicer, debris = messaging.NavTransMsg(), messaging.NavTransMsg()
    attitude, force = messaging.NavAttMsg(), messaging.CmdForceInertialMsg()
    config_t, config_d = messaging.VehicleConfigMsg(), messaging.VehicleConfigMsg()
    att = messaging.NavAttMsgPayload()
    att.sigma_BN = [0.1, -0.2, 0.3]
    attitude.write(att)
    for msg, mass in ((config_t, design.servicer_mass), (config_d, design.debris_mass)):
        payload = messaging.VehicleConfigMsgPayload()
        payload.massSC = float(mass)
        msg.write(payload)
    module.servicerTransInMsg.subscribeTo(servicer)
    module.debrisTransInMsg.subscribeTo(debris)
    module.servicerAttInMsg.subscribeTo(attitude)
    module.servicerVehicleConfigInMsg.subscribeTo(config_t)
    module.debrisVehicleConfigInMsg.subscribeTo(config_d)
    module.eForceInMsg.subscribeTo(force)
    out = []
    initialised = False
    for row in np.asarray(states, dtype=float):
        for msg, r, v in ((servicer, row[0:3], row[3:6]), (debris, row[6:9], row[9:12])):
            payload = messaging.NavTransMsgPayload()
            payload.r_BN_N = [float(x) for x in r]
            payload.v_BN_N = [float(x) for x in v]
            msg.write(payload)
        fpay = messaging.CmdForceInertialMsgPayload()
        fpay.forceRequestInertial = [float(x) for x in row[12:15]]
        force.write(fpay)
        if not initialised:
            sim.InitializeSimulation()
            initialised = True
        sim.TotalSim.SingleStepProcesses()
        out.append(np.array(module.forceInertialOutMsg.read().forceRequestInertial, dtype=float))
    return np.array(out)


def random_states(design, count=50, seed=0):
    """(count, 15) rows (rs, vs, rd, vd, fc): the servicer on a random near-circular orbit of the design's
    radius, the debris 0.3 to 3 separations away in any direction with |phi| < 1.2 rad and
    |theta - theta_r| < pi, relative velocities up to 5 cm/s, forces up to 10 mN on the servicer."""
    rng = np.random.default_rng(seed)
    rows = []
    mu, a = design.mu, design.orbit_radius
    for _ in range(count):
        r = a * (1.0 + 0.01 * rng.uniform(-1, 1))
        e1 = rng.normal(size=3)
        e1 /= np.linalg.norm(e1)
        e2 = np.cross(e1, rng.normal(size=3))
        e2 /= np.linalg.norm(e2)
        rs = r * e1
        vs = math.sqrt(mu / r) * (1.0 + 0.01 * rng.uniform(-1, 1)) * e2 + 1.0 * rng.normal(size=3)
        ih = np.cross(rs, vs) / np.linalg.norm(np.cross(rs, vs))
        hn = np.vstack([e1, np.cross(ih, e1), ih])           # Basilisk's hillFrame of the servicer
        L = design.separation * rng.uniform(0.3, 3.0)
        if design.reference_theta == 0.0:
            theta = rng.uniform(-0.95, 0.95) * math.pi
        else:
            theta = rng.uniform(0.05, 0.95) * math.pi
        phi = rng.uniform(-1.2, 1.2)
        # rho_H from (L, theta, phi): x = L cos(phi) sin(theta), y = -L cos(phi) cos(theta), z = -L sin(phi)
        rho_h = L * np.array([math.cos(phi) * math.sin(theta), -math.cos(phi) * math.cos(theta), -math.sin(phi)])
        rd = rs + hn.T @ rho_h
        vd = vs + 0.05 * rng.uniform(-1, 1, size=3)
        fc = 0.01 * rng.uniform(-1, 1, size=3)
        rows.append(np.concatenate([rs, vs, rd, vd, fc]))
    return np.array(rows)


def compare_with_basilisk(design, count=50, seed=0):
    """`BasiliskLawComparison` of `thrust_command` and `basilisk_law` over `random_states`."""
    states = random_states(design, count, seed)
    theirs = basilisk_law(design, states)
    ours = np.array([thrust_command(design, s[0:3], s[3:6], s[6:9], s[9:12], s[12:15]) for s in states])
    rel = np.max(np.abs(ours - theirs), axis=1) / np.max(np.abs(theirs), axis=1)
    return BasiliskLawComparison(count, float(np.max(rel)), float(np.max(np.abs(theirs))))
