"""The ``egta`` command.

Stable forms (scripts depend on them)::

    egta plugins [--format table|json]
    egta solvers
    egta domains
    egta solve GAME [--solver NAME]... [--seed N] [--format table|csv|json]
    egta convert IN OUT
    egta game DOMAIN [--k K] [--steps-per-role S] [--param name=value]... -o GAME
    egta plan DOMAIN [--mode open-loop|closed-loop|random] [--solver NAME] [--k K]
              [--steps-per-role S] [--horizon T] [--seed N] [--param name=value]... --out DIR
    egta reproduce [--out DIR] [--seeds N]
    egta cache info|clear [PATH]

User errors (a bad file, an unknown name) print one line, ``egta: error: ...``,
and exit with status 2; no traceback.
"""

from __future__ import annotations

import argparse
import csv
import io
import json
import sys
import time
import warnings
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from egta_core import __version__
from egta_core.errors import EgtaError, GameFormatError
from egta_core.formats import SUFFIXES, load_game, save_game
from egta_core.game import MetaGame
from egta_core.plugins import BLOCK_VARIABLE, STRICT_VARIABLE, PluginHost, load_plugins
from egta_core.registry import missing_optional
from egta_core.solver import EQUILIBRIUM_TOLERANCE, SolverResult, run_solver

EXIT_USER_ERROR = 2


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # argparse's own errors: exit 2, one line + usage
        self.print_usage(sys.stderr)
        self.exit(EXIT_USER_ERROR, f"egta: error: {message}\n")


