"""``egta cache``: inspect or empty the persistent profile cache."""

from __future__ import annotations

import argparse
from pathlib import Path

from egta_core.cli.common import EXIT_OK, FORMATTER
from egta_core.errors import EgtaError


def add_parser(commands: argparse._SubParsersAction) -> None:
    """Add ``cache`` to the ``egta`` parser."""
    cache = commands.add_parser(
        "cache",
        help="inspect or empty a profile cache",
        description="Show what a profile cache holds (info) or delete every stored profile (clear).",
        epilog="examples:\n  egta cache info\n  egta cache clear ~/.cache/egtakit/profiles.sqlite",
        formatter_class=FORMATTER,
    )
    cache.add_argument("action", choices=["info", "clear"])
    cache.add_argument("path", nargs="?", type=Path, metavar="PATH", help="cache file (default: the per-user cache)")
    cache.set_defaults(run=run, plugins=False)


def run(args: argparse.Namespace, host: object = None) -> int:
    """``egta cache info|clear [PATH]``; the exit status."""
    from egta_core.building.sqlite_cache import SQLiteCache, default_cache_path

    path = args.path or default_cache_path()
    if not path.exists():
        raise EgtaError(f"{path}: no such cache file")
    with SQLiteCache(path) as cache:
        if args.action == "info":
            info = cache.info()
            print(
                f"{info['path']}: {info['profiles']} profiles in {info['contexts']} builds, "
                f"{info['bytes'] / 1024:.1f} KiB, schema {info['schema']}"
            )
        else:
            print(f"{path}: cleared {cache.clear()} profiles")
    return EXIT_OK
