"""The figures a control engineer looks for: what they show must agree with the analyses they draw.

The Nyquist count against the open-loop poles and the eigenvalues, the shaded
stability region against the Routh-Hurwitz verdict, the pole map against the
uncontrollable pair; and no figure touches pyplot's global state, carries an
offset exponent, or gives one meaning two colours.
"""

import math

import numpy as np
import pytest

import lincoulomb as lc
from lincoulomb.lti.routh import routh_array
from lincoulomb.tether import plots
from lincoulomb.tether.analysis import TetherAnalysis
from lincoulomb.tether.laws import PDLaw
from lincoulomb.tether.polynomial import pd_routh_stable
from lincoulomb.tether.region import region_points, stability_region
from lincoulomb.tether.rootlocus import decay_rate, pd_coefficients
from lincoulomb.tether.stability import loop_transfer, nyquist_test

from conftest import DESIGNS

SHIPPED = sorted(DESIGNS.glob("natarajan2006*.toml"))


def _axes(fig):
    """Every axes of a figure, insets included."""
    out = []
    for ax in fig.axes:
        out += [ax] + list(ax.child_axes)
    return out


@pytest.fixture(scope="module")
def paper():
    return TetherAnalysis(lc.load_tether_design(DESIGNS / "natarajan2006.toml"))


@pytest.fixture(scope="module")
def figures(paper):
    """The tether plots of the paper's design, built once; pyplot's figure list before and after."""
    import matplotlib.pyplot as plt

    before = list(plt.get_fignums())
    # the figure marks the compared PD laws; a hand-picked one (C~1 = 10.5, C~2 = 10) stands in for the comparison
    from lincoulomb.tether.compare import compare_row

    other = TetherAnalysis(lc.TetherDesign("other PD", paper.design.formation, PDLaw(10.5, 10.0), paper.design.initial))
    row = compare_row("other PD", other, (np.ones(4), 1.0))
    built = {
        "region": plots.stability_region_figure(stability_region(paper, rows=[row])),
        "loop": plots.bode_nyquist_figure(paper),
        "poles": plots.pole_map_figure(paper),
        "residual": plots.residual_figure(paper),
        "rootlocus": plots.rootlocus_figure(paper.root_locus),
        "response": plots.response_figure({"linear": paper.linear, "nonlinear": paper.nonlinear}, "paper"),
    }
    for plot in built.values():
        plot.figure.draw_without_rendering()
    return built, before, list(plt.get_fignums()), [row]


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.stem)
def test_nyquist_encirclements_equal_the_unstable_open_loop_poles(path):
    """Z = N + P = 0 for every shipped design: one counterclockwise encirclement per unstable open-loop pole."""
    law = lc.load_tether_design(path).law
    test = nyquist_test(law)
    unstable = [p for p in loop_transfer(law).poles() if p.real > 1e-9]           # python-control's own poles
    assert len(test.open_loop_unstable) == len(unstable) == 1
    # the open loop at Q_ref is lambda^4 - 2 lambda^2 - 27 (Eq. 44 with zero gains): lambda^2 = 1 + sqrt(28)
    assert test.open_loop_unstable[0].real == pytest.approx(math.sqrt(1 + math.sqrt(28)), rel=1e-12)
    assert test.encirclements == -len(unstable)
    assert test.predicted_unstable == test.closed_loop_unstable == 0


@pytest.mark.parametrize("c1, c2, rhp", [(8.0, 3.0, 1), (12.0, -1.0, 4), (4.0, -1.0, 3), (9.5, 0.2, 0)])
def test_nyquist_count_agrees_with_the_eigenvalues_of_unstable_loops(c1, c2, rhp):
    test = nyquist_test(PDLaw(c1, c2))
    assert test.predicted_unstable == rhp
    assert test.closed_loop_unstable == int(np.count_nonzero(np.roots(pd_coefficients(c1, c2)).real > 0)) == rhp


def test_nyquist_criterion_does_not_apply_with_closed_loop_poles_on_the_axis():
    test = nyquist_test(PDLaw(14.0, 0.0))                  # C~2 = 0: two undamped pairs, the curve runs through -1
    assert test.closed_loop_on_axis == 4 and not test.applies and not test.consistent
    assert test.closed_loop_unstable == 0


def test_routh_region_from_casadi_is_eq45_and_the_numeric_test():
    rng = np.random.default_rng(2006)
    c1, c2 = rng.uniform(-5, 30, 400), rng.uniform(-5, 15, 400)
    stable = pd_routh_stable(c1, c2)
    assert np.array_equal(stable, (c1 > 9) & (c2 > 0))
    numeric = [routh_array(pd_coefficients(a, b)).stable for a, b in zip(c1, c2)]
    assert np.array_equal(stable, numeric)
    assert not pd_routh_stable(9.0, 1.0) and not pd_routh_stable(12.0, 0.0)         # the boundaries are not stable


