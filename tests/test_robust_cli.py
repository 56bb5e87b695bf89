"""``lincoulomb robust``: JSON keys, files, exit codes, bad input naming the key, and the report's section."""

import contextlib
import csv
import io
import json

import pytest

from lincoulomb.cli import main

from conftest import DESIGNS

ROBUST = DESIGNS / "natarajan2006-robust.toml"
PAPER = (DESIGNS / "natarajan2006.toml").read_text()


@pytest.fixture(scope="module")
def robust_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("robust") / "out"
    stdout = io.StringIO()
    with contextlib.redirect_stdout(stdout):
        code = main(["robust", str(ROBUST), "--samples", "40", "--seed", "7", "--json", "--out", str(out)])
    return code, json.loads(stdout.getvalue()), out


def test_json_has_the_issue_keys_and_the_design_fails_its_success_rate(robust_run):
    code, d, _ = robust_run
    assert {"conditions", "min_stable_debye_length_m", "actuator_gain_interval"} <= set(d["parametric"])
    assert {"max_stable_control_period_s", "max_stable_control_period_delayed_s"} <= set(d["sampling"])
    assert {"samples", "seed", "success_rate", "success_rate_ci95", "quantiles", "worst",
            "sensitivity"} <= set(d["montecarlo"])
    assert d["montecarlo"]["samples"] == 40 and d["montecarlo"]["seed"] == 7
    assert d["parametric"]["min_stable_debye_length_m"] == pytest.approx(33.6528, abs=1e-4)
    assert d["sampling"]["max_stable_control_period_s"] == pytest.approx(7776.84, abs=0.01)
    rows = {r["name"]: r for r in d["requirements"]}
    assert rows["min_debye_length_m"]["passed"] and rows["min_debye_length_m"]["value"] == pytest.approx(77.858, abs=1e-3)
    assert rows["min_control_period_s"]["passed"] and rows["sampled_stability"]["passed"]
    low, high = d["montecarlo"]["success_rate_ci95"]
    assert rows["min_success_rate"]["value"] == low < d["montecarlo"]["success_rate"] < high
    assert not rows["min_success_rate"]["passed"] and code == 1 and d["passed"] is False


def test_out_writes_robust_json_samples_csv_and_figures(robust_run):
    _, d, out = robust_run
    assert json.loads((out / "robust.json").read_text()) == d
    rows = list(csv.DictReader((out / "samples.csv").read_text().splitlines()))
    assert len(rows) == 40 and rows[7]["index"] == "7"
    assert {"m1_kg", "debye_length_m", "control_period_s", "success", "status", "peak_abs_q_uC"} <= set(rows[0])
    assert sum(r["success"] == "True" for r in rows) == round(d["montecarlo"]["success_rate"] * 40)
    for name in ("spectral_radius.png", "plasma_offset.png", "mc_histograms.png", "mc_failures.png"):
        assert (out / name).read_bytes()[:4] == b"\x89PNG"


def test_passing_design_exits_0(capsys, write_design):
    text = PAPER.replace('[report]\nalternatives = ["natarajan2006-optimum.toml", "natarajan2006-lqr.toml", '
                         '"natarajan2006-saturated.toml"]\n', "")
    text = text.replace("max_settling_orbits = 1.5", "max_settling_orbits = 1.5\nmin_debye_length_m = 100.0\n"
                        "min_control_period_s = 1800.0\nmin_success_rate = 0.5")
    text += "\n[uncertainty]\nsamples = 8\ndL_m = [0.4, 0.6]\n"
    code = main(["robust", str(write_design(text))])
    out = capsys.readouterr().out
    assert code == 0 and out.rstrip().endswith("PASSED")
    assert "success 1, 95 % interval [0.6756, 1]" in out


def test_text_names_the_units_and_which_actuator_error_each_gain_limit_is_for(capsys, write_design):
    text = PAPER.split("[report]")[0].replace("orbits = 3.0", "orbits = 3.0\ncontrol_period_s = 600.0")
    text = text.replace("max_settling_orbits = 1.5", "max_settling_orbits = 1.5\nmin_debye_length_m = 100.0\n"
                        "min_control_period_s = 1800.0\nmin_success_rate = 0.5")
    text += "\n[uncertainty]\nsamples = 8\ndL_m = [0.4, 0.6]\n"
    code = main(["robust", str(write_design(text))])
    lines = capsys.readouterr().out.splitlines()
    assert code == 0
    assert ("  actuator gain k: stable for k in (0.75, inf) with the error on the feedback part only (Q_eq + k δQ); on "
            "the whole command (k Q, as the Monte Carlo draws it) for k > 0.9492 (below it no equilibrium: a fold at "
            "δL = 3.125 m)") in lines
    rows = lines[lines.index("  requirement                value          limit          result") + 1:-1]
    assert rows == ["    asymptotic_stability     stable         stable         pass",
                    "    sampled_stability        600 s          7777 s         pass",
                    "    min_debye_length_m       77.86 m        100 m          pass",
                    "    min_control_period_s     7777 s         1800 s         pass",
                    "    min_success_rate         0.6756         0.5            pass"]


