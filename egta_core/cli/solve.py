"""``egta solve``: solve a game file with one or more solvers, every answer judged by the core."""

from __future__ import annotations

import argparse
import csv
import io
import json
import math
import sys
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any

from egta_core.cli.common import (
    EXIT_INCOMPLETE,
    EXIT_OK,
    FORMATTER,
    SOLVER_HELP,
    count,
    count_text,
    fitted_text,
    seconds,
    solver_factory,
    support_text,
    table,
    terminal_width,
    tolerance,
)
from egta_core.errors import EgtaError
from egta_core.formats.files import SUFFIXES
from egta_core.games.protocol import is_role_symmetric
from egta_core.solving.contract import EQUILIBRIUM_TOLERANCE

if TYPE_CHECKING:
    from egta_core.formats import AnyGame
    from egta_core.games.role_symmetric import RoleSymmetricGame
    from egta_core.plugins.host import PluginHost
    from egta_core.solving.contract import Solver
    from egta_core.solving.results import SolverResult


def add_parser(commands: argparse._SubParsersAction) -> None:
    """Add ``solve`` to the ``egta`` parser."""
    solve = commands.add_parser(
        "solve",
        help="solve a meta-game with one or more solvers",
        description="Solve GAME (a .csv, .nfg or .json file) with the chosen solvers — by default a suite chosen "
        "by the game (pure equilibria; for 2 players Lemke-Howson, and vertex enumeration up to 144 profiles; "
        "for 3 or more support search; see 'egta solvers'), with --solver all every installed solver that "
        "supports it — and print one row per (solver, equilibrium). Every profile is scored by the same "
        "regret computation, whatever solver found it. A role-symmetric GAME (a gameanalysis .json, or a .csv "
        "with count:<role>:<strategy> columns) gets one column per role: a count profile or the role's "
        "mixture. Exits 1 when no solver produced a profile.",
        epilog="examples:\n  egta solve game.nfg\n  egta solve game.csv --solver replicator-dynamics:starts=16 "
        "--solver vertex-enumeration --format json",
        formatter_class=FORMATTER,
    )
    solve.add_argument("game", metavar="GAME", help="game file: " + ", ".join(SUFFIXES))
    solve.add_argument(
        "--solver",
        action="append",
        metavar="NAME",
        help=SOLVER_HELP + " (repeatable; 'all': every installed solver that supports the game; default: a suite "
        "chosen by the game: pure equilibria, then for 2 players Lemke-Howson and, up to 12x12, vertex "
        "enumeration; for 3+ players small-support search, exact, with replicator-newton beyond it)",
    )
    solve.add_argument("--seed", type=count(0), default=0, help="seed for every random choice (default: 0)")
    solve.add_argument(
        "--format",
        choices=["table", "csv", "json"],
        default="table",
        help="output format (default: table); csv has one labelled column per strategy probability",
    )
    solve.add_argument(
        "--time-limit", type=seconds, default=60.0, metavar="SECONDS", help="per-solver time limit (default: 60)"
    )
    solve.add_argument(
        "--tolerance",
        type=tolerance,
        default=EQUILIBRIUM_TOLERANCE,
        help=f"regret at or below which a profile is an equilibrium (default: {EQUILIBRIUM_TOLERANCE:g})",
    )
    solve.add_argument(
        "--strict",
        action="store_true",
        help="refuse a CSV profile given on more than one row (by default repeated rows are samples)",
    )
    solve.add_argument(
        "--stream",
        action="store_true",
        help="print each equilibrium to stderr the moment it is found (vertex-enumeration reports in batches while "
        "it runs, other solvers when they return), then the usual output",
    )
    solve.add_argument(
        "--bootstrap",
        type=count(0),
        default=None,
        metavar="B",
        help="a game with several samples per profile (repeated CSV rows): bootstrap resamples for each answer's "
        "95 %% regret interval, seeded by --seed (default: 200; 0: only the certified bound regret + 2 epsilon); "
        "the k-th samples of all profiles with the same number of samples are resampled together, as one draw "
        "of the simulator (common random numbers stay shared)",
    )
    solve.add_argument(
        "--full",
        metavar="GAME",
        help="when GAME is a reduced role-symmetric game (egta reduce): the full game, to report each answer's "
        "regret there too (column 'full regret')",
    )
    solve.set_defaults(run=run, plugins=True)


