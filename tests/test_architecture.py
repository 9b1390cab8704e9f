"""The house rules of egta_core's layout (docs/architecture.md), checked on the source itself."""

from __future__ import annotations

import ast
import importlib
import subprocess
import sys
import tomllib
import warnings
from pathlib import Path

import pytest

from egta_core._moved import MOVED

ROOT = Path(__file__).resolve().parents[1]
CORE = ROOT / "egta_core"


def _module_name(path: Path) -> str:
    parts = path.relative_to(ROOT).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


MODULES = {_module_name(p): p for p in CORE.rglob("*.py")}


def _lazy_exports(path: Path) -> dict[str, str]:
    """A package's ``_EXPORTS`` (name -> defining module), if it has one."""
    for node in ast.parse(path.read_text()).body:
        if isinstance(node, ast.Assign) and getattr(node.targets[0], "id", None) == "_EXPORTS":
            return ast.literal_eval(node.value)
    return {}


LAZY = {name: _lazy_exports(path) for name, path in MODULES.items() if path.name == "__init__.py"}


def _target(module: str, name: str | None) -> str | None:
    """The egta_core module an import of ``name`` from ``module`` loads (through lazy exports too)."""
    if name is not None:
        if f"{module}.{name}" in MODULES:
            return f"{module}.{name}"
        if name in LAZY.get(module, {}):
            return LAZY[module][name]
    while module and module not in MODULES:
        module = module.rpartition(".")[0]
    return module or None


def _imports(name: str, path: Path) -> set[str]:
    """Every egta_core module ``name`` imports, at the top or inside a function; TYPE_CHECKING blocks excepted."""
    tree = ast.parse(path.read_text())
    skipped = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
            skipped.update(id(child) for child in ast.walk(node))
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found: set[str] = set()
    for node in ast.walk(tree):
        if id(node) in skipped:
            continue
        if isinstance(node, ast.Import):
            found.update(t for a in node.names if a.name.startswith("egta_core") and (t := _target(a.name, None)))
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                parts = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join([*parts, *([node.module] if node.module else [])])
            if base.startswith("egta_core"):
                found.update(t for a in node.names if (t := _target(base, a.name)))
    found.discard(name)
    return found


def _cycles(edges: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components of more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in edges.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    for v in sorted(edges):
        if v not in index:
            visit(v)
    return found


def test_no_module_imports_a_module_that_imports_it_back():
    edges = {name: _imports(name, path) for name, path in MODULES.items()}
    assert _cycles(edges) == []


def test_every_lazy_export_names_a_real_object_and_all_lists_them():
    for package, exports in LAZY.items():
        if not exports:
            continue
        module = importlib.import_module(package)
        assert set(exports) <= set(module.__all__), package
        for name, where in exports.items():
            assert getattr(importlib.import_module(where), name) is getattr(module, name), f"{package}.{name}"


def test_every_package_is_in_the_wheel():
    packages = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]["packages"]
    on_disk = {_module_name(p) for p in CORE.rglob("__init__.py")}
    assert on_disk <= set(packages)


@pytest.mark.parametrize("old", sorted(MOVED))
def test_an_old_module_path_still_imports_the_new_module_with_a_warning(old):
    sys.modules.pop(old, None)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        module = importlib.import_module(old)
    assert module is importlib.import_module(MOVED[old])
    assert any(issubclass(w.category, DeprecationWarning) and MOVED[old] in str(w.message) for w in caught)


def test_nothing_in_the_repository_imports_an_old_module_path():
    folders = ["egta_core", "solvers", "domains", "tests", "docs", "examples", "benchmarks"]
    files = [p for f in folders for p in (ROOT / f).rglob("*") if p.suffix in (".py", ".md")]
    users = []
    for path in files:
        if path.name in ("_moved.py", "test_architecture.py", "architecture.md"):  # they name the old paths on purpose
            continue
        text = path.read_text()
        for old in MOVED:
            for form in (f"import {old}\n", f"from {old} import", f"import {old} as"):
                if form in text:
                    users.append(f"{path.relative_to(ROOT)}: {old}")
    assert users == []


def _loaded_after(statement: str) -> set[str]:
    code = f"import sys; {statement}; print('\\n'.join(sorted(sys.modules)))"
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    return set(done.stdout.split())


def test_a_leaf_module_loads_no_plugin_host_and_no_heavy_library():
    loaded = _loaded_after("import egta_core.errors")
    assert not loaded & {"pluggy", "pandas", "scipy", "numba", "numpy", "multiprocessing", "importlib.metadata"}
    assert sorted(m for m in loaded if m.startswith("egta_core")) == [
        "egta_core",
        "egta_core._lazy",
        "egta_core._moved",
        "egta_core.errors",
    ]


def test_the_command_line_parser_loads_no_numpy():
    loaded = _loaded_after("from egta_core.cli.app import build_parser; build_parser()")
    assert not loaded & {"numpy", "pluggy", "pandas", "scipy", "numba"}
