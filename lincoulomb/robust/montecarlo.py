r"""Monte Carlo on the nonlinear model: does the design survive its uncertainties?

Each sample draws its parameters (`lincoulomb.robust.params`) from its own generator seeded by
(seed, index), runs the nonlinear closed loop (`lincoulomb.robust.model`) through the batch runner
(`lincoulomb.core.integrate.batch`) and is judged. A sample **succeeds** when

* the craft do not collide (L stays above `lincoulomb.core.integrate.COLLISION_FRACTION` L_ref) and
  the state stays finite (the fixed-step integrator has no other way to fail);
* |dL| and |psi| settle: from some time on they stay within ``settling_band_dL`` (1 % of L_ref
  by default) and ``settling_band_psi`` (0.02 rad), and that time is at most
  ``[requirements] max_settling_orbits`` (or within the run when it is not set);
* with a charge bound, every |q| = sqrt(|Q|) the law needed stays within it. The Monte Carlo
  applies the law unsaturated, so a sample that needs more charge than the craft hold fails.

The study reports the success rate with its Wilson 95 % interval, order-statistic quantiles
(50, 90, 99 %) of the settling time, the peak |q| and the final-orbit max |dL|, the worst samples
with their parameters, and Spearman rank correlations of failure (and of the outcomes) with each
uncertain parameter. Because sample i depends on (seed, i) only and the runs are per sample
(no shared step size), any split into chunks, threads or Dask workers gives bit-identical results;
`sample_run` reruns one sample alone.

Sampled control starts every sample at t = 0 and holds the charge for one period; the outputs
are the states at the control instants. The chief orbit of an eccentric sample keeps the nominal
semi-major axis and starts at periapsis; the law still assumes the circular orbit.
"""

import dataclasses
import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from ..core.errors import ParameterError
from ..core.fmt import brief
from ..core.integrate import COLLISION_FRACTION, batch
from ..tether.nonlinear.equilibrium import NadirEquilibrium, reference_equilibrium
from ..tether.nonlinear.kinematics import initial_state
from ..tether.params import InitialState
from ..core.history import TimeHistory
from ..tether.formation import equal_magnitude_charges
from ..tether.response import SIGNALS, time_grid
from .model import STEPS_PER_ORBIT, RunSpec, outputs, run_function
from .params import NOISE, SLOTS, Uncertainty
from .stats import quantiles, rank_correlations, sample_rng, wilson_interval
from ..core.output import table_csv
from .distributed import run_distributed

__all__ = ["QUANTILE_LEVELS", "OUTCOMES", "Study", "study", "draw", "run_chunk", "chunks", "SampleRun",
           "sample_run", "MonteCarloResult", "monte_carlo"]

#: Quantile levels of the report.
QUANTILE_LEVELS = (0.5, 0.9, 0.99)
#: Outcome columns of a sample, as in ``samples.csv``.
OUTCOMES = ("success", "status", "settling_orbits", "settling_orbits_dL", "settling_orbits_psi", "peak_abs_q_uC",
            "final_orbit_max_abs_dL_m", "min_separation_m")
#: Samples per chunk run in one batch call (the memory of a chunk grows with the number of steps).
CHUNK_SIZE = 128
#: Studies of at least this many samples run C code of the step (`lincoulomb.core.codegen`, about 0.5 s to
#: compile per run Function); smaller ones CasADi's virtual machine. The numbers are the same, bit for bit.
COMPILE_FROM = 256


#: Ratio of the run lengths (in steps) that sampled-control runs are rounded up to: samples whose control
#: periods differ share a run Function when their step counts round to the same length.
LENGTH_RATIO = 1.2


