"""The paper's experiment (Section V-B, Table 1): its methods, run one episode at a time.

:mod:`.suite` runs them over scenarios, :mod:`.reproduce` writes the whole experiment.
"""

from __future__ import annotations

import csv
import io
import math

import numpy as np

from egta_core.contracts import Mode
from egta_core.planning.episode import run_episode
from egta_core.planning.planner import RecedingHorizonPlanner, miscoordinated_switches
from egta_core.planning.utilities import Utility

#: Table 1 of the paper, for reference (their units, their unpublished parameters).
PAPER_TABLE = {
    "random": (1093.8, 1053.6, 729.85),
    "open-loop": (747.4, 812.17, 442.36),
    "closed-loop": (676.46, 610.59, 462.08),
}
#: The paper's settings: horizon T, k and T_rs per method.
SETTINGS = {"open-loop": (3, 33), "closed-loop": (3, 5), "random": (3, 5)}
HORIZON = 100


#: Robot ``i`` plans with seed ``seed + ROBOT_SEED_OFFSET * i``: nothing random is shared between robots.
ROBOT_SEED_OFFSET = 1000


def run_planners(
    domain_factory,
    mode: Mode,
    solver_factory,
    *,
    seed: int = 0,
    horizon: int = HORIZON,
    utility: Utility = "own",
    world_factory=None,
    search: str = "full",
):
    """One episode of ``mode``; each robot its own planner, domain model and seed, every robot with the
    utility design ``utility`` (:mod:`egta_core.planning.utilities`). Returns the planners too.

    ``world_factory`` builds the world the episode runs in when it is not the robots' model (default:
    ``domain_factory``): noise the robots do not model, humans that do not behave as modelled.
    ``search`` is the planners' (:class:`~egta_core.planning.planner.RecedingHorizonPlanner`)."""
    domain = (world_factory or domain_factory)()
    k, steps = SETTINGS[mode]
    planners = [
        RecedingHorizonPlanner(
            domain_factory(),
            i,
            solver=solver_factory() if mode != "random" else None,
            k=k,
            steps_per_role=steps,
            mode=mode,
            # planners: each robot its own seed; the random baseline already draws per robot ([seed, robot])
            seed=seed + ROBOT_SEED_OFFSET * i if mode != "random" else seed,
            utility=utility,
            search=search,  # type: ignore[arg-type]
        )
        for i in range(2)
    ]
    return domain, run_episode(domain, planners, horizon=horizon, steps_per_role=steps), planners


def run_method(domain_factory, mode: Mode, solver_factory, *, seed: int = 0, horizon: int = HORIZON):
    """One episode of ``mode``, each robot with its own planner and its own seed (see :func:`run_planners`)."""
    domain, episode, _ = run_planners(domain_factory, mode, solver_factory, seed=seed, horizon=horizon)
    return domain, episode


def coordination_count(
    domain_factory, mode: Mode, solver_factory, *, seed: int, utility: Utility = "own"
) -> tuple[int, int]:
    """``(switches, miscoordinated)`` of one seed pair: robot 1 plans with ``seed``, robot 2 with
    ``seed + ROBOT_SEED_OFFSET``."""
    _, _, planners = run_planners(domain_factory, mode, solver_factory, seed=seed, utility=utility)
    return miscoordinated_switches(planners)


def coordination_row(solver: str, mode: str, counts: list[tuple[int, int]]) -> dict:
    """Miscoordination of independent robots for one solver and planning mode: ``counts`` holds each seed
    pair's :func:`coordination_count`."""
    switches = sum(planned for planned, _ in counts)
    bad = sum(missed for _, missed in counts)
    return {
        "solver": solver,
        "mode": mode,
        "seed_pairs": len(counts),
        "switches": switches,
        "miscoordinated": bad,
        "rate": bad / switches if switches else 0.0,
    }


#: The planning modes whose coordination ``egta reproduce`` counts on the paper's scenario.
COORDINATION_MODES: tuple[Mode, ...] = ("open-loop", "closed-loop")


