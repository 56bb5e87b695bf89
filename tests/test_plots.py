"""Every plot function in the manner of python-control's plots: results in, an optional ``ax``, a `Plot` out.

Without ``ax`` a plot makes its own constrained-layout figure; with the user's axes it draws into exactly
those (no figure title, the layout left alone); a wrong number of axes names ``ax``. And no plot module
computes: they import no numerical library but numpy and matplotlib (python-control for its plot functions
only), call no function of lincoulomb's analyses, and with the results computed, plotting them again
evaluates no model.
"""

import ast
import dataclasses
from pathlib import Path

import numpy as np
import pytest

import lincoulomb as lc
from lincoulomb.core.errors import ParameterError
from lincoulomb.core.history import TimeHistory
from lincoulomb.core.plot import Plot

from conftest import DESIGNS

PACKAGE = Path(lc.__file__).resolve().parent
PLOT_MODULES = sorted(PACKAGE.glob("*/plots.py")) + [PACKAGE / "actuator" / "basilisk_plots.py"]


def _short(design, orbits):
    return dataclasses.replace(design, simulation=dataclasses.replace(design.simulation, orbits=orbits))


@pytest.fixture(scope="module")
def results():
    """One result of every kind a plot takes, each kept short."""
    from lincoulomb.actuator.basilisk import BasiliskComparison, BasiliskRun
    from lincoulomb.actuator.closedloop import actuator_response
    from lincoulomb.actuator.lag import lag_sweep, pd_max_lag_nd
    from lincoulomb.barycenter.analysis import analyze_barycenter
    from lincoulomb.invariant.charges import design_charges
    from lincoulomb.invariant.closedloop import analyze_control
    from lincoulomb.invariant.simulate import verify_design
    from lincoulomb.robust.montecarlo import monte_carlo
    from lincoulomb.robust.offset import offset_study
    from lincoulomb.robust.sampled import SamplingResult
    from lincoulomb.tether.analysis import TetherAnalysis
    from lincoulomb.tether.region import stability_region
    from lincoulomb.tether.saturation import SaturationStudy
    from lincoulomb.trio.analysis import analyze_trio

    paper = TetherAnalysis(_short(lc.load_tether_design(DESIGNS / "natarajan2006.toml"), 1.0))
    out = {"paper": paper, "region": stability_region(paper, rows=[]),
           "responses": {"linear": paper.linear, "nonlinear": paper.nonlinear}}
    bounded = TetherAnalysis(_short(lc.load_tether_design(DESIGNS / "natarajan2006-saturated.toml"), 1.0))
    out["saturation"] = SaturationStudy(           # the histories with bounded charges; no capture search run
        max_abs_charge=bounded.design.max_abs_charge, linear=bounded.linear, nonlinear=bounded.nonlinear,
        nonlinear_error=None, converged=True,
        saturated_fraction_linear=0.0, saturated_fraction_nonlinear=0.0, capture_dL_m=1.0, largest_dL_m=None,
        largest_dL_bracket=None, smallest_dL_m=None, smallest_dL_bracket=None, largest_psi_rad=None,
        largest_psi_bracket=None)
    voltage = lc.load_tether_design(DESIGNS / "natarajan2006-voltage.toml")
    out["actuator"] = actuator_response(voltage, orbits=0.3)
    w, law = voltage.formation.orbit_rate, voltage.law
    tau = pd_max_lag_nd(law.c1, law.c2)
    out["lag"] = (lag_sweep(law, w, tau, 1.0 * w, count=41), tau / w, 1.0)
    t = np.linspace(0.0, 3000.0, 11)
    runs = tuple(BasiliskRun(step, TimeHistory(t, {"dL": 0.5 + 1e-4 * step + 0 * t}, {"dL": "m"}), 1e-4 * step,
                             1e4, 0.0) for step in (20.0, 10.0))
    out["basilisk"] = BasiliskComparison(design="paper", control_period_s=300.0, orbit_rate=w, orbits=0.05, t=t,
                                         dL=0.5 + 0 * t, runs=runs, order=1.0, extrapolated_diff_dL_m=None)
    robust = lc.load_tether_design(DESIGNS / "natarajan2006-robust.toml")
    periods = np.linspace(100.0, 4000.0, 30)
    out["sampling"] = SamplingResult(orbit_rate=w, max_period=2500.0, max_period_delayed=1500.0,
                                     expm_relative_difference=0.0, critical={}, checks=(), design_period=600.0,
                                     curve={"period_s": periods, "rho": periods / 2500.0,
                                            "rho_delayed": periods / 1500.0})
    out["offset"] = offset_study(robust)
    out["mc"] = monte_carlo(_short(robust, 1.0), samples=8, seed=1)
    held = lc.load_design(DESIGNS / "hogan2010-circular-held.toml")
    charges = design_charges(held.shape)
    out.update(shape=held.shape, charges=charges,
               verification=verify_design(held.shape, charges.products, periods=1.0, samples_per_period=60),
               control=analyze_control(dataclasses.replace(held, hold=dataclasses.replace(held.hold, periods=0.3)),
                                       charges, capture=False))
    trio = lc.load_design(DESIGNS / "trio-geo.toml")
    out["trio"] = analyze_trio(dataclasses.replace(trio, hold=dataclasses.replace(trio.hold, orbits=0.2)),
                               capture=False)
    out["barycenter"] = analyze_barycenter(lc.load_design(DESIGNS / "schaub-kim-table1.toml"))
    from lincoulomb.tractor.analysis import analyze_tractor

    tractor = lc.load_design(DESIGNS / "geo-tractor.toml")
    out["tractor"] = analyze_tractor(dataclasses.replace(tractor, simulation=dataclasses.replace(
        tractor.simulation, orbits=0.5)))
    return out