def _build_parser() -> argparse.ArgumentParser:
    formatter = argparse.RawDescriptionHelpFormatter
    parser = _Parser(
        prog="egta",
        description="Empirical game-theoretic analysis: meta-games, solvers, plugins.",
        epilog="Run 'egta COMMAND --help' for a command's options and an example.",
        formatter_class=formatter,
    )
    parser.add_argument("--version", action="version", version=f"egtakit {__version__}")
    commands = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)

    plugins = commands.add_parser(
        "plugins",
        help="list installed plugins and their status",
        description="List every plugin of the 'egta' entry-point group: name, distribution, version, "
        "what it provides and whether it loaded.",
        epilog=f"Skip plugins with {BLOCK_VARIABLE}=name1,name2; make any plugin failure an error with "
        f"{STRICT_VARIABLE}=1.\n\nexample:\n  egta plugins --format json",
        formatter_class=formatter,
    )
    plugins.add_argument("--format", choices=["table", "json"], default="table", help="output format (default: table)")

    commands.add_parser(
        "solvers",
        help="list available solvers",
        description="List every registered solver with a one-line summary.",
        epilog="example:\n  egta solvers",
        formatter_class=formatter,
    )
    commands.add_parser(
        "domains",
        help="list available domains",
        description="List every registered domain (simulator and roles) with a one-line summary.",
        epilog="example:\n  egta domains",
        formatter_class=formatter,
    )

    solve = commands.add_parser(
        "solve",
        help="solve a meta-game with one or more solvers",
        description="Solve GAME (a .csv, .nfg or .json file) with the chosen solvers, or every solver that "
        "supports it, and print one row per (solver, equilibrium). Every profile is scored by the same "
        "regret computation, whatever solver found it.",
        epilog="examples:\n  egta solve game.nfg\n  egta solve game.csv --solver replicator-dynamics "
        "--solver vertex-enumeration --format json",
        formatter_class=formatter,
    )
    solve.add_argument("game", metavar="GAME", help="game file: " + ", ".join(SUFFIXES))
    solve.add_argument(
        "--solver",
        action="append",
        metavar="NAME",
        help="solver to run (repeatable; default: all that support the game)",
    )
    solve.add_argument("--seed", type=int, default=0, help="seed for every random choice (default: 0)")
    solve.add_argument(
        "--format", choices=["table", "csv", "json"], default="table", help="output format (default: table)"
    )
    solve.add_argument(
        "--time-limit", type=float, default=60.0, metavar="SECONDS", help="per-solver time limit (default: 60)"
    )
    solve.add_argument(
        "--tolerance",
        type=float,
        default=EQUILIBRIUM_TOLERANCE,
        help=f"regret at or below which a profile is an equilibrium (default: {EQUILIBRIUM_TOLERANCE:g})",
    )

    convert = commands.add_parser(
        "convert",
        help="convert a game between .csv, .nfg and .json",
        description="Read IN and write OUT, each format chosen by its suffix (.csv, .nfg, .json). Costs are "
        "negated to payoffs for .nfg (Gambit maximises).",
        epilog="example:\n  egta convert game.csv game.nfg",
        formatter_class=formatter,
    )
    convert.add_argument("input", metavar="IN")
    convert.add_argument("output", metavar="OUT")

    def cache_options(sub: argparse.ArgumentParser) -> None:
        group = sub.add_mutually_exclusive_group()
        group.add_argument(
            "--cache",
            type=Path,
            metavar="PATH",
            help="SQLite profile cache (default: $EGTA_CACHE_DIR or ~/.cache/egtakit/profiles.sqlite)",
        )
        group.add_argument("--no-cache", action="store_true", help="do not read or write a persistent cache")

    def domain_options(sub: argparse.ArgumentParser, k_default: int | None, steps_default: int | None) -> None:
        sub.add_argument("domain", metavar="DOMAIN", help="a registered domain (see 'egta domains')")
        sub.add_argument("--k", type=int, default=k_default, help=f"role switches looked ahead (default: {k_default})")
        sub.add_argument(
            "--steps-per-role",
            type=int,
            default=steps_default,
            metavar="S",
            help="steps each role is held, T_rs" + (f" (default: {steps_default})" if steps_default else ""),
        )
        sub.add_argument(
            "--param",
            action="append",
            default=[],
            metavar="NAME=VALUE",
            help="override a domain parameter (repeatable); see docs/collaborative_transport.md",
        )

    game = commands.add_parser(
        "game",
        help="build the meta-game of role sequences at a domain's initial state",
        description="Simulate every profile of role sequences (k segments of S steps) from the domain's initial "
        "state and write the meta-game (costs) to GAME (.csv, .nfg or .json).",
        epilog="example:\n  egta game collaborative-transport --k 3 --steps-per-role 33 -o game.nfg",
        formatter_class=formatter,
    )
    domain_options(game, 3, 33)
    game.add_argument("-o", "--output", required=True, metavar="GAME", help="output file: " + ", ".join(SUFFIXES))
    cache_options(game)
    scale = game.add_argument_group("scale and faults")
    scale.add_argument("--workers", type=int, metavar="N", help="evaluate batches in a local pool of N processes")
    scale.add_argument(
        "--dask-local", type=int, metavar="N", help="start a Dask LocalCluster of N workers (needs egtakit[dask])"
    )
    scale.add_argument("--scheduler", metavar="ADDRESS", help="use the Dask scheduler at ADDRESS (needs egtakit[dask])")
    scale.add_argument(
        "--batch-size", type=int, default=16, metavar="N", help="profiles per unit of work (default: 16)"
    )
    scale.add_argument(
        "--retries", type=int, default=2, metavar="N", help="extra attempts for a failed profile (default: 2)"
    )

    plan = commands.add_parser(
        "plan",
        help="run one episode with each robot planning its own role",
        description="Run one episode of DOMAIN in which each robot has its own receding-horizon planner (own "
        "cache, no communication) and takes its own role from the selected equilibrium. Writes "
        "trajectory.csv, summary.json, trajectory.png and trajectory.gif to DIR.",
        epilog="examples:\n  egta plan collaborative-transport --mode closed-loop --out runs/closed\n"
        "  egta plan collaborative-transport --mode open-loop --param control_cost=2 --out runs/open",
        formatter_class=formatter,
    )
    domain_options(plan, 3, None)
    plan.add_argument(
        "--mode",
        choices=["closed-loop", "open-loop", "random"],
        default="closed-loop",
        help="replan every switch, plan once, or uniform random roles (default: closed-loop)",
    )
    plan.add_argument(
        "--solver",
        default="pure-then-replicator",
        metavar="NAME",
        help="solver (default: pure-then-replicator: every pure equilibrium, else replicator dynamics)",
    )
    plan.add_argument("--horizon", type=int, default=100, metavar="T", help="episode length in steps (default: 100)")
    plan.add_argument("--seed", type=int, default=0, help="seed of the solver and the random baseline (default: 0)")
    plan.add_argument("--no-gif", action="store_true", help="skip the animation (faster)")
    plan.add_argument("--out", required=True, type=Path, metavar="DIR", help="output folder")
    cache_options(plan)

    cache = commands.add_parser(
        "cache",
        help="inspect or empty a profile cache",
        description="Show what a profile cache holds (info) or delete every stored profile (clear).",
        epilog="examples:\n  egta cache info\n  egta cache clear ~/.cache/egtakit/profiles.sqlite",
        formatter_class=formatter,
    )
    cache.add_argument("action", choices=["info", "clear"])
    cache.add_argument("path", nargs="?", type=Path, metavar="PATH", help="cache file (default: the per-user cache)")

    reproduce = commands.add_parser(
        "reproduce",
        help="run the paper's experiment: random, open-loop and closed-loop roles, Table 1 and figures",
        description="Run the paper's case study (collaborative transport): random roles averaged over N seeds, "
        "open-loop (k=3, T_rs=33) and closed-loop (k=3, T_rs=5) planning over T=100 steps. Writes "
        "DIR/costs.csv and DIR/costs.md (the paper's numbers beside ours) and each run's figures.",
        epilog="example:\n  egta reproduce --out results --seeds 20",
        formatter_class=formatter,
    )
    reproduce.add_argument(
        "--out", type=Path, default=Path("results"), metavar="DIR", help="output folder (default: results)"
    )
    reproduce.add_argument("--seeds", type=int, default=20, metavar="N", help="random-baseline seeds (default: 20)")
    reproduce.add_argument(
        "--solver",
        default="pure-then-replicator",
        metavar="NAME",
        help="solver (default: pure-then-replicator: every pure equilibrium, else replicator dynamics)",
    )
    reproduce.add_argument(
        "--param", action="append", default=[], metavar="NAME=VALUE", help="override a domain parameter"
    )
    reproduce.add_argument("--no-gif", action="store_true", help="skip the animations (faster)")
    return parser


