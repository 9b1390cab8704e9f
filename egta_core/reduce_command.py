"""``egta reduce``: the DPR or HR reduction of a role-symmetric game file (see ``egta reduce --help``)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from egta_core.errors import EgtaError
from egta_core.formats import load_game, save_game
from egta_core.reductions import Kind, full_profiles_needed, reduce_game
from egta_core.rsgame import RoleSymmetricGame


def parse_player_counts(text: str, option: str) -> list[int]:
    """``"4"`` or ``"2,3"`` as whole numbers >= 1; a one-line error naming the option otherwise."""
    counts = []
    for part in text.split(","):
        part = part.strip()
        if not part.isdigit() or int(part) < 1:
            raise EgtaError(f"{option} {text!r}: give whole numbers >= 1, one per role, comma-separated")
        counts.append(int(part))
    return counts


def command_reduce(args: argparse.Namespace) -> int:
    """Run ``egta reduce``; returns the exit status (errors raise :class:`EgtaError`: exit 2)."""
    from egta_core.cli import EXIT_INCOMPLETE, EXIT_OK, _check_output_file

    kind: Kind = "dpr" if args.dpr is not None else "hr"
    option = f"--{kind}"
    counts = parse_player_counts(args.dpr if args.dpr is not None else args.hr, option)
    output = _check_output_file(args.output)
    game = load_game(args.game)
    if not isinstance(game, RoleSymmetricGame):
        raise EgtaError(
            f"{args.game}: not a role-symmetric game (reduce needs a gameanalysis .json or a .csv with "
            "count:<role>:<strategy> columns)"
        )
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
