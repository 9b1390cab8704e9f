"""``egta explore``: the double-oracle loop on a complete game file (see ``egta explore --help``)."""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

from egta_core.cli.common import (
    EXIT_OK,
    FORMATTER,
    SOLVER_HELP,
    cache_options,
    count,
    defaults_of,
    finite,
    open_cache,
    parameters,
    prepare_output_folder,
    solver_factory,
)
from egta_core.errors import EgtaError

if TYPE_CHECKING:
    from egta_core.plugins.host import PluginHost


def add_parser(commands: argparse._SubParsersAction) -> None:
    """Add ``explore`` to the ``egta`` parser."""
    explore = commands.add_parser(
        "explore",
        help="grow each player's strategies by best responses (double oracle / PSRO) on a game file or a domain",
        description="Run the exploration loop on a complete GAME file (.csv, .nfg or .json; a role-symmetric game "
        "gets one population per role), or on a "
        "DOMAIN's role-sequence game from its start state (--k, --steps-per-role, --param as for 'egta game'; "
        "each profile simulated when the loop first reads it, through the profile cache): each "
        "iteration solves the game restricted to the players' populations (--solver; default: pure equilibria "
        "where the restricted game has one, else Lemke-Howson for two players, small-support search beyond), "
        "asks an oracle (--oracle; default: exhaustive, every strategy) for each player's best response to it, "
        "measures its gain through the table, and adds those that gain more than "
        "--eps. It stops when no player gains more than --eps — with an exhaustive oracle a certificate: the "
        "answer is an eps-equilibrium of the whole game — or when a budget runs out, and says which. Every cell "
        "the loop reads counts as a simulation. Writes RUN/history.csv (one row per iteration), RUN/result.json "
        "(iterations, cells, regret in the whole game, stop, populations, equilibrium) and RUN/gain.png.",
        epilog="examples:\n  egta explore game.nfg --eps 1e-6 -o run\n"
        "  egta explore kuhn.csv --eps 1e-9 --start 0/0 --solver lemke-howson -o kuhn-run\n"
        "  egta explore collaborative-transport --param robots=3 --k 5 --steps-per-role 5 --eps 1e-6 --check -o t3",
        formatter_class=FORMATTER,
    )
    explore.add_argument(
        "game", metavar="GAME|DOMAIN", help="a complete normal-form game file (.csv, .nfg or .json), or a domain"
    )
    explore.add_argument("--k", type=count(1), help="DOMAIN: role switches looked ahead (default: the domain's)")
    explore.add_argument(
        "--steps-per-role", type=count(1), metavar="S", help="DOMAIN: steps each role is held (default: the domain's)"
    )
    explore.add_argument(
        "--param", action="append", default=[], metavar="NAME=VALUE", help="DOMAIN: override a parameter (repeatable)"
    )
    explore.add_argument(
        "--check",
        action="store_true",
        help="DOMAIN: build the whole game once at the end to report the answer's regret in it (not counted as cells)",
    )
    cache_options(explore)
    explore.add_argument(
        "--eps",
        type=finite("--eps", positive=False),
        required=True,
        metavar="E",
        help="stop when no player's best response gains more than E (cost units)",
    )
    explore.add_argument("-o", "--out", type=Path, required=True, metavar="RUN", help="output folder")
    explore.add_argument("--solver", metavar="NAME", help=f"the restricted games' solver: {SOLVER_HELP}")
    explore.add_argument(
        "--oracle",
        metavar="NAME",
        default="exhaustive",
        help="the best-response oracle (see 'egta oracles'; default: exhaustive)",
    )
    explore.add_argument(
        "--samples",
        type=count(1),
        default=1,
        metavar="N",
        help="DOMAIN with a noisy simulator: read each profile as the mean of N seeded noise realizations (default: 1)",
    )
    explore.add_argument(
        "--workers",
        type=count(1),
        default=1,
        metavar="W",
        help="DOMAIN: simulate in W processes (the same populations for any W: seeds are keyed on the profile "
        "and the sample, not on the worker)",
    )
    explore.add_argument(
        "--eval-solver",
        metavar="NAME",
        help="another solver for the final restricted game, reported beside the loop's answer in result.json "
        "('evaluation': its equilibrium and regret in the whole game)",
    )
    explore.add_argument(
        "--start",
        metavar="S/S/...",
        help="each player's first strategies, by index or label, players separated by '/', strategies by ',' "
        "(default: every player's first strategy)",
    )
    explore.add_argument("--max-iterations", type=count(1), default=100, metavar="N", help="budget (default: 100)")
    explore.add_argument("--max-cells", type=count(1), default=None, metavar="N", help="budget of cells read")
    explore.add_argument(
        "--time-limit", type=finite("--time-limit", positive=True), default=None, metavar="S", help="budget, seconds"
    )
    explore.add_argument("--seed", type=int, default=0, help="the restricted games' solver's seed (default: 0)")
    explore.set_defaults(run=run, plugins=True)


