"""The one sampled-data engine: a zero-order-hold controller at a control period on a nonlinear CasADi plant.

`SampledLoop` integrates a plant ``dx/dt = f(x, u)`` (CasADi SX) from many initial states at
once while a controller, called at every control instant, sets the input ``u`` that is then
held until the next instant. Between two instants the plant is integrated by one CasADi
integrator built once, over the normalized interval s in [0, 1] with the held input and the
interval's duration as parameters, so control instants and output instants need not align
and nothing is rebuilt per step; the runs still active advance together through a CasADi
thread ``map``. After every interval an ``events`` callable may stop runs (the craft
collided, the formation flew apart); a run whose integration fails stops with the solver's
reason. No run ever raises: each comes back with its history so far and ``error`` set.

The controller sees the states of the active runs at a control instant and returns their
inputs, and optionally records (anything per run, a command, a saturation flag), which the
engine keeps by control step. It keeps whatever memory it needs (a computational delay, the
warm start of an allocation) itself, indexed by run.

Used by the two-craft tether's sampled control (`lincoulomb.tether.nonlinear.simulate`), the
loop with real actuators (`lincoulomb.actuator.closedloop`), the held three-craft shapes
(`lincoulomb.invariant.hold`) and the three-craft tether (`lincoulomb.trio.nonlinear`).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from .errors import SimulationError
from .integrate import fixed_step, integrator, solve

__all__ = ["SampledLoop", "SampledRun", "Controller", "Events"]

#: controller(k, t_k, states (n_x, m), runs) -> inputs (n_u, m), or (inputs, records: name -> (m, ...) array)
Controller = Callable[[int, float, np.ndarray, Sequence[int]], Any]
#: events(t, states (n_x, m), runs) -> one error text or None per run
Events = Callable[[float, np.ndarray, Sequence[int]], Sequence[str | None]]


@dataclass(frozen=True)
class SampledRun:
    """The history of one run of a `SampledLoop`.

    Attributes
    ----------
    t : ndarray (n,)
        Output times reached (the plant's time unit).
    states : ndarray (n_x, n)
        States at those times.
    inputs : ndarray (n_u, n)
        The input held from each output time on (the last repeats the one held before it).
    calls : int
        Calls of the controller: the control instants reached (the last instant included).
    records : dict
        Controller records, one entry per call: name -> array (calls, ...).
    error : str or None
        Why the run stopped early.
    """

    t: np.ndarray
    states: np.ndarray
    inputs: np.ndarray
    calls: int
    records: dict
    error: str | None = None


class SampledLoop:
    """A plant under zero-order-hold control, built once and run from any initial states.

    Parameters
    ----------
    name : str
    x, u : casadi.SX
        State and input symbols (column vectors).
    ode : casadi.SX
        dx/dt as an expression of ``x`` and ``u``.
    threads : int
        Worker threads of the map over runs.
    rk4_steps : int, optional
        Integrate each interval with this many steps of CasADi's fixed-step fourth-order Runge-Kutta
        (`lincoulomb.core.integrate.fixed_step`) instead of CVODES: for smooth, non-stiff plants whose
        control intervals are short against their time scales (the callers state the accuracy and a
        test holds it against CVODES).
    integrator_options
        For `lincoulomb.core.integrate.integrator` (``rel_tol``, ``abs_tol``, ``stiffness``, ``method``,
        CasADi options).
    """

    def __init__(self, name: str, x: Any, u: Any, ode: Any, threads: int = 2, rk4_steps: int | None = None,
                 **integrator_options: Any) -> None:
        import casadi as ca

        h = ca.SX.sym("h")
        self.name = name
        self.n_x, self.n_u = int(x.numel()), int(u.numel())
        self.threads = max(1, int(threads))
        if rk4_steps is not None:
            rk = fixed_step(f"{name}_rk4", x, ca.vertcat(u, h), h * ode, int(rk4_steps))
            x0, p = ca.SX.sym("x0", self.n_x), ca.SX.sym("p", self.n_u + 1)
            self.step = ca.Function(f"{name}_step", [x0, p], [rk(x0, p, 1.0)], ["x0", "p"], ["xf"])
        else:
            self.step = integrator(f"{name}_step", {"x": x, "p": ca.vertcat(u, h), "ode": h * ode},
                                   **integrator_options)
        self._maps: dict[int, Any] = {}

    def _mapped(self, count: int) -> Any:
        if count not in self._maps:
            self._maps[count] = self.step.map(count, "thread", min(self.threads, count))
        return self._maps[count]

    def advance(self, x: np.ndarray, u: np.ndarray, h: float) -> tuple[np.ndarray, list[str | None]]:
        """Integrate every column of ``x`` over a duration ``h`` with the inputs ``u`` held; (states, errors).

        A sample that fails gets NaN and the solver's reason (found by rerunning the samples singly,
        with the solver's output captured); the others keep their numbers.
        """
        count = x.shape[1]
        p = np.vstack([u, np.full((1, count), float(h))])
        function = self._mapped(count)
        buffer, trigger = function.buffer()
        x0 = np.ascontiguousarray(x.T)
        p0 = np.ascontiguousarray(p.T)
        out = np.full((count, self.n_x), np.nan)
        names = function.name_in()
        for k, name in enumerate(names):
            if name == "x0":
                buffer.set_arg(k, x0.reshape(-1).data)
            elif name == "p":
                buffer.set_arg(k, p0.reshape(-1).data)
        buffer.set_res(function.name_out().index("xf"), out.reshape(-1).data)
        try:
            trigger()
            failed = buffer.ret() != 0
        except RuntimeError:
            failed = True
        errors: list[str | None] = [None] * count
        if failed or not np.all(np.isfinite(out)):
            for j in range(count):
                try:
                    out[j] = np.asarray(solve(self.step, what=self.name, x0=x[:, j], p=p[:, j])["xf"]).ravel()
                except SimulationError as exc:
                    out[j], errors[j] = np.nan, str(exc)
        return out.T, errors

    def run(self, x0: np.ndarray, control_times: np.ndarray, controller: Controller,
            output_times: np.ndarray | None = None, events: Events | None = None,
            time_unit: tuple[float, str] = (1.0, "")) -> list[SampledRun]:
        """Run the loop from the initial states ``x0`` (n_x or n_x x N).

        Parameters
        ----------
        x0 : ndarray
            Initial states, one column per run.
        control_times : ndarray
            The control instants, starting at the initial time. The controller is called at each one the
            run reaches, the end included when it is one; its input is held until the next.
        controller : callable
            ``controller(k, t_k, states, runs)`` at control instant k for the active runs (module notes).
        output_times : ndarray, optional
            Where the states are recorded (the control instants by default); the run ends at the last.
        events : callable, optional
            ``events(t, states, runs)`` after each interval: an error text stops that run.
        time_unit : (float, str)
            How a failure states its time: the plant's time times the factor, and the unit's name.
        """
        scale, unit = time_unit
        x = np.asarray(x0, dtype=float).reshape(self.n_x, -1).copy()
        count = x.shape[1]
        control = np.asarray(control_times, dtype=float)
        outputs = control if output_times is None else np.asarray(output_times, dtype=float)
        end = outputs[-1]
        grid = np.union1d(outputs, control[control <= end])
        is_control = np.isin(grid, control)
        is_output = np.isin(grid, outputs)
        n_out = outputs.size
        states = np.full((count, self.n_x, n_out), np.nan)
        inputs = np.full((count, self.n_u, n_out), np.nan)
        records: dict[str, list] = {}
        done = np.zeros(count, dtype=int)           # outputs recorded
        steps = np.zeros(count, dtype=int)
        errors: list[str | None] = [None] * count
        held = np.zeros((self.n_u, count))
        active = list(range(count))
        out_index = 0
        for k, t in enumerate(grid):
            if is_control[k] and active:
                step = int(np.searchsorted(control, t))
                answer = controller(step, float(t), x[:, active], active)
                u, rec = answer if isinstance(answer, tuple) else (answer, {})
                held[:, active] = np.asarray(u, dtype=float).reshape(self.n_u, len(active))
                for name, value in rec.items():
                    series = records.setdefault(name, [None] * count)
                    for col, j in enumerate(active):
                        series[j] = series[j] if series[j] is not None else []
                        series[j].append(np.asarray(value)[col])
                for j in active:
                    steps[j] += 1
            if is_output[k]:
                for j in active:
                    states[j, :, out_index] = x[:, j]
                    inputs[j, :, out_index] = held[:, j]
                    done[j] = out_index + 1
                out_index += 1
            if k + 1 == grid.size or not active:
                continue
            new, failures = self.advance(x[:, active], held[:, active], grid[k + 1] - t)
            found = list(events(float(grid[k + 1]), new, active)) if events is not None else [None] * len(active)
            still = []
            for col, j in enumerate(active):
                when = f"t = {grid[k + 1] * scale:.6g}{unit}"
                if failures[col] is not None:
                    errors[j] = f"{failures[col]} (at {when})"
                elif not np.all(np.isfinite(new[:, col])):
                    errors[j] = f"a non-finite state appeared at {when}"
                else:
                    x[:, j] = new[:, col]
                    if found[col] is not None:
                        errors[j] = found[col]
                        if is_output[k + 1]:             # the state that stopped the run is kept
                            states[j, :, out_index] = x[:, j]
                            inputs[j, :, out_index] = held[:, j]
                            done[j] = out_index + 1
                    else:
                        still.append(j)
            active = still
        runs = []
        for j in range(count):
            n = done[j]
            rec = {name: np.array(series[j]) if series[j] is not None else np.empty(0)
                   for name, series in records.items()}
            runs.append(SampledRun(outputs[:n].copy(), states[j, :, :n], inputs[j, :, :n], int(steps[j]), rec,
                                   errors[j]))
        return runs
