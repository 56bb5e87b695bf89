"""Property tests of lincoulomb's design-file loader on random mutations of the shipped designs.

Each example takes a shipped design, applies one to three random mutations to its parsed form
(delete, rename or duplicate a key, change a value's type, extreme floats incl. subnormals and
1e308, huge integers, deep nesting, unicode and control characters in strings and keys, a table
replaced by a scalar), writes it back as TOML and sometimes also mutates the text (a BOM, stray
bytes, a deleted or duplicated line, truncation). Then:

* `test_loader_fuzz`: ``load_design(path)`` returns, or raises `DesignFileError` whose message is one
  line; any other exception fails (so does a RuntimeWarning: it would be an extra stderr line). When
  the only mutation changed the type of one key's value (a number into a string, a table into a
  number, a finite into an infinite float, ...), the error must be raised and name that key. When the
  only mutation replaced one value, an error must blame a key the user can write (``section.key`` of
  the schema, the mutated key, or the file), never an internal name (``formation.separation``,
  ``max_abs_charge``).
* `test_cli_check_fuzz`: the full ``lincoulomb check`` on the mutated tether design, in a forked copy
  of this process (fast, with a timeout and a memory limit): exit 0, 1 or 2, never 3, no hang, exactly
  one stderr line when 2.

Example counts: a few thousand by default (the "hostile" settings profile), 10^5 under the ``slow``
marker (``python -m pytest -m slow test_loader_fuzz.py``). Set HYPOTHESIS_PROFILE=hostile-quick for a
smoke run.

    python test_loader_fuzz.py --survey 2000     # tally what the loader raises, without stopping
"""

import contextlib
import copy
import dataclasses
import importlib
import math
import os
import signal
import sys
import tempfile
import warnings
from collections import Counter
from pathlib import Path

import pytest
from hypothesis import HealthCheck, Phase, given, settings
from hypothesis import strategies as st

sys.path.insert(0, str(Path(__file__).resolve().parent))
import hostile_cases as hc  # noqa: E402

#: Where the loader and its error class live ("module:attribute"): the fixed package may move them.
LOADER = os.environ.get("HOSTILE_LOADER", "lincoulomb.design:load_design")
ERROR = os.environ.get("HOSTILE_ERROR", "lincoulomb.core.errors:DesignFileError")


def _resolve(spec):
    module, attr = spec.split(":")
    return getattr(importlib.import_module(module), attr)


load_design = _resolve(LOADER)
DesignFileError = _resolve(ERROR)

settings.register_profile("hostile", max_examples=1000, deadline=None, print_blob=True,
                          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large,
                                                 HealthCheck.filter_too_much])
settings.register_profile("hostile-quick", parent=settings.get_profile("hostile"), max_examples=200)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "hostile"))

