"""``egta report``: one self-contained HTML page of a game file, an ``egta reproduce`` run or an exploration."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import TYPE_CHECKING

from egta_core.cli.common import EXIT_OK, FORMATTER, count

if TYPE_CHECKING:
    from egta_core.plugins.host import PluginHost


def add_parser(commands: argparse._SubParsersAction) -> None:
    """Add ``report`` to the ``egta`` parser."""
    report = commands.add_parser(
        "report",
        help="write one self-contained HTML page of a game file, an egta reproduce run or an egta explore run",
        description="Write PATH's report as one HTML file that needs no server and fetches nothing (figures "
        "inline, styles inline): open it from disk, print it, send it. What PATH is decides what it shows: a "
        "game file (.csv, .nfg, .json; sampled or not, normal-form or role-symmetric) — its size, a cost heatmap "
        "per player, the default solvers' answers with their regret (and bootstrap interval and certified bound "
        "when sampled) and the pure-profile response graph with its sink components; an 'egta reproduce' folder "
        "(the case study or --robots) — the run's settings and timing, its cost tables, paired comparisons and "
        "claims, its figures and every episode with its trajectory picture; an 'egta explore' folder — the "
        "stop, gain against iterations and cells, the populations and the final equilibrium.",
        epilog="examples:\n  egta report results -o results/report.html\n  egta report game.nfg -o game.html\n"
        "  egta report run -o run/report.html",
        formatter_class=FORMATTER,
    )
    report.add_argument("path", metavar="PATH", help="a game file, an egta reproduce folder or an egta explore folder")
    report.add_argument("-o", "--out", type=Path, required=True, metavar="HTML", help="the page to write")
    report.add_argument(
        "--graph-limit",
        type=count(1),
        default=None,
        metavar="N",
        help="draw a game's response graph up to N pure profiles (default: 256; larger games get a sentence)",
    )
    report.set_defaults(run=run, plugins=True)


def run(args: argparse.Namespace, host: PluginHost) -> int:
    """``egta report``; the exit status."""
    from egta_core.reporting import write_report

    started = time.perf_counter()
    out = write_report(Path(args.path), args.out, host=host, graph_limit=args.graph_limit)
    size = out.stat().st_size
    print(
        f"wrote {out} ({size / 1e6:.1f} MB, {time.perf_counter() - started:.1f} s): open it in a browser",
        file=sys.stdout,
    )
    return EXIT_OK
