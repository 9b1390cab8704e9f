"""``egta reduce``: the DPR or HR reduction of a role-symmetric game file (see ``egta reduce --help``)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import TYPE_CHECKING

from egta_core.cli.common import EXIT_INCOMPLETE, EXIT_OK, FORMATTER, check_output_file, parse_player_counts
from egta_core.errors import EgtaError

if TYPE_CHECKING:
    import numpy as np

    from egta_core.games.metagame import MetaGame
    from egta_core.games.reductions import Kind
    from egta_core.games.role_symmetric import RoleSymmetricGame


def add_parser(commands: argparse._SubParsersAction) -> None:
    """Add ``reduce`` to the ``egta`` parser."""
    reduce = commands.add_parser(
        "reduce",
        help="reduce a role-symmetric game's player counts (DPR or HR)",
        description="Read a role-symmetric GAME (a gameanalysis .json, a count-column .csv, or a symmetric "
        "normal-form game such as egta game writes, read as one role 'all') and write its "
        "deviation-preserving (--dpr) or hierarchical (--hr) reduction to OUT: N players per role, one number "
        "per role, comma-separated. Only exact reductions are computed: DPR of a role from N_r to n_r players "
        "needs (N_r-1)/(n_r-1) whole (and N_r/n_r whole when there are several roles), HR needs N_r/n_r "
        "whole; any other count is refused (exit 2). GAME needs costs only for the profiles the reduction reads; "
        "--needed writes those profiles (to simulate, e.g. with 'egta game DOMAIN --profiles FILE') instead of "
        "reducing.",
        epilog="examples:\n  egta reduce game.json --dpr 4 -o game.dpr4.json\n"
        "  egta reduce market.csv --hr 2,3 -o market.hr.csv\n  egta reduce game.json --dpr 4 --needed -o needed.csv",
        formatter_class=FORMATTER,
    )
    reduce.add_argument(
        "game",
        metavar="GAME",
        help="role-symmetric game file (.json from gameanalysis, or .csv with count: columns), or a symmetric "
        "normal-form game (egta game's output: every player with the same strategies), read as one role 'all'",
    )
    which = reduce.add_mutually_exclusive_group(required=True)
    which.add_argument("--dpr", metavar="N[,N...]", help="deviation-preserving reduction to N players per role")
    which.add_argument("--hr", metavar="N[,N...]", help="hierarchical reduction to N players per role")
    reduce.add_argument("-o", "--output", required=True, metavar="OUT", help="output file: .json or .csv")
    reduce.add_argument(
        "--needed",
        action="store_true",
        help="write the full-game count profiles the reduction reads (a .csv of count: columns), not the reduction",
    )
    reduce.add_argument(
        "--average-seats",
        action="store_true",
        help="a normal-form GAME symmetric only in expectation (Monte Carlo): average each count profile's "
        "cost over its seat assignments instead of refusing seats that differ",
    )
    reduce.set_defaults(run=run, plugins=False)


def run(args: argparse.Namespace, host: object = None) -> int:
    """Run ``egta reduce``; returns the exit status (errors raise :class:`EgtaError`: exit 2)."""
    from egta_core.formats import load_game, save_game
    from egta_core.games.protocol import is_role_symmetric
    from egta_core.games.reductions import full_profiles_needed, reduce_game

    kind: Kind = "dpr" if args.dpr is not None else "hr"
    option = f"--{kind}"
    counts = parse_player_counts(args.dpr if args.dpr is not None else args.hr, option)
    output = check_output_file(args.output)
    loaded = load_game(args.game)
    if is_role_symmetric(loaded):
        game = loaded
    else:
        game = _as_one_role(loaded, args.game, average=args.average_seats)
    if len(counts) == 1 and game.num_roles > 1:
        raise EgtaError(f"{option} {args.dpr or args.hr}: give one count per role ({', '.join(game.roles)})")
    needed = full_profiles_needed(game, kind, counts)
    if args.needed:
        _write_needed(game, needed, output)
        without = int(game.missing[game.profile_indices(needed)].sum())
        print(
            f"wrote {output}: the {len(needed)} full-game profiles {kind.upper()} to {counts} reads "
            f"({without} of them without costs in {args.game})",
            file=sys.stderr,
        )
        return EXIT_OK
    reduced = reduce_game(game, kind, counts)
    save_game(reduced, output)
    print(
        f"wrote {output} ({reduced!r}): read {len(needed)} of the full game's {game.num_profiles} profiles",
        file=sys.stderr,
    )
    if not reduced.is_complete:
        missing = int(reduced.missing.sum())
        print(
            f"egta: {missing} of {reduced.num_profiles} reduced profiles are missing: {args.game} lacks costs for some "
            f"of the {len(needed)} profiles they read (list them with --needed)",
            file=sys.stderr,
        )
        return EXIT_INCOMPLETE
    return EXIT_OK


def _as_one_role(game: MetaGame, path: str, *, average: bool = False) -> RoleSymmetricGame:
    """A normal-form game (``egta game``'s output) read as one role of interchangeable players, said on stderr."""
    from egta_core.errors import InvalidProfileError
    from egta_core.games.role_symmetric import RoleSymmetricGame

    if len(set(game.strategies)) != 1:
        raise EgtaError(
            f"{path}: a normal-form game whose players have different strategies is not symmetric; reduce needs "
            "interchangeable players (or a role-symmetric file: a gameanalysis .json or count-column .csv)"
        )
    try:
        symmetric = RoleSymmetricGame.from_metagame(game, average=average)
    except InvalidProfileError as error:
        raise EgtaError(
            f"{path}: {error} (a game symmetric only in expectation, such as a Monte Carlo one: --average-seats)"
        ) from None
    how = (
        f"each strategy's cost is the mean over the seats playing it, which differed by up to "
        f"{symmetric.symmetry_spread:.3g}"
        if average
        else "where several seat assignments of one are known, their costs were checked to agree"
    )
    print(
        f"read {path} as one role 'all' of its {game.num_players} interchangeable players "
        f"({', '.join(game.players)}), each with the {game.shape[0]} strategies "
        f"{', '.join(game.strategies[0][:4])}{', ...' if game.shape[0] > 4 else ''}; "
        f"{symmetric.num_known_profiles} of {symmetric.num_profiles} count profiles known; {how}",
        file=sys.stderr,
    )
    return symmetric


def _write_needed(game: RoleSymmetricGame, needed: np.ndarray, output: Path) -> None:
    """A count-column CSV of the needed profiles, costs where ``game`` has them (empty cells: missing)."""
    from egta_core.atomic import write_text_atomic
    from egta_core.formats.rs_table import COST_PREFIX, COUNT_PREFIX
    from egta_core.formats.table import format_number

    if output.suffix.lower() != ".csv":
        raise EgtaError(f"{output}: --needed writes a .csv table (count: and cost: columns)")
    names = [f"{role}:{label}" for role, labels in zip(game.roles, game.strategies, strict=True) for label in labels]
    lines = [",".join([COUNT_PREFIX + n for n in names] + [COST_PREFIX + n for n in names])]
    rows = game.profile_indices(needed)
    for vector, row in zip(needed, rows, strict=True):
        costs = [
            "" if c == 0 or game.missing[row] else format_number(float(v))
            for c, v in zip(vector, game.costs[row], strict=True)
        ]
        lines.append(",".join([str(int(c)) for c in vector] + costs))
    write_text_atomic(output, "\n".join(lines) + "\n")
