"""The ``egta`` command: the parser, assembled from one module per subcommand, and the dispatch.

Stable forms (scripts depend on them)::

    egta plugins [--format table|json]
    egta solvers
    egta domains [--params DOMAIN]
    egta oracles
    egta solve GAME [--solver NAME[:key=value,...]]... [--seed N] [--format table|csv|json] [--full GAME]
    egta convert IN OUT
    egta reduce GAME (--dpr N[,N...] | --hr N[,N...]) -o OUT [--needed]
    egta explore GAME|DOMAIN --eps E [--oracle NAME] [--solver NAME] [--start S/S/...] [--max-iterations N] -o RUN
    egta game DOMAIN [--k K] [--steps-per-role S] [--param name=value]... -o GAME
    egta plan DOMAIN [--mode open-loop|closed-loop|random] [--solver NAME[:key=value,...]] [--k K]
              [--steps-per-role S] [--horizon T] [--seed N] [--search auto|full|best-response]
              [--param name=value]... --out DIR
    egta reproduce [DOMAIN] [--out DIR] [--seeds N] [--scenarios M] [--workers N] [--no-gif] [--robots N,...] [--force]
    egta cache info|clear [PATH]
    egta report PATH -o HTML [--graph-limit N]

Exit status: 0 success; 1 the command ran but its result is incomplete (profiles failed
for good in ``egta game``; no requested solver produced a profile in ``egta solve``);
2 a user error (a bad file, option or name: one line ``egta: error: ...``, no traceback);
3 a plugin's bug (its traceback, then one line naming the plugin).

Each subcommand module has ``add_parser(commands)`` (which sets ``run`` and whether the command needs
the plugin host) and ``run(args, host)``. Building the parser imports no plugin host, pandas or scipy,
so ``egta --version`` and ``egta COMMAND --help`` start fast. No module here names a domain: every
default that depends on one (``--k``, ``--steps-per-role``, ``--horizon``) comes from the domain
(:class:`~egta_core.contracts.PlanningDefaults`).
"""

from __future__ import annotations

import argparse
import sys
import warnings
from collections.abc import Sequence
from typing import Any

from egta_core import __version__
from egta_core.cli import cache, convert, explore, game, listing, plan, reduce, report, reproduce, solve
from egta_core.cli.common import EXIT_OK, EXIT_PLUGIN_BUG, EXIT_USER_ERROR, FORMATTER, Parser
from egta_core.errors import EgtaError, PluginBugError

#: The subcommands' parser builders, in the order ``egta --help`` lists them.
_PARSERS = (
    listing.add_parsers,
    solve.add_parser,
    reduce.add_parser,
    explore.add_parser,
    convert.add_parser,
    game.add_parser,
    plan.add_parser,
    cache.add_parser,
    reproduce.add_parser,
    report.add_parser,
)


def build_parser() -> argparse.ArgumentParser:
    """The ``egta`` argument parser with every subcommand."""
    parser = Parser(
        prog="egta",
        description="Empirical game-theoretic analysis: meta-games, solvers, plugins.",
        epilog="Exit status: 0 ok; 1 incomplete result; 2 user error; 3 a plugin's bug.\n"
        "Run 'egta COMMAND --help' for a command's options and an example.",
        formatter_class=FORMATTER,
    )
    parser.add_argument("--version", action="version", version=f"egtakit {__version__}")
    commands = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=Parser)
    for add in _PARSERS:
        add(commands)
    return parser


def _show_warning(message: Any, category: Any, filename: Any, lineno: Any, file: Any = None, line: Any = None) -> None:
    print(f"egta: warning: {message}", file=sys.stderr)


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``egta`` command; returns the exit status."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help()
        return EXIT_USER_ERROR
    warnings.showwarning = _show_warning
    try:
        host = None
        if args.plugins:
            from egta_core.plugins.host import load_plugins

            host = load_plugins()
        return int(args.run(args, host))
    except PluginBugError as error:
        if error.traceback_text:
            sys.stderr.write(error.traceback_text)
        print(f"egta: plugin error: {error}", file=sys.stderr)
        return EXIT_PLUGIN_BUG
    except EgtaError as error:
        print(f"egta: error: {error}", file=sys.stderr)
        return EXIT_USER_ERROR
    except BrokenPipeError:
        return EXIT_OK


if __name__ == "__main__":
    raise SystemExit(main())