# ------------------------------------------------------------------------ output
def _table(header: Sequence[str], rows: Sequence[Sequence[object]]) -> str:
    cells = [[str(h) for h in header]] + [[str(c) for c in row] for row in rows]
    widths = [max(len(r[k]) for r in cells) for k in range(len(header))]
    lines = ["  ".join(c.ljust(w) for c, w in zip(row, widths, strict=True)).rstrip() for row in cells]
    lines.insert(1, "  ".join("-" * w for w in widths))
    return "\n".join(lines) + "\n"


def _support_text(strategy: np.ndarray, labels: Sequence[str]) -> str:
    support = [k for k in np.argsort(-strategy, kind="stable") if strategy[k] > 1e-9]
    if len(support) == 1:
        return labels[support[0]]
    return " + ".join(f"{strategy[k]:.4g} {labels[k]}" for k in support)


def _command_plugins(host: PluginHost, args: argparse.Namespace) -> int:
    if args.format == "json":
        print(json.dumps({"plugins": [p.as_dict() for p in host.plugins]}, indent=1))
        return 0
    rows = [(p.name, p.distribution, p.version, ", ".join(p.provides) or "-", p.status) for p in host.plugins]
    sys.stdout.write(_table(["name", "distribution", "version", "provides", "status"], rows))
    for registry in (host.solvers, host.domains):
        for entry in registry:
            for line in missing_optional(entry):
                print(f"note: {line}")
    print(f"\nSkip plugins with {BLOCK_VARIABLE}=name1,name2; make failures errors with {STRICT_VARIABLE}=1.")
    return 0


def _command_list(registry, kind: str) -> int:
    entries = list(registry)
    if not entries:
        print(f"no {kind}s installed (see 'egta plugins')")
        return 0
    sys.stdout.write(_table(["name", "summary"], [(e.name, e.summary) for e in entries]))
    return 0


def _game_json(game: MetaGame) -> dict:
    return {"players": list(game.players), "strategies": [list(s) for s in game.strategies], "shape": list(game.shape)}


