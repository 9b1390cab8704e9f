"""Plugins: the hooks a plugin implements, the registries it adds to, and the host that loads them.

Modules:

- ``hookspecs``  the hook specifications and :data:`hookimpl`, the marker a plugin uses;
- ``registry``   the registries passed to the hooks (solvers, domains), lazy ``"module:attr"`` entries;
- ``options``    keyword options of plugin factories, and text values converted for them;
- ``host``       :func:`load_plugins` and :class:`PluginHost`: entry points loaded one by one,
  failures reported by name, egtakit's own registrations first.

``from egta_core.plugins import load_plugins`` is the public path (it was a module before 0.3).
"""

from typing import TYPE_CHECKING

from egta_core._lazy import lazy_exports

#: The entry-point group every plugin registers in, egtakit's own included.
ENTRY_POINT_GROUP = "egta"
#: egtakit's own distribution: its plugins load first and keep their names.
OWN_DISTRIBUTION = "egtakit"
#: ``EGTA_STRICT_PLUGINS=1`` makes any plugin failure an error.
STRICT_VARIABLE = "EGTA_STRICT_PLUGINS"
#: ``EGTA_BLOCK_PLUGINS=name1,name2`` skips those plugins.
BLOCK_VARIABLE = "EGTA_BLOCK_PLUGINS"

_EXPORTS = {
    "PluginHost": "egta_core.plugins.host",
    "PluginInfo": "egta_core.plugins.host",
    "PluginWarning": "egta_core.plugins.host",
    "load_plugins": "egta_core.plugins.host",
    "plugin_error_summary": "egta_core.plugins.host",
    "hookimpl": "egta_core.plugins.hookspecs",
    "DomainRegistry": "egta_core.plugins.registry",
    "LazyDomains": "egta_core.plugins.registry",
    "LazyEntry": "egta_core.plugins.registry",
    "LazySolvers": "egta_core.plugins.registry",
    "Registry": "egta_core.plugins.registry",
    "SolverRegistry": "egta_core.plugins.registry",
}
__all__ = [
    "BLOCK_VARIABLE",
    "ENTRY_POINT_GROUP",
    "OWN_DISTRIBUTION",
    "STRICT_VARIABLE",
    "DomainRegistry",
    "LazyDomains",
    "LazyEntry",
    "LazySolvers",
    "PluginHost",
    "PluginInfo",
    "PluginWarning",
    "Registry",
    "SolverRegistry",
    "hookimpl",
    "load_plugins",
    "plugin_error_summary",
]
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)

if TYPE_CHECKING:
    from egta_core.plugins.hookspecs import hookimpl
    from egta_core.plugins.host import (
        PluginHost,
        PluginInfo,
        PluginWarning,
        load_plugins,
        plugin_error_summary,
    )
    from egta_core.plugins.registry import (
        DomainRegistry,
        LazyDomains,
        LazyEntry,
        LazySolvers,
        Registry,
        SolverRegistry,
    )
