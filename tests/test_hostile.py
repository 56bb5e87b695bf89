"""The hostile corpus against lincoulomb's command line.

Every case of `hostile_cases.corpus()` runs with every command that loads its kind of design, in a
fresh temporary directory (the working directory, the design beside copies of the shipped ones,
``--out <tmp>/out``). Each run must: exit with the expected code (2 for bad input), print exactly one
stderr line naming the key (``section.key``; the file for unreadable files; the flag for bad flags),
suggest the nearest valid key for an unknown one, print no traceback, and leave the directory tree
exactly as it was (nothing written, nothing removed, no dot-file leftovers, no out dir).

How a run is made:

* in process (``lincoulomb.cli.main(argv)``, stderr captured at the file-descriptor level with capfd,
  so C-level CasADi output counts too; warnings printed as outside pytest) for ordinary cases;
* in a forked copy of this process (same ``main``, already imported, so fast) with a timeout and an
  address-space limit for the cases that hang or eat memory on a broken tool (fifo, /dev/zero, huge
  sizes, failing simulations);
* by subprocess (``python -m lincoulomb``) for a smoke subset of those, the real entry point.

The legal cases (``x$^$`` names must work, an HTML name is escaped, a missing alternative only warns)
and the failing simulations (exit 1 with one reason line, no CasADi ``WARNING(...)``) have their own
tests. A corpus case marked slow (a collision CVODES grinds on for 15 s) runs only with ``-m slow``.
Cases that need root's permission checks (a folder nobody may list) run by subprocess without
capabilities (``setpriv``), or are skipped saying why. The classes that need a moment rather than an
input (a signal just after publishing, a design file changed during the run, a write the disk refuses:
`hostile_cases.SCENARIOS`) have a test each at the end.

    python -m pytest -q test_hostile.py                 # each case with one command, in turn (about 40 s)
    python -m pytest -q test_hostile.py -m "slow or not slow"   # every case with every command
    python -m pytest -q test_hostile.py -k overflow     # one class
    python -m pytest -q test_hostile.py -m slow         # the rest of the matrix and the slow case(s)
"""

import contextlib
import hashlib
import json
import os
import random
import re
import signal
import subprocess
import sys
import time
import warnings
from pathlib import Path

import pytest

import hostile_cases as hc

CASES = hc.corpus()

#: Time a bad input may take in process before it counts as a hang (the contract: refused quickly).
INPROC_TIMEOUT = 10.0
#: Legal designs compute: they get longer.
LEGAL_TIMEOUT = 120.0
FORK_TIMEOUT = 20.0
SUBPROCESS_TIMEOUT = 30.0

#: Run by subprocess as well (the brief: fifo, /dev/zero, huge sizes), one command each.
SUBPROCESS_SMOKE = {
    "parser-fifo": "check", "parser-devzero": "simulate", "size-name-50MB-tether": "check",
    "size-orbits-1e6": "simulate", "size-study-steps-1e8": "barycenter",
}


def _params(select, rotate=False):
    """(case, command) of every selected case with every command of its kind. With ``rotate``, the default
    suite runs each case with one command, taken in turn over the case's commands so that every command
    meets its share of the corpus; the rest of the matrix is marked slow (``-m slow`` runs it all)."""
    out = []
    for index, case in enumerate(c for c in CASES if select(c)):
        chosen = case.commands[index % len(case.commands)] if case.commands else None
        for cmd in case.commands:
            marks = (pytest.mark.slow,) if (rotate and cmd != chosen) or case.slow else ()
            out.append(pytest.param(case, cmd, id=f"{case.id}-{cmd}", marks=marks))
    return out


class _Hang(BaseException):
    """Raised by SIGALRM inside main(): not an Exception, so main's catch-all does not turn it into exit 3."""


def _alarm(signum, frame):
    raise _Hang()


def run_in_process(argv, timeout):
    from lincoulomb.cli import main

    start = time.monotonic()
    code, timed_out, crashed = None, False, ""
    old = signal.signal(signal.SIGALRM, _alarm)
    signal.setitimer(signal.ITIMER_REAL, timeout)
    try:
        with warnings.catch_warnings():
            warnings.resetwarnings()
            warnings.simplefilter("default")
            warnings.showwarning = hc.show_warning
            code = main(list(argv))
    except _Hang:
        timed_out = True
    except BaseException as exc:     # noqa: BLE001 - whatever escapes main() is a finding
        import traceback
        traceback.print_exc()
        crashed = f"{type(exc).__name__}: {exc}"[:300]
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)
    return hc.Result(code=code, stderr="", elapsed=time.monotonic() - start, timed_out=timed_out, crashed=crashed)


