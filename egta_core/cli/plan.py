"""``egta plan``: one episode in which each robot plans its own role, with no communication."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import TYPE_CHECKING

from egta_core.cli.common import (
    DEFAULT_PLAN_SOLVER,
    EXIT_OK,
    FORMATTER,
    SOLVER_HELP,
    cache_options,
    count,
    defaults_of,
    domain_options,
    notes_for_domain,
    open_cache,
    parameters,
    prepare_output_folder,
    solver_factory,
    utility_option,
)
from egta_core.contracts import MODES
from egta_core.errors import EgtaError

if TYPE_CHECKING:
    from egta_core.contracts import Domain
    from egta_core.plugins.host import PluginHost


def add_parser(commands: argparse._SubParsersAction) -> None:
    """Add ``plan`` to the ``egta`` parser."""
    plan = commands.add_parser(
        "plan",
        help="run one episode with each robot planning its own role",
        description="Run one episode of DOMAIN in which each robot has its own receding-horizon planner (own "
        "cache, no communication) and takes its own role from the selected equilibrium. Writes the domain's "
        "episode files to DIR (at least trajectory.csv and summary.json; figures with matplotlib).",
        epilog="examples (DOMAIN: a name from 'egta domains'):\n"
        "  egta plan DOMAIN --mode closed-loop --out runs/closed\n"
        "  egta plan DOMAIN --mode open-loop --param NAME=VALUE --out runs/open",
        formatter_class=FORMATTER,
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
        help=f"{SOLVER_HELP} (default: {DEFAULT_PLAN_SOLVER}: every pure equilibrium, else the least-regret pure "
        "profiles; no seed enters, so independent robots agree)",
    )
    plan.add_argument("--horizon", type=count(1), metavar="T", help="episode length in steps (default: the domain's)")
    plan.add_argument(
        "--search",
        choices=["auto", "full", "best-response", "explore"],
        default="auto",
        help="full: build and solve the whole meta-game; best-response: explore pure profiles, each confirmed "
        "against every unilateral deviation (for teams); explore: the exploration loop (double oracle / PSRO, "
        "as egta explore; mixed equilibria too, certified against every strategy); auto (default): full up to "
        "4096 profiles, best-response beyond",
    )
    plan.add_argument(
        "--seed", type=count(0), default=0, help="seed of the solver and the random baseline (default: 0)"
    )
    utility_option(
        plan,
        "what each robot's game charges it: own, its own cost (the paper's, default); team, the domain's "
        "team objective J (identical interest); marginal, its contribution J(a) - J(null, others) against "
        "--null-role. Every design selects the equilibrium of least J",
    )
    plan.add_argument(
        "--null-role",
        metavar="ROLE",
        help="with --utility marginal: the role of each robot's null strategy (default: its last role)",
    )
    plan.add_argument(
        "--samples",
        type=count(1),
        default=1,
        metavar="N",
        help="a noisy domain: at every replan each robot builds its meta-game from N noise realizations "
        "seeded by the state it observes and the step, so robots that see the same state agree (default: 1). "
        "The world is the domain's own simulator, one realization of its own (collaborative-transport: "
        "noise_seed 0), which the robots' samples do not share",
    )
    plan.add_argument("--no-gif", action="store_true", help="skip the animation (faster)")
    plan.add_argument("--out", required=True, type=Path, metavar="DIR", help="output folder")
    cache_options(plan)
    plan.set_defaults(run=run, plugins=True)


def run(args: argparse.Namespace, host: PluginHost) -> int:
    """``egta plan``; the exit status."""
    from egta_core.planning.episode import run_episode
    from egta_core.planning.episode_files import write_episode
    from egta_core.planning.planner import RecedingHorizonPlanner

    out = prepare_output_folder(args.out)
    params = parameters(args.param)
    world: Domain = host.domain(args.domain, **params)  # validates the name and parameters first
    if world.simulator is None:
        raise EgtaError(f"domain {args.domain!r} has no batch-first simulator, so it cannot run episodes")
    defaults = defaults_of(world)
    k = args.k or defaults.k
    steps = args.steps_per_role or defaults.steps_for(args.mode)
    horizon = args.horizon or defaults.horizon
    if args.null_role is not None and args.utility != "marginal":
        raise EgtaError("--null-role goes with --utility marginal")
    make_solver = solver_factory(host, args.solver) if args.mode != "random" else None
    notes_for_domain(host, args.domain)
    planners = [
        RecedingHorizonPlanner(
            host.domain(args.domain, **params),  # each robot its own model of the world
            i,
            solver=make_solver() if make_solver else None,
            k=k,
            steps_per_role=steps,
            mode=args.mode,
            seed=args.seed,
            cache=open_cache(args),  # each robot its own connection (and, on real robots, its own file)
            search=args.search,
            samples=args.samples,
            utility=args.utility,
            null_role=args.null_role,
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
