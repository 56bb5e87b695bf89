"""The persistent cache of compiled functions: hits equal fresh builds bit for bit, damaged entries are rebuilt,
concurrent writers both succeed, --no-cache writes nothing, an unwritable cache costs one warning."""

import math
import os
import subprocess
import sys

import numpy as np
import pytest

from lincoulomb.core import cache, codegen

pytestmark = pytest.mark.skipif(codegen.compiler() is None, reason="no C compiler on this machine")


def _function(k=3.0):
    import casadi as ca

    x = ca.SX.sym("x", 3)
    return ca.Function("cached_probe", [x], [ca.vertcat(ca.sin(k * x[0]) * x[1], ca.exp(-x[2]) + x[0] ** 2, x[2] / 7)])


#: A new process that compiles (or loads) `_function()` and prints its value at (0.3, -1.7, 2.2).
PROBE = ("import numpy as np; from lincoulomb.core.codegen import compiled; import casadi as ca; "
         "x = ca.SX.sym('x', 3); f = ca.Function('cached_probe', [x], [ca.vertcat(ca.sin(3.0 * x[0]) * x[1], "
         "ca.exp(-x[2]) + x[0] ** 2, x[2] / 7)]); print(repr(np.asarray(compiled(f)([0.3, -1.7, 2.2])).ravel().tolist()))")


@pytest.fixture
def fresh(tmp_path, monkeypatch):
    """An empty cache directory and an empty in-process table of loaded libraries."""
    monkeypatch.setenv("LINCOULOMB_CACHE_DIR", str(tmp_path / "cache"))
    monkeypatch.delenv("LINCOULOMB_NO_CACHE", raising=False)
    monkeypatch.setattr(codegen, "_LOADED", {})
    return tmp_path / "cache"


def _entries(folder):
    return sorted(p.name for p in folder.glob("lc-*.so")) if folder.exists() else []


def test_a_hit_gives_the_numbers_of_a_fresh_build_bit_for_bit(fresh, monkeypatch):
    x = np.array([0.3, -1.7, 2.2])
    first = np.asarray(codegen.compiled(_function())(x))
    assert len(_entries(fresh)) == 1
    monkeypatch.setattr(codegen, "_LOADED", {})                       # a new process: from the cache
    calls, run = [], subprocess.run
    monkeypatch.setattr(codegen.subprocess, "run", lambda *a, **k: calls.append(a) or run(*a, **k))
    second = np.asarray(codegen.compiled(_function())(x))
    assert not [c for c in calls if "-shared" in c[0]]                # loaded, not compiled again
    np.testing.assert_array_equal(first, second)
    np.testing.assert_array_equal(second, np.asarray(_function()(x)))  # and the same as CasADi's own VM


@pytest.mark.parametrize("damage", ["corrupt", "truncate", "foreign"])
def test_a_damaged_entry_is_rebuilt_never_trusted(fresh, monkeypatch, damage):
    codegen.compiled(_function())
    (entry,) = fresh.glob("lc-*.so")

    def replace(path, data):                # a new file (this process has the old one loaded)
        temporary = path.with_name("damage.tmp")
        temporary.write_bytes(data)
        os.replace(temporary, path)

    if damage == "corrupt":
        data = bytearray(entry.read_bytes())
        data[len(data) // 2] ^= 0xFF
        replace(entry, bytes(data))
    elif damage == "truncate":
        replace(entry, entry.read_bytes()[:100])
    else:                                   # bytes that are no library, with a matching hash: they fail to load
        import hashlib

        replace(entry, b"not a shared library")
        replace(entry.with_suffix(".sha256"), hashlib.sha256(b"not a shared library").hexdigest().encode())
    # a new process (this one has the library loaded already)
    out = subprocess.run([sys.executable, "-c", PROBE], capture_output=True, text=True, timeout=120,
                         env=dict(os.environ, LINCOULOMB_CACHE_DIR=str(fresh)))
    assert out.returncode == 0 and not out.stderr, out.stderr
    x = np.array([0.3, -1.7, 2.2])
    assert out.stdout.strip() == repr(np.asarray(_function()(x)).ravel().tolist())
    assert _entries(fresh) == [entry.name] and entry.read_bytes()[:4] == b"\x7fELF"      # rebuilt in place


def test_two_processes_filling_the_cache_at_once_both_succeed(fresh):
    code = PROBE
    env = dict(os.environ, LINCOULOMB_CACHE_DIR=str(fresh))
    procs = [subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env,
                              text=True) for _ in range(2)]
    outs = [p.communicate(timeout=120) for p in procs]
    assert all(p.returncode == 0 for p in procs), outs
    assert outs[0][0] == outs[1][0] and not outs[0][1] and not outs[1][1]
    assert len(_entries(fresh)) == 1 and not list(fresh.glob(".lincoulomb-tmp-*"))