def _explain(case, cmd, prep, result, problems, before, after):
    added = sorted(set(after) - set(before))
    removed = sorted(set(before) - set(after))
    err = result.stderr if len(result.stderr) < 2000 else result.stderr[:2000] + "..."
    return (f"\n{case.id} [{cmd}] ({case.cls}): {hc.describe(problems)}\n  argv: lincoulomb "
            f"{' '.join(a if len(a) < 80 else a[:80] + '...' for a in prep.argv)}\n  expected exit {case.expect} "
            f"naming {case.keys}{' suggesting ' + case.suggest if case.suggest else ''}; got {result.code}"
            f"{' (timed out)' if result.timed_out else ''} in {result.elapsed:.2f} s"
            f"{'; ' + result.crashed if result.crashed else ''}\n  stderr: {err!r}\n"
            f"  added: {added[:8]}\n  removed: {removed[:8]}\n  note: {case.note}")


def _may_compute(case):
    """A legal design, or one that may be accepted (a BOM): it runs the whole command, so the long timeout."""
    return case.legal or 0 in case.expect


def _run_case(case, cmd, tmp_path, how, capfd=None, monkeypatch=None, out_state=None, prefix=()):
    prep = hc.prepare(case, cmd, tmp_path, out_state=out_state)
    try:
        before = hc.snapshot(tmp_path)
        if how == "inproc":
            monkeypatch.chdir(prep.work)
            capfd.readouterr()
            result = run_in_process(prep.argv, LEGAL_TIMEOUT if _may_compute(case) else INPROC_TIMEOUT)
            captured = capfd.readouterr()
            result.stderr, result.stdout = captured.err, captured.out
        elif how == "fork":
            result = hc.run_forked(prep, timeout=LEGAL_TIMEOUT if _may_compute(case) else FORK_TIMEOUT)
        else:
            result = hc.run_subprocess(sys.executable, prep, timeout=SUBPROCESS_TIMEOUT, prefix=prefix)
        after = hc.snapshot(tmp_path)
        problems = hc.judge(case, cmd, result, before, after, prep)
        assert not problems, _explain(case, cmd, prep, result, problems, before, after)
    finally:
        if case.special in ("gate-deep", "gate-unreadable"):
            hc.remove_tree(tmp_path / "work")          # pytest's own clean-up recurses, and needs permissions


SEPARATE = {"legal-name", "missing-alternative", "exit1"}


@pytest.mark.parametrize("case,cmd", _params(lambda c: not c.isolate and not c.unprivileged and c.cls not in SEPARATE,
                                             rotate=True))
def test_bad_input_in_process(case, cmd, tmp_path, capfd, monkeypatch):
    """Exit 2, one stderr line naming the key, nothing written or removed."""
    _run_case(case, cmd, tmp_path, "inproc", capfd, monkeypatch)


@pytest.mark.parametrize("case,cmd", _params(lambda c: c.isolate and c.cls not in SEPARATE, rotate=True))
def test_bad_input_forked(case, cmd, tmp_path):
    """The same for inputs that hang or exhaust memory on a broken tool (fifo, /dev/zero, huge sizes)."""
    _run_case(case, cmd, tmp_path, "fork")


@pytest.fixture(scope="module")
def unprivileged():
    """The command prefix that drops every capability, or a skip saying why there is none."""
    prefix = hc.unprivileged_prefix()
    if prefix is None:
        pytest.skip("cannot run without capabilities here (no setpriv, or not allowed to drop them): a folder "
                    "nobody may read is readable to root, so the case would prove nothing")
    return prefix


@pytest.mark.parametrize("case,cmd", _params(lambda c: c.unprivileged))
def test_permission_cases_without_capabilities(case, cmd, tmp_path, unprivileged):
    """As a user whom permissions bind (root without capabilities): a folder that cannot be listed is an ERROR."""
    _run_case(case, cmd, tmp_path, "subprocess", prefix=unprivileged)


@pytest.mark.parametrize("case,cmd", [pytest.param(c, SUBPROCESS_SMOKE[c.id], id=f"{c.id}-{SUBPROCESS_SMOKE[c.id]}")
                                      for c in CASES if c.id in SUBPROCESS_SMOKE])
