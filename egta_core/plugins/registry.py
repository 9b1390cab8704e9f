"""Registries that plugins add solvers, domains and exploration oracles to.

A plugin's hook receives a registry and calls :meth:`Registry.add`; the registry
checks the name, remembers which plugin added it, and builds the object on demand
with :meth:`Registry.create`. Unknown names raise
:class:`~egta_core.errors.UnknownNameError` suggesting the nearest known ones.
"""

from __future__ import annotations

import importlib
import re
import traceback
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from egta_core.errors import DuplicateNameError, EgtaError, PluginBugError, UnknownNameError
from egta_core.plugins.hookspecs import hookimpl
from egta_core.plugins.options import check_options

#: Names no plugin may register: they mean something on the command line.
RESERVED_NAMES = frozenset({"all"})
_NAME = re.compile(r"^[a-z0-9][a-z0-9._-]*$")


@dataclass(frozen=True)
class RegistryEntry:
    """One registered name: its factory, one-line summary and the plugin that added it."""

    name: str
    factory: Callable[..., Any] | str
    summary: str
    plugin: str
    distribution: str
    metadata: Mapping[str, Any] = field(default_factory=dict)

    def load_factory(self) -> Callable[..., Any]:
        """The factory, importing it first if it was given as ``"module:attr"``."""
        if callable(self.factory):
            return self.factory
        module_name, _, attribute = self.factory.partition(":")
        try:
            target: Any = importlib.import_module(module_name)
            for part in attribute.split("."):
                target = getattr(target, part)
        except (ImportError, AttributeError) as error:
            raise EgtaError(
                f"{self.name!r} (plugin {self.plugin!r}) cannot be loaded from {self.factory!r}: {error}"
            ) from None
        return target


class Registry:
    """Names to factories for one kind of plugin object (``"solver"`` or ``"domain"``)."""

    #: Keyword options :meth:`add` accepts besides name, factory and summary.
    metadata_keys: frozenset[str] = frozenset({"optional"})

    def __init__(self, kind: str) -> None:
        self.kind = kind
        self._entries: dict[str, RegistryEntry] = {}
        self._staged: list[RegistryEntry] | None = None
        self._plugin = ("(direct)", "")

    # -- used by plugins ----------------------------------------------------------------
    def add(self, name: str, factory: Callable[..., Any] | str, summary: str = "", **metadata: Any) -> None:
        """Register ``factory`` under ``name``.

        Parameters
        ----------
        name : str
            Lower case letters, digits, ``-``, ``_`` and ``.``; unique across plugins.
        factory : callable or str
            Builds the object from keyword parameters; a ``"module:attr"`` string is
            imported only when the object is first created.
        summary : str
            One line for ``egta solvers`` / ``egta domains``; defaults to the
            factory's ``summary`` attribute or the first line of its docstring (give it
            for a ``"module:attr"`` factory: listing must not import the module).
        **metadata
            Options of this kind of registry (:attr:`metadata_keys`):
            ``optional={"module": "what is lost without it; how to install it"}`` names
            optional imports (``egta plugins`` and ``egta plan`` say when one is missing,
            without importing anything); ``experiment=True`` marks a domain that provides
            ``egta reproduce``.
        """
        if not isinstance(name, str) or not _NAME.match(name):
            raise EgtaError(f"invalid {self.kind} name {name!r}: use lower case letters, digits, '-', '_' and '.'")
        if name in RESERVED_NAMES:
            raise EgtaError(f"{self.kind} name {name!r} is reserved (egta solve --solver all runs every solver)")
        if not callable(factory) and not (isinstance(factory, str) and ":" in factory):
            raise EgtaError(f"{self.kind} {name!r}: factory must be a callable or a 'module:attr' string")
        unknown = sorted(set(metadata) - self.metadata_keys)
        if unknown:
            raise EgtaError(
                f"{self.kind} {name!r}: unknown registration option(s) {unknown}; "
                f"known: {sorted(self.metadata_keys) or 'none'}"
            )
        if not summary:
            summary = getattr(factory, "summary", "") or ""
            if not summary and callable(factory) and factory.__doc__:
                summary = factory.__doc__.strip().splitlines()[0]
        entry = RegistryEntry(
            name, factory, str(summary).strip().splitlines()[0] if summary else "", *self._plugin, dict(metadata)
        )
        if self._staged is not None:
            if any(e.name == name for e in self._staged):
                raise DuplicateNameError(f"plugin {self._plugin[0]!r} registers {self.kind} {name!r} twice")
            self._staged.append(entry)
        else:
            self._commit([entry])

    # -- used by the plugin host ------------------------------------------------------
    def begin(self, plugin: str, distribution: str) -> None:
        """Start collecting one plugin's registrations (kept only if :meth:`commit` succeeds)."""
        self._staged = []
        self._plugin = (plugin, distribution)

    def commit(self) -> list[str]:
        """Keep the staged registrations; raise DuplicateNameError (keeping none) on a clash."""
        staged, self._staged = self._staged or [], None
        self._plugin = ("(direct)", "")
        self._commit(staged)
        return [e.name for e in staged]

    def rollback(self) -> None:
        """Drop the staged registrations."""
        self._staged = None
        self._plugin = ("(direct)", "")

    def _commit(self, entries: list[RegistryEntry]) -> None:
        for entry in entries:
            if entry.name in self._entries:
                first = self._entries[entry.name]
                raise DuplicateNameError(
                    f"{self.kind} {entry.name!r} is claimed by two plugins: {first.plugin!r} "
                    f"(distribution {first.distribution or 'unknown'!r}) and {entry.plugin!r} "
                    f"(distribution {entry.distribution or 'unknown'!r}); uninstall or block one "
                    "(EGTA_BLOCK_PLUGINS)"
                )
        for entry in entries:
            self._entries[entry.name] = entry

    # -- lookup -------------------------------------------------------------------------
    def names(self) -> list[str]:
        """Registered names, sorted."""
        return sorted(self._entries)

    def __contains__(self, name: object) -> bool:
        return name in self._entries

    def __iter__(self) -> Iterator[RegistryEntry]:
        return iter(self._entries[n] for n in self.names())

    def __len__(self) -> int:
        return len(self._entries)

    def entry(self, name: str) -> RegistryEntry:
        """The entry for ``name``; UnknownNameError suggests close names."""
        try:
            return self._entries[name]
        except KeyError:
            raise UnknownNameError(self.kind, name, self._entries) from None

    def create(self, name: str, **parameters: Any) -> Any:
        """Build the object registered as ``name`` with ``parameters``.

        Option names are checked against the factory's signature first (a user error,
        :class:`~egta_core.errors.UnknownNameError`); a ``ValueError`` or
        :class:`~egta_core.errors.EgtaError` from the factory is the user's too (a bad
        value). Anything else the factory raises — a ``TypeError`` from inside a factory
        that accepted its options, say — is that plugin's bug:
        :class:`~egta_core.errors.PluginBugError`, with the traceback.
        """
        entry = self.entry(name)
        factory = entry.load_factory()
        check_options(self.kind, name, factory, parameters)
        try:
            instance = factory(**parameters)
        except EgtaError:
            raise
        except ValueError as error:
            raise EgtaError(f"{self.kind} {name!r}: {error}") from None
        except Exception as error:
            raise PluginBugError(
                f"{self.kind} {name!r} from plugin {entry.plugin!r} (distribution {entry.distribution or 'unknown'!r}) "
                f"raised {type(error).__name__}: {error} while being built with {dict(parameters)!r}; "
                "this is a bug in that plugin: please report it to its authors",
                traceback.format_exc(),
            ) from error
        try:
            instance.name = name  # the registered name is the one users see and type
        except AttributeError:
            pass
        return instance