@dataclass(frozen=True)
class Study:
    """A Monte Carlo study of a design: everything a chunk needs, picklable and hashable.

    Build it with `study`. ``distributions`` has one entry per slot of
    `lincoulomb.robust.params.SLOTS`; ``spec`` defines the run Function of continuous control (for
    sampled control, the run Function of a sample follows from its control period: `spec_for`).
    """

    design: object
    uncertainty: Uncertainty
    distributions: tuple
    spec: RunSpec
    step_s: float | None
    t_end_s: float
    q_scale: float

    def __repr__(self) -> str:
        return brief(self, f"{self.samples} samples, seed {self.seed}, {'sampled' if self.sampled else 'continuous'} "
                           "control", "varied: " + (", ".join(self.varied) or "nothing"), title=getattr(self.design, "name", None))

    def spec_for(self, values):
        """The `RunSpec` of a sample with slot values ``values``: for sampled control, substeps so that
        each RK4 step is at most 2 pi / STEPS_PER_ORBIT, and enough steps to reach the end of the run,
        rounded up on a ladder of ratio `LENGTH_RATIO` (a function of the sample's period only)."""
        if not self.sampled:
            return self.spec
        period = values[12]
        f = self.design.formation
        needed = math.ceil(self.t_end_s / period) + 1
        shortest = math.ceil(self.t_end_s / self.distributions[12].high) + 1
        length = shortest
        while length < needed:
            length = max(length + 1, math.ceil(length * LENGTH_RATIO))
        substeps = max(1, math.ceil(period * f.orbit_rate / (2.0 * math.pi / STEPS_PER_ORBIT)))
        return dataclasses.replace(self.spec, substeps=substeps, n_steps=length)

    @property
    def samples(self):
        return self.uncertainty.samples

    @property
    def seed(self):
        return self.uncertainty.seed

    @property
    def sampled(self):
        return self.spec.sampled

    @property
    def varied(self):
        """Names of the slots that are uncertain (their distribution is not a single value)."""
        return tuple(name for (name, _), d in zip(SLOTS, self.distributions) if not d.fixed)

    @property
    def settling_band_dL(self):
        band = self.uncertainty.settling_band_dL
        return 0.01 * self.design.formation.separation if band is None else band

    @property
    def settling_limit(self):
        """Largest settling time of a successful sample [orbits] (None: within the run)."""
        return self.design.requirements.max_settling_orbits


def study(design, samples=None, seed=None):
    """The `Study` of a `lincoulomb.tether.TetherDesign`: its ``[uncertainty]`` (zero if absent), overridden
    by ``samples`` and ``seed``."""
    uncertainty = design.uncertainty if design.uncertainty is not None else Uncertainty()
    changes = {k: v for k, v in (("samples", samples), ("seed", seed)) if v is not None}
    if changes:
        uncertainty = dataclasses.replace(uncertainty, **changes)
    formation, settings = design.formation, design.simulation
    distributions = uncertainty.distributions(design)
    period = distributions[-1]
    q_scale = abs(formation.reference_charge_product)
    q_eq = reference_equilibrium(formation, settings.reference_charge).charge_product / q_scale
    t_end = settings.orbits * formation.orbit_period
    h_max = 2.0 * math.pi / STEPS_PER_ORBIT
    sampled = period.high > 0.0
    if sampled:     # the longest run; each sample's own follows from its period (Study.spec_for)
        n_steps = math.ceil(t_end / period.low) + 1
        substeps = max(1, math.ceil(period.high * formation.orbit_rate / h_max))
        step = None
    else:
        grid = time_grid(formation, settings)
        n_steps = grid.size
        step = float(grid[1] - grid[0])
        substeps = max(1, math.ceil(step * formation.orbit_rate / h_max))
    spec = RunSpec(formation=formation, gain=tuple(float(k) for k in design.law.gain_nd), q_eq=float(q_eq),
                   sampled=sampled, substeps=substeps, n_steps=n_steps)
    return Study(design=design, uncertainty=uncertainty, distributions=distributions, spec=spec, step_s=step,
                 t_end_s=t_end, q_scale=q_scale)


def draw(st, index):
    """Sample ``index``'s slot values (one per `SLOTS`) and measurement noise (steps x 4, or None).

    One standard variate per slot in the order of `SLOTS` (normal or uniform as its distribution
    needs), drawn whether the slot is uncertain or not, then the noise, row by row: so the values
    depend on (seed, index) only.
    """
    rng = sample_rng(st.seed, index)
    values = np.array([d.value(rng.standard_normal() if d.kind == "normal" else rng.random())
                       for d in st.distributions], dtype=float)
    noise = None
    if st.uncertainty.has_noise:
        steps = st.spec_for(values).n_steps
        noise = rng.standard_normal((steps, len(NOISE))) * np.asarray(st.uncertainty.noise)
    return values, noise