def _plots():
    from lincoulomb.actuator import basilisk_plots, plots as actuator
    from lincoulomb.barycenter import plots as barycenter
    from lincoulomb.invariant import plots as invariant
    from lincoulomb.robust import plots as robust
    from lincoulomb.tether import plots as tether
    from lincoulomb.trio import plots as trio
    from lincoulomb.tractor import plots as tractor

    def inv(f):
        return lambda r: (f, (r["shape"], r["verification"].window))

    # name -> (results -> (function, positional arguments), the user's axes (subplots grid), helper axes it adds)
    return {
        "tether.response_figure": (lambda r: (tether.response_figure, (r["responses"],)), 4, 0),
        "tether.rootlocus_figure": (lambda r: (tether.rootlocus_figure, (r["paper"].root_locus,)), (2, 2), 1),
        "tether.saturation_figure": (lambda r: (tether.saturation_figure, (r["saturation"],)), 3, 0),
        "tether.stability_region_figure": (lambda r: (tether.stability_region_figure, (r["region"],)), 1, 0),
        "tether.bode_nyquist_figure": (lambda r: (tether.bode_nyquist_figure, (r["paper"],)), 3, 0),
        "tether.pole_map_figure": (lambda r: (tether.pole_map_figure, (r["paper"],)), 1, 0),
        "tether.residual_figure": (lambda r: (tether.residual_figure, (r["paper"],)), 1, 0),
        "actuator.voltage_figure": (lambda r: (actuator.voltage_figure, (r["actuator"], 12.8e3, 1e-11)), 4, 0),
        "actuator.lag_figure": (lambda r: (actuator.lag_figure, r["lag"]), 1, 0),
        "actuator.basilisk_comparison_figure": (lambda r: (basilisk_plots.basilisk_comparison_figure,
                                                           (r["basilisk"],)), 3, 0),
        "robust.spectral_radius_figure": (lambda r: (robust.spectral_radius_figure, (r["sampling"],)), 1, 0),
        "robust.offset_figure": (lambda r: (robust.offset_figure, (r["offset"],)), 1, 0),
        "robust.histogram_figure": (lambda r: (robust.histogram_figure, (r["mc"],)), 2, 0),
        "robust.failure_figure": (lambda r: (robust.failure_figure, (r["mc"],)), 1, 0),
        "invariant.gamma_figure": (lambda r: (invariant.gamma_figure, (r["charges"], 20e-6)), 2, 0),
        "invariant.trajectory_figure": (inv(invariant.trajectory_figure), 1, 0),
        "invariant.separation_figure": (inv(invariant.separation_figure), 1, 0),
        "invariant.deviation_figure": (lambda r: (invariant.deviation_figure, (r["shape"], r["verification"])), 1, 0),
        "invariant.hold_error_figure": (lambda r: (invariant.hold_error_figure, (r["control"],)), 2, 0),
        "invariant.hold_charge_figure": (lambda r: (invariant.hold_charge_figure, (r["control"],)), 1, 0),
        "trio.hold_error_figure": (lambda r: (trio.hold_error_figure, (r["trio"],)), 5, 0),
        "trio.hold_charge_figure": (lambda r: (trio.hold_charge_figure, (r["trio"],)), 1, 0),
        "tractor.reorbit_figure": (lambda r: (tractor.reorbit_figure, (r["tractor"],)), 2, 0),
        "tractor.hover_region_figure": (lambda r: (tractor.hover_region_figure, (r["tractor"],)), 1, 0),
        "barycenter.fig1_deviations": (lambda r: (barycenter.fig1_deviations, (r["barycenter"].table,)), 1, 1),
        "barycenter.fig2_rate_against_position": (lambda r: (barycenter.fig2_rate_against_position,
                                                             (r["barycenter"].table,)), 1, 0),
        "barycenter.momentum_figure": (lambda r: (barycenter.momentum_figure, (r["barycenter"].scaling,)), 2, 0),
    }