def test_bad_input_subprocess(case, cmd, tmp_path):
    """A few of those through the real entry point, ``python -m lincoulomb``."""
    _run_case(case, cmd, tmp_path, "subprocess")


@pytest.mark.parametrize("case,cmd", _params(lambda c: c.cls == "legal-name", rotate=True))
def test_legal_names(case, cmd, tmp_path, capfd, monkeypatch):
    """``x$^$`` and friends must work (exit 0/1, figures written, the name literal); an HTML name is
    escaped in report.md as in report.html."""
    _run_case(case, cmd, tmp_path, "inproc", capfd, monkeypatch)


@pytest.mark.parametrize("case,cmd", _params(lambda c: c.cls == "missing-alternative"))
def test_missing_alternative(case, cmd, tmp_path, capfd, monkeypatch):
    """A missing alternative: exit 0/1 (not 2), a warning naming it, and the report still written."""
    _run_case(case, cmd, tmp_path, "inproc", capfd, monkeypatch)


@pytest.mark.parametrize("case,cmd", [pytest.param(c, cmd, id=f"{c.id}-{cmd}",
                                                   marks=[pytest.mark.slow] if c.slow else [])
                                      for c in CASES if c.cls == "exit1" for cmd in c.commands])
def test_failed_simulation_one_reason_line(case, cmd, tmp_path):
    """A simulation that fails (craft collide): exit 1, at most 2 stderr lines, no CasADi WARNING(...)."""
    _run_case(case, cmd, tmp_path, "fork")


def _earlier_output_params():
    """The first two bad-input cases of each class, with a command that takes --out."""
    seen, out = {}, []
    for case in CASES:
        if case.legal or case.out_state != "absent" or case.argv is not None or case.cls in SEPARATE or case.slow:
            continue
        cmds = [c for c in case.commands if c in hc.TAKES_OUT]
        if not cmds or seen.get(case.cls, 0) >= 2:
            continue
        seen[case.cls] = seen.get(case.cls, 0) + 1
        out.append(pytest.param(case, cmds[0], id=f"{case.id}-{cmds[0]}"))
    return out


@pytest.mark.parametrize("case,cmd", _earlier_output_params())
def test_earlier_output_survives(case, cmd, tmp_path, capfd, monkeypatch):
    """--out already holds an earlier run's results: a bad input must leave every file as it was."""
    _run_case(case, cmd, tmp_path, "fork" if case.isolate else "inproc", capfd, monkeypatch, out_state="earlier")


def test_corpus_size():
    by = {}
    for c in CASES:
        by[c.cls] = by.get(c.cls, 0) + 1
    assert len(CASES) >= 150
    assert all(by.get(cls, 0) >= 1 for cls in hc.CLASSES), by
    kinds = {c.kind for c in CASES}
    assert {"tether", "invariant", "barycenter"} <= kinds


@pytest.mark.parametrize("case", [pytest.param(c, id=c.id) for c in CASES if not c.legal and 2 in c.expect])
def test_expectations_are_satisfiable(case, tmp_path):
    """The judge itself: an ideal answer (exit 2, one line naming every key and the suggestion, nothing
    written) passes, so a failure above is the tool's, not an impossible expectation."""
    cmd = case.commands[0]
    prep = hc.prepare(case, cmd, tmp_path)
    try:
        subst = {"{file}": prep.file, "{out}": str(prep.out), "{work}": str(prep.work)}

        def first(spec):
            """The first way of naming the key that an answer may print (no raw control character)."""
            options = []
            for text in spec.split("|"):
                text = text.lstrip("~")
                for key, value in subst.items():
                    text = text.replace(key, value)
                options.append(text)
            return next((o for o in options if not hc._raw_control(o)), options[0])

        names = [first(spec) for spec in case.keys]
        line = f"lincoulomb {cmd}: error: {'; '.join(names) or 'input'}: invalid"
        if case.suggest:
            line += f" (did you mean {case.suggest}?)"
        result = hc.Result(code=2, stderr=line + "\n", elapsed=0.01,
                           stdout=" ".join(first(spec) for spec in case.stdout_keys) + "\n")
        tree = hc.snapshot(tmp_path)
        assert hc.judge(case, cmd, result, tree, tree, prep) == []
    finally:
        if case.special in ("gate-deep", "gate-unreadable"):
            hc.remove_tree(tmp_path / "work")