def missing_optional(entry: RegistryEntry) -> list[str]:
    """One line per optional module of ``entry`` that is not installed (found without importing it)."""
    import importlib.util

    lines = []
    for module, consequence in sorted(dict(entry.metadata.get("optional", {})).items()):
        try:
            found = importlib.util.find_spec(module) is not None
        except (ImportError, ValueError):
            found = False
        if not found:
            lines.append(f"{entry.name}: {module} is not installed: {consequence}")
    return lines


class SolverRegistry(Registry):
    """The registry handed to ``egta_register_solvers``."""

    def __init__(self) -> None:
        super().__init__("solver")


class OracleRegistry(Registry):
    """The registry handed to ``egta_register_oracles``."""

    def __init__(self) -> None:
        super().__init__("oracle")


class DomainRegistry(Registry):
    """The registry handed to ``egta_register_domains``.

    ``add`` takes ``experiment=True`` for a domain that provides an experiment
    (:class:`egta_core.contracts.Experiment`) for ``egta reproduce``.
    """

    metadata_keys = frozenset({"optional", "experiment"})

    def __init__(self) -> None:
        super().__init__("domain")


@dataclass(frozen=True)
class LazyEntry:
    """One name a plugin registers without importing its code.

    Attributes
    ----------
    name : str
        The registry name.
    factory : str
        ``"module:attr"``, imported only when the object is first built.
    summary : str
        The one-line summary ``egta solvers`` / ``egta domains`` shows (it cannot be
        read from a class that is not imported yet, so it is given here).
    options : Mapping[str, Any]
        Extra keyword arguments for :meth:`Registry.add` (``experiment=True`` for a domain).
    """

    name: str
    factory: str
    summary: str
    options: Mapping[str, Any] = field(default_factory=dict)


class LazySolvers:
    """A plugin object registering solvers by ``"module:attr"`` (nothing is imported at load).

    Name it from an entry point as ``"package.module:object"``::

        my_solvers = LazySolvers([LazyEntry("my-solver", "my_package.algo:MySolver", "one line")])
    """

    def __init__(self, entries: Sequence[LazyEntry]) -> None:
        self.entries = tuple(entries)

    @hookimpl
    def egta_register_solvers(self, registry: SolverRegistry) -> None:
        """Add every entry, lazily."""
        for entry in self.entries:
            registry.add(entry.name, entry.factory, entry.summary, **entry.options)


class LazyOracles:
    """A plugin object registering exploration oracles by ``"module:attr"``; see :class:`LazySolvers`."""

    def __init__(self, entries: Sequence[LazyEntry]) -> None:
        self.entries = tuple(entries)

    @hookimpl
    def egta_register_oracles(self, registry: OracleRegistry) -> None:
        """Add every entry, lazily."""
        for entry in self.entries:
            registry.add(entry.name, entry.factory, entry.summary, **entry.options)


class LazyDomains:
    """A plugin object registering domains by ``"module:attr"``; see :class:`LazySolvers`."""

    def __init__(self, entries: Sequence[LazyEntry]) -> None:
        self.entries = tuple(entries)

    @hookimpl
    def egta_register_domains(self, registry: DomainRegistry) -> None:
        """Add every entry, lazily."""
        for entry in self.entries:
            registry.add(entry.name, entry.factory, entry.summary, **entry.options)
