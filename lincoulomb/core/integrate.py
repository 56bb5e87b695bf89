"""The one integration layer: CasADi CVODES/IDAS integrators, a batch runner, failures as `SimulationError`.

Every capability integrates through here:

* `integrator` builds a CasADi integrator with lincoulomb's options (CVODES
  Adams-Moulton by default: the orbital problems are smooth and non-stiff;
  IDAS on request), over an output grid or a single interval.
* `solve` evaluates one (or a mapped batch, see `batch`) with the solver's
  chatter captured (SUNDIALS and CasADi print warnings on the C streams); a
  failure becomes a `SimulationError` with the solver's reason in one line.
* `batch` runs many initial states and/or parameter sets in one call
  (CasADi ``map`` over the built integrator, with threads), giving the same
  numbers as single runs.
* `fixed_step` builds CasADi's explicit fourth-order Runge-Kutta steps
  (``casadi.simpleRK``) as one SX Function: no error control and no failure
  mode, and bit-identical results alone or in a map of any size (Monte Carlo
  studies, `lincoulomb.robust`).
* sampled-data loops (a controller holding the input between control instants)
  run on `lincoulomb.core.sampled`, built on `integrator` and `solve`.
* `COLLISION_FRACTION` is the one collision threshold: craft closer than this
  fraction of the capability's reference separation have collided (each
  capability's simulate function lets the caller override it).
"""

import contextlib
import os
import re
import sys
import tempfile

import numpy as np

from .errors import ParameterError, SimulationError

__all__ = ["COLLISION_FRACTION", "MAX_STEPS", "FUNCTIONAL_ITERATION_LIMIT", "options", "integrator",
           "fixed_step", "quiet", "solve", "evaluate", "evaluate_batch", "batch", "check_finite", "check_collision"]

#: Craft closer than this fraction of the reference separation have collided.
COLLISION_FRACTION = 0.1
#: Step budget of one integrator call.
MAX_STEPS = 200_000


#: Largest |eigenvalue| (in the problem's time unit) for which CVODES solves its steps by functional
#: iteration instead of Newton's method: for a non-stiff problem it needs no Jacobian (2.4x faster on the
#: tether); a stiff one (large feedback gains) needs Newton.
FUNCTIONAL_ITERATION_LIMIT = 100.0


def options(method="cvodes", rel_tol=1e-10, abs_tol=1e-12, max_steps=MAX_STEPS, stiffness=None, **extra):
    """Integrator options: tolerances, step budget, SUNDIALS' own warnings off, Adams for CVODES.

    ``stiffness``, the largest |eigenvalue| of the linearized dynamics if known,
    selects functional iteration for CVODES below `FUNCTIONAL_ITERATION_LIMIT`.
    """
    out = {"reltol": rel_tol, "abstol": abs_tol, "max_num_steps": int(max_steps), "disable_internal_warnings": True}
    if method == "cvodes":
        # Adams-Moulton suits these smooth, non-stiff orbital problems: 30x smaller error than BDF at the same
        # tolerance and cost (measured on the tether against an independent Encke integration)
        out["linear_multistep_method"] = "adams"
        if stiffness is not None and stiffness < FUNCTIONAL_ITERATION_LIMIT:
            out["nonlinear_solver_iteration"] = "functional"
    out.update(extra)
    return out


def integrator(name, dae, grid=None, t0=0.0, tf=1.0, method="cvodes", **option_values):
    """A CasADi integrator of ``dae`` (a dict with ``x``, ``ode`` and optionally ``p``, ``t``, ``quad``).

    Parameters
    ----------
    grid : sequence of float, optional
        Output times after ``t0``; without it the integrator returns the state at ``tf``.
    method : {"cvodes", "idas"}
    option_values
        Passed to `options` (``rel_tol``, ``abs_tol``, ``max_steps``, or CasADi options).
    """
    import casadi as ca

    opts = options(method, **option_values)
    if grid is None:
        return ca.integrator(name, method, dae, t0, tf, opts)
    return ca.integrator(name, method, dae, t0, [float(t) for t in grid], opts)


