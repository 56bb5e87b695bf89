"""lincoulomb never removes or overwrites what it did not write, and never leaves half a result."""

import json
import os
import signal
import subprocess
import sys
import time

import pytest

from lincoulomb.cli import main
from lincoulomb.core import output
from lincoulomb.core.output import MANIFEST, OutputDirectory

from conftest import DESIGNS

PAPER = DESIGNS / "natarajan2006.toml"


def tree(folder):
    """Every file under ``folder`` with its bytes (hidden ones included)."""
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


@pytest.fixture
def never_compute(monkeypatch):
    """Fail the test if a command gets as far as computing anything."""
    import lincoulomb.report.build as build
    import lincoulomb.tether.validation as validation

    def refuse(*args, **kwargs):
        raise AssertionError("computed before refusing the output directory")

    monkeypatch.setattr(build, "make_report", refuse)
    monkeypatch.setattr(validation, "validate", refuse)


@pytest.mark.parametrize("command", [["report", "--quiet"], ["simulate"], ["rootlocus"], ["compare", "--no-builtin"]])
def test_a_directory_with_a_foreign_file_is_refused_before_computing(tmp_path, capsys, command, never_compute):
    folder = tmp_path / "d"
    folder.mkdir()
    (folder / "metrics.json").write_text("{}")          # looks like an output, but no manifest says so
    (folder / "notes.txt").write_text("mine")
    before = tree(tmp_path)
    code = main([command[0], str(PAPER), *command[1:], "--out", str(folder)])
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1 and str(folder) in err and "was not written by lincoulomb" in err
    assert tree(tmp_path) == before


def test_a_foreign_file_in_an_earlier_output_is_named_and_kept(tmp_path, capsys):
    out = tmp_path / "sim"
    assert main(["simulate", str(PAPER), "--out", str(out), "--orbits", "0.5"]) == 0
    (out / "thesis.tex").write_text("precious")
    before = tree(tmp_path)
    assert main(["simulate", str(PAPER), "--out", str(out), "--orbits", "0.5"]) == 2
    err = capsys.readouterr().err
    assert "'thesis.tex'" in err and err.count("\n") == 1
    assert tree(tmp_path) == before


def test_empty_out_and_the_current_directory_are_refused(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    for target in ("", ".", str(tmp_path.parent)):
        assert main(["simulate", str(PAPER), "--out", target]) == 2
        assert "--out" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


def test_only_the_files_the_manifest_lists_are_replaced_and_other_commands_files_stay(tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["simulate", str(PAPER), "--out", str(out), "--orbits", "0.5"]) == 0
    assert main(["rootlocus", str(PAPER), "--out", str(out)]) == 0
    manifest = json.loads((out / MANIFEST).read_text())
    assert set(manifest["outputs"]) == {"simulate", "rootlocus"}
    assert manifest["outputs"]["rootlocus"]["files"] == ["rootlocus.json", "rootlocus.png"]
    record = manifest["outputs"]["simulate"]["designs"][0]
    import hashlib
    assert record == {"file": PAPER.name, "sha256": hashlib.sha256(PAPER.read_bytes()).hexdigest()}
    rootlocus = (out / "rootlocus.png").read_bytes()
    assert main(["simulate", str(PAPER), "--model", "linear", "--out", str(out), "--orbits", "0.5"]) == 0
    names = {p.name for p in out.iterdir()}
    assert "nonlinear.csv" not in names                 # listed by the earlier simulate: removed
    assert {"rootlocus.png", "rootlocus.json", "linear.csv", MANIFEST} <= names
    assert (out / "rootlocus.png").read_bytes() == rootlocus
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]


def test_an_interrupted_swap_is_restored_by_the_next_run(tmp_path, monkeypatch):
    out = tmp_path / "out"
    with OutputDirectory(out, "simulate") as d:
        d.publish({"a.csv": b"first"})
    renames = []
    real_rename = os.rename

    def die_after_first_rename(src, dst):
        real_rename(src, dst)
        renames.append(dst)
        raise SystemExit("killed between the two renames")

    monkeypatch.setattr(output.os, "rename", die_after_first_rename)
    with pytest.raises(SystemExit):
        with OutputDirectory(out, "simulate") as d:
            d.publish({"a.csv": b"second"})
    monkeypatch.setattr(output.os, "rename", real_rename)
    assert not out.exists() and renames and ".lincoulomb-old-" in str(renames[0])
    # a leftover half-built directory of another dead run, too
    stale = tmp_path / ".out.lincoulomb-tmp-dead"
    stale.mkdir()
    (stale / ".lincoulomb-building").write_bytes(b"")
    (stale / "a.csv").write_bytes(b"partial")
    with OutputDirectory(out, "simulate") as d:
        assert (out / "a.csv").read_bytes() == b"first"          # the previous results, restored
        d.publish({"a.csv": b"third"})
    assert (out / "a.csv").read_bytes() == b"third"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]


