"""How egtakit installs: unshadowable import names, lazy plugins, optional extras."""

from __future__ import annotations

import inspect
import json
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from egta_core.plugins.host import load_plugins
from egta_core.plugins.registry import LazyDomains, LazySolvers
from tests.conftest import EGTA

HEAVY = ("numba", "matplotlib", "pandas", "nashpy")
BUILTIN_SOLVERS = {
    "pure-equilibria",
    "replicator-dynamics",
    "fictitious-play",
    "regret-matching",
    "vertex-enumeration",
    "nashpy-support-enumeration",
    "nashpy-vertex-enumeration",
    "nashpy-lemke-howson",
    "lemke-howson",
    "pure-then-exact",
    "correlated-equilibrium",
    "coarse-correlated-equilibrium",
    "logit-qre",
    "replicator-newton",
    "support-search",
    "gambit-lcp",
    "gambit-enummixed",
    "gambit-ipa",
    "quantecon-lemke-howson",
    "pure-then-replicator",
    "pure-or-least-regret",
}
BUILTIN_DOMAINS = {"collaborative-transport", "json-lines"}


def _shadowing_folder(root: Path) -> Path:
    """A user's project holding its own ``solvers`` and ``domains`` packages."""
    for package in ("solvers", "domains"):
        (root / package).mkdir()
        (root / package / "__init__.py").write_text("MINE = True\n")
    (root / "solvers" / "fallback.py").write_text("raise ImportError('the user project, not egtakit')\n")
    return root


def _listed_names(stdout: str) -> set[str]:
    return {line.split()[0] for line in stdout.splitlines()[2:] if line.strip()}


@pytest.mark.parametrize("launcher", ["script", "python -m"])
def test_a_folder_with_its_own_solvers_and_domains_packages_sees_every_builtin(tmp_path, launcher):
    folder = _shadowing_folder(tmp_path)
    prefix = [EGTA] if launcher == "script" else [sys.executable, "-m", "egta_core"]
    environment = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    solvers = subprocess.run([*prefix, "solvers"], cwd=folder, capture_output=True, text=True, env=environment)
    domains = subprocess.run([*prefix, "domains"], cwd=folder, capture_output=True, text=True, env=environment)
    assert solvers.returncode == 0 and domains.returncode == 0, solvers.stderr + domains.stderr
    assert "failed" not in solvers.stderr + domains.stderr
    assert BUILTIN_SOLVERS <= _listed_names(solvers.stdout)
    assert BUILTIN_DOMAINS <= _listed_names(domains.stdout)


def _imported_heavy_modules(code: str, cwd: Path) -> list[str]:
    script = textwrap.dedent(code) + textwrap.dedent(
        f"""
        import json, sys
        print(json.dumps(sorted({{m.split(".")[0] for m in sys.modules}} & set({list(HEAVY)!r}))))
        """
    )
    completed = subprocess.run([sys.executable, "-c", script], cwd=cwd, capture_output=True, text=True, check=True)
    return json.loads(completed.stdout.strip().splitlines()[-1])


@pytest.mark.parametrize("command", ["solvers", "domains", "plugins"])
def test_listing_imports_no_heavy_module(tmp_path, command):
    code = f"from egta_core.cli.app import main\nmain([{command!r}])\n"
    assert _imported_heavy_modules(code, tmp_path) == []


def test_solving_a_csv_with_pure_equilibria_imports_no_heavy_module(tmp_path):
    (tmp_path / "pd.csv").write_text(
        "strategy:A,strategy:B,cost:A,cost:B\nC,C,1,1\nC,D,3,0\nD,C,0,3\nD,D,2,2\n", encoding="utf-8"
    )
    code = "from egta_core.cli.app import main\nassert main(['solve', 'pd.csv', '--solver', 'pure-equilibria']) == 0\n"
    assert _imported_heavy_modules(code, tmp_path) == []


def test_every_lazy_summary_equals_the_class_summary():
    """A lazy entry states its summary without importing the class; it must not drift from the class's own."""
    import egtakit_domains.registration as domains
    import egtakit_solvers.registration as solvers

    checked = 0
    for module in (solvers, domains):
        for _, plugin in inspect.getmembers(module, lambda o: isinstance(o, LazySolvers | LazyDomains)):
            for entry in plugin.entries:
                module_name, _, attribute = entry.factory.partition(":")
                target = getattr(__import__(module_name, fromlist=[attribute]), attribute)
                assert target.summary == entry.summary, entry.name
                checked += 1
    assert checked == len(BUILTIN_SOLVERS) + len(BUILTIN_DOMAINS)


def test_builtins_are_installed_under_egtakit_names():
    host = load_plugins(strict=True)
    for entry in list(host.solvers) + list(host.domains):
        if entry.distribution == "egtakit":
            assert isinstance(entry.factory, str)
            assert entry.factory.split(".")[0] in ("egtakit_solvers", "egtakit_domains"), entry.factory


def _without(tmp_path: Path, *modules: str) -> dict[str, str]:
    """An environment in which ``modules`` cannot be imported (as if not installed)."""
    blocker = tmp_path / "blocker"
    blocker.mkdir(exist_ok=True)
    (blocker / "sitecustomize.py").write_text(
        textwrap.dedent(
            f"""
            import importlib.abc, sys

            class _Blocked(importlib.abc.MetaPathFinder):
                def find_spec(self, name, path=None, target=None):
                    if name.split(".")[0] in {set(modules)!r}:
                        raise ModuleNotFoundError(f"No module named {{name!r}} (blocked by the test)")
                    return None

            sys.meta_path.insert(0, _Blocked())
            """
        )
    )
    return {**os.environ, "PYTHONPATH": str(blocker)}


def test_without_numba_plugins_says_so_in_one_line(tmp_path):
    completed = subprocess.run([EGTA, "plugins"], capture_output=True, text=True, env=_without(tmp_path, "numba"))
    assert completed.returncode == 0, completed.stderr
    notes = [line for line in completed.stdout.splitlines() if "numba" in line]
    assert len(notes) == 1 and "egtakit[fast]" in notes[0], completed.stdout


def test_without_numba_and_matplotlib_plan_runs_and_writes_csv_and_json(tmp_path):
    environment = _without(tmp_path, "numba", "matplotlib")
    completed = subprocess.run(
        [EGTA, "plan", "collaborative-transport", "--horizon", "10", "--no-cache", "--out", str(tmp_path / "run")],
        capture_output=True,
        text=True,
        env=environment,
    )
    assert completed.returncode == 0, completed.stderr
    assert (tmp_path / "run" / "trajectory.csv").exists() and (tmp_path / "run" / "summary.json").exists()
    assert not (tmp_path / "run" / "trajectory.png").exists()
    assert sum("numba" in line for line in completed.stderr.splitlines()) == 1, completed.stderr
    assert "egtakit[plots]" in completed.stderr
