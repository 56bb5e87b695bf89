"""A study of your own formation: unequal craft at GEO in a plasma, with bounded charges.

    python examples/my_formation_study.py [--out study]

Builds the design in Python (no design file), evaluates it (the verdict of
`lincoulomb check`), flies it linear and nonlinear, finds how far the initial
error may go with |q| <= 2 uC, and saves the figures; every number comes from
lincoulomb's analyses.
"""

import argparse
from pathlib import Path

import lincoulomb as lc
from lincoulomb.tether.plots import response_figure, saturation_figure


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="study", help="folder for the figures (created)")
    args = parser.parse_args()
    formation = lc.TwoCraftFormation.from_orbit_radius(m1=200.0, m2=80.0, separation=30.0, orbit_radius=42164e3,
                                                       debye_length=800.0)
    design = lc.TetherDesign(name="my-formation", formation=formation, law=lc.PDLaw.from_n_alpha(12.0, 4 / 3**0.5),
                             initial=lc.InitialState(dL=0.4, psi=0.05, theta=0.02),
                             requirements=lc.Requirements(min_decay_rate_nd=0.5, max_settling_orbits=2.0),
                             max_abs_charge=2.0e-6)
    evaluation = lc.evaluate(design)            # every verdict, as `lincoulomb check` gives it
    analysis = evaluation.analysis.tether       # the analyses, each computed once
    check = analysis.check
    q1, q2 = formation.reference_charges
    print(f"reference charges {q1 * 1e6:.4f} / {q2 * 1e6:.4f} uC; Routh-Hurwitz {check.routh.verdict}; "
          f"slowest decay {check.figures.min_decay_rate_nd:.3f} Omega; requirements "
          f"{'pass' if evaluation.passed else 'FAIL'}")
    nl = analysis.nonlinear
    if nl is None:
        raise SystemExit(f"the nonlinear simulation failed: {analysis.nonlinear_error}")
    print(f"nonlinear: last-orbit dL {nl.dL[-200:].min():.4f} to {nl.dL[-200:].max():.4f} {nl.units['dL']} "
          f"(the Debye shielding and the theta libration keep it off zero)")
    sat = analysis.saturation
    assert sat is not None                      # the design bounds its charges
    print(f"with |q| <= 2 uC the loop converges from dL(0) in [{sat.smallest_dL_m:.3f}, {sat.largest_dL_m:.3f}] m")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "response.png").write_bytes(response_figure({"linear": analysis.linear, "nonlinear": nl},
                                                       design.name).png())
    (out / "saturation.png").write_bytes(saturation_figure(sat, design.name).png())
    print(f"figures in {out}/")


if __name__ == "__main__":
    main()
