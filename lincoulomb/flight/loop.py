"""The exported controller flown in the loop on the nonlinear plant, through the shared sampled-data engine.

`flown_response` runs a design's nonlinear sampled-control simulation exactly as
`lincoulomb.tether.nonlinear.nonlinear_response` does (the same `lincoulomb.core.sampled.SampledLoop`,
plant, control instants and output times), with every command computed by a given step function of
the measured SI state (the compiled C through `lincoulomb.flight.build.CompiledLaw`) instead of the
Python law. The measured state is the exact Hill coordinates of the plant's state in SI, as
``lincoulomb simulate`` writes it.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from ..core.errors import ParameterError, SimulationError
from ..core.integrate import COLLISION_FRACTION

__all__ = ["flown_response", "flown_actuator_response"]


def flown_response(design: Any, step: Callable[[Any], dict[str, Any]], orbits: float | None = None) -> Any:
    """The `lincoulomb.core.history.TimeHistory` of ``design`` flown with ``step`` as its controller.

    Parameters
    ----------
    design : TetherDesign
        With ``simulation.control_period_s`` (sampled control).
    step : callable
        ``step(state)`` -> a dict with ``commanded_C2`` and ``applied_C2`` (`CompiledLaw.step`).
    orbits : float, optional
        Overrides the design's.
    """
    import numpy as np

    from ..tether.nonlinear.kinematics import initial_state
    from ..tether.nonlinear.simulate import _outcome, _response, _simulator

    if design.simulation.control_period is None:
        raise ParameterError("simulation.control_period_s", "the controller flies in the loop at a control period")
    sim, equilibrium, t = _simulator(design, orbits, True, COLLISION_FRACTION)
    formation = design.formation
    length, rate = formation.separation, formation.orbit_rate
    q_scale = abs(formation.reference_charge_product)
    hill_one = sim.hill_one

    def controller(k, time, xs, runs):
        held = np.empty((2, len(runs)))
        for col in range(len(runs)):
            hill = np.asarray(hill_one(xs[:, col])).ravel()
            state = (hill[0] * length - length, hill[1], hill[2], hill[3] * length * rate, hill[4] * rate,
                     hill[5] * rate)
            out = step(state)
            held[:, col] = out["applied_C2"] / q_scale, out["commanded_C2"] / q_scale
        return held

    x0 = initial_state(formation, design.initial, equilibrium)
    run = sim.loop.run(x0[None, :].T, sim.control_steps, controller, output_times=sim.tau,
                       time_unit=(1 / (2 * np.pi), " orbits"))[0]
    return _response(design, t, _outcome(sim._finish, run), COLLISION_FRACTION)


def flown_actuator_response(design: Any, step: Callable[[Any], dict[str, Any]], orbits: float | None = None) -> Any:
    """The sampled actuator loop of ``design`` (`lincoulomb.actuator.closedloop.actuator_response`) with the
    potentials set every control period by ``step`` (its ``voltages_kV``) instead of the Python allocation.

    The plant, the charging lag and the current limit, the initial charges, the control instants and the
    output times are the Python loop's.
    """
    import numpy as np

    from ..actuator.closedloop import _history, _setup, _x0s
    from ..tether.nonlinear.equations import tether_model

    if design.simulation.control_period is None:
        raise ParameterError("simulation.control_period_s", "the controller flies in the loop at a control period")
    sim, equilibrium, t = _setup(design, orbits, COLLISION_FRACTION)
    x0s = _x0s(design, equilibrium, sim, [design.initial])
    tau = sim["tau"]
    formation = design.formation
    length, rate = formation.separation, formation.orbit_rate
    hill_of_state = tether_model(formation).hill
    control = np.arange(0.0, tau[-1] + 1e-12, design.simulation.control_period * rate)

    def controller(k, time, xs, runs):
        held = np.empty((2, len(runs)))
        for col in range(len(runs)):
            hill = np.asarray(hill_of_state(xs[:12, col])).ravel()
            state = (hill[0] * length - length, hill[1], hill[2], hill[3] * length * rate, hill[4] * rate,
                     hill[5] * rate)
            held[:, col] = np.asarray(step(state)["voltages_kV"]) * 1e3
        return held

    run = sim["loop"].run(x0s.T, control, controller, output_times=tau, time_unit=(1 / (2 * np.pi), " orbits"))[0]
    if run.error is not None:
        raise SimulationError(f"the actuator loop's integration failed: {run.error}")
    post = np.asarray(sim["post"].map(tau.size)(run.states, run.inputs))
    return _history(design, t, run.states, post, COLLISION_FRACTION, True)
