"""Finding and loading plugins (pluggy, entry-point group ``egta``).

Every solver and domain — egtakit's own included — comes from a plugin: a module
named by an entry point in the ``egta`` group, implementing the hooks of
:mod:`egta_core.plugins.hookspecs`. :func:`load_plugins` builds a :class:`PluginHost`:

- each entry point is imported on its own; one that fails is reported by name and
  distribution (a warning, and status ``failed`` in ``egta plugins``) and every
  other plugin keeps working. In strict mode (``strict=True`` or the environment
  variable ``EGTA_STRICT_PLUGINS=1``) the first failure raises
  :class:`~egta_core.errors.PluginLoadError` instead;
- ``EGTA_BLOCK_PLUGINS=name1,name2`` skips those entry points (status ``blocked``);
- two distributions with the same entry-point name, or two plugins registering the
  same solver or domain name, is an error naming both; egtakit's own plugins load first,
  so a third-party plugin that registers a built-in's name is the one refused;
- a name in ``EGTA_BLOCK_PLUGINS`` that matches no installed plugin is reported;
- a plugin implementing a hook that does not exist (a misspelling) fails to load.
"""

from __future__ import annotations

import difflib
import os
import warnings
from collections.abc import Iterable
from dataclasses import dataclass, field
from importlib import metadata
from typing import Any, TypeVar, cast

import pluggy

from egta_core.contracts import Domain, implements, protocol_members
from egta_core.errors import EgtaError, PluginBugError, PluginLoadError
from egta_core.plugins import BLOCK_VARIABLE, ENTRY_POINT_GROUP, OWN_DISTRIBUTION, STRICT_VARIABLE, hookspecs
from egta_core.plugins.registry import DomainRegistry, OracleRegistry, Registry, SolverRegistry
from egta_core.solving.contract import Solver

_T = TypeVar("_T")


class PluginWarning(UserWarning):
    """A plugin failed to load; the others keep working."""