def _result_json(result: SolverResult) -> dict:
    return {
        "solver": result.solver,
        "equilibria": [
            {
                "strategies": [s.tolist() for s in e.strategies],
                "costs": e.costs.tolist(),
                "regret": e.regret,
            }
            for e in result.equilibria
        ],
        "converged": result.converged,
        "seconds": result.seconds,
        "status": result.status,
        "message": result.message,
        "notes": result.notes,
    }


def _command_solve(host: PluginHost, args: argparse.Namespace) -> int:
    game = load_game(args.game)
    game.require_complete("solving")
    if args.time_limit <= 0:
        raise EgtaError(f"--time-limit must be positive, got {args.time_limit:g}")
    if args.solver:
        solvers = [host.solver(name) for name in args.solver]
    else:
        solvers = [host.solver(entry.name) for entry in host.solvers]
        solvers = [s for s in solvers if s.supports(game)]
        if not solvers:
            raise EgtaError(f"{args.game}: no installed solver supports this game (see 'egta solvers')")
    results = []
    for solver in solvers:
        if args.format == "table":
            print(f"running {solver.name} ...", file=sys.stderr, flush=True)
        results.append(run_solver(solver, game, seed=args.seed, time_limit=args.time_limit, tolerance=args.tolerance))
    if args.format == "json":
        print(json.dumps({"game": _game_json(game), "results": [_result_json(r) for r in results]}, indent=1))
        return 0
    players = list(game.players)
    if args.format == "csv":
        buffer = io.StringIO()
        writer = csv.writer(buffer, lineterminator="\n")
        writer.writerow(
            ["solver", "equilibrium"]
            + [f"strategy:{p}" for p in players]
            + [f"cost:{p}" for p in players]
            + ["max_regret", "converged", "seconds", "status"]
        )
        for r in results:
            if not r.equilibria:
                writer.writerow(
                    [r.solver, ""] + [""] * (2 * len(players)) + ["", r.converged, f"{r.seconds:.6g}", r.status]
                )
            for k, e in enumerate(r.equilibria):
                writer.writerow(
                    [r.solver, k]
                    + [" ".join(repr(float(v)) for v in s) for s in e.strategies]
                    + [repr(float(c)) for c in e.costs]
                    + [repr(e.regret), r.converged, f"{r.seconds:.6g}", r.status]
                )
        sys.stdout.write(buffer.getvalue())
        return 0
    rows = []
    for r in results:
        if not r.equilibria:
            rows.append([r.solver, "-"] + ["-"] * (2 * len(players)) + ["-", r.converged, f"{r.seconds:.4f}", r.status])
        for k, e in enumerate(r.equilibria):
            rows.append(
                [r.solver, k]
                + [_support_text(s, game.strategies[i]) for i, s in enumerate(e.strategies)]
                + [f"{c:.6g}" for c in e.costs]
                + [f"{e.regret:.2e}", r.converged, f"{r.seconds:.4f}", r.status]
            )
    print(f"{game!r}")
    sys.stdout.write(
        _table(
            ["solver", "eq"]
            + players
            + [f"cost:{p}" for p in players]
            + ["max regret", "converged", "seconds", "status"],
            rows,
        )
    )
    for r in results:
        for line in ([r.message] if r.message else []) + r.notes:
            print(f"note: {r.solver}: {line}")
    return 0


def _command_convert(args: argparse.Namespace) -> int:
    if Path(args.output).suffix.lower() not in SUFFIXES:  # fail before reading a large input
        raise GameFormatError(
            f"unknown file type {Path(args.output).suffix or '(no suffix)'!r}; use one of {', '.join(SUFFIXES)}",
            source=args.output,
        )
    game = load_game(args.input)
    save_game(game, args.output)
    print(f"wrote {args.output} ({game!r})", file=sys.stderr)
    return 0


def _parameters(pairs: Sequence[str]) -> dict[str, str]:
    out = {}
    for pair in pairs:
        name, sep, value = pair.partition("=")
        if not sep or not name.strip():
            raise EgtaError(f"--param {pair!r}: expected NAME=VALUE")
        out[name.strip()] = value.strip()
    return out


def _check_counts(args: argparse.Namespace) -> None:
    for option in ("k", "steps_per_role", "horizon", "seeds"):
        value = getattr(args, option, None)
        if value is not None and value < 1:
            raise EgtaError(f"--{option.replace('_', '-')} must be at least 1, got {value}")