def test_the_paper_shielding_key_reaches_the_verdict(capsys, write_design):
    """debye_model = "paper" (e^(-L/lambda)): the vacuum law holds no stable formation below 537.4 m, so the
    robust design's min_debye_length_m = 100 m fails; the default passes it (77.86 m)."""
    text = ROBUST.read_text().replace("orbit_rate_rad_s = 7.2915e-5", 'orbit_rate_rad_s = 7.2915e-5\ndebye_model = "paper"')
    code = main(["robust", str(write_design(text)), "--samples", "8", "--json"])
    d = json.loads(capsys.readouterr().out)
    rows = {r["name"]: r for r in d["requirements"]}
    assert code == 1 and d["parametric"]["debye_model"] == d["plasma_offset"]["debye_model"] == "paper"
    assert rows["min_debye_length_m"]["value"] == pytest.approx(537.36, abs=0.01) and not rows["min_debye_length_m"]["passed"]
    assert d["parametric"]["min_stable_debye_length_m"] == pytest.approx(114.866, abs=1e-3)
    code = main(["robust", str(write_design(text)), "--samples", "8"])
    out = capsys.readouterr().out.splitlines()
    assert out[1] == "  Debye shielding (formation.debye_model = 'paper'): f = e^(-r), the paper's (Natarajan & Schaub Eq. 2), r = L/λ"
    assert out[2] == "  Routh-Hurwitz in C1, C2, r, k: C2*k > 0; C1*k*exp(-r) - 3*r - 9 > 0"


@pytest.mark.parametrize("label,text,message", [
    ("std out of range", "[uncertainty]\nmass_rel_std = [0.5, 0.05]\n", "uncertainty.mass_rel_std: must be at most 0.1"),
    ("unknown key", "[uncertainty]\nsample = 10\n", "uncertainty.sample: unknown key; did you mean 'samples'?"),
    ("reversed range", "[uncertainty]\ndebye_length_m = [1400.0, 100.0]\n", "uncertainty.debye_length_m: must be"),
    ("noise without a period", "[uncertainty]\nnoise_L_m = 0.01\n", "uncertainty.noise_L_m: measurement noise"),
    ("too short a Debye length", "[uncertainty]\ndebye_length_m = [0.1, 100.0]\n", "uncertainty.debye_length_m: "
                                                                                  "must be at least 0.5"),
    ("success rate above 1", "[requirements]\nmin_success_rate = 1.5\n", "requirements.min_success_rate"),
])
def test_bad_uncertainty_exits_2_naming_the_key(capsys, write_design, label, text, message):
    body = PAPER.replace("[requirements]\nmin_decay_rate_nd = 0.5\nmax_settling_orbits = 1.5\n", "")
    code = main(["robust", str(write_design(body + "\n" + text))])
    err = capsys.readouterr().err.strip()
    assert code == 2 and len(err.splitlines()) == 1 and message in err, (label, err)


@pytest.mark.parametrize("flag,value", [("--samples", "0"), ("--seed", "-1"), ("--scheduler", " ")])
def test_bad_flags_exit_2_naming_the_flag(capsys, flag, value):
    code = main(["robust", str(ROBUST), flag, value])
    err = capsys.readouterr().err.strip()
    assert code == 2 and flag in err and len(err.splitlines()) == 1


def test_report_section_shows_the_robustness_results():
    import lincoulomb as lc
    from lincoulomb.core.document import Report
    from lincoulomb.report.render import markdown
    from lincoulomb.robust.analysis import RobustAnalysis
    from lincoulomb.robust.report import section

    design = lc.load_tether_design(ROBUST)
    analysis = RobustAnalysis(design, samples=12)
    text = markdown(Report("r", [], [section(analysis)], {}))
    for needle in ("Wilson 95 % interval", "33.653 m", "77.858 m", "T* = 7776.8 s", "spectral_radius.png",
                   "mc_failures.png", "plasma_offset.png", "mc_histograms.png", "Spearman", "converges", "diverges"):
        assert needle in text, needle


@pytest.mark.slow
def test_report_of_the_robust_design(tmp_path):
    out = tmp_path / "report"
    assert main(["report", str(ROBUST), "--out", str(out), "--quiet"]) == 1
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["passed"] is False and metrics["robust"]["montecarlo"]["samples"] == 1000
    names = [r["name"] for r in metrics["robust"]["requirements"]]
    assert "min_success_rate" in names
    assert "min_success_rate" in (out / "report.md").read_text()
