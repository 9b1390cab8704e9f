"""Public names resolved on first use (PEP 562), so importing a package loads none of its modules.

A package's ``__init__`` maps each public name to the module that defines it::

    __getattr__, __dir__ = lazy_exports(__name__, {"MetaGame": "egta_core.games.metagame"})

``import egta_core.errors`` then loads ``egta_core/__init__.py`` and ``errors.py`` only — no
plugin host, pandas or scipy — and ``egta_core.MetaGame`` imports ``games.metagame`` the first
time it is read.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Mapping
from typing import Any


def lazy_exports(package: str, exports: Mapping[str, str]) -> tuple[Callable[[str], Any], Callable[[], list[str]]]:
    """A module ``__getattr__`` and ``__dir__`` that import each exported name's module when it is read.

    Parameters
    ----------
    package : str
        The package's ``__name__`` (for the error message and the cache).
    exports : Mapping[str, str]
        Public name -> the full name of the module that defines it.
    """
    namespace = importlib.import_module(package).__dict__

    def __getattr__(name: str) -> Any:  # noqa: N807  (the module hook PEP 562 names)
        module = exports.get(name)
        if module is None:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(module), name)
        namespace[name] = value  # later reads are plain attribute look-ups
        return value

    def __dir__() -> list[str]:  # noqa: N807
        return sorted(set(namespace) | set(exports))

    return __getattr__, __dir__