def _inputs(st, values, noise):
    """(xa0, canonical noise) of one sample; None for xa0 when the draw is not physical."""
    design, f = st.design, st.design.formation
    m1, m2, gain, bias = values[0], values[1], values[2], values[3]
    if not (m1 > 0 and m2 > 0):
        return None, None
    big_m = m1 + m2
    lam, e, period = values[10], values[11], values[12]
    initial = InitialState(*values[4:10])
    equilibrium = reference_equilibrium(f, design.simulation.reference_charge)
    if e != 0.0:
        # periapsis of the orbit with the nominal semi-major axis: radius a(1 - e), rate sqrt((1 + e)/(1 - e)^3) n
        equilibrium = NadirEquilibrium(equilibrium.charge_product,
                                       equilibrium.formation_rate * math.sqrt((1.0 + e) / (1.0 - e) ** 3),
                                       equilibrium.orbit_radius * (1.0 - e), "periapsis")
    x0 = initial_state(f, initial, equilibrium)
    h = (period if st.sampled else st.step_s) * f.orbit_rate
    params = (m1 / big_m, m2 / big_m, f.reduced_mass / (m1 * m2 / big_m), f.separation / lam, gain,
              bias / st.q_scale, h)
    xa0 = np.concatenate([x0, params])
    canonical = np.zeros((st.spec_for(values).n_steps, 4))
    if noise is not None:
        # z = (psi, psi', x, x') from the noise on (L, psi, L_dot, psi_dot)
        w, length = f.orbit_rate, f.separation
        canonical = np.column_stack([noise[:, 1], noise[:, 3] / w, noise[:, 0] / length, noise[:, 2] / (length * w)])
    return xa0, canonical.ravel()


def _settling(t, y, band):
    """First time after which |y| stays within ``band`` (0 if always), None if the last sample is outside."""
    outside = np.flatnonzero(np.abs(y) > band)
    if outside.size == 0:
        return 0.0
    if outside[-1] == y.size - 1:
        return None
    return float(t[outside[-1] + 1])


def _judge(st, y):
    """The outcome of one sample from its run output rows (see `OUTCOMES`)."""
    f = st.design.formation
    period = f.orbit_period
    l, psi, q = y["l"], y["psi"], y["q"]
    t = y["t"]
    finite = np.isfinite(l) & np.isfinite(psi) & np.isfinite(y["theta"]) & np.isfinite(q)
    end = t.size if finite.all() else int(np.argmin(finite))
    collided = np.flatnonzero(l[:end] < COLLISION_FRACTION)
    status = "ok"
    if collided.size:
        end, status = int(collided[0]) + 1, "collided"
    elif end < t.size:
        status = "non-finite"
    length = f.separation
    dL = (l[:end] - 1.0) * length
    t_orbits = t[:end] / period
    settle_dl = settle_psi = None
    if status == "ok":
        settle_dl = _settling(t_orbits, dL, st.settling_band_dL)
        settle_psi = _settling(t_orbits, psi[:end], st.uncertainty.settling_band_psi)
    settle = None if settle_dl is None or settle_psi is None else max(settle_dl, settle_psi)
    peak_q = math.sqrt(float(np.max(np.abs(q[:end]))) * st.q_scale) * 1e6 if end else math.inf
    last = t_orbits >= t_orbits[-1] - 1.0 if end else np.zeros(0, bool)
    final = float(np.max(np.abs(dL[last]))) if end else math.inf
    if status == "ok":
        limit = st.settling_limit
        bound = st.design.max_abs_charge
        if settle is None:
            status = "not settled"
        elif limit is not None and settle > limit:
            status = "settles late"
        elif bound is not None and peak_q > bound * 1e6:
            status = "charge bound"
    return {"success": status == "ok", "status": status,
            "settling_orbits": math.inf if settle is None else settle,
            "settling_orbits_dL": math.inf if settle_dl is None else settle_dl,
            "settling_orbits_psi": math.inf if settle_psi is None else settle_psi,
            "peak_abs_q_uC": peak_q, "final_orbit_max_abs_dL_m": final,
            "min_separation_m": float(np.min(l[:end])) * length if end else 0.0}


def _times(st, values):
    """Output times [s] of a sample and how many of its run's steps they use."""
    if st.sampled:
        period = values[12]
        count = math.ceil(st.t_end_s / period) + 1
        return np.arange(count) * period
    return np.arange(st.spec.n_steps) * st.step_s


