"""The fixed part of the Basilisk scenario script that `lincoulomb.actuator.basilisk` writes.

``BODY`` is Python source, appended verbatim after the design's numbers (the constants block the
exporter writes); it needs Basilisk and NumPy only, not lincoulomb.
"""

BODY = r'''

# ---------------------------------------------------------------------------------------------------
# Nothing below depends on the design: it reads the numbers above.
# ---------------------------------------------------------------------------------------------------

COLUMNS = ["t_s", "t_orbits", "dL_m", "psi_rad", "theta_rad", "dL_dot_m_s", "psi_dot_rad_s", "theta_dot_rad_s",
           "q1_uC", "q2_uC", "Q_uC2"] + (["Q_cmd_uC2"] if MAX_ABS_CHARGE_C is not None else []) + ["V1_kV", "V2_kV"]


def mrp_to_dcm_nb(sigma):
    """[NB] (body to inertial) of the MRP attitude sigma_BN (Schaub & Junkins, Eq. 3.152, transposed)."""
    s = np.asarray(sigma, dtype=float)
    s2 = s @ s
    cross = np.array([[0.0, -s[2], s[1]], [s[2], 0.0, -s[0]], [-s[1], s[0], 0.0]])
    return (np.eye(3) + (8.0 * cross @ cross - 4.0 * (1.0 - s2) * cross) / (1.0 + s2) ** 2).T


def craft_elastance(positions, sigmas):
    """Craft potentials from craft charges, V = S_c q [V/C], at the current geometry.

    All spheres of a craft share its potential (msmForceTorque's model): with the sphere elastance
    S (S_ii = k_c/R_i, S_ij = k_c/|c_i - c_j|, as msmForceTorque.cpp) and B marking which craft owns
    which sphere, S_c = (B^T S^-1 B)^-1.  For one sphere per craft S_c = S.
    """
    centres, radii, owner = [], [], []
    for k in range(2):
        dcm = mrp_to_dcm_nb(sigmas[k])
        for radius, offset in zip(SPHERE_RADII_M[k], SPHERE_OFFSETS_M[k]):
            centres.append(np.asarray(positions[k]) + dcm @ np.asarray(offset, dtype=float))
            radii.append(radius)
            owner.append(k)
    centres = np.array(centres)
    dist = np.linalg.norm(centres[:, None, :] - centres[None, :, :], axis=2)
    np.fill_diagonal(dist, radii)
    S = COULOMB_CONSTANT / dist
    B = np.zeros((len(owner), 2))
    B[np.arange(len(owner)), owner] = 1.0
    return np.linalg.inv(B.T @ np.linalg.solve(S, B))


def hill_coordinates(r1, v1, r2, v2):
    """(L, psi, theta, L_dot, psi_dot, theta_dot) of rho = r1 - r2 in the Hill frame of the centre of mass.

    psi = atan2(rho.o_t, rho.o_r), theta = atan2(-rho.o_h, sqrt((rho.o_r)^2 + (rho.o_t)^2)) (Natarajan &
    Schaub 2006, Eq. 9 inverted, no small angles); the rates are exact time derivatives, the frame's own
    rotation included (its normal turns with R x A, A the point-mass gravity of the centre of mass).
    Works on one state or on rows of states.
    """
    r1, v1, r2, v2 = (np.atleast_2d(np.asarray(a, dtype=float)) for a in (r1, v1, r2, v2))
    m1, m2 = MASSES_KG
    big_m = m1 + m2
    R = (m1 * r1 + m2 * r2) / big_m
    V = (m1 * v1 + m2 * v2) / big_m
    g1 = -MU * r1 / np.linalg.norm(r1, axis=1, keepdims=True) ** 3
    g2 = -MU * r2 / np.linalg.norm(r2, axis=1, keepdims=True) ** 3
    A = (m1 * g1 + m2 * g2) / big_m
    rho, rho_dot = r1 - r2, v1 - v2

    def dot(a, b):
        return np.sum(a * b, axis=1, keepdims=True)

    r_norm = np.linalg.norm(R, axis=1, keepdims=True)
    o_r = R / r_norm
    h = np.cross(R, V)
    h_norm = np.linalg.norm(h, axis=1, keepdims=True)
    o_h = h / h_norm
    o_t = np.cross(o_h, o_r)
    o_r_dot = (V - o_r * dot(o_r, V)) / r_norm
    h_dot = np.cross(R, A)
    o_h_dot = (h_dot - o_h * dot(o_h, h_dot)) / h_norm
    o_t_dot = np.cross(o_h_dot, o_r) + np.cross(o_h, o_r_dot)
    cx, cy, cz = dot(rho, o_r), dot(rho, o_t), dot(rho, o_h)
    cxd = dot(rho_dot, o_r) + dot(rho, o_r_dot)
    cyd = dot(rho_dot, o_t) + dot(rho, o_t_dot)
    czd = dot(rho_dot, o_h) + dot(rho, o_h_dot)
    p = np.sqrt(cx**2 + cy**2)
    pd = (cx * cxd + cy * cyd) / p
    length = np.sqrt(p**2 + cz**2)
    out = np.hstack([length, np.arctan2(cy, cx), np.arctan2(-cz, p), (p * pd + cz * czd) / length,
                     (cx * cyd - cy * cxd) / p**2, (cz * pd - p * czd) / length**2])
    return out


def charge_law(hill):
    """The design's law: the commanded product Q = Q_eq - |Q_ref| K z [C^2] and the craft charges [C].

    z = (psi, psi', x, x') with x = dL / L_ref and ' = d/d(Omega t) (lincoulomb's canonical in-plane
    state); the charges have equal magnitudes, q1 = sqrt|Q| (clipped to the charge bound), q2 = sign(Q) q1
    (Natarajan & Schaub 2006, Eqs. 18, 21-22).
    """
    length, psi, _, length_dot, psi_dot, _ = hill
    z = np.array([psi, psi_dot / ORBIT_RATE, length / L_REF - 1.0, length_dot / (L_REF * ORBIT_RATE)])
    command = Q_EQUILIBRIUM - Q_REF_ABS * float(np.dot(GAIN, z))
    q1 = math.sqrt(abs(command))
    if MAX_ABS_CHARGE_C is not None:
        q1 = min(q1, MAX_ABS_CHARGE_C)
    return command, np.array([q1, -q1 if command < 0 else q1])


class ChargeController(sysModel.SysModel):
    """Every CONTROL_PERIOD_S: read both craft's states, evaluate the law, write the two craft voltages.

    The voltages hold the commanded charges at the current geometry (V = S_c q), clipped to
    +-MAX_ABS_VOLTAGE_V, and are held until the next control instant.  It runs in the dynamics task after
    the spacecraft (which have just written their states at this time) and before msmForceTorque.
    """

    def __init__(self, period_ns, hold="voltage"):
        super().__init__()
        self.period_ns = period_ns
        self.hold = hold              # "voltage" (a real power supply); "charge" re-solves V = S_c q every step
        self.charges = None
        self.stateInMsgs = [messaging.SCStatesMsgReader(), messaging.SCStatesMsgReader()]
        self.voltOutMsgs = [messaging.VoltMsg(), messaging.VoltMsg()]
        self.commands = []            # (t [s], commanded Q, applied charges, voltages) at each control instant

    def Reset(self, CurrentSimNanos):
        for msg in self.voltOutMsgs:
            msg.write(messaging.VoltMsgPayload(voltage=0.0), CurrentSimNanos, self.moduleID)

    def UpdateState(self, CurrentSimNanos):
        control = CurrentSimNanos % self.period_ns == 0
        if not control and self.hold == "voltage":
            return
        states = [reader() for reader in self.stateInMsgs]
        r = [np.array(s.r_BN_N) for s in states]
        v = [np.array(s.v_BN_N) for s in states]
        sigmas = [np.array(s.sigma_BN) for s in states]
        if control:
            command, self.charges = charge_law(hill_coordinates(r[0], v[0], r[1], v[1])[0])
        volts = craft_elastance(r, sigmas) @ self.charges
        if MAX_ABS_VOLTAGE_V is not None:
            volts = np.clip(volts, -MAX_ABS_VOLTAGE_V, MAX_ABS_VOLTAGE_V)
        for msg, volt in zip(self.voltOutMsgs, volts):
            msg.write(messaging.VoltMsgPayload(voltage=float(volt)), CurrentSimNanos, self.moduleID)
        if control:
            self.commands.append((CurrentSimNanos * 1e-9, command, self.charges, volts))


def run(step_s=DEFAULT_STEP_S, duration_s=DURATION_S, output_step_s=None, hold="voltage"):
    """Fly the closed loop in Basilisk; returns the CSV columns (a dict of arrays) at every output step.

    step_s : the dynamics task rate [s] (Basilisk's RK4 step; the MSM force is computed at its start and
        held over it); it must divide CONTROL_PERIOD_S.
    duration_s : simulated time [s] (rounded down to whole steps).
    output_step_s : spacing of the rows [s], a multiple of step_s (default: CONTROL_PERIOD_S).
    hold : "voltage" (default): the craft hold the voltages of each control instant, as a power supply
        does, and their charges drift with the geometry; "charge": the voltages are re-solved every step
        for the commanded charges (lincoulomb's sampled model, which holds charges; for comparisons).
    """
    step_ns = int(round(step_s * 1e9))
    period_ns = int(round(CONTROL_PERIOD_S * 1e9))
    output_step_s = CONTROL_PERIOD_S if output_step_s is None else output_step_s
    output_ns = int(round(output_step_s * 1e9))
    if step_ns <= 0 or period_ns % step_ns or output_ns <= 0 or output_ns % step_ns:
        raise ValueError(f"--step {step_s} s must divide the control period {CONTROL_PERIOD_S} s and the output "
                         f"step {output_step_s} s")
    stop_ns = (int(round(duration_s * 1e9)) // step_ns) * step_ns

    sim = SimulationBaseClass.SimBaseClass()
    process = sim.CreateNewProcess("dynamics")
    process.addTask(sim.CreateNewTask("dynTask", step_ns))

    # the two craft: point masses (the hub's inertia only carries the attitude, which stays inertial:
    # the MSM torques are not applied, lincoulomb's tether model being two point masses)
    crafts = []
    gravity = simIncludeGravBody.gravBodyFactory()
    earth = gravity.createCustomGravObject("earth", MU)          # point-mass gravity, the design's mu
    earth.isCentralBody = True
    for k, (r0, v0) in enumerate(((R1_0, V1_0), (R2_0, V2_0))):
        sc = spacecraft.Spacecraft()
        sc.ModelTag = f"craft{k + 1}"
        sc.hub.mHub = MASSES_KG[k]
        sc.hub.r_BcB_B = [[0.0], [0.0], [0.0]]
        sc.hub.IHubPntBc_B = [[MASSES_KG[k], 0.0, 0.0], [0.0, MASSES_KG[k], 0.0], [0.0, 0.0, MASSES_KG[k]]]
        sc.hub.r_CN_NInit = [[x] for x in r0]
        sc.hub.v_CN_NInit = [[x] for x in v0]
        gravity.addBodiesTo(sc)
        sim.AddModelToTask("dynTask", sc, 100)
        crafts.append(sc)

    if hold not in ("voltage", "charge"):
        raise ValueError(f"hold must be 'voltage' or 'charge', got {hold!r}")
    controller = ChargeController(period_ns, hold)
    controller.ModelTag = "chargeController"
    sim.AddModelToTask("dynTask", controller, 90)

    msm = msmForceTorque.MsmForceTorque()
    msm.ModelTag = "msmForceTorque"
    sim.AddModelToTask("dynTask", msm, 80)
    forces = []
    for k, sc in enumerate(crafts):
        msm.addSpacecraftToModel(sc.scStateOutMsg, messaging.DoubleVector(list(SPHERE_RADII_M[k])),
                                 simHelpers.npList2EigenXdVector([list(o) for o in SPHERE_OFFSETS_M[k]]))
        controller.stateInMsgs[k].subscribeTo(sc.scStateOutMsg)
        msm.voltInMsgs[k].subscribeTo(controller.voltOutMsgs[k])
        force = extForceTorque.ExtForceTorque()
        force.ModelTag = f"eForce{k + 1}"
        force.cmdForceInertialInMsg.subscribeTo(msm.eForceOutMsgs[k])
        sc.addDynamicEffector(force)
        sim.AddModelToTask("dynTask", force, 70)
        forces.append(force)

    recorders = [sc.scStateOutMsg.recorder(output_ns) for sc in crafts]
    recorders += [controller.voltOutMsgs[k].recorder(output_ns) for k in range(2)]
    for rec in recorders:
        sim.AddModelToTask("dynTask", rec, 10)

    sim.InitializeSimulation()
    sim.ConfigureStopTime(stop_ns)
    sim.ExecuteSimulation()

    t = recorders[0].times() * 1e-9
    r1, v1 = recorders[0].r_BN_N, recorders[0].v_BN_N
    r2, v2 = recorders[1].r_BN_N, recorders[1].v_BN_N
    volts = np.column_stack([recorders[2].voltage, recorders[3].voltage])
    hill = hill_coordinates(r1, v1, r2, v2)
    # the charges the spheres hold at each row: msmForceTorque's solve S q = V at that geometry
    sig1, sig2 = recorders[0].sigma_BN, recorders[1].sigma_BN
    charges = np.array([np.linalg.solve(craft_elastance([a, b], [s1, s2]), v)
                        for a, b, s1, s2, v in zip(r1, r2, sig1, sig2, volts)])
    columns = {"t_s": t, "t_orbits": t * ORBIT_RATE / (2.0 * math.pi), "dL_m": hill[:, 0] - L_REF,
               "psi_rad": hill[:, 1], "theta_rad": hill[:, 2], "dL_dot_m_s": hill[:, 3],
               "psi_dot_rad_s": hill[:, 4], "theta_dot_rad_s": hill[:, 5], "q1_uC": charges[:, 0] * 1e6,
               "q2_uC": charges[:, 1] * 1e6, "Q_uC2": charges[:, 0] * charges[:, 1] * 1e12}
    if MAX_ABS_CHARGE_C is not None:
        held = np.array([c[1] for c in controller.commands])
        index = np.minimum((t / CONTROL_PERIOD_S + 1e-9).astype(int), len(held) - 1)
        columns["Q_cmd_uC2"] = held[index] * 1e12
    columns["V1_kV"], columns["V2_kV"] = volts[:, 0] / 1e3, volts[:, 1] / 1e3
    return columns


def write_csv(columns, path):
    """The columns as CSV, as `lincoulomb simulate` writes them (shortest round-trip decimals)."""
    data = np.column_stack([columns[name] for name in COLUMNS])
    with open(path, "w", encoding="utf-8") as handle:
        handle.write(",".join(COLUMNS) + "\n")
        for row in data:
            handle.write(",".join(map(repr, row.tolist())) + "\n")


def main(argv=None):
    parser = argparse.ArgumentParser(description=f"Basilisk closed loop of the lincoulomb design {DESIGN_NAME!r}")
    parser.add_argument("--step", type=float, default=DEFAULT_STEP_S,
                        help=f"dynamics step [s], dividing the control period {CONTROL_PERIOD_S} s "
                             f"(default {DEFAULT_STEP_S})")
    parser.add_argument("--csv", default=f"{DESIGN_NAME}-basilisk.csv", help="output CSV (default: %(default)s)")
    parser.add_argument("--orbits", type=float, default=DURATION_S * ORBIT_RATE / (2.0 * math.pi),
                        help="simulated time in orbits (default: the design's, %(default)s)")
    parser.add_argument("--output-step", type=float, default=None,
                        help="row spacing [s], a multiple of --step (default: the control period)")
    parser.add_argument("--hold", choices=("voltage", "charge"), default="voltage",
                        help="what the craft hold between control instants (default: voltage, as a power "
                             "supply; charge: the voltages re-solved every step, lincoulomb's sampled model)")
    args = parser.parse_args(argv)
    if not (args.step > 0 and args.orbits > 0):
        parser.error("--step and --orbits must be positive")
    try:
        columns = run(args.step, args.orbits * 2.0 * math.pi / ORBIT_RATE, args.output_step, args.hold)
    except ValueError as exc:
        parser.error(str(exc))
    write_csv(columns, args.csv)
    print(f"{DESIGN_NAME}: {len(columns['t_s'])} rows to {args.csv}; final dL {columns['dL_m'][-1]:.6g} m, "
          f"max |V| {np.max(np.abs([columns['V1_kV'], columns['V2_kV']])):.6g} kV")
    return 0


if __name__ == "__main__":
    sys.exit(main())
'''
