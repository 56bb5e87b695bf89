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
  numbers as single runs; `batch_step` does so for one step of several
  sampled-data runs, reporting which sample failed instead of raising.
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

__all__ = ["COLLISION_FRACTION", "MAX_STEPS", "options", "integrator", "quiet", "solve", "batch", "batch_step",
           "check_finite", "check_collision"]

#: Craft closer than this fraction of the reference separation have collided.
COLLISION_FRACTION = 0.1
#: Step budget of one integrator call.
MAX_STEPS = 200_000


def options(method="cvodes", rel_tol=1e-10, abs_tol=1e-12, max_steps=MAX_STEPS, **extra):
    """Integrator options: tolerances, step budget, SUNDIALS' own warnings off, Adams for CVODES."""
    out = {"reltol": rel_tol, "abstol": abs_tol, "max_num_steps": int(max_steps), "disable_internal_warnings": True}
    if method == "cvodes":
        # Adams-Moulton suits these smooth, non-stiff orbital problems: 30x smaller error than BDF at the same
        # tolerance and cost (measured on the tether against an independent Encke integration)
        out["linear_multistep_method"] = "adams"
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


def batch(function, inputs, threads=2):
    """Run ``function`` (an integrator) on many inputs at once with CasADi ``map``; same numbers as single runs.

    Parameters
    ----------
    function : casadi.Function
        A built integrator.
    inputs : dict
        Input name -> array of shape (n_in, N): column k is sample k (``x0``, ``p``).
    threads : int
        Worker threads of the map.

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
    mapped = function.map(count, "thread", max(1, int(threads)))
    return solve(mapped, what=f"{function.name()} (batch of {count})", **inputs)


def batch_step(function, x0, p, what=None):
    """One call of an integrator ``function`` for every column of ``x0`` and ``p`` (`batch`), never raising.

    Returns ``(xf, errors)``: the final states (same shape as ``x0``) and None when every sample
    succeeded, else a list with the `SimulationError` message of each failed sample (None for the
    others) and NaN in its column, found by rerunning the samples singly.
    """
    x0 = np.asarray(x0, dtype=float)
    p = np.asarray(p, dtype=float)
    try:
        return np.asarray(batch(function, {"x0": x0, "p": p})["xf"]).reshape(x0.shape), None
    except SimulationError:
        out, errors = np.full(x0.shape, np.nan), [None] * x0.shape[1]
        for j in range(x0.shape[1]):
            try:
                out[:, j] = np.asarray(solve(function, what=what, x0=x0[:, j], p=p[:, j])["xf"]).ravel()
            except SimulationError as exc:
                errors[j] = str(exc)
        return out, errors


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