PLOTS = _plots()


def _count(grid):
    return grid if isinstance(grid, int) else grid[0] * grid[1]


def _artists(axes):
    """What an axes holds: lines, collections (contours, fills), patches (bars), images, texts, insets."""
    return (len(axes.lines) + len(axes.collections) + len(axes.patches) + len(axes.images) + len(axes.texts)
            + len(axes.child_axes))


def _lines_belong(plot):
    """Every line the plot lists is on its panel, one of the panel's insets, or a helper axes of the figure."""
    panels = list(plot.axes.flat)
    helpers = [a for a in plot.figure.axes if a not in panels]
    assert set(plot.lines) and len(plot.lines) == len(panels)
    for axis, lines in zip(panels, plot.lines.values()):
        for line in lines:
            assert line.axes is axis or line.axes in axis.child_axes or line.axes in helpers


def test_every_plot_function_is_covered():
    """The table above lists every public plot function of every plot module."""
    names = set()
    for path in PLOT_MODULES:
        tree = ast.parse(path.read_text())
        exported = next(ast.literal_eval(n.value) for n in tree.body if isinstance(n, ast.Assign)
                        and any(getattr(t, "id", None) == "__all__" for t in n.targets))
        package = path.parent.name
        names |= {f"{package}.{n}" for n in exported if n != "FIGURES"}
    assert names == set(PLOTS)
    assert len(names) == 27


@pytest.mark.parametrize("name", PLOTS)
def test_without_ax_a_plot_makes_its_own_constrained_figure(results, name):
    from matplotlib.figure import Figure
    from matplotlib.layout_engine import ConstrainedLayoutEngine

    build, grid, helpers = PLOTS[name]
    function, args = build(results)
    plot = function(*args)
    assert isinstance(plot, Plot) and isinstance(plot.figure, Figure) and plot.figure.canvas.manager is None
    assert isinstance(plot.figure.get_layout_engine(), ConstrainedLayoutEngine)
    assert plot.axes.size == _count(grid)
    panels = list(plot.axes.flat)
    assert all(a.figure is plot.figure for a in panels)
    assert set(panels) <= set(plot.figure.axes) and len(plot.figure.axes) == len(panels) + helpers
    assert all(_artists(a) > 0 for a in panels), "a panel left empty"
    _lines_belong(plot)