def test_decay_rate_is_the_slowest_pole(paper):
    rng = np.random.default_rng(45)
    c1, c2 = rng.uniform(0, 25, 50), rng.uniform(-2, 12, 50)
    poles = [np.roots(pd_coefficients(a, b)) for a, b in zip(c1, c2)]
    np.testing.assert_allclose(decay_rate(c1, c2), [-p.real.max() for p in poles], atol=1e-7)


def test_shaded_region_agrees_with_the_routh_verdict(figures):
    from matplotlib.contour import ContourSet

    ax = figures[0]["region"].axes[0]
    fills = [c for c in ax.collections if isinstance(c, ContourSet) and c.filled]
    assert len(fills) == 1 and list(fills[0].levels) == [0.5, 1.5]
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    rng = np.random.default_rng(1)
    points = np.column_stack([rng.uniform(x0, x1, 3000), rng.uniform(y0, y1, 3000)])
    step = max((x1 - x0), (y1 - y0)) / 400                  # one cell of the shading grid
    clear = (np.abs(points[:, 0] - 9) > step) & (np.abs(points[:, 1]) > step)
    inside = fills[0].get_paths()[0].contains_points(points[clear])
    assert np.array_equal(inside, (points[clear, 0] > 9) & (points[clear, 1] > 0))
    assert inside.any() and not inside.all()


def test_region_marks_the_design_the_optimum_and_the_compared_pd_laws(paper, figures):
    from dataclasses import replace

    rows = figures[3]
    design, optimum, pd_rows, others = region_points(paper, rows)
    assert design == pytest.approx((12.0, 2.28 * 3.0**0.5)) and optimum == pytest.approx((12.0, 4.0), abs=1e-6)
    assert pd_rows == [("other PD", pytest.approx((10.5, 10.0)))] and others == []
    lqr = lc.load_tether_design(DESIGNS / "natarajan2006-lqr.toml")
    row = replace(rows[0], name="lqr", gain_nd=tuple(lqr.law.gain_nd))
    assert region_points(paper, [row])[3] == ["lqr"]                       # LQR: no point in the plane
    texts = [h for h in figures[0]["region"].axes[0].get_legend().get_texts()]
    assert any("other PD (10.5, 10)" in t.get_text() for t in texts)


def test_pole_map_shows_both_uncontrollable_poles(paper, figures):
    ax = figures[0]["poles"].axes[0]
    theta = [line for line in ax.lines if "uncontrollable" in str(line.get_label())]
    assert len(theta) == 1
    points = sorted(map(tuple, np.round(theta[0].get_xydata(), 12)))
    assert points == [(0.0, -2.0), (0.0, 2.0)]
    coupled = [line for line in ax.lines if "coupled" in str(line.get_label())][0].get_xydata()
    np.testing.assert_allclose(np.sort_complex(coupled[:, 0] + 1j * coupled[:, 1]),
                               np.sort_complex(paper.check.figures.poles_nd))


def test_loop_figure_states_the_count_and_the_report_margins(paper, figures):
    plot = figures[0]["loop"]
    titles = " ".join(ax.get_title(loc="left") for ax in plot.axes)
    assert "N = −1" in titles and "P = 1" in titles and "Z = N + P = 0" in titles
    assert f"GM {paper.check.figures.margins.gain_margin_db:.2f} dB".replace("-", "−") in titles


def test_residual_law_passes_through_the_prediction(paper, figures):
    ax = figures[0]["residual"].axes[0]
    law = [line for line in ax.lines if "law" in str(line.get_label())][0]
    theta, ptp_cm = law.get_xydata().T
    run = max(paper.residual.runs, key=lambda r: r.theta)
    assert np.interp(run.theta, theta, ptp_cm) == pytest.approx(run.predicted_ptp_dL * 100, rel=1e-3)
    np.testing.assert_allclose(ptp_cm[1:] / theta[1:]**2, ptp_cm[-1] / theta[-1]**2)       # exactly theta0^2


def test_figures_are_figures_and_leave_pyplot_alone(figures):
    from matplotlib.figure import Figure

    built, before, after, _ = figures
    assert after == before
    assert all(isinstance(plot.figure, Figure) and plot.figure.canvas.manager is None for plot in built.values())


def test_no_axis_has_an_offset_text(figures):
    for name, plot in figures[0].items():
        for ax in _axes(plot.figure):
            assert (ax.xaxis.get_offset_text().get_text(), ax.yaxis.get_offset_text().get_text()) == ("", ""), name


def test_panels_are_labelled_in_order(figures):
    for name in ("loop", "rootlocus", "response"):
        titles = [ax.get_title(loc="left") for ax in figures[0][name].axes.flat if ax.get_title(loc="left")]
        letters = sorted(t[:3] for t in titles)
        assert letters == [f"({c})" for c in "abcd"[:len(letters)]] and len(letters) >= 3, name