_INVALID = {"success": False, "status": "invalid draw", "settling_orbits": math.inf, "settling_orbits_dL": math.inf,
            "settling_orbits_psi": math.inf, "peak_abs_q_uC": math.inf, "final_orbit_max_abs_dL_m": math.inf,
            "min_separation_m": 0.0}


def _runs(st, specs, inputs, threads):
    """Run output rows of each sample: one batch call per distinct `RunSpec` among ``specs``."""
    rows = [None] * len(specs)
    compiled = st.samples >= COMPILE_FROM
    for spec in dict.fromkeys(s for s in specs if s is not None):
        members = [j for j, s in enumerate(specs) if s == spec]
        xa = np.array([inputs[j][0] for j in members]).T
        noise = np.array([inputs[j][1] for j in members]).T
        y = batch(run_function(spec, compiled), {"xa0": xa, "noise": noise}, threads, capture=False)["y"]
        runs = outputs(y, spec.n_steps)
        for col, j in enumerate(members):
            rows[j] = {name: (v[:, col] if v.ndim > 1 else v) for name, v in runs.items()}
    return rows


def run_chunk(st, indices, threads=2):
    """Draw, run and judge the samples ``indices`` of study ``st``, batched by run Function.

    Returns a dict: ``index`` (array), ``values`` (n x len(SLOTS)) and one array per `OUTCOMES`
    entry. The numbers of each sample do not depend on the other indices.
    """
    indices = np.asarray(indices, dtype=np.int64)
    values, inputs, specs = [], [], []
    for i in indices:
        v, n = draw(st, i)
        x0, nz = _inputs(st, v, n)
        values.append(v)
        inputs.append((x0, nz))
        specs.append(None if x0 is None else st.spec_for(v))
    out = {"index": indices, "values": np.array(values, dtype=float).reshape(-1, len(SLOTS))}
    judged = []
    for v, run in zip(out["values"], _runs(st, specs, inputs, threads)):
        if run is None:
            judged.append(_INVALID)
            continue
        t = _times(st, v)
        judged.append(_judge(st, {**{name: r[:t.size] for name, r in run.items()}, "t": t}))
    for name in OUTCOMES:
        out[name] = np.array([j[name] for j in judged], dtype=object if name == "status" else None)
    return out


def chunks(count, size=CHUNK_SIZE):
    """The index ranges [start, stop) of ``count`` samples in chunks of ``size``."""
    return [(start, min(start + size, count)) for start in range(0, count, size)]


@dataclass(frozen=True)
class SampleRun:
    """One sample alone: its parameters, its outcome and its `TimeHistory` (`sample_run`)."""

    index: int
    values: dict
    outcome: dict
    history: TimeHistory

    def __repr__(self) -> str:
        return brief(self, f"sample {self.index}: {self.outcome.get('status')}",
                     f"settling {self.outcome.get('settling_orbits', float('nan')):.3g} orbits",
                     f"final-orbit max |δL| {self.outcome.get('final_orbit_max_abs_dL_m', float('nan')):.3g} m")


def sample_run(st, index):
    """Rerun sample ``index`` of study ``st`` alone; its outcome equals the study's, bit for bit."""
    if not 0 <= index < st.samples:
        raise ParameterError("index", f"must be a sample index from 0 to {st.samples - 1}, got {index!r}")
    chunk = run_chunk(st, [index], threads=1)
    values, noise = draw(st, index)
    x0, nz = _inputs(st, values, noise)
    if x0 is None:
        raise ParameterError("index", f"sample {index} drew a non-physical mass; it has no history")
    rows = _runs(st, [st.spec_for(values)], [(x0, nz)], 1)[0]
    t = _times(st, values)
    f = st.design.formation
    product = rows["q"][:t.size] * st.q_scale
    q1, q2 = equal_magnitude_charges(product)
    signals = {"dL": (rows["l"][:t.size] - 1.0) * f.separation, "psi": rows["psi"][:t.size],
               "theta": rows["theta"][:t.size], "q1": q1 * 1e6, "q2": q2 * 1e6, "Q": product * 1e12}
    history = TimeHistory(t, signals, {name: SIGNALS[name][0] for name in signals}, state_names=("dL", "psi", "theta"),
                          input_names=("q1", "q2", "Q"), labels={name: SIGNALS[name][1] for name in signals},
                          period=f.orbit_period, hold=st.sampled, title=f"sample {index}")
    return SampleRun(index=index, values=dict(zip((n for n, _ in SLOTS), values.tolist())),
                     outcome={name: (chunk[name][0].item() if hasattr(chunk[name][0], "item") else chunk[name][0])
                              for name in OUTCOMES}, history=history)