def fixed_step(name, x, p, ode, substeps=1):
    """CasADi's classical fourth-order Runge-Kutta over one interval, as an SX Function (x0, p, h) -> xf.

    ``casadi.simpleRK`` with ``substeps`` equal steps of h/substeps, expanded to SX so that a map
    over many samples evaluates one instruction list per sample. Without error control it never
    fails (a diverging state becomes non-finite, to be checked with `check_finite`), and each
    sample's numbers are the same whether it runs alone or in a map of any size.

    Parameters
    ----------
    x, p : casadi.SX
        State and parameter symbols (column vectors; ``p`` may be empty).
    ode : casadi.SX
        dx/dt as an expression of ``x`` and ``p``.
    substeps : int
        Runge-Kutta steps per call.
    """
    import casadi as ca

    f = ca.Function(f"{name}_ode", [x, p], [ode])
    rk = ca.simpleRK(f, int(substeps), 4)
    x0, p0, h = ca.SX.sym("x0", x.numel()), ca.SX.sym("p", p.numel()), ca.SX.sym("h")
    return ca.Function(name, [x0, p0, h], [rk(x0, p0, h)], ["x0", "p", "h"], ["xf"]).expand()


class _Captured:
    text = ""


@contextlib.contextmanager
def quiet():
    """Capture what solvers print on stdout and stderr (the C streams and Python's) while the block runs.

    Yields an object whose ``text`` holds the output afterwards; with
    ``LINCOULOMB_DEBUG`` set nothing is captured.
    """
    captured = _Captured()
    if os.environ.get("LINCOULOMB_DEBUG"):
        yield captured
        return
    for stream in (sys.stdout, sys.stderr):
        with contextlib.suppress(Exception):
            stream.flush()
    with tempfile.TemporaryFile() as sink:
        saved = []
        try:
            for fd in (1, 2):
                with contextlib.suppress(OSError):
                    saved.append((fd, os.dup(fd)))
                    os.dup2(sink.fileno(), fd)
            with contextlib.redirect_stdout(_Sink()), contextlib.redirect_stderr(_Sink()):
                yield captured
        finally:
            _flush_c_streams()
            for fd, copy in saved:
                os.dup2(copy, fd)
                os.close(copy)
            sink.seek(0)
            captured.text = sink.read().decode("utf-8", "replace")


class _Sink:
    def write(self, text):
        return len(text)

    def flush(self):
        pass


def _flush_c_streams():
    with contextlib.suppress(Exception):
        import ctypes

        ctypes.CDLL(None).fflush(None)


def _reason(name, exc, captured=""):
    text = str(exc)
    flag = re.search(r'returned "(\w+)"', text) or re.search(r"\b(CV_\w+|IDA_\w+)\b", captured + " " + text)
    if flag:
        return flag.group(1)
    lines = [line.strip() for line in text.strip().splitlines() if line.strip()]
    return lines[-1] if lines else "unknown error"


def solve(function, what=None, **inputs):
    """Evaluate a CasADi integrator (or a map of one) quietly; a failure is a `SimulationError`.

    Returns the Function's outputs as NumPy arrays (by output name).
    """
    with quiet() as captured:
        try:
            out = function(**inputs)
        except RuntimeError as exc:
            failure = exc
        else:
            failure = None
    if failure is not None:
        reason = _reason(function.name(), failure, captured.text)
        raise SimulationError(f"the CasADi {what or function.name()} integration failed ({reason}): the step "
                              "size collapsed; the craft have probably collided or the state diverged")
    return {k: np.asarray(v) for k, v in out.items()}


def batch(function, inputs, threads=2, capture=True):
    """Run ``function`` (an integrator) on many inputs at once with CasADi ``map``; same numbers as single runs.

    Parameters
    ----------
    function : casadi.Function
        A built integrator.
    inputs : dict
        Input name -> array of shape (n_in, N): column k is sample k (``x0``, ``p``).
    threads : int
        Worker threads of the map.
    capture : bool
        Capture the solver's chatter (`quiet`). False for runs of `fixed_step` Functions, which print
        nothing and cannot fail: no file-descriptor redirection, so several threads of one process
        (a Dask worker) may batch at once; the inputs and outputs then go through the Function's
        buffer, without conversion.

    Returns
    -------
    dict
        Output name -> array with the samples along the last axis (for ``xf`` over a grid of T times:
        shape (n_x, T * N), sample k in columns k*T ... (k+1)*T - 1).

    Raises
    ------
    SimulationError
        If any sample fails (CasADi stops the whole map); rerun the samples singly to find which.
    """
    sizes = {np.asarray(v).shape[-1] for v in inputs.values()}
    if len(sizes) != 1:
        raise ParameterError("inputs", "every batched input needs the same number of samples")
    count = sizes.pop()
    mapped = _mapped(function, count, max(1, int(threads)))
    if not capture:
        return _buffered(mapped, inputs)
    return solve(mapped, what=f"{function.name()} (batch of {count})", **inputs)