#: Examples of the CLI variant (each may run a full check, about half a second): a fiftieth of the loader's.
CLI_EXAMPLES = max(20, settings().max_examples // 50)
SLOW_EXAMPLES = 100_000
LOAD_TIMEOUT = 10.0

DOCS = {name: hc.shipped(name) for name in hc.shipped_names()}
TETHER = [n for n, d in DOCS.items() if hc._kind_of(d) == "tether"]
VALID_KEYS = sorted({k for kind in hc.SCHEMA.values() for keys in kind.values() for k in keys})


class Raw:
    """Pre-rendered TOML for a value (deep nestings the recursive writer would choke on)."""

    def __init__(self, text, kind):
        self.text, self.kind = text, kind

    def __toml__(self):
        return self.text

    def __repr__(self):
        return f"Raw({self.text[:40]!r}{'...' if len(self.text) > 40 else ''})"


# ------------------------------------------------------------------------------------------------------------
# strategies

EXTREME_FLOATS = [0.0, -0.0, 5e-324, -5e-324, 2.2250738585072014e-308, 1e-300, 1e-200, 1e-30, 1e-9, 1e-3, 0.5,
                  1.0, -1.0, 9.0, 12.0, 25.0, -30.0, 1e3, 6378136.0, 6378137.0, 1e9, 1e103, 1e154, 1e200, 1e300,
                  1.7976931348623157e308, -1.7976931348623157e308, math.inf, -math.inf, math.nan]
HUGE_INTS = [0, 1, -1, 2, 7, 8, 10**8, 10**9, 2**31, 2**53 + 1, 2**63 - 1, 2**63, -2**63, 10**30, 10**100]
SPECIAL_STRINGS = ["", " ", ".", "..", "../x", "/etc/passwd", "a/b", "a\\b", "a\nb", "a\rb", "a\u0000b", "\u001b[31m",
                   "x$^$", "$x_{$", "<img onerror=alert(1)>", "pd", "lqr", "PD", "exact", "linearized", "idas",
                   "cvodes", "paper", "max-separation", "natarajan2006-optimum.toml", "missing.toml", "\ufeff",
                   "\u202e", "\u2028", "1e308", "nan", "12", "true"]

any_char = st.characters(min_codepoint=0, max_codepoint=0x10FFFF, blacklist_categories=("Cs",))
strings = st.one_of(st.sampled_from(SPECIAL_STRINGS), st.text(any_char, max_size=24))
floats = st.one_of(st.sampled_from(EXTREME_FLOATS), st.floats(allow_nan=True, allow_infinity=True),
                   st.floats(min_value=-1e3, max_value=1e3))
ints = st.one_of(st.sampled_from(HUGE_INTS), st.integers(min_value=-(2**70), max_value=2**70))
leaves = st.one_of(floats, ints, st.booleans(), strings, st.dates(), st.datetimes())
values = st.recursive(leaves, lambda inner: st.one_of(st.lists(inner, max_size=5),
                                                      st.dictionaries(strings, inner, max_size=3)),
                      max_leaves=12)


def _typo(draw, key):
    """A near miss of ``key``: swap, drop, double, change case, insert a character."""
    if not key:
        return "x"
    i = draw(st.integers(0, len(key) - 1))
    how = draw(st.sampled_from(["swap", "drop", "double", "case", "insert", "suffix"]))
    if how == "swap" and len(key) > 1:
        j = min(i + 1, len(key) - 1)
        i = j - 1
        return key[:i] + key[j] + key[i] + key[j + 1:]
    if how == "drop" and len(key) > 1:
        return key[:i] + key[i + 1:]
    if how == "double":
        return key[:i] + key[i] + key[i:]
    if how == "case":
        return key[:i] + key[i].swapcase() + key[i + 1:]
    if how == "insert":
        return key[:i] + draw(any_char) + key[i:]
    return key + draw(st.sampled_from(["_", "s", "\n", "\r", " ", "\u200b", "_m"]))


def _paths(doc, prefix=()):
    """Every key path of ``doc`` (into tables, not into arrays)."""
    out = []
    for k, v in doc.items():
        out.append(prefix + (k,))
        if isinstance(v, dict):
            out += _paths(v, prefix + (k,))
    return out


def _at(doc, path):
    d = doc
    for p in path[:-1]:
        d = d[p]
    return d


def type_class(v):
    if isinstance(v, bool):
        return "bool"
    if isinstance(v, (int, float)):
        return "number" if (isinstance(v, int) or math.isfinite(v)) else "nonfinite"
    if isinstance(v, str):
        return "string"
    if isinstance(v, (list, tuple)):
        return "list"
    if isinstance(v, dict):
        return "table"
    if isinstance(v, Raw):
        return v.kind
    return "date"


@dataclasses.dataclass
class Example:
    base: str
    ops: list
    data: bytes
    retyped: str = None      # "section.key" whose value changed type class (the only mutation), else None
    revalued: str = None     # "section.key" whose value was replaced (the only mutation), else None
    kind: str = None         # the kind of the mutated design

    def __repr__(self):
        return f"Example(base={self.base!r}, ops={self.ops!r}, retyped={self.retyped!r}, text={self.data[:1500]!r})"


@st.composite
def mutated(draw, bases=None):
    base = draw(st.sampled_from(bases or sorted(DOCS)))
    doc = copy.deepcopy(DOCS[base])
    ops = []
    retyped = []
    for _ in range(draw(st.sampled_from([1, 1, 1, 1, 2, 2, 3]))):
        paths = _paths(doc)
        if not paths:
            break
        path = draw(st.sampled_from(paths))
        parent, key = _at(doc, path), path[-1]
        op = draw(st.sampled_from(["delete", "rename", "duplicate", "set", "set", "set", "add", "nest", "scalar"]))
        if op == "delete":
            del parent[key]
        elif op == "rename":
            mode = draw(st.sampled_from(["typo", "typo", "random", "valid"]))
            new = _typo(draw, key) if mode == "typo" else draw(strings if mode == "random" else
                                                                st.sampled_from(VALID_KEYS))
            items = [(new if k == key else k, v) for k, v in parent.items()]
            parent.clear()
            parent.update(items)
            op = f"rename->{new!r}"
        elif op == "duplicate":           # the key (and value) copied into another table
            tables = [p for p in paths if isinstance(_at(doc, p)[p[-1]], dict)] + [()]
            target = draw(st.sampled_from(tables))
            dest = doc if target == () else _at(doc, target)[target[-1]]
            if dest is not parent:
                dest[key] = copy.deepcopy(parent[key])
            op = f"duplicate->{'.'.join(target) or '(top)'}"
        elif op == "set":
            old = parent[key]
            if isinstance(old, list) and old and draw(st.booleans()):     # one element of an array
                new = list(old)
                new[draw(st.integers(0, len(old) - 1))] = draw(st.one_of(floats, ints, leaves))
            else:
                new = draw(st.one_of(floats, floats, ints, values))
            parent[key] = new
            if type_class(new) != type_class(old):
                retyped.append(".".join(path))
            op = f"set {new!r}"[:200]
        elif op == "add":
            tables = [p for p in paths if isinstance(_at(doc, p)[p[-1]], dict)] + [()]
            target = draw(st.sampled_from(tables))
            dest = doc if target == () else _at(doc, target)[target[-1]]
            mode = draw(st.sampled_from(["typo", "random", "valid"]))
            new = _typo(draw, key) if mode == "typo" else draw(strings if mode == "random" else
                                                                st.sampled_from(VALID_KEYS))
            dest[new] = draw(values)
            op = f"add {'.'.join(target)}.{new!r}"
        elif op == "nest":
            depth = draw(st.sampled_from([2, 5, 50, 400, 1500, 3000]))
            old = parent[key]
            inner = hc.toml_value(old) if not isinstance(old, dict) else "1.0"
            if draw(st.booleans()):
                parent[key] = Raw("[" * depth + inner + "]" * depth, "list")
            else:
                parent[key] = Raw("{a = " * depth + inner + "}" * depth, "table")
            # a nesting too deep for the parser can only be blamed on the file, not on the key
            if depth <= 50 and type_class(parent[key]) != type_class(old):
                retyped.append(".".join(path))
            op = f"nest {depth} ({parent[key].kind})"
        elif op == "scalar":
            old = parent[key]
            parent[key] = draw(leaves)
            if type_class(parent[key]) != type_class(old):
                retyped.append(".".join(path))
            op = f"scalar {parent[key]!r}"[:200]
        ops.append((".".join(path), op))
    data = hc.dump_toml(doc).encode("utf-8")
    if draw(st.integers(0, 5)) == 0:
        data = _text_mutation(draw, data)
        ops.append(("(text)", "mutated"))
    single = retyped[0] if len(ops) == 1 and len(retyped) == 1 else None
    revalued = ops[0][0] if len(ops) == 1 and ops[0][1].startswith(("set", "scalar", "nest")) else None
    return Example(base=base, ops=ops, data=data, retyped=single, revalued=revalued, kind=hc._kind_of(doc))


def _text_mutation(draw, data):
    how = draw(st.sampled_from(["bom", "bytes", "delete-line", "duplicate-line", "truncate", "crlf"]))
    lines = data.split(b"\n")
    if how == "bom":
        return b"\xef\xbb\xbf" + data
    if how == "bytes":
        at = draw(st.integers(0, len(data)))
        return data[:at] + draw(st.binary(min_size=1, max_size=8)) + data[at:]
    if how == "delete-line" and lines:
        i = draw(st.integers(0, len(lines) - 1))
        return b"\n".join(lines[:i] + lines[i + 1:])
    if how == "duplicate-line" and lines:
        i = draw(st.integers(0, len(lines) - 1))
        return b"\n".join(lines[:i + 1] + lines[i:])
    if how == "truncate":
        return data[:draw(st.integers(0, len(data)))]
    return data.replace(b"\n", b"\r\n")


# ------------------------------------------------------------------------------------------------------------
# properties

class _Hang(BaseException):
    pass


def _alarm(signum, frame):
    raise _Hang()


@contextlib.contextmanager
def _time_limit(seconds):
    old = signal.signal(signal.SIGALRM, _alarm)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)