def test_rootlocus_loci_are_continuous_lines(figures):
    ax_n, ax_alpha = figures[0]["rootlocus"].axes[0]
    assert ax_alpha.get_ylabel() == "Im λ [Ω]"
    loci = [line for line in ax_n.lines + ax_alpha.lines if line.get_linestyle() == "-" and len(line.get_xdata()) > 100]
    assert len(loci) == 4 * 3 + 4                                  # four branches per α in (a), four in (b)
    for line in loci:
        assert line.get_marker() in ("None", "", None)
        span = max(np.ptp(line.axes.get_xlim()), np.ptp(line.axes.get_ylim()))
        assert np.hypot(*np.diff(line.get_xydata(), axis=0).T).max() < 0.05 * span      # drawn as lines, no gaps


@pytest.mark.parametrize("name", ["rootlocus", "region"])
def test_design_and_optimum_markers_do_not_overlap(figures, name):
    fig = figures[0][name].figure
    pairs = 0
    for ax in _axes(fig):
        def drawn(line):
            return len(line.get_xdata()) > 0

        design = [line for line in ax.lines if drawn(line) and line.get_marker() == "o"
                  and line.get_markeredgecolor() == "red"]
        optimum = [line for line in ax.lines if drawn(line) and line.get_marker() == "*"]
        for d in design:
            for o in optimum:
                gap = np.linalg.norm(ax.transData.transform(d.get_xydata())[:, None, :]
                                     - ax.transData.transform(o.get_xydata())[None, :, :], axis=-1)
                radius = (d.get_markersize() + o.get_markersize()) / 2 * fig.dpi / 72
                assert gap.min() > radius, ax.get_title(loc="left")
                pairs += 1
    assert pairs >= (3 if name == "rootlocus" else 1)


def test_one_colour_per_model_in_the_saturation_figure():
    from lincoulomb.tether.saturation import SaturationStudy

    design = lc.load_tether_design(DESIGNS / "natarajan2006-saturated.toml")
    analysis = TetherAnalysis(design)
    # the histories are the design's; the limits (not drawn) are left out: no bisection is run
    study = SaturationStudy(max_abs_charge=design.max_abs_charge, linear=analysis.linear,
                            nonlinear=analysis.nonlinear, nonlinear_error=None, converged=True,
                            saturated_fraction_linear=0.0, saturated_fraction_nonlinear=0.0, capture_dL_m=1.0,
                            largest_dL_m=None, largest_dL_bracket=None, smallest_dL_m=None, smallest_dL_bracket=None,
                            largest_psi_rad=None, largest_psi_bracket=None)
    plot = plots.saturation_figure(study, "saturated")
    colours = {}
    for ax in plot.axes:
        for line in ax.lines:
            label = str(line.get_label())
            model = label.split(":")[0]
            if model in ("linear", "nonlinear"):
                colours.setdefault(model, set()).add(line.get_color())
    assert colours["linear"] == {plots.LINEAR} and colours["nonlinear"] == {plots.NONLINEAR}
    assert [ax.get_title(loc="left")[:3] for ax in plot.axes] == ["(a)", "(b)", "(c)"]


def test_invariant_gamma_figure_has_no_exponent_and_says_microcoulomb():
    from lincoulomb.invariant.charges import design_charges
    from lincoulomb.invariant.plots import gamma_figure

    design = lc.load_design(DESIGNS / "hogan2010-circular.toml")
    charges = design_charges(design.shape)
    plot = gamma_figure(charges, 20e-6, design.name)
    plot.figure.draw_without_rendering()
    texts = []
    for ax in plot.axes:
        assert (ax.xaxis.get_offset_text().get_text(), ax.yaxis.get_offset_text().get_text()) == ("", "")
        texts += [ax.get_xlabel(), ax.get_ylabel()] + [t.get_text() for t in ax.get_legend().get_texts()]
    assert not any("uC" in t for t in texts) and any("μC" in t for t in texts)


def test_a_figure_displays_itself_as_the_png_of_the_reports():
    """Jupyter shows an object through ``_repr_png_``: no pyplot, backend or magic is needed."""
    import pickle

    import matplotlib

    from lincoulomb.core.figures import new_figure, png_bytes

    # matplotlib's default style: another library imported in this process (Basilisk) may have switched on
    # figure.autolayout, under which two drawings of one figure differ
    with matplotlib.style.context("default"):
        fig = new_figure(figsize=(3, 2))
        fig.add_subplot().plot([0, 1], [1, 0])
        png = fig._repr_png_()
        assert png[:8] == b"\x89PNG\r\n\x1a\n" and png == png_bytes(fig)
    assert fig.canvas.manager is None
    again = pickle.loads(pickle.dumps(fig))
    assert type(again) is type(fig) and again._repr_png_()[:8] == png[:8]
