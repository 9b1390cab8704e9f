"""``egta plugins``, ``egta solvers``, ``egta domains`` and ``egta oracles``: what is installed."""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Iterable
from typing import TYPE_CHECKING, Any

from egta_core.cli.common import EXIT_OK, FORMATTER, fitted_text, table, terminal_width
from egta_core.plugins import BLOCK_VARIABLE, STRICT_VARIABLE

if TYPE_CHECKING:
    from egta_core.plugins.host import PluginHost


def add_parsers(commands: argparse._SubParsersAction) -> None:
    """Add ``plugins``, ``solvers``, ``domains`` and ``oracles`` to the ``egta`` parser."""
    plugins = commands.add_parser(
        "plugins",
        help="list installed plugins and their status",
        description="List every plugin of the 'egta' entry-point group: name, distribution, version, "
        "what it provides and whether it loaded; and optional packages a plugin lacks.",
        epilog=f"Skip plugins with {BLOCK_VARIABLE}=name1,name2; make any plugin failure an error with "
        f"{STRICT_VARIABLE}=1.\n\nexample:\n  egta plugins --format json",
        formatter_class=FORMATTER,
    )
    plugins.add_argument("--format", choices=["table", "json"], default="table", help="output format (default: table)")
    plugins.set_defaults(run=run_plugins, plugins=True)

    solvers = commands.add_parser(
        "solvers",
        help="list available solvers",
        description="List every registered solver with a one-line summary.",
        epilog="example:\n  egta solvers",
        formatter_class=FORMATTER,
    )
    solvers.set_defaults(run=run_solvers, plugins=True)

    domains = commands.add_parser(
        "domains",
        help="list available domains, or one domain's parameters",
        description="List every registered domain (simulator and roles) with a one-line summary; with --params, "
        "list one domain's parameters (default, unit, meaning) and its planning defaults.",
        epilog="examples:\n  egta domains\n  egta domains --params DOMAIN",
        formatter_class=FORMATTER,
    )
    domains.add_argument("--params", metavar="DOMAIN", help="show this domain's parameters")
    domains.set_defaults(run=run_domains, plugins=True)

    oracles = commands.add_parser(
        "oracles",
        help="list available best-response oracles (egta explore --oracle)",
        description="List every registered best-response oracle for strategy exploration with a one-line summary.",
        epilog="example:\n  egta oracles",
        formatter_class=FORMATTER,
    )
    oracles.set_defaults(run=run_oracles, plugins=True)


def run_plugins(args: argparse.Namespace, host: PluginHost) -> int:
    """``egta plugins``: one row per plugin, then the optional packages plugins lack."""
    from egta_core.plugins.registry import missing_optional

    if args.format == "json":
        print(json.dumps({"plugins": [p.as_dict() for p in host.plugins]}, indent=1))
        return EXIT_OK
    rows = [(p.name, p.distribution, p.version, ", ".join(p.provides) or "-", p.status) for p in host.plugins]
    sys.stdout.write(table(["name", "distribution", "version", "provides", "status"], rows, width=terminal_width()))
    for registry in (host.solvers, host.domains):
        for entry in registry:
            for line in missing_optional(entry):
                print(fitted_text(f"note: {line}"))
    print(
        "\n"
        + fitted_text(f"Skip plugins with {BLOCK_VARIABLE}=name1,name2; make failures errors with {STRICT_VARIABLE}=1.")
    )
    return EXIT_OK


def run_solvers(args: argparse.Namespace, host: PluginHost) -> int:
    """``egta solvers``."""
    return _list(host.solvers, "solver")


def run_oracles(args: argparse.Namespace, host: PluginHost) -> int:
    """``egta oracles``."""
    return _list(host.oracles, "oracle")


def run_domains(args: argparse.Namespace, host: PluginHost) -> int:
    """``egta domains [--params DOMAIN]``."""
    return _domain_params(host, args.params) if args.params else _list(host.domains, "domain")


def _list(registry: Iterable[Any], kind: str) -> int:
    entries = list(registry)
    if not entries:
        print(f"no {kind}s installed (see 'egta plugins')")
        return EXIT_OK
    sys.stdout.write(table(["name", "summary"], [(e.name, e.summary) for e in entries], width=terminal_width()))
    return EXIT_OK


def _domain_params(host: PluginHost, name: str) -> int:
    from egta_core.contracts import DescribesParameters, HasPlanningDefaults, PlanningDefaults, implements

    entry = host.domains.entry(name)
    factory = entry.load_factory()
    print(fitted_text(f"{name}: {entry.summary}"))
    if implements(factory, DescribesParameters):
        rows = [
            (p.name, "required" if p.default is None else p.default, p.unit or "-", p.description)
            for p in factory.parameter_info()
        ]
        print()
        sys.stdout.write(table(["parameter", "default", "unit", "meaning"], rows, width=terminal_width()))
        print("\nSet any of them with --param NAME=VALUE (egta game, egta plan, egta reproduce).")
    else:
        print("\nThis domain does not describe its parameters (it has no parameter_info()); see its documentation.")
    if implements(factory, HasPlanningDefaults) and isinstance(factory.planning_defaults, PlanningDefaults):
        defaults = factory.planning_defaults
        steps = ", ".join(f"{use} {value}" for use, value in defaults.steps_per_role.items())
        print(fitted_text(f"Defaults: k={defaults.k}, steps per role: {steps}; horizon {defaults.horizon} steps."))
    return EXIT_OK