#: The static-role baselines: each fixed role pair held for the whole run.
STATIC_PAIRS = {"static L/L": (0, 0), "static L/F": (0, 1), "static F/L": (1, 0), "static F/F": (1, 1)}
#: The role library with the two roles that give way to the humans (``yield``, ``detour``).
FOUR_ROLES = "leader,follower,yield,detour"
#: Fixed rules with those roles, held for the whole run (role indices of :data:`FOUR_ROLES`).
FOUR_ROLE_STATICS = {"static Y/Y": (2, 2), "static D/D": (3, 3), "static L/Y": (0, 2), "static L/D": (0, 3)}
#: Redraw cadences of the random baseline: those of the planners it is compared with.
RANDOM_CADENCES = (5, 33)


def run_static(domain_factory, roles: tuple[int, int], *, horizon: int = HORIZON):
    """One episode in which each robot holds one role throughout (``domain_factory`` builds the world)."""
    domain = domain_factory()
    providers = [lambda state, step, role=role: role for role in roles]
    return domain, run_episode(domain, providers, horizon=horizon, steps_per_role=SETTINGS["closed-loop"][1])


def run_random(domain_factory, *, seed: int, cadence: int, horizon: int = HORIZON):
    """One episode of uniform random roles, each robot redrawing every ``cadence`` steps from its own generator."""
    domain = domain_factory()
    planners = [
        RecedingHorizonPlanner(domain_factory(), i, k=1, steps_per_role=cadence, mode="random", seed=seed)
        for i in range(2)
    ]
    return domain, run_episode(domain, planners, horizon=horizon, steps_per_role=cadence)


def aggregate(method: str, runs: list[dict]) -> dict:
    """One table row: the mean over ``runs`` (episode summaries) of each cost, success and collisions."""
    scored = np.array([r["scored_player_costs"] for r in runs])
    raw = np.array([r["player_costs"] for r in runs])
    return {
        "method": method,
        "player_1_cost": float(scored[:, 0].mean()),
        "player_2_cost": float(scored[:, 1].mean()),
        "team_cost": float(np.mean([r["scored_team_cost"] for r in runs])),
        "raw_player_1_cost": float(raw[:, 0].mean()),
        "raw_player_2_cost": float(raw[:, 1].mean()),
        "raw_team_cost": float(np.mean([r["team_cost"] for r in runs])),
        "success_rate": float(np.mean([r["success"] for r in runs])),
        "collisions": float(np.mean([r["collisions"] for r in runs])),
        "min_human_distance": float(min(r["min_human_distance"] for r in runs)),
        "runs": len(runs),
    }


def csv_text(rows: list[dict]) -> str:
    """``rows`` (dictionaries with the same keys) as CSV text with a header."""
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=list(rows[0]), lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)
    return buffer.getvalue()


def markdown_table(rows: list[dict]) -> str:
    """``costs.md``'s table: one column per method, the paper's numbers beside ours."""
    lines = [
        "# Cost comparison (the paper's Table 1, egtakit's parameters)",
        "",
        "Team cost = time + collision-avoidance terms, no control term, as the paper defines it. A run that has "
        "not reached the goal at T = 100 is charged the failure penalty (the time cost of the way left plus the "
        "most an arriving run could pay in the other terms), so not arriving never looks cheaper; costs.csv also "
        "has the raw costs. The paper's numbers come from its own, unpublished parameters: compare directions, "
        "not values.",
        "",
        "| | " + " | ".join(r["method"] for r in rows) + " |",
        "|---|" + "---:|" * len(rows),
    ]
    for label, key in (
        ("player 1 cost", "player_1_cost"),
        ("player 2 cost", "player_2_cost"),
        ("team cost", "team_cost"),
    ):
        lines.append(f"| {label} | " + " | ".join(f"{r[key]:.2f}" for r in rows) + " |")
    for label, key in (
        ("paper: player 1 cost", "paper_player_1_cost"),
        ("paper: player 2 cost", "paper_player_2_cost"),
        ("paper: team cost", "paper_team_cost"),
    ):
        lines.append(f"| {label} | " + " | ".join("–" if math.isnan(r[key]) else f"{r[key]:.2f}" for r in rows) + " |")
    for label, key in (("success rate", "success_rate"), ("collisions", "collisions"), ("runs", "runs")):
        lines.append(f"| {label} | " + " | ".join(f"{r[key]:g}" for r in rows) + " |")
    return "\n".join(lines) + "\n"