# ------------------------------------------------------------------------------------------------------------
# the classes that need a moment rather than an input (hostile_cases.SCENARIOS)

ROOT = Path(__file__).resolve().parents[1]
SATURATED = ROOT / "designs" / "natarajan2006-saturated.toml"     # its report runs for a minute: time to signal


def _fast_design(tmp_path, name="d.toml"):
    """A fast passing two-craft design of its own (no [report] alternatives to look for)."""
    path = tmp_path / name
    path.write_text(hc.dump_toml(hc._settle_free(hc._fast(hc.T, (hc.delete, "report")))))
    return path


def _cli(*args):
    return [sys.executable, "-m", "lincoulomb", *args]


def _outside(tmp_path, *owned):
    """The tree under ``tmp_path`` without lincoulomb's own outputs ``owned`` (paths relative to it)."""
    return {k: v for k, v in hc.snapshot(tmp_path).items() if not any(k == o or k.startswith(o + "/") for o in owned)}


def test_every_scenario_class_has_its_test():
    for cls, (_, test) in hc.SCENARIOS.items():
        assert callable(globals().get(test)), (cls, test)


def test_a_design_changed_during_the_report_keeps_the_hash_of_what_was_read(tmp_path, monkeypatch, capsys):
    """The report's numbers come from the bytes read at load; its SHA-256 (report.md, metrics.json, the
    manifest) is of those bytes, not of what the file holds when the report is written."""
    import lincoulomb.report.build as build
    from lincoulomb.cli import main

    design = tmp_path / "d.toml"                              # a barycenter study: the quickest report
    design.write_text(hc.dump_toml(hc._fast(hc.B)))
    read = design.read_bytes()
    name = hc.shipped(hc.B)["name"]
    changed = read.replace(f'name = "{name}"'.encode(), b'name = "changed-meanwhile"') + b"# edited meanwhile\n"
    real = build.make_report

    def edit_then_make(evaluation, progress=None):
        design.write_bytes(changed)
        return real(evaluation, progress)

    monkeypatch.setattr(build, "make_report", edit_then_make)
    out = tmp_path / "r"
    assert main(["report", str(design), "--out", str(out), "--quiet"]) == 0
    assert capsys.readouterr().err == ""
    digest = hashlib.sha256(read).hexdigest()
    metrics = json.loads((out / "metrics.json").read_text())
    manifest = json.loads((out / "lincoulomb-manifest.json").read_text())
    assert metrics["design"] == name and metrics["design_sha256"] == digest
    assert manifest["outputs"]["report"]["designs"] == [{"file": "d.toml", "sha256": digest}]
    assert f"SHA-256 `{digest}`" in (out / "report.md").read_text()
    assert design.read_bytes() == changed                      # the user's edit is theirs: untouched


def _file_size_limit(limit):
    """A child's set-up: files at most ``limit`` bytes, a write past it failing with EFBIG (not killed)."""
    def limit_file_size():
        import resource

        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))
    return limit_file_size


WRITE_FAILURES = {
    # label: (argv after the design, stdout, stderr, what the one line names, the outputs that may appear)
    "file-too-large": (["simulate", "{design}", "--out", "{tmp}/sim", "--orbits", "0.2"], None, subprocess.PIPE,
                       ("could not write output", "{tmp}/sim/", "File too large"), ()),
    "stdout-full": (["check", "{design}", "--json"], "/dev/full", subprocess.PIPE,
                    ("could not write output", "stdout", "No space left on device"), ()),
    "stdout-full-files-written": (["simulate", "{design}", "--out", "{tmp}/sim", "--json", "--orbits", "0.2"],
                                  "/dev/full", subprocess.PIPE, ("could not write output", "stdout"), ("sim",)),
    "stderr-full": (["check", "{tmp}/missing.toml"], None, "/dev/full", (), ()),
    "junit-too-large": (["check", "{design}", "--junit", "{tmp}/results.xml"], None, subprocess.PIPE,
                        ("could not write output", "{tmp}/results.xml", "File too large"), ()),
}


#: Cases that add nothing the others do not show, left to -m slow.
SLOW_WRITE_FAILURES = ("junit-too-large", "stdout-full-files-written")


@pytest.mark.parametrize("label", [pytest.param(k, marks=[pytest.mark.slow] if k in SLOW_WRITE_FAILURES else [])
                                   for k in WRITE_FAILURES])
