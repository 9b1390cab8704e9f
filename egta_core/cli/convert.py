"""``egta convert``: a game file from one format to another, chosen by suffix."""

from __future__ import annotations

import argparse
import sys

from egta_core.cli.common import EXIT_OK, FORMATTER, check_output_file


def add_parser(commands: argparse._SubParsersAction) -> None:
    """Add ``convert`` to the ``egta`` parser."""
    convert = commands.add_parser(
        "convert",
        help="convert a game between .csv, .nfg and .json",
        description="Read IN and write OUT, each format chosen by its suffix (.csv, .nfg, .json). Costs are "
        "negated to payoffs for .nfg (Gambit maximises).",
        epilog="example:\n  egta convert game.csv game.nfg",
        formatter_class=FORMATTER,
    )
    convert.add_argument("input", metavar="IN")
    convert.add_argument("output", metavar="OUT")
    convert.set_defaults(run=run, plugins=False)


def run(args: argparse.Namespace, host: object = None) -> int:
    """``egta convert``; the exit status."""
    from egta_core.formats import load_game, save_game

    output = check_output_file(args.output)  # fail before reading a large input
    game = load_game(args.input)
    save_game(game, output)
    if game.samples is not None and output.suffix.lower() == ".nfg":
        print(f"note: {output} holds the means of {len(game.samples)} samples (.nfg keeps no samples)", file=sys.stderr)
    print(f"wrote {output} ({game!r})", file=sys.stderr)
    return EXIT_OK
