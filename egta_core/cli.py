"""The ``egta`` command.

Stable forms (scripts depend on them)::

    egta plugins [--format table|json]
    egta solvers
    egta domains [--params DOMAIN]
    egta solve GAME [--solver NAME[:key=value,...]]... [--seed N] [--format table|csv|json] [--full GAME]
    egta convert IN OUT
    egta reduce GAME (--dpr N[,N...] | --hr N[,N...]) -o OUT [--needed]
    egta game DOMAIN [--k K] [--steps-per-role S] [--param name=value]... -o GAME
    egta plan DOMAIN [--mode open-loop|closed-loop|random] [--solver NAME[:key=value,...]] [--k K]
              [--steps-per-role S] [--horizon T] [--seed N] [--search auto|full|best-response]
              [--param name=value]... --out DIR
    egta reproduce [DOMAIN] [--out DIR] [--seeds N] [--scenarios M] [--workers N] [--no-gif] [--robots N,...]
    egta cache info|clear [PATH]

Exit status: 0 success; 1 the command ran but its result is incomplete (profiles failed
for good in ``egta game``; no requested solver produced a profile in ``egta solve``);
2 a user error (a bad file, option or name: one line ``egta: error: ...``, no traceback);
3 a plugin's bug (its traceback, then one line naming the plugin).

This module names no domain: every default that depends on one (``--k``,
``--steps-per-role``, ``--horizon``) comes from the domain
(:class:`~egta_core.contracts.PlanningDefaults`).
"""

from __future__ import annotations

import argparse
import csv
import io
import json
import math
import os
import sys
import time
import warnings
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from egta_core import __version__
from egta_core.builder import sequence_labels
from egta_core.contracts import (
    GENERIC_DEFAULTS,
    MODES,
    Closeable,
    DescribesParameters,
    Domain,
    Experiment,
    HasEvaluator,
    HasPlanningDefaults,
    PlanningDefaults,
    ScenarioSuite,
    TeamExperiment,
    implements,
)
from egta_core.errors import EgtaError, GameFormatError, PluginBugError
from egta_core.formats import SUFFIXES, AnyGame, load_game, save_game
from egta_core.game import MetaGame
from egta_core.options import convert_options, parse_spec
from egta_core.plugins import BLOCK_VARIABLE, STRICT_VARIABLE, PluginHost, load_plugins
from egta_core.registry import Registry, missing_optional
from egta_core.rsgame import RoleSymmetricGame
from egta_core.solver import EQUILIBRIUM_TOLERANCE, Solver, SolverResult

EXIT_OK = 0
EXIT_INCOMPLETE = 1
EXIT_USER_ERROR = 2
EXIT_PLUGIN_BUG = 3
#: The solver ``egta plan`` and ``egta reproduce`` use by default.
DEFAULT_PLAN_SOLVER = "pure-or-least-regret"


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> Any:  # argparse's own errors: exit 2, one line + usage
        self.print_usage(sys.stderr)
        self.exit(EXIT_USER_ERROR, f"egta: error: {message}\n")


# ------------------------------------------------------------------------ option types
def _count(minimum: int) -> Callable[[str], int]:
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None
        if value < minimum:
            raise argparse.ArgumentTypeError(f"must be at least {minimum}, got {value}")
        return value

    parse.__name__ = "whole number"
    return parse


def _finite(what: str, *, positive: bool) -> Callable[[str], float]:
    """A parser of finite numbers ``> 0`` (``positive``) or ``>= 0``; NaN and infinities refused."""
    bound = "> 0" if positive else ">= 0"

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected {what}, got {text!r}") from None
        if not math.isfinite(value) or value < 0 or (positive and value == 0):
            raise argparse.ArgumentTypeError(f"must be {what} {bound} (finite), got {text!r}")
        return value

    parse.__name__ = what
    return parse


_seconds = _finite("a number of seconds", positive=True)
_tolerance = _finite("a number", positive=False)


_SOLVER_HELP = (
    "NAME or NAME:key=value,... with options of the solver's factory, e.g. "
    "replicator-dynamics:max_iterations=5000,tolerance=1e-9"
)