def run(args: argparse.Namespace, host: PluginHost) -> int:
    """``egta solve``; the exit status."""
    from egta_core.api import default_solvers, result_columns, result_rows, run_many
    from egta_core.formats import load_game

    game = load_game(args.game, strict=args.strict)
    game.require_complete("solving")
    full_game = _load_full_game(args.full, game) if args.full else None
    solvers: list[Solver] | None = None  # None: every installed solver (--solver all)
    if not args.solver:
        solvers = [solver_factory(host, spec)() for spec in default_solvers(game, host)]
    elif args.solver != ["all"]:
        specs = list(dict.fromkeys(s for s in args.solver if s != "all"))  # a repeated --solver runs once
        if len(specs) != len(args.solver) and "all" in args.solver:
            raise EgtaError("--solver all runs every solver: give it alone")
        solvers = [solver_factory(host, spec)() for spec in specs]
    if args.format == "table":
        print(f"solving {args.game} ...", file=sys.stderr, flush=True)
    results = run_many(
        game,
        solvers,
        seed=args.seed,
        time_limit=args.time_limit,
        tolerance=args.tolerance,
        host=host,
        full_game=full_game,
        bootstrap=args.bootstrap,
        on_answer=_answer_printer(game) if args.stream else None,
        on_progress=_progress if solvers is None else None,  # --solver all: which run, which are left out
    )
    status = EXIT_OK if any(r.equilibria for r in results) else EXIT_INCOMPLETE
    if args.format == "json":
        print(json.dumps({"game": _game_json(game), "results": [_result_json(r) for r in results]}, indent=1))
    elif args.format == "csv":
        buffer = io.StringIO()
        writer = csv.writer(buffer, lineterminator="\n")
        writer.writerow(result_columns(game))
        for row in result_rows(game, results):
            writer.writerow([_csv_cell(v) for v in row])
        sys.stdout.write(buffer.getvalue())
    else:
        _print_table(game, results)
    if status != EXIT_OK:
        print("egta: no solver produced a profile (see the status and notes above)", file=sys.stderr)
    return status


def _progress(event: str, solver: str, detail: str) -> None:
    """``egta solve --solver all``: one stderr line per solver left out (and why), started and finished."""
    if event == "skipped":
        print(f"skipped {solver}: it needs {detail}", file=sys.stderr, flush=True)
    elif event == "start":
        print(f"running {solver} ({detail}) ...", file=sys.stderr, flush=True)
    else:
        print(f"  {solver}: {detail}", file=sys.stderr, flush=True)


def _answer_printer(game: AnyGame) -> Callable[[str, Any, float], None]:
    """``egta solve --stream``: one stderr line per answer as it is found."""

    found: dict[str, int] = {}

    def show(solver: str, equilibrium: Any, seconds: float) -> None:
        found[solver] = found.get(solver, 0) + 1
        if equilibrium.counts is not None and is_role_symmetric(game):
            shown = [
                count_text(equilibrium.counts[game.role_slice(i)], game.strategies[i]) for i in range(game.num_roles)
            ]
        else:
            shown = [support_text(s, game.strategies[i]) for i, s in enumerate(equilibrium.strategies)]
        players = " | ".join(f"{p}: {text}" for p, text in zip(game.players, shown, strict=True))
        print(
            f"found {solver} #{found[solver]} after {seconds:.3f} s: {players}; max regret {equilibrium.regret:.2e}",
            file=sys.stderr,
            flush=True,
        )

    return show


def _load_full_game(path: str, game: AnyGame) -> RoleSymmetricGame:
    from egta_core.formats import load_game

    full = load_game(path)
    if not is_role_symmetric(game) or not is_role_symmetric(full):
        raise EgtaError(f"--full {path}: scoring in a full game needs a role-symmetric GAME and full game")
    return full


