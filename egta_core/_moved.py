"""The module paths of egtakit 0.2, kept importable for one release with a DeprecationWarning.

egtakit 0.3 groups ``egta_core`` into subpackages that follow the pipeline (see
``docs/architecture.md``). ``import egta_core.game`` still works and returns
:mod:`egta_core.games.metagame` itself (the same module object, so ``isinstance`` and
pickles agree), after warning once with the new path. Nothing inside egtakit imports an old
path; ``tests/test_architecture.py`` checks that.
"""

from __future__ import annotations

import importlib
import importlib.abc
import importlib.machinery
import importlib.util
import sys
import warnings
from types import ModuleType

#: Old module path -> the module that holds its contents now.
MOVED: dict[str, str] = {
    "egta_core.game": "egta_core.games.metagame",
    "egta_core.rsgame": "egta_core.games.role_symmetric",
    "egta_core.samples": "egta_core.games.samples",
    "egta_core.reductions": "egta_core.games.reductions",
    "egta_core.convention": "egta_core.games.convention",
    "egta_core.pure_scoring": "egta_core.games.pure_profiles",
    "egta_core.pure_kernel": "egta_core.games.pure_profiles_kernel",
    "egta_core.limits": "egta_core.games.limits",
    "egta_core.concepts": "egta_core.solving.concepts",
    "egta_core.solver": "egta_core.solving",
    "egta_core.iterative": "egta_core.solving.iterative",
    "egta_core.options": "egta_core.plugins.options",
    "egta_core.registry": "egta_core.plugins.registry",
    "egta_core.hookspecs": "egta_core.plugins.hookspecs",
    "egta_core.simulator": "egta_core.building.roles",
    "egta_core.builder": "egta_core.building.builder",
    "egta_core.cache": "egta_core.building.cache",
    "egta_core.sqlite_cache": "egta_core.building.sqlite_cache",
    "egta_core.executors": "egta_core.building.executors",
    "egta_core.blackbox": "egta_core.building.blackbox",
    "egta_core.sampling": "egta_core.building.adaptive_sampling",
    "egta_core.planner": "egta_core.planning.planner",
    "egta_core.exploration": "egta_core.planning.exploration",
    "egta_core.episode": "egta_core.planning.episode",
    "egta_core.episode_files": "egta_core.planning.episode_files",
    "egta_core.statistics": "egta_core.planning.statistics",
    "egta_core.reduce_command": "egta_core.cli.reduce",
}


class MovedModuleFinder(importlib.abc.MetaPathFinder, importlib.abc.Loader):
    """Finds an old path of :data:`MOVED` and returns the module that replaced it."""

    def find_spec(
        self, fullname: str, path: object = None, target: object = None
    ) -> importlib.machinery.ModuleSpec | None:
        if fullname not in MOVED:
            return None
        return importlib.util.spec_from_loader(fullname, self)

    def create_module(self, spec: importlib.machinery.ModuleSpec) -> ModuleType:
        new = MOVED[spec.name]
        warnings.warn(
            f"{spec.name} moved to {new} in egtakit 0.3; the old path goes in the next release",
            DeprecationWarning,
            stacklevel=2,
        )
        return importlib.import_module(new)

    def exec_module(self, module: ModuleType) -> None:
        """Nothing to run: the module returned by :meth:`create_module` is already loaded."""


def install() -> None:
    """Put the finder on ``sys.meta_path`` once."""
    if not any(isinstance(finder, MovedModuleFinder) for finder in sys.meta_path):
        sys.meta_path.append(MovedModuleFinder())
