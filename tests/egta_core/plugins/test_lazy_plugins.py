"""A plugin registered by a light object costs nothing until its solver is used: its module is not imported
to list it, and is imported (once) when the solver is built."""

import sys
from importlib import metadata

from egta_core.plugins.host import load_plugins

HEAVY = """
import sys

sys.modules[__name__].imported = True  # a marker standing in for a slow import (scipy.optimize, say)

from egtakit_solvers.pure_equilibria import PureEquilibria


class Slow(PureEquilibria):
    name = "slow-solver"
    summary = "a solver whose module is slow to import"
"""
LIGHT = """
from egta_core.plugins.registry import LazyEntry, LazySolvers

solvers = LazySolvers([LazyEntry("slow-solver", "lazy_demo_heavy:Slow", "a solver whose module is slow to import")])
"""


def test_a_light_registration_lists_a_solver_without_importing_its_module(tmp_path, monkeypatch):
    (tmp_path / "lazy_demo_heavy.py").write_text(HEAVY)
    (tmp_path / "lazy_demo_light.py").write_text(LIGHT)
    monkeypatch.syspath_prepend(str(tmp_path))
    entry = metadata.EntryPoint(name="lazy-demo", value="lazy_demo_light:solvers", group="egta")
    host = load_plugins(strict=True, entry_points=[entry])
    assert host.solvers.entry("slow-solver").summary == "a solver whose module is slow to import"
    assert "lazy_demo_heavy" not in sys.modules  # listed, not imported
    solver = host.solver("slow-solver")
    assert sys.modules["lazy_demo_heavy"].imported and solver.name == "slow-solver"
    sys.modules.pop("lazy_demo_heavy", None)
    sys.modules.pop("lazy_demo_light", None)