def _game_json(game: AnyGame) -> dict[str, Any]:

    info: dict[str, Any] = {
        "players": list(game.players),
        "strategies": [list(s) for s in game.strategies],
        "shape": list(game.shape),
    }
    if is_role_symmetric(game):
        info["roles"] = list(game.roles)
        info["role_players"] = list(game.role_players)
    return info


def _result_json(result: SolverResult) -> dict[str, Any]:
    return {
        "solver": result.solver,
        "concept": result.concept,
        "equilibria": [
            {
                "strategies": [s.tolist() for s in e.strategies],
                "costs": e.costs.tolist(),
                "regret": e.regret,
                "player_regrets": e.player_regrets.tolist(),
                "concept_gap": e.concept_gap,
                **({"counts": e.counts.tolist()} if e.counts is not None else {}),
                **({"full_regret": e.full_regret} if not math.isnan(e.full_regret) else {}),
                **({"regret_interval": list(e.regret_interval)} if e.regret_interval is not None else {}),
                **({"regret_bound": e.regret_bound} if not math.isnan(e.regret_bound) else {}),
                **({"joint": e.joint.tolist()} if e.joint is not None else {}),
            }
            for e in result.equilibria
        ],
        "converged": result.converged,
        "seconds": result.seconds,
        "status": result.status,
        "message": result.message,
        "notes": result.notes,
        **({"epsilon": result.epsilon, "confidence": result.confidence} if not math.isnan(result.epsilon) else {}),
    }


def _csv_cell(value: object) -> str:
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return ""
    if isinstance(value, float):
        return repr(value)
    return str(value)


def _interval_text(interval: tuple[float, float] | None) -> str:
    return "-" if interval is None else f"[{interval[0]:.2e}, {interval[1]:.2e}]"


def _print_table(game: AnyGame, results: Sequence[SolverResult]) -> None:

    players = list(game.players)
    role_symmetric = is_role_symmetric(game)
    full = role_symmetric and any(not math.isnan(e.full_regret) for r in results for e in r.equilibria)
    sampled = game.sampled
    # another concept than Nash among the results: its gap beside the Nash regret, and which concept
    concepts = any(r.concept != "nash" for r in results)
    rows: list[list[object]] = []
    for r in results:
        if not r.equilibria:
            rows.append(
                [r.solver, "-"]
                + ["-"] * (2 * len(players))
                + ["-"] * (2 if full else 1)
                + (["-", "-"] if concepts else [])
                + (["-", "-"] if sampled else [])
                + [r.converged, f"{r.seconds:.4f}", r.status]
            )
        for k, e in enumerate(r.equilibria):
            if e.counts is not None and is_role_symmetric(game):
                shown = [count_text(e.counts[game.role_slice(i)], game.strategies[i]) for i in range(game.num_roles)]
            else:
                shown = [support_text(s, game.strategies[i]) for i, s in enumerate(e.strategies)]
            rows.append(
                [r.solver, k]
                + shown
                + [f"{c:.6g}" for c in e.costs]
                + [f"{e.regret:.2e}"]
                + ([f"{e.full_regret:.2e}" if not math.isnan(e.full_regret) else "-"] if full else [])
                + ([r.concept, f"{e.concept_gap:.2e}"] if concepts else [])
                + ([_interval_text(e.regret_interval), f"{e.regret_bound:.2e}"] if sampled else [])
                + [r.converged, f"{r.seconds:.4f}", r.status]
            )
    print(f"{game!r}")
    sys.stdout.write(
        table(
            ["solver", "eq"]
            + players
            + [f"cost:{p}" for p in players]
            + ["max regret"]
            + (["full regret"] if full else [])
            + (["concept", "concept gap"] if concepts else [])
            + (["regret 95% CI", "certified <="] if sampled else [])
            + ["converged", "seconds", "status"],
            rows,
            width=terminal_width(),
            keys=2,
        )
    )
    for r in results:
        for line in ([r.message] if r.message else []) + r.notes:
            print(fitted_text(f"note: {r.solver}: {line}"))