def test_a_refused_write_exits_4_naming_the_path(label, tmp_path):
    """Exit 4 (neither 1, a failed requirement, nor 2, bad input), one line naming what could not be written,
    nothing half-written and nothing else touched."""
    argv, stdout, stderr, named, owned = WRITE_FAILURES[label]
    design = _fast_design(tmp_path)
    if label == "junit-too-large":                          # three designs' testcases: past the 4 KiB limit
        for k in range(3):
            _fast_design(tmp_path, f"more{k}.toml")
        argv = ["check", str(tmp_path), "--junit", "{tmp}/results.xml"]
    argv = [a.format(design=design, tmp=tmp_path) for a in argv]
    before = hc.snapshot(tmp_path)
    with contextlib.ExitStack() as stack:
        out = stack.enter_context(open(stdout, "w")) if stdout else subprocess.DEVNULL
        err = stack.enter_context(open(stderr, "w")) if isinstance(stderr, str) else stderr
        proc = subprocess.run(_cli(*argv), cwd=tmp_path, stdout=out, stderr=err, env=hc.child_env(), timeout=300,
                              preexec_fn=_file_size_limit(1024) if "too-large" in label else None)
    assert proc.returncode == 4, proc.stderr
    if named:
        lines = proc.stderr.decode().splitlines()
        assert len(lines) == 1 and all(n.format(tmp=tmp_path) in lines[0] for n in named), lines
    assert _outside(tmp_path, *owned) == before                 # no temporary leftovers, nothing else changed
    if owned:                                                   # the files are complete: only stdout failed
        assert {"metrics.json", "response.png", "lincoulomb-manifest.json"} <= {p.name for p in (tmp_path / "sim").iterdir()}


def test_a_folder_that_cannot_be_written_exits_4_naming_it(tmp_path, unprivileged):
    locked = tmp_path / "locked"
    locked.mkdir()
    os.chmod(locked, 0o555)
    design = _fast_design(tmp_path)
    before = hc.snapshot(tmp_path)
    proc = subprocess.run([*unprivileged, *_cli("simulate", str(design), "--out", str(locked / "sim"))],
                          cwd=tmp_path, capture_output=True, text=True, env=hc.child_env(), timeout=300)
    assert proc.returncode == 4 and proc.stderr.count("\n") == 1, proc.stderr
    assert "could not write output" in proc.stderr and str(locked) in proc.stderr and "Permission denied" in proc.stderr
    assert hc.snapshot(tmp_path) == before


@pytest.mark.parametrize("moment", ["after", "before"])
def test_a_signal_after_publishing_says_the_new_results_stand(moment, tmp_path, monkeypatch, capsys):
    """SIGTERM just after the new results are in place: the line says they are (exit 143); just before: the
    previous results stay and the line says so."""
    from lincoulomb.cli import main
    from lincoulomb.core import output

    design = _fast_design(tmp_path)
    out = tmp_path / "sim"
    assert main(["simulate", str(design), "--out", str(out), "--orbits", "0.2"]) == 0
    previous = {p.name: p.read_bytes() for p in out.iterdir()}
    capsys.readouterr()
    real = output.OutputDirectory.publish

    def publish_and_signal(self, files):
        if moment == "before":
            os.kill(os.getpid(), signal.SIGTERM)
        path = real(self, files)
        os.kill(os.getpid(), signal.SIGTERM)
        return path

    monkeypatch.setattr(output.OutputDirectory, "publish", publish_and_signal)
    assert main(["simulate", str(design), "--out", str(out), "--orbits", "0.3"]) == 143
    err = capsys.readouterr().err
    now = {p.name: p.read_bytes() for p in out.iterdir()}
    if moment == "after":
        assert err == f"lincoulomb simulate: terminated after writing the new results to {out}\n"
        assert now != previous and set(now) == set(previous)
    else:
        assert err == f"lincoulomb simulate: terminated; {out} was left as it was\n"
        assert now == previous
    assert sorted(p.name for p in tmp_path.iterdir()) == ["d.toml", "sim"]


def test_sighup_ends_the_run_like_sigterm(tmp_path):
    out = tmp_path / "report"
    proc = subprocess.Popen(_cli("report", str(SATURATED), "--out", str(out), "--quiet"), stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, env=hc.child_env())
    time.sleep(1.0)
    proc.send_signal(signal.SIGHUP)
    _, err = proc.communicate(timeout=300)
    assert proc.returncode == 129 and err == f"lincoulomb report: terminated (SIGHUP); {out} was left as it was\n"
    assert list(tmp_path.iterdir()) == []                    # no .report.lincoulomb-tmp-*, no lock