def _build_parser() -> argparse.ArgumentParser:
    formatter = argparse.RawDescriptionHelpFormatter
    parser = _Parser(
        prog="egta",
        description="Empirical game-theoretic analysis: meta-games, solvers, plugins.",
        epilog="Exit status: 0 ok; 1 incomplete result; 2 user error; 3 a plugin's bug.\n"
        "Run 'egta COMMAND --help' for a command's options and an example.",
        formatter_class=formatter,
    )
    parser.add_argument("--version", action="version", version=f"egtakit {__version__}")
    commands = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)

    plugins = commands.add_parser(
        "plugins",
        help="list installed plugins and their status",
        description="List every plugin of the 'egta' entry-point group: name, distribution, version, "
        "what it provides and whether it loaded; and optional packages a plugin lacks.",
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
    domains = commands.add_parser(
        "domains",
        help="list available domains, or one domain's parameters",
        description="List every registered domain (simulator and roles) with a one-line summary; with --params, "
        "list one domain's parameters (default, unit, meaning) and its planning defaults.",
        epilog="examples:\n  egta domains\n  egta domains --params DOMAIN",
        formatter_class=formatter,
    )
    domains.add_argument("--params", metavar="DOMAIN", help="show this domain's parameters")

    solve = commands.add_parser(
        "solve",
        help="solve a meta-game with one or more solvers",
        description="Solve GAME (a .csv, .nfg or .json file) with the chosen solvers, or every solver that "
        "supports it, and print one row per (solver, equilibrium). Every profile is scored by the same "
        "regret computation, whatever solver found it. A role-symmetric GAME (a gameanalysis .json, or a .csv "
        "with count:<role>:<strategy> columns) gets one column per role: a count profile or the role's "
        "mixture. Exits 1 when no solver produced a profile.",
        epilog="examples:\n  egta solve game.nfg\n  egta solve game.csv --solver replicator-dynamics:starts=16 "
        "--solver vertex-enumeration --format json",
        formatter_class=formatter,
    )
    solve.add_argument("game", metavar="GAME", help="game file: " + ", ".join(SUFFIXES))
    solve.add_argument(
        "--solver",
        action="append",
        metavar="NAME",
        help=_SOLVER_HELP + " (repeatable; 'all': every installed solver that supports the game; default: a suite "
        "chosen by the game: pure equilibria, then for 2 players Lemke-Howson and, up to 12x12, vertex "
        "enumeration; for 3+ players small-support search, exact, with replicator-newton beyond it)",
    )
    solve.add_argument("--seed", type=_count(0), default=0, help="seed for every random choice (default: 0)")
    solve.add_argument(
        "--format",
        choices=["table", "csv", "json"],
        default="table",
        help="output format (default: table); csv has one labelled column per strategy probability",
    )
    solve.add_argument(
        "--time-limit", type=_seconds, default=60.0, metavar="SECONDS", help="per-solver time limit (default: 60)"
    )
    solve.add_argument(
        "--tolerance",
        type=_tolerance,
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
        type=_count(0),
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

    reduce = commands.add_parser(
        "reduce",
        help="reduce a role-symmetric game's player counts (DPR or HR)",
        description="Read a role-symmetric GAME (a gameanalysis .json or a count-column .csv) and write its "
        "deviation-preserving (--dpr) or hierarchical (--hr) reduction to OUT: N players per role, one number "
        "per role, comma-separated. Only exact reductions are computed: DPR of a role from N_r to n_r players "
        "needs (N_r-1)/(n_r-1) whole (and N_r/n_r whole when there are several roles), HR needs N_r/n_r "
        "whole; any other count is refused (exit 2). GAME needs costs only for the profiles the reduction reads; "
        "--needed writes those profiles (to simulate) instead of reducing.",
        epilog="examples:\n  egta reduce game.json --dpr 4 -o game.dpr4.json\n"
        "  egta reduce market.csv --hr 2,3 -o market.hr.csv\n  egta reduce game.json --dpr 4 --needed -o needed.csv",
        formatter_class=formatter,
    )
    reduce.add_argument("game", metavar="GAME", help="role-symmetric game file: .json (gameanalysis) or .csv")
    which = reduce.add_mutually_exclusive_group(required=True)
    which.add_argument("--dpr", metavar="N[,N...]", help="deviation-preserving reduction to N players per role")
    which.add_argument("--hr", metavar="N[,N...]", help="hierarchical reduction to N players per role")
    reduce.add_argument("-o", "--output", required=True, metavar="OUT", help="output file: .json or .csv")
    reduce.add_argument(
        "--needed",
        action="store_true",
        help="write the full-game count profiles the reduction reads (a .csv of count: columns), not the reduction",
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

    def domain_options(sub: argparse.ArgumentParser) -> None:
        sub.add_argument("domain", metavar="DOMAIN", help="a registered domain (see 'egta domains')")
        sub.add_argument("--k", type=_count(1), help="role switches looked ahead (default: the domain's)")
        sub.add_argument(
            "--steps-per-role",
            type=_count(1),
            metavar="S",
            help="steps each role is held, T_rs (default: the domain's)",
        )
        sub.add_argument(
            "--param",
            action="append",
            default=[],
            metavar="NAME=VALUE",
            help="override a domain parameter (repeatable); 'egta domains --params DOMAIN' lists them",
        )

    game = commands.add_parser(
        "game",
        help="build the meta-game of role sequences at a domain's initial state",
        description="Simulate every profile of role sequences (k segments of S steps) from the domain's initial "
        "state and write the meta-game (costs) to GAME (.csv, .nfg or .json). Finished work is kept in the "
        "profile cache as it goes, so a killed build resumes. Profiles that fail for good are reported by label "
        "and left out (exit status 1).",
        epilog="examples (DOMAIN: a name from 'egta domains'):\n  egta game DOMAIN -o game.nfg\n"
        "  egta game DOMAIN --k 3 --steps-per-role 33 --workers 2 -o game.json",
        formatter_class=formatter,
    )
    domain_options(game)
    game.add_argument("-o", "--output", required=True, metavar="GAME", help="output file: " + ", ".join(SUFFIXES))
    game.add_argument(
        "--samples",
        type=_samples_option,
        default=1,
        metavar="N|auto",
        help="a noisy domain: simulate every profile N times, each sample one seeded noise realization shared by "
        "all profiles (common random numbers); the game holds the means and every sample (default: 1). auto: "
        "sample adaptively until the selected pure profile's regret is certified <= --epsilon (95 %%, t-intervals on "
        "each deviator's gain over paired samples, in which the shared noise cancels) or --budget samples are spent",
    )
    game.add_argument(
        "--epsilon",
        type=_finite("--epsilon", positive=True),
        metavar="E",
        help="with --samples auto: the regret to certify",
    )
    game.add_argument(
        "--budget", type=_count(1), metavar="B", help="with --samples auto: the most samples to draw (default: 100000)"
    )
    game.add_argument("--seed", type=_count(0), default=0, help="seed of the samples' noise (default: 0)")
    cache_options(game)
    scale = game.add_argument_group("scale and faults")
    scale.add_argument("--workers", type=_count(1), metavar="N", help="run work units in a local pool of N processes")
    scale.add_argument(
        "--dask-local", type=_count(1), metavar="N", help="start a Dask LocalCluster of N workers (needs egtakit[dask])"
    )
    scale.add_argument("--scheduler", metavar="ADDRESS", help="use the Dask scheduler at ADDRESS (needs egtakit[dask])")
    scale.add_argument(
        "--unit-size",
        "--batch-size",
        dest="unit_size",
        type=_count(1),
        metavar="N",
        help="profiles per unit of work (whole sub-trees of the prefix tree; default: 4096 in process, "
        "else 4 units per worker)",
    )
    scale.add_argument(
        "--retries", type=_count(0), default=2, metavar="N", help="extra attempts for a failed profile (default: 2)"
    )
    scale.add_argument(
        "--force", action="store_true", help="build even beyond 10 million profiles (EGTA_MAX_BUILD_PROFILES)"
    )

    plan = commands.add_parser(
        "plan",
        help="run one episode with each robot planning its own role",
        description="Run one episode of DOMAIN in which each robot has its own receding-horizon planner (own "
        "cache, no communication) and takes its own role from the selected equilibrium. Writes the domain's "
        "episode files to DIR (at least trajectory.csv and summary.json; figures with matplotlib).",
        epilog="examples (DOMAIN: a name from 'egta domains'):\n"
        "  egta plan DOMAIN --mode closed-loop --out runs/closed\n"
        "  egta plan DOMAIN --mode open-loop --param NAME=VALUE --out runs/open",
        formatter_class=formatter,
    )
    domain_options(plan)
    plan.add_argument(
        "--mode",
        choices=list(MODES),
        default="closed-loop",
        help="replan every switch, plan once, or uniform random roles (default: closed-loop)",
    )
    plan.add_argument(
        "--solver",
        default=DEFAULT_PLAN_SOLVER,
        metavar="NAME",
        help=f"{_SOLVER_HELP} (default: {DEFAULT_PLAN_SOLVER}: every pure equilibrium, else the least-regret pure "
        "profiles; no seed enters, so independent robots agree)",
    )
    plan.add_argument("--horizon", type=_count(1), metavar="T", help="episode length in steps (default: the domain's)")
    plan.add_argument(
        "--search",
        choices=["auto", "full", "best-response"],
        default="auto",
        help="full: build and solve the whole meta-game; best-response: explore pure profiles, each confirmed "
        "against every unilateral deviation (for teams); auto (default): full up to 4096 profiles",
    )
    plan.add_argument(
        "--seed", type=_count(0), default=0, help="seed of the solver and the random baseline (default: 0)"
    )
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
        help="run a domain's experiment (default: the paper's case study), with its tables and figures",
        description="Run the experiment a domain provides. The default domain is the one that registers the "
        "paper's case study (registered with experiment=True by egtakit). The case study runs every method "
        "(random roles every 5 and 33 steps over N seeds, the four static role pairs, open-loop and closed-loop "
        "planning with and without the cost-to-go, and with the paper's replicator dynamics) on the paper's "
        "scenario (DIR/costs.md, the paper's numbers beside ours, and each run's files and figures) and on a "
        "seeded suite of M scenarios (DIR/suite.md and suite.csv: means with 95 % confidence intervals, one "
        "CSV row per scenario, method and seed), counts the paper's claims (DIR/claims.md), and checks which "
        "survive a ±20 % change of each parameter (DIR/sensitivity.png).",
        epilog="examples:\n  egta reproduce --out results\n  egta reproduce --scenarios 200 --workers 4 --no-gif\n"
        "  egta reproduce --scenarios 0 --seeds 8   (the paper's scenario only)\n"
        "  egta reproduce DOMAIN --param NAME=VALUE --out results-2\n"
        "  egta reproduce --robots 2,4,6,8,10 --out teams   (N-robot teams against assignment baselines)",
        formatter_class=formatter,
    )
    reproduce.add_argument(
        "domain", nargs="?", metavar="DOMAIN", help="a domain that provides an experiment (default: see above)"
    )
    reproduce.add_argument(
        "--out", type=Path, default=Path("results"), metavar="DIR", help="output folder (default: results)"
    )
    reproduce.add_argument(
        "--seeds",
        type=_count(1),
        default=20,
        metavar="N",
        help="random-baseline runs on the paper's scenario, and seed pairs for its coordination count (default: 20)",
    )
    reproduce.add_argument(
        "--solver",
        default=DEFAULT_PLAN_SOLVER,
        metavar="NAME",
        help=f"{_SOLVER_HELP} (default: {DEFAULT_PLAN_SOLVER})",
    )
    reproduce.add_argument(
        "--param", action="append", default=[], metavar="NAME=VALUE", help="override a domain parameter"
    )
    reproduce.add_argument(
        "--scenarios",
        type=_count(0),
        default=None,
        metavar="M",
        help="size of the seeded scenario suite run besides the paper's scenario; 0: none "
        "(default: the domain's, 50 for the case study)",
    )
    reproduce.add_argument(
        "--workers",
        type=_count(1),
        default=None,
        metavar="N",
        help="processes for the suite (default: the CPUs this process may use, at most 4)",
    )
    reproduce.add_argument("--no-gif", action="store_true", help="skip the animations (faster)")
    reproduce.add_argument(
        "--robots",
        metavar="N[,N...]",
        help="run the team experiment instead: every method on --scenarios M scenarios (default: the domain's, 20 "
        "for the case study) for each team size N (DIR/teams.md, teams.csv, team_cost.png, replan_time.png)",
    )
    return parser


# ------------------------------------------------------------------------ output paths
def _check_output_file(path: str | Path) -> Path:
    """Refuse, before any work, an output file that cannot be written: bad suffix, a folder, no parent folder."""
    path = Path(path)
    if path.suffix.lower() not in SUFFIXES:
        raise GameFormatError(
            f"unknown file type {path.suffix or '(no suffix)'!r}; use one of {', '.join(SUFFIXES)}", source=str(path)
        )
    if path.is_dir():
        raise EgtaError(f"{path}: is a folder; give a file name")
    parent = path.parent if str(path.parent) else Path(".")
    if not parent.is_dir():
        raise EgtaError(f"{path}: the folder {parent} does not exist (create it first)")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise EgtaError(f"{path}: the folder {parent} is not writable")
    if path.exists() and not os.access(path, os.W_OK):
        raise EgtaError(f"{path}: exists and is not writable")
    return path


def _prepare_output_folder(path: Path) -> Path:
    """Create the output folder now (or refuse in one line), before any work is done."""
    if path.exists() and not path.is_dir():
        raise EgtaError(f"--out {path}: exists and is not a folder")
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise EgtaError(f"--out {path}: cannot create the folder ({error.strerror or error})") from None
    if not os.access(path, os.W_OK | os.X_OK):
        raise EgtaError(f"--out {path}: the folder is not writable")
    return path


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


def _progress_printer(label: str, *, always: bool = False, stream: Any = None) -> Callable[[int, int], None]:
    """Progress on stderr: one updating line on a terminal; whole lines (every 10 %) in a log."""
    stream = stream or sys.stderr
    terminal = hasattr(stream, "isatty") and stream.isatty()
    state = {"shown": False, "last_tenth": -1}

    def progress(done: int, total: int) -> None:
        if not (always or total >= 256 or state["shown"]):
            return
        state["shown"] = True
        text = f"{label}: {done}/{total} profiles"
        if terminal:
            print(f"\r{text}", end="" if done < total else "\n", file=stream, flush=True)
            return
        tenth = 10 if done >= total else (10 * done) // max(total, 1)
        if tenth > state["last_tenth"]:
            state["last_tenth"] = tenth
            print(text, file=stream, flush=True)

    return progress


def _command_plugins(host: PluginHost, args: argparse.Namespace) -> int:
    if args.format == "json":
        print(json.dumps({"plugins": [p.as_dict() for p in host.plugins]}, indent=1))
        return EXIT_OK
    rows = [(p.name, p.distribution, p.version, ", ".join(p.provides) or "-", p.status) for p in host.plugins]
    sys.stdout.write(_table(["name", "distribution", "version", "provides", "status"], rows))
    for registry in (host.solvers, host.domains):
        for entry in registry:
            for line in missing_optional(entry):
                print(f"note: {line}")
    print(f"\nSkip plugins with {BLOCK_VARIABLE}=name1,name2; make failures errors with {STRICT_VARIABLE}=1.")
    return EXIT_OK


def _command_list(registry: Registry, kind: str) -> int:
    entries = list(registry)
    if not entries:
        print(f"no {kind}s installed (see 'egta plugins')")
        return EXIT_OK
    sys.stdout.write(_table(["name", "summary"], [(e.name, e.summary) for e in entries]))
    return EXIT_OK


def _defaults_of(domain: object) -> PlanningDefaults:
    return domain.planning_defaults if implements(domain, HasPlanningDefaults) else GENERIC_DEFAULTS


def _command_domain_params(host: PluginHost, name: str) -> int:
    entry = host.domains.entry(name)
    factory = entry.load_factory()
    print(f"{name}: {entry.summary}")
    if implements(factory, DescribesParameters):
        rows = [
            (p.name, "required" if p.default is None else p.default, p.unit or "-", p.description)
            for p in factory.parameter_info()
        ]
        print()
        sys.stdout.write(_table(["parameter", "default", "unit", "meaning"], rows))
        print("\nSet any of them with --param NAME=VALUE (egta game, egta plan, egta reproduce).")
    else:
        print("\nThis domain does not describe its parameters (it has no parameter_info()); see its documentation.")
    if implements(factory, HasPlanningDefaults) and isinstance(factory.planning_defaults, PlanningDefaults):
        defaults = factory.planning_defaults
        steps = ", ".join(f"{use} {value}" for use, value in defaults.steps_per_role.items())
        print(f"Defaults: k={defaults.k}, steps per role: {steps}; horizon {defaults.horizon} steps.")
    return EXIT_OK


def _solver_factory(host: PluginHost, spec: str) -> Callable[[], Solver]:
    """A factory for ``NAME[:key=value,...]``, checked now (name, option names and values)."""
    name, raw = parse_spec(spec)
    entry = host.solvers.entry(name)
    options = convert_options("solver", name, entry.load_factory(), raw)
    host.solver(name, **options)  # build once now: bad values are the user's error before any work

    def build() -> Solver:
        return host.solver(name, **options)

    return build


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


def _command_solve(host: PluginHost, args: argparse.Namespace) -> int:
    from egta_core.api import result_columns, result_rows, run_many

    game = load_game(args.game, strict=args.strict)
    game.require_complete("solving")
    full_game = _load_full_game(args.full, game) if args.full else None
    from egta_core.api import default_solvers

    solvers: list[Solver] | None = None  # None: every installed solver (--solver all)
    if not args.solver:
        solvers = [_solver_factory(host, spec)() for spec in default_solvers(game, host)]
    elif args.solver != ["all"]:
        specs = list(dict.fromkeys(s for s in args.solver if s != "all"))  # a repeated --solver runs once
        if len(specs) != len(args.solver) and "all" in args.solver:
            raise EgtaError("--solver all runs every solver: give it alone")
        solvers = [_solver_factory(host, spec)() for spec in specs]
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
        _print_solve_table(game, results)
    if status != EXIT_OK:
        print("egta: no solver produced a profile (see the status and notes above)", file=sys.stderr)
    return status


def _answer_printer(game: AnyGame) -> Callable[[str, Any, float], None]:
    """``egta solve --stream``: one stderr line per answer as it is found."""
    found: dict[str, int] = {}

    def show(solver: str, equilibrium: Any, seconds: float) -> None:
        found[solver] = found.get(solver, 0) + 1
        if equilibrium.counts is not None and isinstance(game, RoleSymmetricGame):
            shown = [
                _count_text(equilibrium.counts[game.role_slice(i)], game.strategies[i]) for i in range(game.num_roles)
            ]
        else:
            shown = [_support_text(s, game.strategies[i]) for i, s in enumerate(equilibrium.strategies)]
        players = " | ".join(f"{p}: {text}" for p, text in zip(game.players, shown, strict=True))
        print(
            f"found {solver} #{found[solver]} after {seconds:.3f} s: {players}; max regret {equilibrium.regret:.2e}",
            file=sys.stderr,
            flush=True,
        )

    return show


def _load_full_game(path: str, game: AnyGame) -> RoleSymmetricGame:
    full = load_game(path)
    if not isinstance(game, RoleSymmetricGame) or not isinstance(full, RoleSymmetricGame):
        raise EgtaError(f"--full {path}: scoring in a full game needs a role-symmetric GAME and full game")
    return full


def _game_json(game: AnyGame) -> dict[str, Any]:
    info: dict[str, Any] = {
        "players": list(game.players),
        "strategies": [list(s) for s in game.strategies],
        "shape": list(game.shape),
    }
    if isinstance(game, RoleSymmetricGame):
        info["roles"] = list(game.roles)
        info["role_players"] = list(game.role_players)
    return info


def _interval_text(interval: tuple[float, float] | None) -> str:
    return "-" if interval is None else f"[{interval[0]:.2e}, {interval[1]:.2e}]"


def _count_text(counts: np.ndarray, labels: Sequence[str]) -> str:
    return ", ".join(f"{labels[k]} x{int(c)}" for k, c in enumerate(counts) if c)


def _print_solve_table(game: AnyGame, results: Sequence[SolverResult]) -> None:
    players = list(game.players)
    role_symmetric = isinstance(game, RoleSymmetricGame)
    full = role_symmetric and any(not math.isnan(e.full_regret) for r in results for e in r.equilibria)
    sampled = isinstance(game, MetaGame) and game.samples is not None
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
            if e.counts is not None and isinstance(game, RoleSymmetricGame):
                shown = [_count_text(e.counts[game.role_slice(i)], game.strategies[i]) for i in range(game.num_roles)]
            else:
                shown = [_support_text(s, game.strategies[i]) for i, s in enumerate(e.strategies)]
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
        _table(
            ["solver", "eq"]
            + players
            + [f"cost:{p}" for p in players]
            + ["max regret"]
            + (["full regret"] if full else [])
            + (["concept", "concept gap"] if concepts else [])
            + (["regret 95% CI", "certified <="] if sampled else [])
            + ["converged", "seconds", "status"],
            rows,
        )
    )
    for r in results:
        for line in ([r.message] if r.message else []) + r.notes:
            print(f"note: {r.solver}: {line}")


def _command_convert(args: argparse.Namespace) -> int:
    output = _check_output_file(args.output)  # fail before reading a large input
    game = load_game(args.input)
    save_game(game, output)
    if isinstance(game, MetaGame) and game.samples is not None and output.suffix.lower() == ".nfg":
        print(f"note: {output} holds the means of {len(game.samples)} samples (.nfg keeps no samples)", file=sys.stderr)
    print(f"wrote {output} ({game!r})", file=sys.stderr)
    return EXIT_OK


def _parameters(pairs: Sequence[str]) -> dict[str, str]:
    out = {}
    for pair in pairs:
        name, sep, value = pair.partition("=")
        if not sep or not name.strip():
            raise EgtaError(f"--param {pair!r}: expected NAME=VALUE")
        out[name.strip()] = value.strip()
    return out


def _open_cache(args: argparse.Namespace) -> Any:
    from egta_core.sqlite_cache import SQLiteCache, default_cache_path

    if getattr(args, "no_cache", False):
        return None
    return SQLiteCache(args.cache or default_cache_path())


def _notes_for_domain(host: PluginHost, name: str) -> None:
    for line in missing_optional(host.domains.entry(name)):
        print(f"note: {line}", file=sys.stderr)


def _command_game(host: PluginHost, args: argparse.Namespace) -> int:
    from egta_core.builder import build_domain_game
    from egta_core.executors import open_executor

    output = _check_output_file(args.output)
    domain: Domain = host.domain(args.domain, **_parameters(args.param))
    defaults = _defaults_of(domain)
    k = args.k or defaults.k
    steps = args.steps_per_role or defaults.steps_for("game")
    if args.samples == "auto":
        return _command_game_adaptive(domain, args, output, k, steps)
    if args.epsilon is not None or args.budget is not None:
        raise EgtaError("--epsilon and --budget go with --samples auto")
    cache = _open_cache(args)
    start = time.perf_counter()
    with open_executor(args.workers, args.dask_local, args.scheduler) as chosen:
        try:
            game, report = build_domain_game(
                domain,
                k=k,
                steps_per_role=steps,
                cache=cache,
                executor=chosen.executor,
                parallelism=chosen.workers,
                unit_size=args.unit_size,
                retries=args.retries,
                progress=_progress_printer(args.domain, always=chosen.executor is not None),
                force=args.force,
                samples=args.samples,
                seed=args.seed,
            )
        finally:
            if implements(domain, HasEvaluator) and implements(domain.evaluator, Closeable):
                domain.evaluator.close()
    if not game.is_complete and output.suffix.lower() == ".nfg":
        for label, message in report.failed.items():
            print(f"egta: failed profile {label}: {message}", file=sys.stderr)
        raise EgtaError(
            f"{output}: {len(report.failed)} profiles failed and .nfg cannot hold missing profiles; "
            "nothing was written (the finished profiles are in the cache: rerun with -o GAME.json or .csv)"
        )
    save_game(game, output)
    print(f"wrote {output}: {game!r}; {report.summary()}; {time.perf_counter() - start:.3f} s", file=sys.stderr)
    if report.failed:
        for label, message in report.failed.items():
            print(f"egta: failed profile {label}: {message}", file=sys.stderr)
        print(
            f"egta: {len(report.failed)} profiles failed after {args.retries} retries; the game is marked incomplete",
            file=sys.stderr,
        )
        return EXIT_INCOMPLETE
    return EXIT_OK


def _samples_option(text: str) -> int | str:
    if text.strip() == "auto":
        return "auto"
    return _count(1)(text)


def _command_game_adaptive(domain: Domain, args: argparse.Namespace, output: Path, k: int, steps: int) -> int:
    from egta_core.sampling import adaptive_sample, domain_draw

    if args.epsilon is None:
        raise EgtaError("--samples auto needs --epsilon E (the regret to certify)")
    start = time.perf_counter()
    draw = domain_draw(domain, domain.initial_state(), k=k, steps_per_role=steps, seed=args.seed)
    sizes = [len(r) ** k for r in domain.roles]
    game, report = adaptive_sample(draw, sizes, epsilon=args.epsilon, budget=args.budget or 100_000, complete=True)
    labels = [sequence_labels(r, k) for r in domain.roles]
    assert game.samples is not None  # a sampled game
    game = MetaGame.from_samples(
        game.shape,
        np.array([np.unravel_index(int(p), game.shape) for p in game.samples.profiles]),
        game.samples.costs,
        labels,
        domain.players,
        f"{domain.name} role sequences, k={k}, steps per role={steps}, adaptive samples (seed {args.seed})",
    )
    save_game(game, output)
    chosen = game.profile_label(report.candidate)
    verdict = "certified" if report.certified else "NOT certified (budget spent)"
    print(
        f"wrote {output}: {game!r}; {report.samples} samples in {report.rounds} rounds "
        f"(+ {report.completion} to complete the table); {chosen}: regret "
        f"{report.regret:.3g}, at most {report.regret_upper:.3g} with 95 % confidence ({verdict} <= {args.epsilon:g}); "
        f"{time.perf_counter() - start:.3f} s",
        file=sys.stderr,
    )
    return EXIT_OK if report.certified else EXIT_INCOMPLETE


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
    return EXIT_OK


def _command_plan(host: PluginHost, args: argparse.Namespace) -> int:
    from egta_core.episode import run_episode
    from egta_core.episode_files import write_episode
    from egta_core.planner import RecedingHorizonPlanner

    out = _prepare_output_folder(args.out)
    params = _parameters(args.param)
    world: Domain = host.domain(args.domain, **params)  # validates the name and parameters first
    if world.simulator is None:
        raise EgtaError(f"domain {args.domain!r} has no batch-first simulator, so it cannot run episodes")
    defaults = _defaults_of(world)
    k = args.k or defaults.k
    steps = args.steps_per_role or defaults.steps_for(args.mode)
    horizon = args.horizon or defaults.horizon
    make_solver = _solver_factory(host, args.solver) if args.mode != "random" else None
    _notes_for_domain(host, args.domain)
    planners = [
        RecedingHorizonPlanner(
            host.domain(args.domain, **params),  # each robot its own model of the world
            i,
            solver=make_solver() if make_solver else None,
            k=k,
            steps_per_role=steps,
            mode=args.mode,
            seed=args.seed,
            cache=_open_cache(args),  # each robot its own connection (and, on real robots, its own file)
            search=args.search,
        )
        for i in range(len(world.roles))
    ]
    episode = run_episode(world, planners, horizon=horizon, steps_per_role=steps)
    summary = write_episode(world, episode, out, title=f"{args.mode}, k={k}, T_rs={steps}", gif=not args.no_gif)
    for note in summary.get("notes", []):
        print(f"note: {note}", file=sys.stderr)
    plans = sorted(summary["plan_seconds"]) or [0.0]
    extra = "".join(
        f", {key.replace('_', ' ')} {summary[key]:.2f}"
        if isinstance(summary[key], float)
        else f", {key} {summary[key]}"
        for key in ("team_cost", "success", "collisions")
        if key in summary
    )
    print(
        f"{args.mode}: player costs {[round(float(c), 2) for c in summary['player_costs']]}{extra}, "
        f"median plan {1e3 * plans[len(plans) // 2]:.2f} ms; wrote {out}/"
    )
    return EXIT_OK


def _experiment_domain(host: PluginHost) -> str:
    """The domain ``egta reproduce`` runs when none is named: the one registered with ``experiment=True``."""
    marked = [e for e in host.domains if e.metadata.get("experiment")]
    if not marked:
        raise EgtaError("no installed domain provides an experiment; name one: egta reproduce DOMAIN")
    own = [e for e in marked if e.distribution == "egtakit"]
    if len(own) == 1:
        return own[0].name
    if len(marked) == 1:
        return marked[0].name
    raise EgtaError("several domains provide experiments: " + ", ".join(e.name for e in marked) + "; name one")


def _default_workers() -> int:
    """The CPUs this process may run on, at most 4."""
    try:
        available = len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not Linux
        available = os.cpu_count() or 1
    return max(1, min(4, available))


def _command_reproduce(host: PluginHost, args: argparse.Namespace) -> int:
    name = args.domain or _experiment_domain(host)
    domain = host.domain(name, **_parameters(args.param))
    if args.robots is not None and not implements(domain, TeamExperiment):
        raise EgtaError(f"domain {name!r} runs no team experiment: --robots does not apply")
    if not implements(domain, Experiment):
        raise EgtaError(f"domain {name!r} provides no experiment (it has no reproduce method)")
    if args.robots is not None:
        return _reproduce_teams(host, domain, name, args)
    experiment: Experiment = domain
    suite: dict[str, int] = {}
    if implements(domain, ScenarioSuite):
        scenarios = domain.default_scenarios if args.scenarios is None else args.scenarios
        suite = {"scenarios": scenarios, "workers": args.workers or _default_workers()}
    elif args.scenarios is not None or args.workers is not None:
        raise EgtaError(f"domain {name!r} runs no scenario suite: --scenarios and --workers do not apply")
    out = _prepare_output_folder(args.out)
    make_solver = _solver_factory(host, args.solver)
    _notes_for_domain(host, name)
    experiment.reproduce(make_solver, out, seeds=args.seeds, gif=not args.no_gif, **suite)
    table = out / "costs.md"
    if table.exists():
        print(table.read_text(encoding="utf-8"))
    return EXIT_OK


def _reproduce_teams(host: PluginHost, domain: object, name: str, args: argparse.Namespace) -> int:
    from egta_core.reduce_command import parse_player_counts

    if not implements(domain, TeamExperiment):
        raise EgtaError(f"domain {name!r} runs no team experiment: --robots does not apply")
    robots = parse_player_counts(args.robots, "--robots")
    out = _prepare_output_folder(args.out)
    _notes_for_domain(host, name)
    domain.reproduce_teams(out, robots=robots, scenarios=args.scenarios, workers=args.workers or _default_workers())
    table = out / "teams.md"
    if table.exists():
        print(table.read_text(encoding="utf-8"))
    return EXIT_OK


def _show_warning(message: Any, category: Any, filename: Any, lineno: Any, file: Any = None, line: Any = None) -> None:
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
        if args.command == "reduce":
            from egta_core.reduce_command import command_reduce

            return command_reduce(args)
        if args.command == "cache":
            return _command_cache(args)
        host = load_plugins()
        if args.command == "plugins":
            return _command_plugins(host, args)
        if args.command == "solvers":
            return _command_list(host.solvers, "solver")
        if args.command == "domains":
            return _command_domain_params(host, args.params) if args.params else _command_list(host.domains, "domain")
        if args.command == "solve":
            return _command_solve(host, args)
        if args.command == "game":
            return _command_game(host, args)
        if args.command == "plan":
            return _command_plan(host, args)
        if args.command == "reproduce":
            return _command_reproduce(host, args)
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
    parser.error(f"unknown command {args.command!r}")
    return EXIT_USER_ERROR


if __name__ == "__main__":
    raise SystemExit(main())