def valid_field(kind, field, mutated):
    """A blamed field must be a key the user can write: ``section.key`` of the schema, a section, ``name``,
    the mutated key itself (or a key under it), or the file."""
    schema = hc.SCHEMA.get(kind, {})
    ok = set(schema.get("", []))
    ok |= {f"{s}.{k}" for s, keys in schema.items() if s for k in keys}
    for part in str(field).split(" or "):
        part = part.strip()
        if part in ok or part == mutated or part.startswith(mutated + ".") or part.endswith(hc.DESIGN_FILE):
            continue
        return False
    return True


def outcome(example):
    """("ok" | "error" | "exception" | "hang" | "warning", detail) of loading the example."""
    with tempfile.TemporaryDirectory(prefix="hostile-fuzz-") as tmp:
        designs = Path(tmp) / "designs"
        designs.mkdir()
        path = designs / hc.DESIGN_FILE
        path.write_bytes(example.data)
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            try:
                with _time_limit(LOAD_TIMEOUT):
                    load_design(path)
            except _Hang:
                return "hang", f"load_design took over {LOAD_TIMEOUT:g} s"
            except DesignFileError as exc:
                message = str(exc)
                if len(message.splitlines()) != 1:
                    return "multiline", message
                field = getattr(exc, "field", None)
                if example.revalued and field is not None and not valid_field(example.kind, field,
                                                                              example.revalued):
                    return "internal-name", f"blames {field!r}, not a design-file key ({message})"
                return "error", message
            except BaseException as exc:    # noqa: BLE001 - anything else is a finding
                if isinstance(exc, KeyboardInterrupt):
                    raise
                return "exception", f"{type(exc).__module__}.{type(exc).__name__}: {str(exc)[:300]}"
            finally:
                runtime = [w for w in caught if issubclass(w.category, RuntimeWarning)]
            if runtime:
                w = runtime[0]
                return "warning", f"{w.category.__name__}: {w.message} ({Path(w.filename).name}:{w.lineno})"
        return "ok", ""


