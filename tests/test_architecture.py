"""The house rules: one direction of flow, no import cycle, shells that only format, a light start.

The import graph is built from every import statement, wherever it stands (module level or inside a
function; imports under ``if TYPE_CHECKING:`` are for type checkers only and do not count).
"""

import ast
import subprocess
import sys
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "lincoulomb"
#: The layers, lowest first: a package may import only packages of its own layer or below.
LAYERS = (
    ("core",),
    ("lti",),
    ("tether", "barycenter", "invariant"),
    ("actuator", "robust", "trio"),
    ("flight", "tractor"),
    ("design",),
    ("report",),
    ("cli",),
)
CAPABILITIES = ("tether", "actuator", "robust", "invariant", "trio", "barycenter", "flight", "tractor")
SHELLS = ("report", "cli")
#: Libraries worth a function-level import: loading them costs a noticeable time.
HEAVY = ("numpy", "control", "matplotlib", "sympy", "osqp", "casadi", "scipy", "dask", "distributed", "Basilisk", "mypy",
         "pandas", "tqdm")


def _module(path):
    parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _type_checking_nodes(tree):
    skip = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
            skip.update(id(n) for n in ast.walk(node))
    return skip


def _imports(path, module_level_only=False):
    """(target module, line, at module level) of every lincoulomb import of ``path`` (relative imports resolved),
    without those under ``TYPE_CHECKING``."""
    tree = ast.parse(path.read_text())
    name = _module(path)
    package = name if path.name == "__init__.py" else name.rsplit(".", 1)[0]
    skip = _type_checking_nodes(tree)
    top = {id(n) for n in tree.body}
    out = []
    for node in ast.walk(tree):
        if id(node) in skip or (module_level_only and id(node) not in top):
            continue
        targets = []
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            if target.startswith("lincoulomb"):
                targets = [target] + [f"{target}.{a.name}" for a in node.names]
        elif isinstance(node, ast.Import):
            targets = [a.name for a in node.names if a.name.startswith("lincoulomb")]
        out += [(t, node.lineno, id(node) in top) for t in targets]
    return out


def _imported_names(path):
    """(module of each imported name, line, at module level): what an import statement really loads."""
    tree = ast.parse(path.read_text())
    name = _module(path)
    package = name if path.name == "__init__.py" else name.rsplit(".", 1)[0]
    skip = _type_checking_nodes(tree)
    top = {id(n) for n in tree.body}
    out = []
    for node in ast.walk(tree):
        if id(node) in skip:
            continue
        if isinstance(node, ast.ImportFrom) and (node.level or (node.module or "").startswith("lincoulomb")):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module
            out += [(_resolve(f"{target}.{a.name}"), node.lineno, id(node) in top) for a in node.names]
        elif isinstance(node, ast.Import):
            out += [(_resolve(a.name), node.lineno, id(node) in top) for a in node.names
                    if a.name.startswith("lincoulomb")]
    return out


#: Function-level imports with another reason than a heavy library.
DEFERRED = {"lincoulomb.__main__": "the command line is imported inside the Ctrl-C handler of the entry point"}


def _third_party(path):
    """(library, line, at module level) of every import of a library that is not lincoulomb's."""
    tree = ast.parse(path.read_text())
    skip = _type_checking_nodes(tree)
    top = {id(n) for n in tree.body}
    out = []
    for node in ast.walk(tree):
        if id(node) in skip:
            continue
        if isinstance(node, ast.ImportFrom) and not node.level and node.module:
            out.append((node.module.split(".")[0], node.lineno, id(node) in top))
        elif isinstance(node, ast.Import):
            out += [(a.name.split(".")[0], node.lineno, id(node) in top) for a in node.names]
    return [item for item in out if item[0] != "lincoulomb"]


MODULES = {_module(p): p for p in PACKAGE.rglob("*.py")}


def _layer(module):
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else ""


def _rank(package):
    for k, layer in enumerate(LAYERS):
        if package in layer:
            return k
    return None


