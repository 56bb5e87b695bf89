r"""The nonlinear tether closed loop with uncertain parameters, as one CasADi Function per study.

The model is Natarajan & Schaub's Eq. (48), the one two-craft model of
`lincoulomb.tether.nonlinear.equations` built parametric (centre of mass R and relative vector rho
in canonical units, cancellation-free differential gravity), with the parameters a Monte Carlo
sample varies as inputs:

* the mass fractions w1 = m1/M, w2 = m2/M: r1 = R + eps w2 rho, r2 = R - eps w1 rho;
* the Coulomb scale c = mu_r0/mu_r: the law's charge, sized for the nominal masses, accelerates rho
  by :math:`3\,c\,(Q/|Q_{ref}|)\, f\,\tilde\rho/|\tilde\rho|^3` (|Q_ref| of the nominal design);
* the Debye ratio ell = L_ref/lambda of the true plasma: f = (1 + ell l) e^(-ell l), l = |rho|, or
  e^(-ell l) with the paper's shielding (the formation's ``debye_model``);
* the actuator: the craft realise Q = k Q_cmd + b (gain k, bias b in units of |Q_ref|).

The law is the design's, Q_cmd/|Q_ref| = q_eq - K z, on the measured in-plane state z = (psi,
psi', x, x') of the exact Hill coordinates (plus measurement noise when sampled), with q_eq the
design's reference equilibrium (its nominal plasma). One run advances ``n_steps`` steps of
CasADi's fixed-step RK4 (`lincoulomb.core.integrate.fixed_step`) in one ``mapaccum``: a control
period per step (the charge held) or, for continuous control, an output interval per step (the law
inside the right-hand side). It returns, at the start of every step, (L/L_ref, psi, theta, Q/|Q_ref|).
Mapped over samples by `lincoulomb.core.integrate.batch`, every sample's numbers are the same
whatever the batch, the chunk or the worker.

Accuracy: with steps of at most 2 pi/`STEPS_PER_ORBIT` in tau, dL agrees with CVODES at rel_tol
1e-13 to about 1e-5 m over three orbits of Table 1 (a test compares with
`lincoulomb.tether.nonlinear.nonlinear_response`).
"""

from dataclasses import dataclass
from functools import lru_cache

import casadi as ca
import numpy as np

from ..core.integrate import fixed_step
from ..tether.laws.command import charge_command
from ..tether.nonlinear.equations import STATE_SIZE, tether_model
from ..core.codegen import compiled as compile_c

__all__ = ["STEPS_PER_ORBIT", "MODEL_PARAMETERS", "OUTPUTS", "RunSpec", "step_function", "run_function", "outputs"]

#: Runge-Kutta steps per orbit at least (the step is at most 2 pi / STEPS_PER_ORBIT in tau).
STEPS_PER_ORBIT = 200
#: Model parameters of a sample, in the order of the parameter vector.
MODEL_PARAMETERS = ("w1", "w2", "coulomb_scale", "debye_ratio", "gain", "bias_nd", "h")
#: Rows of a run's output, one column per step.
OUTPUTS = ("l", "psi", "theta", "q")


@dataclass(frozen=True)
class RunSpec:
    """What defines a run Function (hashable: runs are built once per process and spec).

    Attributes
    ----------
    formation : TwoCraftFormation
        The nominal formation (canonical units, eps = L_ref/r_c).
    gain : tuple of 4 floats
        The law's K over (psi, psi', x, x').
    q_eq : float
        The law's equilibrium charge product over |Q_ref|.
    sampled : bool
        Sample-and-hold (one control period per step, measurement noise as an input) or continuous.
    substeps : int
        RK4 steps per step.
    n_steps : int
        Steps per run.
    """

    formation: object
    gain: tuple
    q_eq: float
    sampled: bool
    substeps: int
    n_steps: int


def _law(spec, hill, noise=None):
    return charge_command(spec.gain, spec.q_eq, hill, noise)


@lru_cache(maxsize=16)
def step_function(spec, compiled=False):
    """One step of a run: (xa, noise) -> (xa after the step, the `OUTPUTS` at its start); ``n_steps`` unused.

    With ``compiled`` the step is C code (`lincoulomb.core.codegen.compiled`): the same numbers, faster.
    """
    if compiled:
        return compile_c(step_function(spec, False))
    # the one two-craft model (`lincoulomb.tether.nonlinear.equations`), its masses, Coulomb scale and plasma
    # parameters; the measurement: exact Hill coordinates of the nominal masses' kinematics
    model = tether_model(spec.formation, parametric=True)
    x = model.x
    hill = model.hill_expr
    p = ca.SX.sym("p", len(MODEL_PARAMETERS))
    w1, w2, c, ell, gain, bias, h = (p[i] for i in range(len(MODEL_PARAMETERS)))
    physics = ca.vertcat(w1, w2, c, ell)

    def ode(q):
        return ca.substitute(ca.substitute(model.ode, model.p, physics), model.q, q)

    xa = ca.vertcat(x, p)
    if spec.sampled:
        q_held = ca.SX.sym("q_held")
        held = ca.vertcat(q_held, w1, w2, c, ell)
        rk = fixed_step("held_rk4", x, held, ode(q_held), spec.substeps)
        noise = ca.SX.sym("noise", 4)
        q = gain * _law(spec, hill, noise) + bias
        step = ca.Function("held_step", [xa, noise], [ca.vertcat(rk(x, ca.vertcat(q, w1, w2, c, ell), h), p),
                                                      ca.vertcat(hill[0], hill[1], hill[2], q)])
    else:
        q = gain * _law(spec, hill) + bias
        params = ca.vertcat(w1, w2, c, ell, gain, bias)
        rk = fixed_step("law_rk4", x, params, ode(q), spec.substeps)
        unused = ca.SX.sym("noise", 4)
        step = ca.Function("law_step", [xa, unused], [ca.vertcat(rk(x, params, h), p),
                                                      ca.vertcat(hill[0], hill[1], hill[2], q)])
    return step


@lru_cache(maxsize=64)
def run_function(spec, compiled=False):
    """The CasADi Function of one run: (xa0, noise) -> y (`RunSpec`, `OUTPUTS`).

    xa0 stacks the initial state (12) and the parameters `MODEL_PARAMETERS`; ``noise`` (4 n_steps,
    step-major) is added to the measured z = (psi, psi', x, x') at each control step (ignored for
    continuous control); y stacks the `OUTPUTS` of every step (4 n_steps, step-major). ``compiled``
    makes the step C code (`step_function`), with the same results.
    """
    import dataclasses

    step = step_function(dataclasses.replace(spec, n_steps=0), compiled)
    run = step.mapaccum("run_accumulated", spec.n_steps)
    xa0 = ca.MX.sym("xa0", STATE_SIZE + len(MODEL_PARAMETERS))
    noise_all = ca.MX.sym("noise", 4 * spec.n_steps)
    _, y = run(xa0, ca.reshape(noise_all, 4, spec.n_steps))
    return ca.Function("tether_run", [xa0, noise_all], [ca.vec(y)], ["xa0", "noise"], ["y"])


def outputs(y, n_steps):
    """Split a run's output column(s) into rows: dict name -> array (n_steps,) or (n_steps, samples)."""
    y = np.asarray(y).reshape(n_steps, len(OUTPUTS), -1)
    return {name: y[:, i].squeeze(-1) if y.shape[-1] == 1 else y[:, i] for i, name in enumerate(OUTPUTS)}
