"""A user's script: every name of `lincoulomb.__all__`, type-checked with ``mypy --strict`` by tests/test_typing.py."""

import lincoulomb as lc

f = lc.TwoCraftFormation(m1=150, m2=150, separation=25, orbit_rate=7.2915e-5)
product: float = f.reference_charge_product
q1, q2 = f.reference_charges
same: float = lc.reference_charge_product(150, 150, 25, 7.2915e-5)
charges = lc.equal_magnitude_charges(product)
law = lc.PDLaw.from_n_alpha(12, 2.28)
other = lc.PDLaw(12.0, 4.0)
design = lc.TetherDesign("paper", f, law, lc.InitialState(dL=0.5, psi=0.1, theta=0.1), lc.SimulationSettings(orbits=1.0),
                         lc.Requirements(min_decay_rate_nd=0.5))
plant = lc.dimensional_model(f)
canonical = lc.canonical_model()
scaled = lc.nondimensionalize(plant, f)
loop = lc.closed_loop(law)
routh = lc.routh_array(lc.pd_characteristic_polynomial(law.c1, law.c2))
verdict: str | None = routh.verdict
figures = lc.stability_figures(design)
slowest: float = figures.min_decay_rate_nd
history = lc.linear_response(design)
last: float = float(history.dL[-1])
check = lc.check_design(design)
evaluation: lc.Evaluation = lc.evaluate(design)
passed: bool = evaluation.passed
names = [r.name for r in evaluation.requirements]
loaded = lc.load_tether_design("designs/natarajan2006.toml")
anything = lc.load_design("designs/hogan2010-circular.toml")
read = lc.read_design("designs/natarajan2006.toml")
kinds = [kind.name for kind in lc.KINDS]
version: str = lc.__version__
errors: tuple[type[Exception], ...] = (lc.LincoulombError, lc.ParameterError, lc.DesignFileError, lc.SimulationError)
reveal_type(f)
reveal_type(design)
reveal_type(evaluation)
reveal_type(history)
reveal_type(loaded)
