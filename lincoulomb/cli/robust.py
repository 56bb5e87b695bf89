"""``lincoulomb robust DESIGN.toml``: parametric, sampled-control and Monte Carlo robustness of a tether design."""

from .common import add_output_options, output_directory
from ..core.errors import ParameterError
from ..core.figures import png_bytes
from ..core.fmt import in_symbols, num, vector, verdict, symbols
from ..core.output import dumps
from ..core.text import one_line
from ..core.progress import Progress
from ..robust.analysis import RobustAnalysis

NAME = "robust"

#: Every file robust may write.
FILES = ("robust.json", "samples.csv", "spectral_radius.png", "plasma_offset.png", "mc_histograms.png",
         "mc_failures.png")


def add_parser(sub):
    p = sub.add_parser(NAME, help="robustness of a two-craft design: plasma, actuator, sampling, Monte Carlo",
                       description="Routh-Hurwitz in the Debye ratio and the actuator gain, the offset of the law "
                                   "in a plasma, the longest stable control period (with and without one sample "
                                   "of delay) and the Monte Carlo of the [uncertainty] section on the nonlinear "
                                   "model, judged against [requirements]. --out DIR writes robust.json, "
                                   "samples.csv and the figures. Exit 0 if every requirement holds, 1 if one "
                                   "fails, 2 on bad input.")
    p.add_argument("design", help="design file (TOML)")
    p.add_argument("--samples", type=int, metavar="N", help="Monte Carlo samples (default: [uncertainty] samples)")
    p.add_argument("--seed", type=int, metavar="S", help="root seed (default: [uncertainty] seed)")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="run the Monte Carlo on this dask.distributed scheduler (tcp://host:8786)")
    p.add_argument("--json", action="store_true", help="print robust.json to stdout instead of a summary")
    add_output_options(p, "default: no files")
    p.set_defaults(run=run)


class _Bar:
    """Progress of the Monte Carlo chunks on stderr (a terminal only)."""

    def __init__(self):
        self.bar = None

    def __call__(self, done, total):
        if self.bar is None:
            self.bar = Progress(total)
        self.bar.step(f"Monte Carlo chunk {done}/{total}")

    def close(self):
        if self.bar is not None:
            self.bar.close()


def _with_unit(value, unit, sym):
    """A requirement's value or limit with its unit (a number only: not a verdict word or an absent value)."""
    text = num(value, none=sym["none"])
    number = isinstance(value, (int, float)) and not isinstance(value, bool)
    return f"{text} {in_symbols(unit, sym)}" if unit and number else text