@dataclass
class PluginInfo:
    """What ``egta plugins`` shows about one plugin."""

    name: str
    distribution: str
    version: str
    provides: list[str] = field(default_factory=list)
    hooks: list[str] = field(default_factory=list)
    status: str = "ok"

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready form."""
        return {
            "name": self.name,
            "distribution": self.distribution,
            "version": self.version,
            "provides": list(self.provides),
            "hooks": list(self.hooks),
            "status": self.status,
        }


class PluginHost:
    """The loaded plugins and the registries they filled.

    Attributes
    ----------
    solvers : SolverRegistry
    domains : DomainRegistry
    oracles : OracleRegistry
        Best-response oracles for strategy exploration.
    plugins : list of PluginInfo
        In load order (sorted by entry-point name).
    """

    def __init__(self, *, strict: bool = False) -> None:
        self.strict = strict
        self.manager = pluggy.PluginManager(hookspecs.PROJECT)
        self.manager.add_hookspecs(hookspecs)
        self.solvers = SolverRegistry()
        self.domains = DomainRegistry()
        self.oracles = OracleRegistry()
        self.plugins: list[PluginInfo] = []

    # -- typed facade over pm.hook ----------------------------------------------------
    def _call_register(self, plugin: object, hook: str, registry: Any) -> None:
        others = [p for p in self.manager.get_plugins() if p is not plugin]
        caller = self.manager.subset_hook_caller(hook, remove_plugins=others)
        caller(registry=registry)

    def register(self, plugin: object, name: str, *, distribution: str = "", version: str = "") -> PluginInfo:
        """Register one plugin object (a module or any object with hook functions).

        Used for entry points and directly by tests. Returns its :class:`PluginInfo`;
        on failure the status says why (strict mode raises instead).
        """
        info = PluginInfo(name, distribution or "unknown", version or "unknown")
        self.plugins.append(info)
        try:
            self.manager.register(plugin, name=name)
        except ValueError as error:  # pluggy: name or object already registered
            return self._fail(info, f"cannot register: {error}")
        try:
            self.manager.check_pending()
        except pluggy.PluginValidationError as error:
            self.manager.unregister(plugin)
            return self._fail(info, f"invalid hook: {error}")
        info.hooks = sorted(caller.name for caller in self.manager.get_hookcallers(plugin) or [])
        for hook, registry in (
            ("egta_register_solvers", self.solvers),
            ("egta_register_domains", self.domains),
            ("egta_register_oracles", self.oracles),
        ):
            if hook not in info.hooks:
                continue
            registry.begin(name, info.distribution)
            try:
                self._call_register(plugin, hook, registry)
                names = registry.commit()
            except Exception as error:
                registry.rollback()
                self._rollback(info)
                self.manager.unregister(plugin)
                return self._fail(info, f"{hook} failed: {type(error).__name__}: {error}", error)
            info.provides.extend(f"{registry.kind}:{n}" for n in names)
        return info

    def _rollback(self, info: PluginInfo) -> None:
        for item in info.provides:
            kind, _, name = item.partition(":")
            registry = {"solver": self.solvers, "domain": self.domains, "oracle": self.oracles}[kind]
            registry._entries.pop(name, None)
        info.provides = []

    def _fail(self, info: PluginInfo, message: str, error: Exception | None = None) -> PluginInfo:
        info.status = f"failed: {message}"
        text = (
            f"plugin {info.name!r} (distribution {info.distribution!r}) failed to load: {message}; "
            f"the other plugins still work (set {BLOCK_VARIABLE}={info.name} to skip it)"
        )
        if self.strict:
            raise PluginLoadError(text) from error
        warnings.warn(text, PluginWarning, stacklevel=3)
        return info

    def block(self, name: str, distribution: str, version: str) -> None:
        """Record a blocked plugin."""
        self.plugins.append(PluginInfo(name, distribution, version, status=f"blocked ({BLOCK_VARIABLE})"))

    # -- conveniences ----------------------------------------------------------------
    def solver(self, name: str, **parameters: Any) -> Solver:
        """Build the solver registered as ``name``; it must follow :class:`~egta_core.solving.Solver`."""
        return self._checked(self.solvers, name, parameters, Solver)

    def domain(self, name: str, **parameters: Any) -> Domain:
        """Build the domain registered as ``name``; it must follow :class:`~egta_core.contracts.Domain`."""
        return self._checked(self.domains, name, parameters, Domain)

    def oracle(self, name: str, **parameters: Any) -> Any:
        """Build the exploration oracle registered as ``name``; it must follow
        :class:`~egta_core.exploring.contract.BestResponseOracle`."""
        from egta_core.exploring.contract import BestResponseOracle

        return self._checked(self.oracles, name, parameters, BestResponseOracle)

    def _checked(self, registry: Registry, name: str, parameters: dict[str, Any], protocol: type[_T]) -> _T:
        instance = registry.create(name, **parameters)
        if not implements(instance, protocol):
            entry = registry.entry(name)
            missing = [m for m in protocol_members(cast(Any, protocol)) if not hasattr(instance, m)]
            raise PluginBugError(
                f"{registry.kind} {name!r} from plugin {entry.plugin!r} (distribution {entry.distribution!r}) "
                f"does not follow the {protocol.__name__} contract: it lacks {', '.join(missing)} "
                "(see egta_core.contracts); please report it to the plugin's authors"
            )
        return instance


def _distribution(entry_point: metadata.EntryPoint, known: dict[int, tuple[str, str]] | None = None) -> tuple[str, str]:
    """``(name, version)`` of the distribution providing ``entry_point``.

    Each read of a distribution's metadata parses its METADATA file (about a millisecond); ``known``
    keeps each distribution's answer (by object) for one :func:`load_plugins` call, which asks several
    times per plugin.
    """
    dist = getattr(entry_point, "dist", None)
    if dist is None:
        return "unknown", "unknown"
    if known is not None and id(dist) in known:
        return known[id(dist)]
    fields = dist.metadata
    answer = (fields["Name"] or dist.name, fields["Version"] or dist.version)
    if known is not None:
        known[id(dist)] = answer
    return answer


def _truthy(value: str | None) -> bool:
    return (value or "").strip().lower() in ("1", "true", "yes", "on")


def load_plugins(
    *,
    strict: bool | None = None,
    blocked: Iterable[str] | None = None,
    entry_points: Iterable[metadata.EntryPoint] | None = None,
) -> PluginHost:
    """Load every plugin of the ``egta`` entry-point group.

    Parameters
    ----------
    strict : bool, optional
        Raise on the first plugin failure; default from ``EGTA_STRICT_PLUGINS``.
    blocked : iterable of str, optional
        Entry-point names to skip; default from ``EGTA_BLOCK_PLUGINS`` (comma-separated).
    entry_points : iterable of EntryPoint, optional
        Use these instead of the installed ones (tests use this for fake plugins).

    Returns
    -------
    PluginHost
    """
    if strict is None:
        strict = _truthy(os.environ.get(STRICT_VARIABLE))
    if blocked is None:
        blocked = [b.strip() for b in os.environ.get(BLOCK_VARIABLE, "").split(",") if b.strip()]
    blocked = set(blocked)
    if entry_points is None:
        entry_points = metadata.entry_points(group=ENTRY_POINT_GROUP)
    host = PluginHost(strict=strict)
    by_name: dict[str, list[metadata.EntryPoint]] = {}
    for entry_point in entry_points:
        by_name.setdefault(entry_point.name, []).append(entry_point)
    known = set(by_name)
    for name in sorted(blocked - known):
        warnings.warn(
            f"{BLOCK_VARIABLE} names {name!r}, which is no installed plugin"
            + (f"; did you mean {close[0]!r}?" if (close := difflib.get_close_matches(name, known, n=1)) else "")
            + f" (installed: {', '.join(sorted(known))})",
            PluginWarning,
            stacklevel=2,
        )

    parsed: dict[int, tuple[str, str]] = {}  # each distribution's metadata, parsed once

    def load_order(name: str) -> tuple[bool, str]:
        # egtakit's own plugins first: a third-party plugin registering a built-in's name is the one refused
        return (_distribution(by_name[name][0], parsed)[0] != OWN_DISTRIBUTION, name)

    for name in sorted(by_name, key=load_order):
        claims = by_name[name]
        distinct = {(_distribution(ep, parsed)[0], ep.value) for ep in claims}
        own = [ep for ep in claims if _distribution(ep, parsed)[0] == OWN_DISTRIBUTION]
        if own and len(distinct) > 1:
            # a built-in's name: egtakit's registration stays, only the other distributions are refused
            for other in claims:
                other_distribution, other_version = _distribution(other, parsed)
                if other_distribution != OWN_DISTRIBUTION:
                    info = PluginInfo(name, other_distribution, other_version)
                    host.plugins.append(info)
                    host._fail(
                        info,
                        f"the plugin name {name!r} is egtakit's own; {other_distribution!r} ({other.value}) may not "
                        "claim it and was not loaded (rename its entry point)",
                    )
            claims = own[:1]
            distinct = {(OWN_DISTRIBUTION, claims[0].value)}
        first = claims[0]
        distribution, version = _distribution(first, parsed)
        if len(distinct) > 1:
            owners = " and ".join(f"{d!r} ({v})" for d, v in sorted(distinct))
            info = PluginInfo(name, distribution, version)
            host.plugins.append(info)
            host._fail(info, f"the plugin name {name!r} is claimed by two distributions: {owners}; uninstall one")
            continue
        if name in blocked:
            host.block(name, distribution, version)
            continue
        try:
            plugin = first.load()
        except Exception as error:
            info = PluginInfo(name, distribution, version)
            host.plugins.append(info)
            host._fail(info, f"import of {first.value!r} failed: {type(error).__name__}: {error}", error)
            continue
        host.register(plugin, name, distribution=distribution, version=version)
    return host


def plugin_error_summary(host: PluginHost) -> list[str]:
    """One line per failed plugin (for command-line output)."""
    return [f"{p.name}: {p.status}" for p in host.plugins if p.status.startswith("failed")]


__all__ = [
    "BLOCK_VARIABLE",
    "ENTRY_POINT_GROUP",
    "STRICT_VARIABLE",
    "EgtaError",
    "PluginHost",
    "PluginInfo",
    "PluginWarning",
    "load_plugins",
]