def _progress_printer(label: str, always: bool = False):
    state = {"start": time.perf_counter(), "shown": False}

    def progress(done: int, total: int) -> None:
        if always or total >= 256 or state["shown"]:
            state["shown"] = True
            print(f"\r{label}: {done}/{total} profiles", end="" if done < total else "\n", file=sys.stderr, flush=True)

    return progress


def _open_cache(args: argparse.Namespace):
    from egta_core.sqlite_cache import SQLiteCache, default_cache_path

    if getattr(args, "no_cache", False):
        return None
    return SQLiteCache(args.cache or default_cache_path())


def _make_executor(args: argparse.Namespace):
    """The executor the options ask for, and a function that shuts it down."""
    chosen = [name for name in ("workers", "dask_local", "scheduler") if getattr(args, name, None)]
    if len(chosen) > 1:
        raise EgtaError("choose one of --workers, --dask-local and --scheduler")
    if args.workers:
        import concurrent.futures
        import multiprocessing

        pool = concurrent.futures.ProcessPoolExecutor(args.workers, mp_context=multiprocessing.get_context("spawn"))
        return pool, pool.shutdown
    if args.dask_local or args.scheduler:
        try:
            from distributed import Client, LocalCluster
        except ImportError:
            raise EgtaError("Dask is not installed; install it with: pip install 'egtakit[dask]'") from None
        if args.dask_local:
            cluster = LocalCluster(
                n_workers=args.dask_local, threads_per_worker=1, processes=True, dashboard_address=None
            )
            client = Client(cluster)

            def close() -> None:
                client.close()
                cluster.close()
        else:
            try:
                client = Client(args.scheduler, timeout=10)
            except OSError as error:
                raise EgtaError(f"--scheduler {args.scheduler}: cannot connect ({error})") from None
            close = client.close
        return client.get_executor(), close
    return None, lambda: None


def _command_game(host: PluginHost, args: argparse.Namespace) -> int:
    from egta_core.builder import build_domain_metagame
    from egta_core.cache import context_key
    from egta_core.executor_build import SimulatorEvaluator, build_with_executor

    _check_counts(args)
    for option in ("workers", "dask_local", "batch_size"):
        value = getattr(args, option)
        if value is not None and value < 1:
            raise EgtaError(f"--{option.replace('_', '-')} must be at least 1, got {value}")
    if args.retries < 0:
        raise EgtaError(f"--retries must be >= 0, got {args.retries}")
    if Path(args.output).suffix.lower() not in SUFFIXES:
        raise GameFormatError(
            f"unknown file type {Path(args.output).suffix or '(no suffix)'!r}; use one of {', '.join(SUFFIXES)}",
            source=args.output,
        )
    domain = host.domain(args.domain, **_parameters(args.param))
    cache = _open_cache(args)
    start = time.perf_counter()
    evaluator = getattr(domain, "evaluator", None)
    if evaluator is None and not (args.workers or args.dask_local or args.scheduler):
        game = build_domain_metagame(
            domain, k=args.k, steps_per_role=args.steps_per_role, cache=cache, progress=_progress_printer(args.domain)
        )
        failed = {}
        line = f"{game.num_profiles} profiles"
    else:
        if evaluator is None:
            evaluator = SimulatorEvaluator(domain.simulator)
        state = domain.initial_state()
        version = getattr(domain, "version", None) or domain.simulator.version
        context = context_key(domain.name, domain.parameters, version, state, args.steps_per_role)
        executor, close = _make_executor(args)
        try:
            game, report = build_with_executor(
                evaluator,
                domain.roles,
                state,
                k=args.k,
                steps_per_role=args.steps_per_role,
                players=domain.players,
                executor=executor,
                cache=cache,
                cache_context=context,
                batch_size=args.batch_size,
                retries=args.retries,
                progress=_progress_printer(args.domain, always=True),
                title=f"{domain.name} role sequences, k={args.k}, steps per role={args.steps_per_role}",
            )
        finally:
            close()
            if hasattr(evaluator, "close"):
                evaluator.close()
        failed = report.failed
        line = report.summary()
    if not game.is_complete and Path(args.output).suffix.lower() == ".nfg":
        raise EgtaError(
            f"{args.output}: the game is incomplete ({len(failed)} profiles failed) and .nfg cannot "
            "hold missing profiles; write .json or .csv"
        )
    save_game(game, args.output)
    print(f"wrote {args.output}: {game!r}; {line}; {time.perf_counter() - start:.3f} s", file=sys.stderr)
    if failed:
        for label, message in failed.items():
            print(f"egta: failed profile {label}: {message}", file=sys.stderr)
        print(
            f"egta: {len(failed)} profiles failed after {args.retries} retries; the game is marked incomplete",
            file=sys.stderr,
        )
        return 1
    return 0