def check_loader(example):
    kind, detail = outcome(example)
    # one assert per kind of failure: hypothesis reports each distinct one (they differ by line)
    assert kind != "exception", f"not a DesignFileError: {detail}"
    assert kind != "multiline", f"the DesignFileError message is not one line: {detail!r}"
    assert kind != "hang", detail
    assert kind != "warning", f"a RuntimeWarning (an extra stderr line in the CLI): {detail}"
    assert kind != "internal-name", detail
    assert kind in ("ok", "error"), f"{kind}: {detail}"
    if example.retyped:
        assert kind == "error", f"{example.retyped} changed type but the design loaded"
        assert hc._named(example.retyped, detail), f"error does not name {example.retyped}: {detail!r}"


@given(mutated())
def test_loader_fuzz(example):
    check_loader(example)


@pytest.mark.slow
@settings(max_examples=SLOW_EXAMPLES)
@given(mutated())
def test_loader_fuzz_slow(example):
    check_loader(example)


def check_cli(example):
    with tempfile.TemporaryDirectory(prefix="hostile-fuzz-cli-") as tmp:
        root = Path(tmp)
        work = root / "work"
        (work / "designs").mkdir(parents=True)
        path = work / "designs" / hc.DESIGN_FILE
        path.write_bytes(example.data)
        for name in hc.shipped_names():
            (work / "designs" / name).write_bytes((hc.DESIGNS / name).read_bytes())
        prep = hc.Prepared(root=root, work=work, design=str(path), out=root / "out", argv=["check", str(path)],
                           file=path.name)
        result = hc.run_forked(prep, timeout=30.0)
    assert not result.timed_out, "check hung (over 30 s)"
    assert not result.crashed, f"{result.crashed}: {result.stderr[-2000:]}"
    assert result.code in (0, 1, 2), f"exit {result.code}: {result.stderr[-2000:]}"
    lines = hc._stderr_lines(result.stderr)
    if result.code == 2:
        assert len(lines) == 1, f"exit 2 with {len(lines)} stderr lines: {result.stderr[-2000:]!r}"
    assert "Traceback" not in result.stderr, result.stderr[-2000:]


@settings(max_examples=CLI_EXAMPLES)
@given(mutated(bases=TETHER))
def test_cli_check_fuzz(example):
    check_cli(example)


@pytest.mark.slow
@settings(max_examples=SLOW_EXAMPLES // 10)
@given(mutated(bases=TETHER))
def test_cli_check_fuzz_slow(example):
    check_cli(example)


# ------------------------------------------------------------------------------------------------------------

def survey(n, seed=0):
    """Tally the loader's outcomes on ``n`` random examples (no shrinking, no stopping)."""
    tally, examples = Counter(), {}

    @settings(max_examples=n, database=None, phases=[Phase.generate], derandomize=seed == 0)
    @given(mutated())
    def run(example):
        kind, detail = outcome(example)
        if kind not in ("ok", "error") or (example.retyped and (kind != "error" or not hc._named(example.retyped,
                                                                                                 detail))):
            label = kind if kind not in ("ok", "error") else "retyped key not blamed"
            sig = f"{label}: {detail.split(':')[0] if kind == 'exception' else detail[:90]}"
            if kind == "exception":
                sig = f"{label}: {detail[:120]}"
            tally[sig] += 1
            examples.setdefault(sig, example)
        else:
            tally[kind] += 1

    run()
    return tally, examples


if __name__ == "__main__":
    import argparse
    p = argparse.ArgumentParser(description="tally the loader's outcomes on random mutations")
    p.add_argument("--survey", type=int, default=1000)
    a = p.parse_args()
    tally, examples = survey(a.survey)
    for sig, count in tally.most_common():
        print(f"{count:6d}  {sig}")
        if sig in examples:
            print(f"        e.g. {examples[sig].base} {examples[sig].ops}")