def _starts(text: str | None, game) -> list[list[int]] | None:
    if text is None:
        return None
    groups = text.split("/")
    players = len(game.shape)
    if len(groups) != players:
        raise EgtaError(f"--start: {len(groups)} groups for {players} players (separate players with '/')")
    out = []
    for i, group in enumerate(groups):
        chosen = []
        for item in (s.strip() for s in group.split(",")):
            if item in game.strategies[i]:
                chosen.append(game.strategies[i].index(item))
            elif item.isdigit() and int(item) < game.shape[i]:
                chosen.append(int(item))
            else:
                raise EgtaError(
                    f"--start: player {game.players[i]!r} has no strategy {item!r} "
                    f"(an index 0..{game.shape[i] - 1} or one of its labels)"
                )
        out.append(chosen)
    return out


def run(args: argparse.Namespace, host: PluginHost) -> int:
    """``egta explore``; the exit status."""
    from egta_core.atomic import write_text_atomic
    from egta_core.exploring import double_oracle
    from egta_core.exploring.tables import DomainTable
    from egta_core.formats import load_game
    from egta_core.games.protocol import is_role_symmetric

    source = Path(args.game)
    game: Any
    if source.exists() or source.suffix.lower() in (".csv", ".nfg", ".json"):
        for option in ("k", "steps_per_role", "check", "param"):
            if getattr(args, option):
                raise EgtaError(f"--{option.replace('_', '-')} applies to a DOMAIN, not to a game file")
        for option in ("samples", "workers"):
            if getattr(args, option) != 1:
                raise EgtaError(f"--{option.replace('_', '-')} applies to a DOMAIN, not to a game file")
        game = load_game(args.game)
        if not game.is_complete:
            missing = len(game.missing) if is_role_symmetric(game) else len(game.missing_profiles())
            raise EgtaError(f"{args.game}: {missing} profiles are missing; exploring a table needs all")
    else:
        if args.game not in host.domains:
            raise EgtaError(f"{args.game!r} is neither a game file nor an installed domain (see 'egta domains')")
        domain = host.domain(args.game, **parameters(args.param))
        defaults = defaults_of(domain)
        executor = None
        if args.workers > 1:
            import concurrent.futures

            executor = concurrent.futures.ProcessPoolExecutor(args.workers)
        game = DomainTable(
            domain,
            domain.initial_state(),
            k=args.k or defaults.k,
            steps_per_role=args.steps_per_role or defaults.steps_for("game"),
            cache=open_cache(args),
            check=args.check,
            samples=args.samples,
            seed=args.seed,
            executor=executor,
            parallelism=args.workers,
        )
    table = game
    if not isinstance(game, DomainTable) and is_role_symmetric(game):
        from egta_core.exploring.tables import RoleSymmetricTable

        table = RoleSymmetricTable(game)
    starts = _starts(args.start, table)
    oracle = host.oracle(args.oracle)
    solver = solver_factory(host, args.solver)() if args.solver else None
    out = prepare_output_folder(args.out)
    try:
        result = double_oracle(
            table,
            epsilon=args.eps,
            solver=solver,
            oracle=oracle,
            starts=starts,
            max_iterations=args.max_iterations,
            max_cells=args.max_cells,
            time_limit=args.time_limit,
            seed=args.seed,
            log=sys.stderr,
            evaluation_solver=solver_factory(host, args.eval_solver)() if args.eval_solver else None,
        )
    finally:
        executor = getattr(table, "oracle", None) and table.oracle.executor
        if executor is not None:
            executor.shutdown()
    rows = [step.row() for step in result.history]
    header = list(rows[0])
    lines = [",".join(header)] + [",".join(_csv_cell(row[h]) for h in header) for row in rows]
    write_text_atomic(out / "history.csv", "\n".join(lines) + "\n")
    summary = result.summary(table)
    write_text_atomic(out / "result.json", json.dumps(summary, indent=1) + "\n")
    written = ["history.csv", "result.json"]
    from egta_core.planning.episode_files import matplotlib_available

    if matplotlib_available():
        _plot(result, out / "gain.png")
        written.append("gain.png")
    if result.stop == "converged" and not result.certified:
        verdict = (
            f"converged against what oracle {result.oracle!r} found (every gain <= {args.eps:g}); it does not search "
            "every strategy, so this is no certificate for the whole game"
        )
    elif result.certified:
        verdict = f"converged: every gain <= {args.eps:g}, an eps-equilibrium of the whole game"
        if result.noise_bound:
            verdict += f" (with the sampling error, +/- {result.noise_bound:.3g} a cell, counted)"
    elif result.stop == "noise":
        verdict = (
            f"stopped (noise) without a certificate: the largest gain {summary['largest_gain']:.6g} is within the "
            f"samples' error band (2 x {result.noise_bound:.3g}) of eps; sample the cells more or raise --eps"
        )
    else:
        verdict = f"stopped ({result.stop}) without a certificate: the largest gain is {summary['largest_gain']:.6g}"
    simulated = getattr(table, "simulated", None)
    if simulated is not None:
        summary["simulated"] = simulated
        write_text_atomic(out / "result.json", json.dumps(summary, indent=1) + "\n")
    regret = "not computed (--check builds the whole game)" if math.isnan(result.regret) else f"{result.regret:.3g}"
    print(
        f"{verdict}; {result.iterations} iterations, population "
        f"{'/'.join(str(len(p)) for p in result.populations)} of {'/'.join(str(s) for s in table.shape)}, "
        f"{result.cells} of {result.total_cells} cells ({result.cells / result.total_cells:.1%}); regret in the "
        f"whole game {regret}; wrote {out}/{', '.join(written)}"
    )
    return EXIT_OK


