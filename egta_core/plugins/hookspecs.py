"""The hooks a plugin may implement, and the markers to implement them with.

A plugin is a module (or any object) named by an entry point in the ``egta`` group::

    [project.entry-points.egta]
    my-solvers = "my_package.solvers"

whose functions decorated with :data:`hookimpl` carry these names. Hooks are
called once per plugin, when :func:`egta_core.plugins.host.load_plugins` runs (each
``egta`` command does this at start-up); the order between plugins is not defined,
so never depend on it.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import pluggy

if TYPE_CHECKING:
    from egta_core.plugins.registry import DomainRegistry, OracleRegistry, SolverRegistry

PROJECT = "egta"

#: Marks a hook specification (used by egtakit itself).
hookspec = pluggy.HookspecMarker(PROJECT)
#: Marks a plugin's implementation of a hook: ``@hookimpl def egta_register_solvers(registry): ...``
hookimpl = pluggy.HookimplMarker(PROJECT)


@hookspec
def egta_register_solvers(registry: SolverRegistry) -> None:
    """Add solvers to ``registry``.

    Parameters
    ----------
    registry : egta_core.plugins.registry.SolverRegistry
        Call ``registry.add(name, factory, summary)`` for each solver. ``factory``
        is a callable (typically the solver class) or a lazy ``"module:attr"``
        string; called with keyword parameters, it returns an object following the
        :class:`egta_core.solving.Solver` protocol.

    Called once per plugin when plugins are loaded. A name another plugin already
    registered is refused (:class:`egta_core.errors.DuplicateNameError`, naming
    both plugins), and none of this plugin's registrations are kept.
    """


@hookspec
def egta_register_domains(registry: DomainRegistry) -> None:
    """Add domains (a simulator and its roles) to ``registry``.

    Parameters
    ----------
    registry : egta_core.plugins.registry.DomainRegistry
        Call ``registry.add(name, factory, summary)`` for each domain; ``factory``
        is a callable or a lazy ``"module:attr"`` string that builds the domain from
        keyword parameters.

    Called once per plugin when plugins are loaded, with the same duplicate rule
    as :func:`egta_register_solvers`.
    """


@hookspec
def egta_register_oracles(registry: OracleRegistry) -> None:
    """Add best-response oracles for strategy exploration (``egta explore --oracle NAME``).

    Parameters
    ----------
    registry : egta_core.plugins.registry.OracleRegistry
        Call ``registry.add(name, factory, summary)`` for each oracle; ``factory`` is a callable or a
        lazy ``"module:attr"`` string that builds, from keyword parameters, an object following
        :class:`egta_core.exploring.contract.BestResponseOracle`.

    Called once per plugin when plugins are loaded, with the same duplicate rule as
    :func:`egta_register_solvers`.
    """
