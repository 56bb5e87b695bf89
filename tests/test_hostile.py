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

import hashlib
import json
import os
import random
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