def _lazy_exports(module):
    """Name -> module of a package that exports its names lazily (`lincoulomb.core.lazy.lazy_exports`)."""
    path = MODULES.get(module)
    if path is None or path.name != "__init__.py":
        return {}
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Call) and getattr(node.func, "id", None) == "lazy_exports" and len(node.args) == 3:
            return {name: f"{module}.{sub}" for name, sub in ast.literal_eval(node.args[2]).items()}
    return {}


def _resolve(target):
    """The module a target names (``lincoulomb.core.fmt.num`` -> ``lincoulomb.core.fmt``; a lazily exported name
    -> the module that defines it), or None."""
    while target and target not in MODULES:
        package, _, name = target.rpartition(".")
        lazy = _lazy_exports(package).get(name)
        target = lazy if lazy is not None else package
    return target or None


def test_every_package_has_a_layer():
    packages = {_layer(m) for m in MODULES} - {"", "__main__"}
    assert packages == {p for layer in LAYERS for p in layer}, "a package without a layer in LAYERS"


def test_the_layers_flow_one_way_counting_function_level_imports():
    for module, path in MODULES.items():
        here = _rank(_layer(module))
        if here is None:
            continue
        for target, line, _ in _imports(path):
            there = _rank(_layer(target))
            if there is not None and _layer(target) != _layer(module):
                assert there < here, f"{module}:{line} imports {target}, of a layer not below its own"


def _cycles(graph):
    state, found = {}, []

    def visit(node, trail):
        state[node] = "open"
        for nxt in graph.get(node, ()):
            if state.get(nxt) == "open":
                found.append(trail + [node, nxt])
            elif nxt not in state:
                visit(nxt, trail + [node])
        state[node] = "done"

    for node in sorted(graph):
        if node not in state:
            visit(node, [])
    return found


def test_no_import_cycle_between_packages():
    graph = {}
    for module, path in MODULES.items():
        for target, _, _ in _imports(path):
            a, b = _layer(module), _layer(target)
            if a and b and a != b:
                graph.setdefault(a, set()).add(b)
    assert not _cycles(graph), _cycles(graph)


def test_no_import_cycle_between_modules():
    graph = {}
    for module, path in MODULES.items():
        for target, _, _ in _imports(path):
            resolved = _resolve(target)
            if resolved is not None and resolved != module and not module.startswith(resolved + "."):
                graph.setdefault(module, set()).add(resolved)
    assert not _cycles(graph), _cycles(graph)


def _heavy_at_load(module, seen=None):
    """Whether importing ``module`` loads a heavy library (its module-level imports, followed)."""
    seen = set() if seen is None else seen
    if module in seen or module not in MODULES:
        return False
    seen.add(module)
    path = MODULES[module]
    if any(lib in HEAVY for lib, _, top in _third_party(path) if top):
        return True
    return any(_heavy_at_load(_resolve(t), seen) for t, _, top in _imports(path) if top and _resolve(t))


def test_a_function_level_import_only_defers_a_heavy_library():
    lazy = []
    for module, path in MODULES.items():
        if module in DEFERRED:
            continue
        for resolved, line, top in _imported_names(path):
            if not top and resolved is not None and not _heavy_at_load(resolved):
                lazy.append(f"{module}:{line} imports {resolved} in a function, though it loads nothing heavy")
    assert not lazy, "\n".join(sorted(set(lazy)))


def test_capabilities_import_no_shell_and_no_design_layer():
    for module, path in MODULES.items():
        if _layer(module) in CAPABILITIES:
            for target, line, _ in _imports(path):
                assert _layer(target) not in SHELLS + ("design",), (module, line, target)


def test_shells_build_no_integrator_and_run_no_simulation():
    # the shells call the library's analyses; they never integrate, nor loop simulations themselves
    forbidden = ("integrator(", "nonlinear_response(", "simulate_formation(", "verify_design(", "import casadi",
                 "integrate(", "linear_response(", "residual_study(", "Requirement(", "passed =")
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
    # not even NumPy: ``lincoulomb --help`` costs a fraction of a NumPy import
    heavy = ("numpy", "control", "matplotlib", "sympy", "osqp", "casadi", "scipy")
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