@pytest.mark.parametrize("name", PLOTS)
def test_with_the_users_axes_a_plot_draws_into_exactly_those(results, name):
    from matplotlib.figure import Figure

    build, grid, helpers = PLOTS[name]
    function, args = build(results)
    fig = Figure(figsize=(9.0, 9.0), layout="none")   # whatever the rcParams say (Basilisk's turn autolayout on)
    axes = fig.subplots(*((grid, 1) if isinstance(grid, int) else grid))
    mine = list(np.ravel(axes))
    before = [_artists(a) for a in mine]
    layout = fig.get_layout_engine()
    plot = function(*args, ax=axes, title="a title that needs a figure of its own")
    assert plot.figure is fig and list(plot.axes.flat) == mine
    assert all(_artists(a) > n for a, n in zip(mine, before)), "a panel of the user's left empty"
    assert len(fig.axes) == len(mine) + helpers and all(a in fig.axes for a in mine)
    assert fig.get_suptitle() == "" and fig.get_layout_engine() is layout
    _lines_belong(plot)
    assert any(plot.lines.values()) or name == "robust.histogram_figure"        # histograms draw bars only
    fig.draw_without_rendering()


@pytest.mark.parametrize("name", PLOTS)
def test_a_wrong_number_of_axes_names_ax(results, name):
    from matplotlib.figure import Figure

    build, grid, _ = PLOTS[name]
    function, args = build(results)
    axes = Figure().subplots(_count(grid) + 1)
    with pytest.raises(ParameterError, match="ax") as raised:
        function(*args, ax=axes)
    assert raised.value.field == "ax" and f"{_count(grid)} axes" in raised.value.message
    assert sum(_artists(a) for a in axes) == 0                   # nothing drawn before the check


def test_a_plot_takes_the_axes_as_any_sequence_and_refuses_axes_of_two_figures(results):
    from matplotlib.figure import Figure

    from lincoulomb.invariant.plots import gamma_figure

    fig = Figure()
    first, second = fig.subplots(2)
    plot = gamma_figure(results["charges"], ax=[first, second])
    assert list(plot.axes) == [first, second] and len(plot.lines["charges"]) >= 4
    with pytest.raises(ParameterError, match="one figure"):
        gamma_figure(results["charges"], ax=[first, Figure().subplots()])
    with pytest.raises(ParameterError, match="axes"):
        gamma_figure(results["charges"], ax=["not", "axes"])


def test_the_loop_plot_takes_a_frequency_response_not_frequencies(results):
    from lincoulomb.tether.plots import bode_nyquist_figure
    from lincoulomb.tether.stability import loop_frequency_response

    paper = results["paper"]
    omega = np.logspace(-1, 1, 50)
    plot = bode_nyquist_figure(paper, loop_frequency_response(paper.design.law, omega))
    np.testing.assert_allclose(plot.lines["magnitude"][0].get_xdata(), omega)
    with pytest.raises(ParameterError, match="frequency response"):
        bode_nyquist_figure(paper, omega)


def test_png_bytes_and_the_report_figure_take_a_plot(results):
    from lincoulomb.core.document import Figure
    from lincoulomb.core.figures import png_bytes
    from lincoulomb.tether.plots import pole_map_figure

    plots = [pole_map_figure(results["paper"]) for _ in range(3)]         # each rendered once: the same bytes
    assert png_bytes(plots[0]) == png_bytes(plots[1].figure) == plots[2].png()
    assert png_bytes(plots[0]).startswith(b"\x89PNG")
    block = Figure("poles.png", plots[0], "the poles")
    assert block.figure is plots[0].figure and block.png.startswith(b"\x89PNG")


