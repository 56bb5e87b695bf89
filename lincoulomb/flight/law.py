"""The numbers of a two-craft design's controller, and the Python law the exported C is checked against.

`flight_law` reads off a `lincoulomb.tether.params.TetherDesign` everything its control step needs
(`FlightLaw`): the reference separation and orbit rate that turn the six measured SI states into the
canonical coordinates, the reference charge product, the equilibrium product the law regulates
about, the gain and the charge bound. A design whose law the export cannot reproduce is refused
with a `lincoulomb.core.errors.ParameterError` naming why (exit 2 on the command line).

`python_step` is the Python law on measured SI states, built from the functions the simulations
use (`lincoulomb.tether.laws.command.charge_command`, the closed-form allocation
`lincoulomb.core.allocation.two_craft_charges` exactly as the sampled simulation holds it, and
`lincoulomb.tether.laws.mpc.MPCPolicy` for the MPC): the reference the compiled C must equal.

The measured state is the CSV of ``lincoulomb simulate``: (δL [m], ψ [rad], θ [rad], δL̇ [m/s],
ψ̇ [rad/s], θ̇ [rad/s]); its Hill coordinates are (1 + δL/L_ref, ψ, θ, δL̇/(L_ref Ω), ψ̇/Ω, θ̇/Ω),
the inverse of the conversion `lincoulomb.tether.nonlinear.simulate` makes for its histories.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from ..core.errors import ParameterError
from ..tether.laws.command import charge_command, measured_state

__all__ = ["STATE_NAMES", "STATE_UNITS", "FlightLaw", "flight_law", "hill_of", "python_step", "python_steps"]

#: The measured states, in the order of the controller's input (``lincoulomb simulate``'s CSV columns).
STATE_NAMES = ("dL", "psi", "theta", "dL_dot", "psi_dot", "theta_dot")
#: Their SI units.
STATE_UNITS = ("m", "rad", "rad", "m/s", "rad/s", "rad/s")


@dataclass(frozen=True)
class FlightLaw:
    """What a two-craft controller's step needs, in SI and canonical units.

    Attributes
    ----------
    name : str
        The design's name.
    law : str
        ``"pd"``, ``"lqr"`` or ``"mpc"``.
    separation_m : float
        L_ref [m].
    orbit_rate_rad_s : float
        Ω [rad/s].
    q_ref_C2 : float
        The reference charge product Q_ref [C²] (signed).
    q_scale_C2 : float
        \\|Q_ref\\| [C²].
    q_eq : float
        The equilibrium product the law regulates about, Q_eq/\\|Q_ref\\|.
    gain : tuple of 4 floats
        K over z = (ψ, ψ', x, x').
    max_abs_charge_C : float or None
        The charge bound q_max [C].
    bound : float or None
        q_max²/\\|Q_ref\\|, the largest \\|Q\\|/\\|Q_ref\\| two bounded craft make.
    mpc : MPCLaw or None
        The model predictive law (``law == "mpc"``).
    spheres : tuple or None
        With an ``[actuator]`` section: (R_1 [m], R_2 [m], V_max [V] or None, k_c), the single equal
        spheres whose potentials the flight computer sets (`lincoulomb.actuator.closedloop`).
    """

    name: str
    law: str
    separation_m: float
    orbit_rate_rad_s: float
    q_ref_C2: float
    q_scale_C2: float
    q_eq: float
    gain: tuple
    max_abs_charge_C: float | None
    bound: float | None
    mpc: Any = None
    spheres: tuple | None = None

    @property
    def reference_charges_C(self) -> tuple[float, float]:
        """The equal-magnitude charges of Q_ref [C]."""
        q = math.sqrt(abs(self.q_ref_C2))
        return q, (-q if self.q_ref_C2 < 0 else q)


def flight_law(design: Any) -> FlightLaw:
    """The `FlightLaw` of a two-craft design.

    Raises
    ------
    ParameterError
        For a design whose controller has no export (naming why): an ``[actuator]`` section with
        unequal or several spheres per craft (their allocation needs the OSQP allocator), with a
        ``[charge]`` bound too, or with the MPC; an active ``[libration]`` modulation; a law other than
        PD, LQR and MPC.
    """
    from ..tether.nonlinear.equilibrium import reference_equilibrium

    law = design.law
    name = getattr(law, "name", None)
    if name not in ("pd", "lqr", "mpc"):
        raise ParameterError("control.law", f"the {name!r} law has no C export (PD, LQR and MPC have)")
    actuator = getattr(design, "actuator", None)
    spheres = None
    if actuator is not None:
        if name == "mpc":
            raise ParameterError("[actuator]", "an MPC law with an [actuator] section has no C export")
        if not actuator.single_spheres or actuator.sphere_radii_m[0][0] != actuator.sphere_radii_m[1][0]:
            raise ParameterError("actuator.sphere_radii_m", "the C export allocates voltages in closed form, for "
                                                            "one sphere per craft of equal radii (other craft need "
                                                            "the OSQP allocator, not exported yet)")
        if design.max_abs_charge is not None:
            raise ParameterError("charge.max_abs_uC", "with an [actuator] section the voltage limit bounds the "
                                                      "craft; a [charge] bound as well has no C export")
        spheres = (float(actuator.sphere_radii_m[0][0]), float(actuator.sphere_radii_m[1][0]),
                   None if actuator.max_abs_voltage_V is None else float(actuator.max_abs_voltage_V),
                   float(design.formation.coulomb_constant))
    libration = getattr(design, "libration", None)
    if libration is not None and libration.active:
        raise ParameterError("[libration]", "the separation modulation of [libration] has no C export yet")
    formation, settings = design.formation, design.simulation
    if name == "mpc":
        period = settings.control_period
        if period is None or not math.isclose(law.period_nd, period * formation.orbit_rate, rel_tol=1e-12):
            raise ParameterError("control_period", "the MPC law's period must be the design's control period "
                                                   "(simulation.control_period_s)")
    equilibrium = reference_equilibrium(formation, settings.reference_charge)
    q_scale = abs(formation.reference_charge_product)
    q_max = design.max_abs_charge
    return FlightLaw(
        name=design.name, law=name, separation_m=float(formation.separation),
        orbit_rate_rad_s=float(formation.orbit_rate), q_ref_C2=float(formation.reference_charge_product),
        q_scale_C2=float(q_scale), q_eq=float(equilibrium.charge_product / q_scale),
        gain=tuple(float(k) for k in law.gain_nd), max_abs_charge_C=None if q_max is None else float(q_max),
        bound=None if q_max is None else float(q_max**2 / q_scale), mpc=law if name == "mpc" else None,
        spheres=spheres)


def hill_of(law: FlightLaw, state: Any) -> tuple:
    """The Hill coordinates (L/L_ref, ψ, θ, L', ψ', θ') of a measured SI state (numbers or CasADi)."""
    length, rate = law.separation_m, law.orbit_rate_rad_s
    return (1.0 + state[0] / length, state[1], state[2], state[3] / (length * rate), state[4] / rate,
            state[5] / rate)


def _held(law: FlightLaw, command: float) -> float:
    """The product the two craft hold, Q/|Q_ref|: the closed form of `Simulator` (clipped to the bound)."""
    from ..core.allocation import two_craft_charges

    if law.bound is None:
        return command
    q1, q2 = two_craft_charges(command / law.bound, 1.0)
    return float(q1 * q2) * law.bound


def python_step(law: FlightLaw, state: Any, policy: Any = None) -> dict[str, Any]:
    """The Python law on one measured SI state: the charges [μC], the commanded and held products [C²].

    ``policy`` is the `lincoulomb.tether.laws.mpc.MPCPolicy` of an MPC law (kept across steps: its solver
    warm-starts); one is made when None.
    """
    import numpy as np

    from ..tether.formation import equal_magnitude_charges

    hill = hill_of(law, [float(v) for v in state])
    if law.law == "mpc":
        if policy is None:
            policy = mpc_policy(law)
        command = float(policy.command(np.asarray(measured_state(hill))))
    else:
        command = float(charge_command(law.gain, law.q_eq, hill))
    if law.spheres is not None:
        return _voltage_step(law, hill, command)
    applied = _held(law, command)
    q1, q2 = equal_magnitude_charges(applied * law.q_scale_C2)
    return {"charges_uC": (q1 * 1e6, q2 * 1e6), "commanded_C2": command * law.q_scale_C2,
            "applied_C2": applied * law.q_scale_C2,
            "saturated": law.bound is not None and abs(command / law.bound) > 1.0}


def _voltage_step(law: FlightLaw, hill: tuple, command: float) -> dict[str, Any]:
    """The sampled actuator loop's allocation (`lincoulomb.actuator.closedloop.held_charges`): the charges
    of the commanded product within the voltage limit at the measured separation, and their potentials."""
    import numpy as np

    from ..actuator.closedloop import held_charges

    product = command * math.sqrt(law.q_scale_C2) ** 2      # as the actuator loop forms it
    length = hill[0] * law.separation_m
    assert law.spheres is not None
    v_max = law.spheres[2]
    q, s = held_charges(law.spheres, product, length, None)
    volts = s @ q
    return {"charges_uC": (float(q[0]) * 1e6, float(q[1]) * 1e6), "voltages_kV": tuple(float(v) / 1e3 for v in volts),
            "commanded_C2": product, "applied_C2": float(q[0] * q[1]),
            "saturated": bool(v_max is not None and q[0] < np.sqrt(abs(product)))}


def mpc_policy(law: FlightLaw) -> Any:
    """A fresh `lincoulomb.tether.laws.mpc.MPCPolicy` of an MPC `FlightLaw`."""
    from ..tether.laws.mpc import MPCPolicy

    return MPCPolicy(law.mpc, law.q_eq, law.bound)


def python_steps(law: FlightLaw, states: Any) -> Any:
    """`python_step` on the rows of ``states`` (n, 6), one policy across them: the charges (n, 2) [μC]."""
    import numpy as np

    policy = mpc_policy(law) if law.law == "mpc" else None
    return np.array([python_step(law, row, policy)["charges_uC"] for row in np.atleast_2d(states)])