def test_no_cache_writes_nothing(fresh, monkeypatch):
    monkeypatch.setenv("LINCOULOMB_NO_CACHE", "1")
    x = np.array([0.3, -1.7, 2.2])
    np.testing.assert_array_equal(np.asarray(codegen.compiled(_function())(x)), np.asarray(_function()(x)))
    assert not fresh.exists()


def test_an_unwritable_cache_costs_one_warning_and_changes_no_verdict(tmp_path, monkeypatch, capsys):
    blocked = tmp_path / "file"
    blocked.write_text("not a directory")
    monkeypatch.setenv("LINCOULOMB_CACHE_DIR", str(blocked / "cache"))
    monkeypatch.setattr(codegen, "_LOADED", {})
    monkeypatch.setattr(cache, "_warned", False)
    x = np.array([0.3, -1.7, 2.2])
    for k in (3.0, 4.0):
        out = np.asarray(codegen.compiled(_function(k))(x))
        np.testing.assert_array_equal(out, np.asarray(_function(k)(x)))
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "cache" in err[0] and str(blocked) in err[0]
    assert blocked.read_text() == "not a directory"


def test_the_cache_keeps_its_size_and_touches_nothing_else(fresh, monkeypatch):
    fresh.mkdir(parents=True)
    mine = fresh / "notes.txt"
    mine.write_text("mine")
    for k in (1.0, 2.0, 3.0):
        codegen.compiled(_function(k))
    sizes = [p.stat().st_size for p in fresh.glob("lc-*.so")]
    cache._trim(fresh, limit=sum(sizes) - 1)          # one over: the least recently used goes
    assert len(_entries(fresh)) == 2
    info = cache.info()
    assert info.entries == 2 and info.directory == fresh
    assert cache.clear() == 2 and _entries(fresh) == [] and mine.read_text() == "mine"


def test_cache_info_and_clear_on_the_command_line(fresh, capsys):
    from lincoulomb.cli import main

    codegen.compiled(_function())
    assert main(["cache", "info"]) == 0
    assert "1 entries" in capsys.readouterr().out
    assert main(["cache", "clear"]) == 0 and _entries(fresh) == []


def test_the_gate_notes_each_designs_seconds_and_a_bad_note_changes_nothing(fresh, tmp_path):
    from lincoulomb.design.gate import SECONDS_NOTE, expected_seconds

    from test_gate import gate_folder

    def check(*args):
        return subprocess.run([sys.executable, "-m", "lincoulomb", "check", str(folder), *args], capture_output=True,
                              text=True, timeout=600, env=dict(os.environ, LINCOULOMB_CACHE_DIR=str(fresh)))

    folder = gate_folder(tmp_path)
    designs = sorted(folder.glob("*.toml"))
    assert expected_seconds(designs) == [math.inf] * len(designs)          # never judged: first in line
    first = check()
    note = cache.read_note(SECONDS_NOTE)
    judged = [p for p in designs if str(p.resolve()) in note]
    assert judged and all(note[str(p.resolve())] > 0 for p in judged)
    assert expected_seconds(judged) == [note[str(p.resolve())] for p in judged]
    for damage in (b"\x00not json", b"[1, 2]", b'{"' + str(designs[0].resolve()).encode() + b'": "soon"}'):
        (fresh / f"lc-note-{SECONDS_NOTE}.json").write_bytes(damage)
        again = check("-j", "2")
        assert (again.returncode, again.stdout) == (first.returncode, first.stdout)
    assert cache.clear() == 0 and not list(fresh.glob("lc-note-*"))        # clear takes the notes too


def test_no_cache_writes_no_note(fresh, monkeypatch, tmp_path):
    from lincoulomb.cli import main

    from test_gate import gate_folder

    monkeypatch.setenv("LINCOULOMB_NO_CACHE", "1")
    main(["check", str(gate_folder(tmp_path))])
    assert not fresh.exists()