#: Numerical libraries a plot module may not import (python-control only for its ``*_plot`` functions).
FORBIDDEN = {"casadi", "scipy", "sympy", "osqp", "dask", "pandas", "Basilisk"}
#: numpy functions that evaluate a model rather than present results.
MODEL_NUMPY = {"roots", "poly", "polyfit", "polyval", "meshgrid", "vectorize", "eig", "eigvals", "solve", "inv",
               "lstsq", "svd", "expm", "fft"}
#: What a plot module may import from lincoulomb and call: the plotting helpers, not the analyses.
HELPERS = ("lincoulomb.core.plot", "lincoulomb.core.figures", "lincoulomb.core.errors")


def _absolute(path, node):
    package = ".".join(path.relative_to(PACKAGE.parent).with_suffix("").parts[:-1])
    if not node.level:
        return node.module or ""
    base = package.split(".")[: len(package.split(".")) - node.level + 1]
    return ".".join(base + ([node.module] if node.module else []))


@pytest.mark.parametrize("path", PLOT_MODULES, ids=lambda p: f"{p.parent.name}/{p.name}")
def test_no_plot_module_computes(path):
    tree = ast.parse(path.read_text())
    aliases, imported = {}, {}            # local name -> module (import x as y), local name -> its module (from)
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for a in node.names:
                assert a.name.split(".")[0] not in FORBIDDEN, a.name
                aliases[a.asname or a.name] = a.name
        elif isinstance(node, ast.ImportFrom):
            module = _absolute(path, node)
            assert module.split(".")[0] not in FORBIDDEN, module
            for a in node.names:
                imported[a.asname or a.name] = module
    analyses = {local for local, module in imported.items() if module.startswith("lincoulomb")
                and module not in HELPERS}
    assert not any(m.startswith("lincoulomb") and m not in HELPERS for m in aliases.values())
    for node in ast.walk(tree):
        if not isinstance(node, ast.Call):
            continue
        func = node.func
        if isinstance(func, ast.Name):
            assert func.id not in analyses, f"{path.name}:{node.lineno} calls {func.id} of an analysis module"
        chain = []
        while isinstance(func, ast.Attribute):
            chain.insert(0, func.attr)
            func = func.value
        if isinstance(func, ast.Name) and chain:
            module = aliases.get(func.id, imported.get(func.id, ""))
            assert func.id not in analyses, f"{path.name}:{node.lineno} calls {func.id}.{'.'.join(chain)}"
            if module == "control":
                assert chain[-1].endswith("_plot"), f"{path.name}:{node.lineno} computes with control.{chain[-1]}"
            if module == "numpy":
                assert not set(chain) & MODEL_NUMPY, f"{path.name}:{node.lineno} computes with numpy.{chain}"


def test_plotting_computed_results_again_evaluates_no_model(results, monkeypatch):
    """Once the results hold what their plots draw, plotting them again runs none of the models behind them."""
    import control

    from lincoulomb.invariant import closedloop, plant, shape, simulate
    from lincoulomb.tether import polynomial, rootlocus, stability
    from lincoulomb.trio import nonlinear

    names = [n for n in PLOTS if n.split(".")[0] in ("tether", "invariant", "trio")]
    calls = [PLOTS[n][0](results) for n in names]
    for function, args in calls:
        function(*args)

    def model(*args, **kwargs):
        raise AssertionError("a plot evaluated a model")

    for module, attribute in ((rootlocus, "decay_rate"), (rootlocus, "continuous_branches"),
                              (polynomial, "pd_routh_stable"), (stability, "loop_frequency_response"),
                              (control, "frequency_response"), (control, "nyquist_response"),
                              (shape, "products_on_line"), (shape, "charge_magnitudes"),
                              (simulate, "design_separations"), (plant.ShapePlant, "design_state"),
                              (closedloop, "hold_errors"), (nonlinear, "hold_errors")):
        monkeypatch.setattr(module, attribute, model)
    for function, args in calls:
        assert isinstance(function(*args), Plot)