def test_a_second_writer_is_refused_and_leaves_nothing(tmp_path, capsys):
    out = tmp_path / "out"
    with OutputDirectory(out, "simulate"):
        assert main(["simulate", str(PAPER), "--out", str(out), "--orbits", "0.5"]) == 2
        err = capsys.readouterr().err
        assert "another lincoulomb run" in err and err.count("\n") == 1
    assert sorted(p.name for p in tmp_path.iterdir()) == []


def _cli(*args):
    return [sys.executable, "-m", "lincoulomb", *args]


def test_wait_takes_the_lock_when_the_other_run_releases_it(tmp_path):
    out = tmp_path / "out"
    holder = OutputDirectory(out, "simulate").claim()
    proc = subprocess.Popen(_cli("rootlocus", str(PAPER), "--out", str(out), "--wait"), stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    time.sleep(1.0)
    assert proc.poll() is None                          # still waiting for the lock
    holder.publish({"linear.csv": b"x"})
    holder.release()
    _, err = proc.communicate(timeout=300)
    assert proc.returncode == 0, err
    assert {"linear.csv", "rootlocus.png"} <= {p.name for p in out.iterdir()}


SATURATED = DESIGNS / "natarajan2006-saturated.toml"      # its report runs about 80 simulations: a long run


@pytest.mark.parametrize("delay", [0.8, 2.5])
def test_ctrl_c_prints_one_line_exits_130_and_keeps_the_previous_report(tmp_path, delay):
    out = tmp_path / "report"
    with OutputDirectory(out, "report") as previous:
        previous.publish({"report.md": b"the previous report"})
    before = tree(tmp_path)
    proc = subprocess.Popen(_cli("report", str(SATURATED), "--out", str(out), "--quiet"), stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    time.sleep(delay)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=300)
    assert proc.returncode == 130 and err == f"lincoulomb report: interrupted; {out} was left as it was\n"
    assert tree(tmp_path) == before


def test_sigterm_exits_143_and_cleans_up(tmp_path):
    out = tmp_path / "report"
    proc = subprocess.Popen(_cli("report", str(SATURATED), "--out", str(out), "--quiet"), stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    time.sleep(1.5)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=300)
    assert proc.returncode == 143 and err == f"lincoulomb report: terminated; {out} was left as it was\n"
    assert list(tmp_path.iterdir()) == []


@pytest.mark.slow
@pytest.mark.parametrize("seed", range(20))
def test_sigkill_at_a_random_moment_never_mixes_results(tmp_path, seed):
    """Killed anywhere, the directory holds the old set or the new one; the next run cleans up."""
    import random

    out = tmp_path / "sim"
    assert main(["simulate", str(PAPER), "--out", str(out), "--orbits", "0.5"]) == 0
    old = tree(out)
    proc = subprocess.Popen(_cli("simulate", str(PAPER), "--out", str(out), "--orbits", "1"),
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    time.sleep(random.Random(seed).uniform(0.5, 6.0))
    proc.kill()
    proc.wait()
    with OutputDirectory(out, "simulate"):
        now = tree(out)
        manifest = json.loads(now[MANIFEST])
        assert now == old or set(now) == set(manifest["outputs"]["simulate"]["files"]) | {MANIFEST}
    assert sorted(p.name for p in tmp_path.iterdir()) == ["sim"]


def _variant(tmp_path, name, design_name):
    """A short two-craft design of its own (one orbit, no alternatives) named ``design_name``."""
    text = PAPER.read_text().split("[report]")[0].replace('"natarajan2006"', f'"{design_name}"')
    text = text.replace("orbits = 3.0", "orbits = 1.0").replace("max_settling_orbits = 1.5\n", "")
    path = tmp_path / name
    path.write_text(text)
    return path


def test_commands_sharing_an_out_never_replace_each_others_files(tmp_path, capsys):
    """report d --out X, then rootlocus v2 --out X and simulate v2 --out X: both refused, naming the file the report
    wrote, and X (report.md and the figures it points at) byte-identical; the manifest still lists them."""
    d, v2 = _variant(tmp_path, "d.toml", "d"), _variant(tmp_path, "v2.toml", "v2")
    out = tmp_path / "X"
    assert main(["report", str(d), "--out", str(out), "--quiet"]) == 0
    capsys.readouterr()
    before = tree(tmp_path)
    for command, clash in (("rootlocus", "rootlocus.png"), ("simulate", "metrics.json")):
        assert main([command, str(v2), "--out", str(out)]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and f"--out: {out} holds '{clash}'" in err and "`lincoulomb report`" in err
        assert "from d.toml" in err
    assert tree(tmp_path) == before
    manifest = json.loads((out / MANIFEST).read_text())
    assert set(manifest["outputs"]) == {"report"}
    assert {"report.md", "rootlocus.png", "response.png", "metrics.json"} <= set(manifest["outputs"]["report"]["files"])


def test_a_name_known_only_when_publishing_is_refused_then_and_nothing_is_replaced(tmp_path):
    """A report's figure names are known once it is made: publish refuses a name another command wrote."""
    from lincoulomb.core.errors import ParameterError

    out = tmp_path / "X"
    with OutputDirectory(out, "rootlocus") as folder:
        folder.publish({"rootlocus.png": b"the locus", "rootlocus.json": b"{}"})
    before = tree(tmp_path)
    with OutputDirectory(out, "report", names=("report.md",), complete=False) as folder:
        with pytest.raises(ParameterError, match="holds 'rootlocus.png', which `lincoulomb rootlocus` wrote"):
            folder.publish({"report.md": b"see rootlocus.png", "rootlocus.png": b"the report's figure"})
    assert tree(tmp_path) == before


@pytest.mark.slow
def test_a_report_into_a_folder_where_another_command_wrote_its_figure_is_refused_before_replacing(tmp_path, capsys):
    """The report's figure names are known only once it is made: it is refused then, and nothing is replaced."""
    d = _variant(tmp_path, "d.toml", "d")
    out = tmp_path / "X"
    assert main(["rootlocus", str(d), "--out", str(out)]) == 0
    capsys.readouterr()
    before = tree(tmp_path)
    assert main(["report", str(d), "--out", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "holds 'rootlocus.png', which `lincoulomb rootlocus` wrote there" in err
    assert tree(tmp_path) == before


def test_a_command_declares_every_file_it_writes(tmp_path):
    """A file outside a command's declared names is a bug (exit 3 in the suite), not a silent collision."""
    with OutputDirectory(tmp_path / "o", "simulate", names=("metrics.json",)) as folder:
        with pytest.raises(ValueError, match="declared"):
            folder.publish({"metrics.json": b"{}", "other.csv": b""})
    assert list(tmp_path.iterdir()) == []


def test_the_manifest_hashes_the_bytes_read_not_the_file_as_it_is_now(tmp_path):
    from lincoulomb.core.designfile import read_design_file

    design = tmp_path / "d.toml"
    design.write_bytes(PAPER.read_bytes())
    file = read_design_file(design)
    design.write_text("# replaced after it was read\n")
    with OutputDirectory(tmp_path / "o", "simulate", [file]) as folder:
        folder.publish({"a.csv": b"x"})
    record = json.loads((tmp_path / "o" / MANIFEST).read_text())["outputs"]["simulate"]["designs"][0]
    import hashlib
    assert record == {"file": "d.toml", "sha256": hashlib.sha256(PAPER.read_bytes()).hexdigest()}


@pytest.mark.parametrize("command", ["simulate", "report"])
def test_a_blocked_default_destination_is_named_as_the_default(tmp_path, capsys, monkeypatch, command):
    monkeypatch.chdir(tmp_path)
    d = _variant(tmp_path, "d.toml", "d")
    folder = "reports" if command == "report" else "out"
    (tmp_path / folder).write_text("mine")
    before = tree(tmp_path)
    assert main([command, str(d), *(["--quiet"] if command == "report" else [])]) == 2
    err = capsys.readouterr().err
    assert err == (f"lincoulomb {command}: error: output directory: {tmp_path / folder / 'd'} cannot be created: "
                   f"{tmp_path / folder} is not a directory; it is the default (no --out given): choose another "
                   "with --out DIR\n")
    assert tree(tmp_path) == before


def test_out_under_a_symbolic_link_loop_is_bad_input_naming_out(tmp_path, capsys):
    (tmp_path / "loop").symlink_to("loop")
    d = _variant(tmp_path, "d.toml", "d")
    for command in ("simulate", "rootlocus", "compare", "report"):
        assert main([command, str(d), "--out", str(tmp_path / "loop" / "x"), "--quiet"]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and "--out:" in err and "symbolic link loop" in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["d.toml", "loop"]
