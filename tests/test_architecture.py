"""The house rules: one direction of flow, no import cycle, shells that only format, a light start."""

import ast
import subprocess
import sys
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "lincoulomb"
CAPABILITIES = ("tether", "invariant", "barycenter", "robust", "trio")
SHELLS = ("report", "cli")


def _module(path):
    parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _imports(path, module_level_only):
    """Modules imported by ``path`` (relative imports resolved), at module level or anywhere."""
    tree = ast.parse(path.read_text())
    name = _module(path)
    package = name if path.name == "__init__.py" else name.rsplit(".", 1)[0]
    nodes = tree.body if module_level_only else list(ast.walk(tree))
    out = set()
    for node in nodes:
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            if target.startswith("lincoulomb"):
                out.add(target)
                out.update(f"{target}.{a.name}" for a in node.names)
        elif isinstance(node, ast.Import):
            out.update(a.name for a in node.names if a.name.startswith("lincoulomb"))
    return out


MODULES = {_module(p): p for p in PACKAGE.rglob("*.py")}


def _layer(module):
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else ""


@pytest.mark.parametrize("layer", ["core", "lti"])
def test_the_core_imports_no_capability_and_no_shell(layer):
    for module, path in MODULES.items():
        if _layer(module) != layer:
            continue
        for target in _imports(path, module_level_only=False):
            assert _layer(target) in ("core", "lti", "") or target == "lincoulomb", (module, target)
            if layer == "core":
                assert _layer(target) != "lti", (module, target)


def test_capabilities_import_no_shell():
    for module, path in MODULES.items():
        if _layer(module) in CAPABILITIES:
            for target in _imports(path, module_level_only=False):
                assert _layer(target) not in SHELLS, (module, target)


def test_no_import_cycle_at_module_level():
    graph = {m: sorted(t for t in _imports(p, True) if t in MODULES and t != m) for m, p in MODULES.items()}
    state = {}

    def visit(node, trail):
        state[node] = "open"
        for nxt in graph[node]:
            assert state.get(nxt) != "open", "import cycle: " + " -> ".join(trail + [node, nxt])
            if nxt not in state:
                visit(nxt, trail + [node])
        state[node] = "done"

    for module in graph:
        if module not in state:
            visit(module, [])


def test_shells_build_no_integrator_and_run_no_simulation():
    # the shells call the library's analyses; they never integrate, nor loop simulations themselves
    forbidden = ("integrator(", "nonlinear_response(", "simulate_formation(", "verify_design(", "import casadi",
                 "integrate(", "linear_response(", "residual_study(")
    for module, path in MODULES.items():
        if _layer(module) in SHELLS:
            text = path.read_text()
            for word in forbidden:
                assert word not in text, (module, word)


def test_nothing_switches_the_matplotlib_backend():
    for path in PACKAGE.rglob("*.py"):
        assert "matplotlib.use" not in path.read_text().replace("matplotlib.use\" anywhere", ""), path


@pytest.mark.parametrize("code", [
    "import lincoulomb",
    "import lincoulomb.cli; lincoulomb.cli.build_parser()",
])
def test_a_light_start_imports_no_heavy_library(code):
    heavy = ("control", "matplotlib", "sympy", "osqp", "casadi", "scipy")
    probe = f"import sys; {code}; print(sorted({{m.split('.')[0] for m in sys.modules}} & set({heavy!r})))"
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


def test_check_imports_neither_python_control_nor_matplotlib(tmp_path):
    design = PACKAGE.parent / "designs" / "natarajan2006.toml"
    probe = ("import sys; from lincoulomb.cli import main; code = main(['check', %r]); "
             "print(code, sorted({m.split('.')[0] for m in sys.modules} & {'control', 'matplotlib', 'osqp'}))"
             % str(design))
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True).stdout
    assert out.strip().splitlines()[-1] == "0 []"
