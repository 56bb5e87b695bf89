"""One time-history type for every simulation: the same signals, units, CSV, pandas and plot wherever it comes from."""

import numpy as np
import pytest

from conftest import DESIGNS
from lincoulomb import load_design, load_tether_design
from lincoulomb.core.history import TimeHistory
from lincoulomb.core.plot import Plot


def _histories():
    """A history of every kind of simulation lincoulomb runs."""
    from lincoulomb.actuator.closedloop import actuator_response
    from lincoulomb.invariant.hold import design_hold_law, perturbed_state, simulate_hold
    from lincoulomb.invariant.plant import ShapePlant
    from lincoulomb.invariant.simulate import integrate
    from lincoulomb.robust.montecarlo import sample_run, study
    from lincoulomb.tether.nonlinear.simulate import nonlinear_response
    from lincoulomb.tether.response import linear_response

    paper = load_tether_design(DESIGNS / "natarajan2006.toml")
    shape = load_design(DESIGNS / "hogan2010-circular.toml").shape
    plant = ShapePlant(shape)
    law = design_hold_law(plant)
    import dataclasses

    from lincoulomb.robust.params import Uncertainty

    sampled = dataclasses.replace(paper, uncertainty=Uncertainty(samples=1))
    return {"linear": linear_response(paper, orbits=0.5), "nonlinear": nonlinear_response(paper, orbits=0.5),
            "actuator": actuator_response(load_tether_design(DESIGNS / "natarajan2006-voltage.toml"), orbits=0.3),
            "held shape": simulate_hold(law, perturbed_state(plant, dr12=0.01), periods=0.2)[0],
            "invariant": integrate(shape, plant.products, 0.1 * shape.period, 20),
            "monte carlo sample": sample_run(study(sampled), 0).history}


@pytest.fixture(scope="module")
def histories():
    return _histories()


def test_every_simulation_returns_the_one_history_type_with_units_and_a_short_repr(histories):
    for name, h in histories.items():
        assert isinstance(h, TimeHistory), name
        assert set(h.units) == set(h.names) and h.t.shape[0] == h.signals[h.names[0]].shape[0]
        assert len(repr(h)) < 1024 and h.names[0] in repr(h), name
        assert h.states.shape[1] == h.t.size and h.inputs.shape[1] in (0, h.t.size)


def test_the_tether_histories_speak_one_unit_system(histories):
    for name in ("linear", "nonlinear", "actuator", "monte carlo sample"):
        h = histories[name]
        assert (h.units["dL"], h.units["psi"], h.units["q1"], h.units["Q"]) == ("m", "rad", "μC", "μC²"), name
        np.testing.assert_allclose(h.Q, h.q1 * h.q2, rtol=1e-12) if name != "actuator" else None
    a = histories["actuator"]
    assert a.units["V1"] == "kV" and a.units["I1"] == "μA"
    # after three orbits the paper's loop holds its reference charge, 1.4419 μC (Table 1)
    from lincoulomb.tether.response import linear_response

    settled = linear_response(load_tether_design(DESIGNS / "natarajan2006.toml"))
    assert settled.q1[-1] == pytest.approx(1.4419, abs=5e-5) and settled.q2[-1] == pytest.approx(-1.4419, abs=5e-5)


def test_csv_and_pandas_hold_the_same_columns(histories):
    h = histories["nonlinear"]
    frame = h.to_pandas()
    header = h.csv_text().splitlines()[0].split(",")
    assert header[:3] == ["t_s", "t_orbits", "dL_m"] and "q1_uC" in header and "Q_uC2" in header
    assert list(frame.columns) == header[1:] and frame.index.name == "t_s"
    np.testing.assert_array_equal(frame["dL_m"].to_numpy(), h.dL)
    held = histories["held shape"]
    assert "s_0_m" in held.to_pandas().columns and held.hold      # vector signals split per component


def test_plot_draws_into_the_users_axes_and_returns_the_lines(histories):
    from matplotlib.figure import Figure

    h = histories["nonlinear"]
    own = h.plot(["dL", "psi"])
    assert isinstance(own, Plot) and own.axes.size == 2 and len(own.lines["dL"]) == 1
    np.testing.assert_array_equal(own.lines["dL"][0].get_ydata(), h.dL)
    fig = Figure()
    axes = fig.subplots(1, 2)
    mine = h.plot(["dL", "q1"], ax=axes)
    assert mine.figure is fig and list(mine.axes) == list(axes) and axes[1].get_ylabel() == "q₁ [μC]"
    with pytest.raises(Exception, match="ax"):
        h.plot(["dL", "q1", "psi"], ax=axes)
    assert own._repr_png_()[:4] == b"\x89PNG"


def test_a_held_input_repeats_the_last_value_and_steps_count_the_intervals(histories):
    held = histories["held shape"]
    assert held.hold and np.array_equal(held.q[-1], held.q[-2])
    assert not histories["linear"].hold


def test_signals_read_as_attributes_items_and_say_what_exists():
    h = TimeHistory(np.arange(3.0), {"x": np.ones(3)}, {"x": "m"})
    assert h.x is h["x"] and "x" in h and h.get("y") is None
    with pytest.raises(AttributeError, match="holds x"):
        h.y
    with pytest.raises(ValueError, match="samples"):
        TimeHistory(np.arange(3.0), {"x": np.ones(4)})
