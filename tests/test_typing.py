"""The package type-checks with mypy, and a user's script over the public API type-checks with ``mypy --strict``.

The user's view is an installed package: mypy follows lincoulomb's modules silently (their own
errors are the package test's business), and reports what the user's code meets: untyped calls,
names a type checker cannot see, ``Any`` where a class should be.
"""

import re
from pathlib import Path


ROOT = Path(__file__).resolve().parents[1]


def _mypy(*args):
    from mypy import api

    return api.run(list(args))


def test_mypy_finds_no_issue(tmp_path):
    stdout, stderr, status = _mypy("--config-file", str(ROOT / "pyproject.toml"), "--cache-dir", str(tmp_path),
                                   str(ROOT / "lincoulomb"))
    assert status == 0, stdout + stderr


def test_a_users_script_over_every_public_name_type_checks_strictly(strict_mypy_cache):
    import lincoulomb

    script = ROOT / "tests" / "typed" / "user_script.py"
    text = script.read_text()
    assert all(re.search(rf"\blc\.{re.escape(name)}\b", text) for name in lincoulomb.__all__), \
        "the script must use every name of lincoulomb.__all__"
    stdout, stderr, status = _mypy("--strict", "--follow-imports=silent", "--cache-dir", str(strict_mypy_cache), str(script))
    assert status == 0, stdout + stderr
    revealed = dict(re.findall(r"user_script\.py:(\d+): note: Revealed type is \"([^\"]+)\"", stdout))
    lines = text.splitlines()
    shown = {lines[int(n) - 1].strip(): kind for n, kind in revealed.items()}
    assert shown == {"reveal_type(f)": "lincoulomb.tether.formation.TwoCraftFormation",
                     "reveal_type(design)": "lincoulomb.tether.params.TetherDesign",
                     "reveal_type(evaluation)": "lincoulomb.design.evaluation.Evaluation",
                     "reveal_type(history)": "lincoulomb.core.history.TimeHistory",
                     "reveal_type(loaded)": "lincoulomb.tether.params.TetherDesign"}


def test_the_examples_type_check_strictly(strict_mypy_cache):
    examples = sorted(str(p) for p in (ROOT / "examples").glob("*.py"))
    stdout, stderr, status = _mypy("--strict", "--follow-imports=silent", "--cache-dir", str(strict_mypy_cache), *examples)
    assert status == 0, stdout + stderr


def test_every_lazily_exported_name_is_visible_to_type_checkers():
    import ast

    for init in (ROOT / "lincoulomb").rglob("__init__.py"):
        tree = ast.parse(init.read_text())
        call = next((n for n in ast.walk(tree) if isinstance(n, ast.Call) and getattr(n.func, "id", None)
                     == "lazy_exports"), None)
        if call is None:
            continue
        exports = set(ast.literal_eval(call.args[2]))
        seen = set()
        for node in ast.walk(tree):
            if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
                seen |= {a.asname or a.name for n in ast.walk(node) if isinstance(n, ast.ImportFrom) for a in n.names}
        assert exports <= seen, (init, sorted(exports - seen))


def test_the_package_ships_its_type_marker():
    assert (ROOT / "lincoulomb" / "py.typed").is_file()