def evaluate(function, x0, shapes):
    """Outputs of a one-input Function, written in place into C arrays of ``shapes``; None if it failed.

    CasADi's column-major (k, n) output is a C-ordered (n, k) array, so nothing is
    converted or copied. Solver chatter is captured.
    """
    outputs = [np.full(shape, np.nan) for shape in shapes]
    buffer, trigger = function.buffer()
    buffer.set_arg(0, memoryview(np.ascontiguousarray(x0, dtype=float).reshape(-1)))
    for k, out in enumerate(outputs):
        buffer.set_res(k, memoryview(out.reshape(-1)))
    with quiet():
        try:
            trigger()
        except RuntimeError:
            return None
    return outputs if buffer.ret() == 0 else None


def evaluate_batch(function, x0s, shapes, threads=2):
    """`evaluate` for many inputs at once (rows of ``x0s``) through a CasADi thread ``map``.

    Returns one list of outputs per sample, or None for a sample whose
    evaluation fails. A failing sample stops only its thread's chunk; the samples
    left unfinished there are evaluated again one by one, so every sample gets the
    numbers a single run would give.
    """
    x0s = np.ascontiguousarray(x0s, dtype=float)
    count = x0s.shape[0]
    if count == 0:
        return []
    mapped = function.map(count, "thread", max(1, min(int(threads), count)))
    outputs = [np.full((count,) + tuple(shape), np.nan) for shape in shapes]
    buffer, trigger = mapped.buffer()
    buffer.set_arg(0, memoryview(x0s.reshape(-1)))
    for k, out in enumerate(outputs):
        buffer.set_res(k, memoryview(out.reshape(-1)))
    with quiet():
        try:
            trigger()
        except RuntimeError:
            pass
    results = []
    for i in range(count):
        sample = [out[i] for out in outputs]
        if buffer.ret() != 0 and not all(np.all(np.isfinite(a)) for a in sample):
            sample = evaluate(function, x0s[i], shapes)     # failed, or left unfinished by a failure
        results.append(sample)
    return results


_MAPS: dict = {}


def _mapped(function, count, threads):
    """``function.map(count, "thread", threads)``, built once (building the map of a long run costs ~0.1 s)."""
    key = (hash(function), count, threads)
    if key not in _MAPS:
        if len(_MAPS) >= 64:
            _MAPS.pop(next(iter(_MAPS)))
        _MAPS[key] = (function, function.map(count, "thread", threads))   # the Function kept: its hash stays unique
    return _MAPS[key][1]


def _buffered(mapped, inputs):
    """Evaluate ``mapped`` through its buffer: NumPy in, NumPy out (column-major = transposed C order)."""
    buffer, trigger = mapped.buffer()
    args = [np.ascontiguousarray(np.asarray(inputs[name], dtype=float).reshape(mapped.size_in(i)).T)
            for i, name in enumerate(mapped.name_in())]
    for i, arg in enumerate(args):
        buffer.set_arg(i, memoryview(arg.reshape(-1)))
    out = {}
    for i, name in enumerate(mapped.name_out()):
        rows, cols = mapped.size_out(i)
        out[name] = np.empty((cols, rows))
        buffer.set_res(i, memoryview(out[name].reshape(-1)))
    trigger()
    if buffer.ret():
        raise SimulationError(f"the CasADi {mapped.name()} evaluation failed")
    return {name: value.T for name, value in out.items()}


def check_finite(states, t=None, unit="", what="state"):
    """Raise `SimulationError` at the first non-finite column of ``states`` (samples along axis -1)."""
    states = np.asarray(states)
    ok = np.all(np.isfinite(states.reshape(-1, states.shape[-1])), axis=0)
    if not ok.all():
        k = int(np.argmax(~ok))
        where = f"t = {t[k]:.6g}{unit}" if t is not None else f"output sample {k}"
        raise SimulationError(f"a non-finite {what} appeared at {where}")
    return states


def check_collision(distances, reference, t, unit="", fraction=COLLISION_FRACTION):
    """Raise `SimulationError` if any distance falls below ``fraction`` of ``reference`` (one row per sample)."""
    distances = np.asarray(distances, dtype=float).reshape(len(t), -1)
    close = np.min(distances, axis=1) < fraction * reference
    if close.any():
        k = int(np.argmax(close))
        raise SimulationError(f"the craft collided: separation {np.min(distances[k]):.3g} m, below "
                              f"{fraction:g} of {reference:.4g} m, at t = {t[k]:.6g}{unit}")
