"""``lincoulomb simulate DESIGN.toml``: linear and nonlinear responses, CSV, metrics and a Fig. 5 plot."""

import math
from pathlib import Path

from .common import add_output_options, add_quiet, output_directory, progress_bar
from ..core.errors import ParameterError
from ..core.figures import png_bytes
from ..core.fmt import num, symbols
from ..core.output import dumps
from ..core.text import one_line

NAME = "simulate"

#: Every file simulate may write.
FILES = ("linear.csv", "nonlinear.csv", "metrics.json", "response.png", "saturation.png")


def add_parser(sub):
    p = sub.add_parser(NAME, help="simulate a two-craft design (linear and nonlinear) and compare",
                       description="Integrate the linear model and the nonlinear inertial model (CasADi) "
                                   "of a two-craft design from its initial state; write DIR/linear.csv, "
                                   "DIR/nonlinear.csv, DIR/metrics.json and DIR/response.png; with a charge "
                                   "bound also the saturation study (DIR/saturation.png, metrics.json "
                                   "'saturation'). Exit 1 if a simulation fails, 2 on bad input.")
    p.add_argument("design", help="design file (TOML)")
    p.add_argument("--model", choices=("linear", "nonlinear", "both"), default="both")
    p.add_argument("--orbits", type=float, help="simulated time in orbits (default: the design's)")
    add_output_options(p, "default: out/<design name>")
    p.add_argument("--json", action="store_true", help="print metrics.json to stdout")
    add_quiet(p)
    p.set_defaults(run=run)


def run(args):
    from ..design import read_design

    loaded = read_design(args.design, "tether")
    design = loaded.design
    if args.orbits is not None and not (math.isfinite(args.orbits) and 0 < args.orbits <= 1000):
        raise ParameterError("--orbits", f"must be positive, finite and at most 1000, got {args.orbits!r}")
    with output_directory(args, NAME, [loaded.file], Path("out") / design.name, names=FILES) as out:
        from ..tether.plots import response_figure, saturation_figure
        from ..tether.saturation import STUDY_STEPS, saturation_study
        from ..tether.validation import MODELS, validate

        models = MODELS if args.model == "both" else (args.model,)
        bounded = design.max_abs_charge is not None and "nonlinear" in models
        bar = progress_bar(args, 2 + (STUDY_STEPS if bounded else 0), NAME)
        bar("linear and nonlinear models" if len(models) == 2 else f"{models[0]} model")
        result = validate(design, models, args.orbits)
        responses = {name: getattr(result, name) for name in models}
        files = {f"{name}.csv": r.csv_text().encode() for name, r in responses.items()}
        if bounded:
            study = saturation_study(design, args.orbits, progress=bar)
            result.metrics["saturation"] = study.to_dict()
        bar("figures")
        files["response.png"] = png_bytes(response_figure(responses, f"{design.name}: linear (—) and nonlinear (--)"))
        if bounded:
            files["saturation.png"] = png_bytes(saturation_figure(
                study, f"{design.name}: |q| ≤ {design.max_abs_charge * 1e6:.4g} μC"))
        files["metrics.json"] = (dumps(result.metrics) + "\n").encode()
        out.publish(files)
        bar.close()
    if args.json:
        print(dumps(result.metrics))
    else:
        sym = symbols()
        m = result.metrics
        print(f"design {design.name}: wrote {', '.join(sorted(files))} to {one_line(out.path)}")
        for name in models:
            mm = m[name]
            print(f"  {name:<9} settling {sym['dL']} {num(mm['settling_orbits_dL'], '.3f', none='not settled')} "
                  f"{sym['psi']} {num(mm['settling_orbits_psi'], '.3f', none='not settled')} orbits; "
                  f"final-orbit ptp {sym['dL']} {mm['final_orbit_ptp_dL_m']:.3g} m; max |q| "
                  f"{mm['max_abs_q_C'] * 1e6:.4g} {sym['uC']}")
        if "saturation" in m:
            sat = m["saturation"]

            def limit(key, unit):
                return num(sat[key], ".4g", unit, none="none (not even from zero)")

            print(f"  with |q| {sym['le']} {sat['max_abs_uC']:.4g} {sym['uC']}: the design's manoeuvre "
                  f"{'converges' if sat['design_converges'] else 'does NOT converge'}; converging region "
                  f"{sym['dL']}(0) from {limit('smallest_converging_dL_m', ' m')} to "
                  f"{limit('largest_converging_dL_m', ' m')}, |{sym['psi']}(0)| up to "
                  f"{limit('largest_converging_psi_rad', ' rad')} (static capture limit "
                  f"{sat['capture_dL_m']:.4g} m)")
        if "max_abs_diff_dL_m" in m:
            predicted = m["libration_residual"]["predicted_ptp_dL_m"]
            print(f"  max |{sym['dL']} linear - {sym['dL']} nonlinear| = {m['max_abs_diff_dL_m']:.3g} m"
                  + ("; the closed loop is unstable" if predicted is None
                     else f"; predicted libration residual ptp {predicted:.3g} m"))
    return 0