def _csv_cell(value: object) -> str:
    if isinstance(value, float):
        return "" if math.isnan(value) else repr(value)
    text = str(value)
    return f'"{text}"' if "," in text else text


def _plot(result, path: Path) -> None:
    import io

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from egta_core.atomic import write_bytes_atomic

    gains = [max(step.gains) for step in result.history]
    cells = [step.cells for step in result.history]
    floor = max(min([g for g in gains if g > 0], default=1e-16), 1e-16) / 10
    shown = [max(g, floor) for g in gains]
    fig, axes = plt.subplots(1, 2, figsize=(9.0, 3.6), dpi=110, constrained_layout=True)
    for ax, x, label in ((axes[0], range(1, len(gains) + 1), "iteration"), (axes[1], cells, "cells read")):
        ax.plot(list(x), shown, "o-", color="#1f77b4", ms=3)
        if result.epsilon > 0:
            ax.axhline(result.epsilon, color="black", ls="--", lw=0.8, label=f"eps = {result.epsilon:g}")
            ax.legend(fontsize=8)
        ax.set_yscale("log")
        ax.set_xlabel(label)
        ax.set_ylabel("largest best-response gain (cost, log)")
        ax.grid(alpha=0.3, which="both")
    fig.suptitle(f"double oracle: {result.stop} after {result.iterations} iterations", fontsize=10)
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png")
    plt.close(fig)
    write_bytes_atomic(path, buffer.getvalue())
