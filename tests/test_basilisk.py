"""lincoulomb against Basilisk (AVS Lab, ``bsk``): the multi-sphere forces, and the exported scenario.

The cross-check drives Basilisk's ``msmForceTorque`` the way its own unit test does
(``src/simulation/dynamics/msmForceTorque/_UnitTest/test_msmForceTorque.py``): spacecraft state and
voltage messages in, one process step, the force, torque and charge messages read back.  Both sides
use k_c = 8.99e9 N m^2/C^2 (Basilisk hard-codes it in msmForceTorque.cpp; lincoulomb's
``COULOMB_CONSTANT``).
"""

import numpy as np
import pytest

Basilisk = pytest.importorskip("Basilisk", reason="Basilisk (pip install 'lincoulomb[basilisk]') is not installed")

from lincoulomb.actuator.elastance import K_C, craft_charges_from_voltages, msm_forces  # noqa: E402


def mrp_to_dcm_bn(sigma):
    """[BN] of the modified Rodrigues parameters sigma (Schaub & Junkins, Eq. 3.152), written here
    independently of Basilisk's RigidBodyKinematics."""
    s = np.asarray(sigma, dtype=float)
    s2 = s @ s
    cross = np.array([[0.0, -s[2], s[1]], [s[2], 0.0, -s[0]], [-s[1], s[0], 0.0]])
    return np.eye(3) + (8.0 * cross @ cross - 4.0 * (1.0 - s2) * cross) / (1.0 + s2) ** 2


def basilisk_msm(positions, sigmas, radii, offsets, voltages):
    """Forces (inertial), torques (body, about B) and sphere charges from Basilisk's msmForceTorque."""
    from Basilisk.architecture import messaging
    from Basilisk.simulation import msmForceTorque
    from Basilisk.utilities import SimulationBaseClass, macros, simHelpers

    sim = SimulationBaseClass.SimBaseClass()
    process = sim.CreateNewProcess("process")
    process.addTask(sim.CreateNewTask("task", macros.sec2nano(1.0)))
    module = msmForceTorque.MsmForceTorque()
    sim.AddModelToTask("task", module)
    keep = []                     # the messages must outlive the run
    for r, sigma, rad, off, volt in zip(positions, sigmas, radii, offsets, voltages):
        state = messaging.SCStatesMsgPayload()
        state.r_BN_N = [float(x) for x in r]
        state.sigma_BN = [float(x) for x in sigma]
        state_msg = messaging.SCStatesMsg().write(state)
        volt_msg = messaging.VoltMsg().write(messaging.VoltMsgPayload(voltage=float(volt)))
        keep.append((state_msg, volt_msg))
        module.addSpacecraftToModel(state_msg, messaging.DoubleVector([float(x) for x in rad]),
                                    simHelpers.npList2EigenXdVector([[float(x) for x in o] for o in off]))
    for k, (_, volt_msg) in enumerate(keep):
        module.voltInMsgs[k].subscribeTo(volt_msg)
    sim.InitializeSimulation()
    sim.TotalSim.SingleStepProcesses()
    n = len(voltages)
    forces = np.array([module.eForceOutMsgs[k].read().forceRequestInertial for k in range(n)])
    torques = np.array([module.eTorqueOutMsgs[k].read().torqueRequestBody for k in range(n)])
    charges = [np.array(simHelpers.columnToRowList(module.chargeMsmOutMsgs[k].read().q)).ravel() for k in range(n)]
    return forces, torques, charges


def lincoulomb_msm(positions, sigmas, radii, offsets, voltages):
    """The same through lincoulomb: sphere centres in the inertial frame, torques rotated into the body."""
    dcm_nb = [mrp_to_dcm_bn(s).T for s in sigmas]
    spheres = [(np.asarray(p) + np.asarray(o, dtype=float) @ c.T, np.asarray(r, dtype=float))
               for p, o, r, c in zip(positions, offsets, radii, dcm_nb)]
    forces, torques = msm_forces(spheres, voltages, origins=positions)
    _, charges = craft_charges_from_voltages(spheres, voltages)
    return forces, np.array([c.T @ t for c, t in zip(dcm_nb, torques)]), charges


def relative(a, b):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return float(np.max(np.abs(a - b)) / np.max(np.abs(b)))