def _merge(parts):
    parts = sorted(parts, key=lambda p: int(p["index"][0]) if len(p["index"]) else -1)
    return {key: np.concatenate([p[key] for p in parts]) for key in parts[0]}


@dataclass(frozen=True)
class MonteCarloResult:
    """The samples of a study and what they say (`monte_carlo`).

    Attributes
    ----------
    study : Study
    data : dict
        ``index``, ``values`` (samples x slots) and one array per `OUTCOMES` entry, in index order.
    """

    study: Study
    data: dict

    @property
    def samples(self):
        return int(self.data["index"].size)

    def __repr__(self) -> str:
        lo, hi = self.success_rate_ci95
        return brief(self, f"{self.successes} of {self.samples} samples succeed, success rate {self.success_rate:.4g} "
                           f"(Wilson 95 % [{lo:.4g}, {hi:.4g}])", title=getattr(self.study.design, "name", None))

    @property
    def successes(self):
        return int(np.count_nonzero(self.data["success"].astype(bool)))

    @property
    def success_rate(self):
        return self.successes / self.samples

    @property
    def success_rate_ci95(self):
        """Wilson 95 % interval of the success rate."""
        return wilson_interval(self.successes, self.samples)

    def column(self, name):
        """The values of slot ``name`` over the samples."""
        return self.data["values"][:, [n for n, _ in SLOTS].index(name)]

    @cached_property
    def quantiles(self):
        return {"levels": list(QUANTILE_LEVELS),
                **{name: quantiles(self.data[name].astype(float), QUANTILE_LEVELS)
                   for name in ("settling_orbits", "peak_abs_q_uC", "final_orbit_max_abs_dL_m")}}

    def failures_by_status(self):
        status, counts = np.unique(self.data["status"].astype(str), return_counts=True)
        return {s: int(c) for s, c in zip(status, counts) if s != "ok"}

    def worst(self, count=5):
        """The ``count`` worst samples: failures first (largest final-orbit |dL|), then the slowest to settle."""
        failed = ~self.data["success"].astype(bool)
        final = self.data["final_orbit_max_abs_dL_m"].astype(float)
        settle = self.data["settling_orbits"].astype(float)
        order = sorted(range(self.samples), key=lambda j: (not failed[j], -np.nan_to_num(final[j], nan=np.inf)
                                                           if failed[j] else -settle[j], self.data["index"][j]))
        rows = []
        for j in order[:count]:
            row = {"index": int(self.data["index"][j])}
            row.update({name: self.data[name][j] for name in OUTCOMES})
            row["parameters"] = {name: float(self.column(name)[j]) for name in self.study.varied}
            rows.append(row)
        return rows

    def effective_gain(self):
        """k mu_r0/mu_r of each sample: the factor between the charge the law commands for the nominal masses
        and the one the true masses need, times the actuator gain (the loop's gain on the whole Q)."""
        f = self.study.design.formation
        m1, m2 = self.column("m1_kg"), self.column("m2_kg")
        return self.column("actuator_gain") * f.reduced_mass * (m1 + m2) / (m1 * m2)

    @cached_property
    def sensitivity(self):
        """Spearman rank correlations with each uncertain parameter, the two most influential ones, and the
        correlations with the derived effective gain (`effective_gain`) and its distance from 1."""
        columns = {name: self.column(name) for name in self.study.varied}
        failure = (~self.data["success"].astype(bool)).astype(float)
        out = {"measure": "Spearman rank correlation (scipy.stats.spearmanr)",
               "failure": rank_correlations(columns, failure),
               "settling_orbits": rank_correlations(columns, self.data["settling_orbits"].astype(float)),
               "final_orbit_max_abs_dL_m": rank_correlations(columns,
                                                             self.data["final_orbit_max_abs_dL_m"].astype(float))}
        basis = "failure" if 0 < self.successes < self.samples else "final_orbit_max_abs_dL_m"
        ranked = sorted((name for name, rho in out[basis].items() if rho is not None),
                        key=lambda name: -abs(out[basis][name]))
        out["ranked_by"] = basis
        out["most_influential"] = ranked[:2]
        if {"m1_kg", "m2_kg", "actuator_gain"} & set(self.study.varied):
            gain = self.effective_gain()
            outcome = failure if basis == "failure" else self.data[basis].astype(float)
            out["derived"] = {"effective_gain": rank_correlations({"k": gain}, outcome)["k"],
                              "effective_gain_error": rank_correlations({"k": np.abs(gain - 1.0)}, outcome)["k"],
                              "definition": "effective_gain = k mu_r0/mu_r (actuator gain times nominal over "
                                            "true reduced mass); effective_gain_error = |effective_gain - 1|"}
        return out

    def rows(self):
        """One dict per sample: index, its uncertain parameters and its outcome (for ``samples.csv``)."""
        out = []
        for j in range(self.samples):
            row = {"index": int(self.data["index"][j])}
            row.update({name: float(self.column(name)[j]) for name in self.study.varied})
            row.update({name: self.data[name][j] for name in OUTCOMES})
            out.append(row)
        return out

    def csv_text(self):
        """``samples.csv``: index, the uncertain parameters (SI units in the names), the outcome."""
        names = ("index",) + self.study.varied + OUTCOMES
        rows = [{k: (None if isinstance(v, float) and not math.isfinite(v) else
                     bool(v) if isinstance(v, (bool, np.bool_)) else v) for k, v in r.items()} for r in self.rows()]
        return table_csv(rows, [(n, n, "") for n in names])

    def to_dict(self):
        st = self.study
        lo, hi = self.success_rate_ci95
        return {
            "samples": self.samples, "seed": st.seed,
            "control": "sampled" if st.sampled else "continuous",
            "integration": (f"CasADi fixed-step RK4 (casadi.simpleRK), steps of at most 2 pi/{STEPS_PER_ORBIT} "
                            f"in Omega t, up to {st.spec.substeps} per "
                            + ("control period" if st.sampled else "output interval")),
            "distributions": {name: d.to_dict() for (name, _), d in zip(SLOTS, st.distributions) if not d.fixed},
            "measurement_noise_std": dict(zip(NOISE, st.uncertainty.noise)),
            "success_criteria": {"settling_band_dL_m": st.settling_band_dL,
                                 "settling_band_psi_rad": st.uncertainty.settling_band_psi,
                                 "max_settling_orbits": st.settling_limit,
                                 "max_abs_q_uC": None if st.design.max_abs_charge is None
                                 else st.design.max_abs_charge * 1e6,
                                 "collision_fraction": COLLISION_FRACTION},
            "successes": self.successes, "success_rate": self.success_rate,
            "success_rate_ci95": [lo, hi], "ci_method": "Wilson score",
            "failures": self.failures_by_status(),
            "quantiles": self.quantiles,
            "worst": self.worst(),
            "sensitivity": self.sensitivity,
        }


def monte_carlo(design, samples=None, seed=None, scheduler=None, chunk_size=CHUNK_SIZE, progress=None, threads=2):
    """Run the Monte Carlo study of a design, in process or on a Dask cluster.

    Parameters
    ----------
    design : TetherDesign
    samples, seed : int, optional
        Override ``[uncertainty] samples`` and ``seed``.
    scheduler : str, optional
        Address of a ``dask.distributed`` scheduler (`lincoulomb.robust.distributed`); None runs in
        this process through the batch runner.
    chunk_size : int
        Samples per batch call (per task on a cluster). The results do not depend on it.
    progress : callable, optional
        Called as ``progress(done, total)`` after each chunk.
    threads : int
        Threads of each in-process batch call.

    Returns
    -------
    MonteCarloResult
    """
    st = study(design, samples, seed)
    ranges = chunks(st.samples, chunk_size)
    if scheduler is not None:
        parts = run_distributed(scheduler, run_chunk, st, ranges, progress)
    else:
        parts = []
        for k, (start, stop) in enumerate(ranges):
            parts.append(run_chunk(st, range(start, stop), threads))
            if progress is not None:
                progress(k + 1, len(ranges))
    return MonteCarloResult(st, _merge(parts))