def _text(analysis, d, sym):
    design = analysis.design
    p = d["parametric"]
    shielding = ("e^(-r), the paper's (Natarajan & Schaub Eq. 2)" if design.formation.debye_model == "paper" else
                 "(1 + r) e^(-r), the force of a shielded charge")
    lines = [f"design {design.name}: {design.law.describe(sym)}",
             f"  Debye shielding (formation.debye_model = {design.formation.debye_model!r}): f = {shielding}, "
             "r = L/lambda".replace("lambda", sym["lambda"]),
             "  Routh-Hurwitz in " + ", ".join(p["symbols"]) + ": " + "; ".join(p["reduced_conditions"])]
    if d["plasma_offset"] is not None:
        lam, why = analysis.min_debye_length()
        k = p["actuator_gain_interval"]
        o = d["plasma_offset"]
        lines.append(f"  stable down to a Debye length of {lam:.4g} m ({why})")
        lines.append("  actuator gain k: stable for k in "
                     + ("none" if k is None else f"({num(k[0])}, {num(k[1], none='inf')})")
                     + f" with the error on the feedback part only (Q_eq + k {sym['dQ']}); on the whole command "
                     f"(k Q, as the Monte Carlo draws it) for k > {o['min_command_gain']:.4g}"
                     + ("" if o["offset_at_min_command_gain_m"] is None else
                        f" (below it no equilibrium: a fold at {sym['dL']} = {o['offset_at_min_command_gain_m']:.4g} m)"))
        law = "vacuum" if o["law_debye_length_m"] is None else f"{o['law_debye_length_m']:g} m"
        lines.append(f"  offset of the law (equilibrium charge for {law}): " + ", ".join(
            f"{r['debye_length_m']:.4g} m -> {num(r['offset_m'], '.3g', none='none held')}"
            + (" m" if r["offset_m"] is not None else "") for r in o["offsets"]))
    s = d["sampling"]
    if s is not None:
        lines.append(f"  longest stable control period {s['max_stable_control_period_s']:.5g} s "
                     f"({s['max_stable_control_period_orbits']:.4f} orbit), with one sample of delay "
                     f"{s['max_stable_control_period_delayed_s']:.5g} s "
                     f"({s['max_stable_control_period_delayed_orbits']:.4f} orbit)")
        for c in s["nonlinear_checks"]:
            lines.append(f"    nonlinear, delay {c['delay_samples']}, {c['period_factor']:g} T*: {c['outcome']} "
                         f"(growth per orbit {num(c['measured_growth_per_orbit'], '.3g')}, predicted "
                         f"{c['predicted_growth_per_orbit']:.3g})")
    mc = d["montecarlo"]
    if mc is not None:
        lo, hi = mc["success_rate_ci95"]
        q = mc["quantiles"]
        failures = ", ".join(f"{k} {v}" for k, v in mc["failures"].items()) or "none"
        lines.append(f"  Monte Carlo, {mc['samples']} samples (seed {mc['seed']}, {mc['control']} control): success "
                     f"{mc['success_rate']:.4g}, 95 % interval [{lo:.4g}, {hi:.4g}]; failures: {failures}")
        lines.append(f"    quantiles {'/'.join(f'{v * 100:g}' for v in q['levels'])} %: settling "
                     f"{vector(q['settling_orbits'], '.3g', '/', none=sym['none'])} orbits, peak |q| "
                     f"{vector(q['peak_abs_q_uC'], '.4g', '/', none=sym['none'])} {sym['uC']}, final-orbit max "
                     f"|{sym['dL']}| {vector(q['final_orbit_max_abs_dL_m'], '.3g', '/', none=sym['none'])} m")
        sens = mc["sensitivity"]
        ranked = sens[sens["ranked_by"]]
        lines.append(f"    most influential ({sens['ranked_by']}, Spearman): "
                     + (", ".join(f"{n} {ranked[n]:+.3f}" for n in sens["most_influential"]) or "none")
                     + ("" if "derived" not in sens else
                        f"; derived: effective gain k {sym['mu']}_r0/{sym['mu']}_r {num(sens['derived']['effective_gain'], '+.3f')}, "
                        f"its distance from 1 {num(sens['derived']['effective_gain_error'], '+.3f')}"))
        for w in mc["worst"][:3]:
            params = ", ".join(f"{k}={v:.4g}" for k, v in w["parameters"].items())
            lines.append(f"    sample {w['index']}: {w['status']}, final-orbit max |{sym['dL']}| "
                         f"{num(w['final_orbit_max_abs_dL_m'], '.3g')} m ({params})")
    lines.append("  requirement                value          limit          result")
    for r in analysis.requirements:
        lines.append(f"    {r.name:<24} {_with_unit(r.value, r.unit, sym):<14} {_with_unit(r.limit, r.unit, sym):<14} "
                     f"{verdict(r.passed)}")
    lines.append("PASSED" if analysis.passed else "FAILED: " + "; ".join(
        f"{r.name} ({r.detail or num(r.value)})" for r in analysis.failures))
    return "\n".join(lines)


def run(args):
    from ..design import read_design

    loaded = read_design(args.design, "tether")
    design = loaded.design
    if args.samples is not None and not 1 <= args.samples <= 10**7:
        raise ParameterError("--samples", f"must be from 1 to 10^7, got {args.samples}")
    if args.seed is not None and not 0 <= args.seed < 2**64:
        raise ParameterError("--seed", f"must be from 0 to 2^64 - 1, got {args.seed}")
    if args.scheduler is not None and not args.scheduler.strip():
        raise ParameterError("--scheduler", "is empty; give a scheduler address such as tcp://host:8786")
    with output_directory(args, NAME, [loaded.file], names=FILES) as out:
        bar = _Bar()
        analysis = RobustAnalysis(design, args.samples, args.seed, args.scheduler, progress=bar)
        try:
            d = analysis.to_dict()
        finally:
            bar.close()
        if out is not None:
            out.publish(_files(analysis, d))
    if args.json:
        print(dumps(d))
    else:
        print(_text(analysis, d, symbols()))
        if out is not None:
            print(f"wrote robust.json{', samples.csv' if d['montecarlo'] else ''} and the figures to "
                  f"{one_line(out.path)}")
    return 0 if analysis.passed else 1


def _files(analysis, d):
    from ..robust.plots import failure_figure, histogram_figure, offset_figure, spectral_radius_figure

    name = analysis.design.name
    files = {"robust.json": (dumps(d) + "\n").encode()}
    if analysis.sampling is not None:
        files["spectral_radius.png"] = png_bytes(spectral_radius_figure(analysis.sampling, f"{name}: sampled control"))
    if analysis.offset is not None:
        files["plasma_offset.png"] = png_bytes(offset_figure(analysis.offset, f"{name}: law in a plasma"))
    mc = analysis.montecarlo
    if mc is not None:
        files["samples.csv"] = mc.csv_text().encode()
        files["mc_histograms.png"] = png_bytes(histogram_figure(mc, f"{name}: Monte Carlo"))
        files["mc_failures.png"] = png_bytes(failure_figure(mc))
    return files