def _command_cache(args: argparse.Namespace) -> int:
    from egta_core.sqlite_cache import SQLiteCache, default_cache_path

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
    return 0


def _command_plan(host: PluginHost, args: argparse.Namespace) -> int:
    from egta_core.episode import run_episode
    from egta_core.planner import RecedingHorizonPlanner

    _check_counts(args)
    steps = args.steps_per_role or (33 if args.mode == "open-loop" else 5)
    params = _parameters(args.param)
    world = host.domain(args.domain, **params)  # validates the name and parameters first
    writer = getattr(world, "write_episode", None)
    if writer is None:  # say so before running the episode, not after
        raise EgtaError(f"domain {args.domain!r} cannot write episodes (it has no write_episode method)")
    if args.mode != "random":
        host.solver(args.solver)
    planners = [
        RecedingHorizonPlanner(
            host.domain(args.domain, **params),  # each robot its own model of the world
            i,
            solver=host.solver(args.solver) if args.mode != "random" else None,
            k=args.k,
            steps_per_role=steps,
            mode=args.mode,
            seed=args.seed,
            cache=_open_cache(args),  # each robot its own connection (and, on real robots, its own file)
        )
        for i in range(len(world.roles))
    ]
    episode = run_episode(world, planners, horizon=args.horizon, steps_per_role=steps)
    summary = writer(episode, args.out, title=f"{args.mode}, k={args.k}, T_rs={steps}", gif=not args.no_gif)
    plans = summary.get("plan_seconds") or [0.0]
    print(
        f"{args.mode}: player costs {[round(c, 2) for c in summary['player_costs']]}, team cost "
        f"{summary.get('team_cost', float('nan')):.2f}, success {summary.get('success')}, collisions "
        f"{summary.get('collisions')}, median plan {1e3 * sorted(plans)[len(plans) // 2]:.2f} ms; wrote {args.out}/"
    )
    return 0


def _command_reproduce(host: PluginHost, args: argparse.Namespace) -> int:
    _check_counts(args)
    domain = host.domain("collaborative-transport", **_parameters(args.param))
    host.solver(args.solver)
    domain.reproduce(lambda: host.solver(args.solver), args.out, seeds=args.seeds, gif=not args.no_gif)
    print((args.out / "costs.md").read_text())
    return 0


def _show_warning(message, category, filename, lineno, file=None, line=None) -> None:
    print(f"egta: warning: {message}", file=sys.stderr)


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``egta`` command; returns the exit status."""
    parser = _build_parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help()
        return EXIT_USER_ERROR
    warnings.showwarning = _show_warning
    try:
        if args.command == "convert":
            return _command_convert(args)
        if args.command == "cache":
            return _command_cache(args)
        host = load_plugins()
        if args.command == "plugins":
            return _command_plugins(host, args)
        if args.command == "solvers":
            return _command_list(host.solvers, "solver")
        if args.command == "domains":
            return _command_list(host.domains, "domain")
        if args.command == "solve":
            return _command_solve(host, args)
        if args.command == "game":
            return _command_game(host, args)
        if args.command == "plan":
            return _command_plan(host, args)
        if args.command == "reproduce":
            return _command_reproduce(host, args)
    except EgtaError as error:
        print(f"egta: error: {error}", file=sys.stderr)
        return EXIT_USER_ERROR
    except BrokenPipeError:
        return 0
    parser.error(f"unknown command {args.command!r}")
    return EXIT_USER_ERROR


if __name__ == "__main__":
    raise SystemExit(main())