def test_a_lock_left_by_a_killed_run_is_taken_over(tmp_path, capsys):
    from lincoulomb.cli import main

    out = tmp_path / "report"
    proc = subprocess.Popen(_cli("report", str(SATURATED), "--out", str(out), "--quiet"), stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, env=hc.child_env())
    lock = tmp_path / ".report.lincoulomb-lock"
    deadline = time.monotonic() + 60
    while not lock.exists() and time.monotonic() < deadline:
        time.sleep(0.05)
    proc.kill()
    proc.wait()
    assert lock.exists() and lock.stat().st_size == 0          # what SIGKILL leaves, every time
    design = _fast_design(tmp_path)
    assert main(["simulate", str(design), "--out", str(out), "--orbits", "0.2"]) == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["d.toml", "report"]    # taken over, then removed


#: What runs before the entry point: importing the package itself (one line and a lazy table).
_BEFORE_ENTRY = ("lincoulomb/__init__.py", "lincoulomb/core/__init__.py", "lincoulomb/core/lazy.py")


def _our_traceback(err):
    """A traceback (or an "Exception ignored" report) through lincoulomb's code once its entry point runs; one
    from the interpreter's own start-up (site, runpy, importing the package) is not lincoulomb's to prevent."""
    frames = re.findall(r'File "([^"]+)"', err)
    return any("/lincoulomb/" in f and not f.endswith(_BEFORE_ENTRY) for f in frames)


@pytest.mark.parametrize("tries", [pytest.param(12, id="12"), pytest.param(60, id="60", marks=pytest.mark.slow)])
def test_an_early_ctrl_c_prints_no_traceback(tries, tmp_path):
    """Ctrl-C at random moments of a short run's first 150 ms: exit 130 with one line, or the verdict."""
    design = _fast_design(tmp_path)
    rng = random.Random(2024)
    for _ in range(tries):
        proc = subprocess.Popen(_cli("check", str(design)), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                                text=True, env=hc.child_env())
        time.sleep(rng.uniform(0.0, 0.15))
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=120)
        assert not _our_traceback(err), err
        if proc.returncode == 130 and "Traceback" not in err:
            assert err == "lincoulomb check: interrupted\n", err
        else:
            assert proc.returncode in (0, -signal.SIGINT) or "Traceback" in err, (proc.returncode, err)


def test_a_library_warning_is_one_line(tmp_path, monkeypatch, capsys):
    """A library's warning (matplotlib's tight layout, which an extreme --alpha gives on some machines) is said
    in one line naming the library, without its path or category."""
    import lincoulomb.tether.plots as plots
    from lincoulomb.cli import main

    real = plots.rootlocus_figure
    where = os.path.join(os.path.dirname(os.__file__), "site-packages", "matplotlib", "layout_engine.py")

    def warn_then_draw(*args, **kwargs):
        warnings.warn_explicit("Tight layout not applied. tight_layout cannot make Axes height small enough to "
                               "accommodate all Axes decorations.", UserWarning, where, 190,
                               module="matplotlib.layout_engine")
        return real(*args, **kwargs)

    monkeypatch.setattr(plots, "rootlocus_figure", warn_then_draw)
    design = _fast_design(tmp_path)
    assert main(["rootlocus", str(design), "--alpha", "300", "--out", str(tmp_path / "rl")]) == 0
    err = capsys.readouterr().err
    assert err == ("lincoulomb rootlocus: warning from matplotlib: Tight layout not applied. tight_layout cannot make "
                   "Axes height small enough to accommodate all Axes decorations.\n")


def test_an_alternative_listed_twice_is_compared_once(tmp_path):
    """``[report] alternatives = ["self.toml", "./self.toml"]``: one file, one row (the report's comparison is
    the corpus case alternatives-dedup-self-twice, under -m slow)."""
    from lincoulomb.design import load_design
    from lincoulomb.tether.analysis import load_alternatives

    design = tmp_path / "self.toml"
    design.write_text(hc.dump_toml(hc._fast(hc.T, (hc.set_, "report.alternatives", ["self.toml", "./self.toml"]))))
    loaded, missing = load_alternatives(load_design(design, "tether"), load_design)
    assert [name for name, _ in loaded] == ["self.toml"] and missing == ()