def test_coulomb_constant_is_basilisks():
    """Basilisk's msmForceTorque.cpp sets kc = 8.99e9; lincoulomb uses the same value."""
    assert K_C == 8.99e9


def test_basilisk_unit_test_case():
    """Basilisk's own unit-test configuration (three craft, 2-3 spheres each, MRP attitudes)."""
    positions = [[10.0, 2.0, 3.0], [-10.0, -2.0, 3.0], [1.0, 1.0, 0.0]]
    sigmas = [[0.1, 0.2, 0.3], [-0.1, 0.2, 0.3], [0.1, 0.2, -0.3]]
    offs = [[1.0, 2.0, 3.0], [4.0, 5.0, 6.0], [14.0, 5.0, 6.0]]
    rads = [1.0, 2.0, 1.5]
    radii, offsets = [rads[:2], rads, rads[:2]], [offs[:2], offs, offs[:2]]
    voltages = [30e3, -10e3, 20e3]
    fb, tb, qb = basilisk_msm(positions, sigmas, radii, offsets, voltages)
    fl, tl, ql = lincoulomb_msm(positions, sigmas, radii, offsets, voltages)
    assert relative(fl, fb) < 1e-9
    assert relative(tl, tb) < 1e-9
    assert relative(np.concatenate(ql), np.concatenate(qb)) < 1e-9
    # and Basilisk's Mathematica truth value of the first force (6 digits)
    assert fb[0] == pytest.approx([6.48179e-05, 0.00147205, 0.000924806], rel=1e-5)


@pytest.mark.parametrize("separation_radii", [2.01, 2.5, 4.0, 25.0, 60.0])
def test_one_sphere_per_craft(separation_radii):
    """One 1 m sphere per craft, from just apart (centres 2.01 R: the surfaces 1 cm apart) to 60 m."""
    radius = 1.0
    rng = np.random.default_rng(int(separation_radii * 100))
    direction = rng.normal(size=3)
    direction /= np.linalg.norm(direction)
    base = np.array([4.2164e7, 0.0, 0.0])           # at GEO, as the tether flies
    positions = [base, base + separation_radii * radius * direction]
    sigmas = [[0.0, 0.0, 0.0], [0.2, -0.1, 0.3]]
    for voltages in ([30e3, -30e3], [12e3, 5e3]):
        fb, _, qb = basilisk_msm(positions, sigmas, [[radius], [0.8]], [[[0, 0, 0]], [[0, 0, 0]]], voltages)
        fl, _, ql = lincoulomb_msm(positions, sigmas, [[radius], [0.8]], [[[0, 0, 0]], [[0, 0, 0]]], voltages)
        assert relative(fl, fb) < 1e-9
        assert relative(np.concatenate(ql), np.concatenate(qb)) < 1e-9
        assert np.allclose(fb[0], -fb[1], rtol=1e-12, atol=0)       # action and reaction


@pytest.mark.parametrize("separation", [3.0, 8.0, 25.0, 50.0])
def test_several_spheres_per_craft(separation):
    """Three and two spheres per craft with body-frame offsets and non-identity attitudes, 3 to 50 m apart."""
    positions = [[7.0e6, -1.0e5, 2.0e4], [7.0e6 + separation * 0.6, -1.0e5 + separation * 0.8, 2.0e4]]
    sigmas = [[0.1, -0.25, 0.3], [-0.3, 0.1, 0.05]]
    radii = [[0.5, 0.3, 0.3], [0.6, 0.25]]
    offsets = [[[0.0, 0.0, 0.0], [0.9, 0.0, 0.0], [-0.9, 0.1, 0.0]], [[0.0, 0.0, 0.2], [0.0, 1.0, -0.1]]]
    voltages = [25e3, -18e3]
    fb, tb, qb = basilisk_msm(positions, sigmas, radii, offsets, voltages)
    fl, tl, ql = lincoulomb_msm(positions, sigmas, radii, offsets, voltages)
    assert relative(fl, fb) < 1e-9
    assert relative(tl, tb) < 1e-9
    assert relative(np.concatenate(ql), np.concatenate(qb)) < 1e-9
    assert np.all(np.abs(tb) > 0)          # the offsets make torques: the check is not of zeros
