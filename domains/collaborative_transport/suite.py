"""Every method of the experiment on every scenario of a seeded suite, with confidence intervals.

:func:`run_suite` runs, on each scenario of :mod:`~.scenarios`: random roles redrawn every 5
and every 33 steps (``random_seeds`` runs each), the four static role pairs, open-loop and
closed-loop planning with the run's solver (with and without the cost-to-go), closed loop with the
team-aligned utilities (:data:`ALIGNED`), and the same
two planners with the paper's replicator dynamics (for miscoordination). Each robot plans
with its own seed (robot 1: the scenario's index, robot 2: that plus 1000). It returns one
row per (scenario, method, seed) — ``suite.csv`` — and, per scenario, the paper's claims
and the switches at which independent robots miscoordinated.
"""

from __future__ import annotations

import math
import sys
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from egta_core.planning.planner import miscoordinated_switches
from egta_core.planning.statistics import cluster_rate_interval, mean_interval, paired_comparison
from egta_core.planning.utilities import Utility

from .claims import CLAIMS, evaluate_runs
from .experiment import (
    FOUR_ROLE_STATICS,
    FOUR_ROLES,
    RANDOM_CADENCES,
    STATIC_PAIRS,
    aggregate,
    run_planners,
    run_random,
    run_static,
)
from .report import summarize
from .scenarios import Scenario

#: The team-aligned utility designs the suite runs beside the paper's (``own``), closed loop.
ALIGNED: tuple[Utility, ...] = ("team", "marginal")
#: The rollout cost-to-go's horizon in the suite's rollout method: the episode's own (no search).
ROLLOUT_STEPS = 100
#: The planner with the four-role library (:data:`~.experiment.FOUR_ROLES`): team utility, the rollout,
#: and best-response exploration of the 64 x 64 game (seed-free, so the robots still agree).
FOUR_ROLE_METHOD = "closed-loop, team utility, rollout, four roles"

#: Worlds that are not the robots' model, run beside the suite (``suite_worlds.csv``): what each world
#: changes. ``noisy``: every human's acceleration gets a noise the robots do not model (m/s^2 per step, a
#: fresh realization per world draw); ``mismatch``: the world's humans do not yield to the rod
#: (``human_repulsion`` 0) while the robots' model has them yield.
WORLDS: dict[str, dict[str, float]] = {"noisy": {"human_noise": 1.0}, "mismatch": {"human_repulsion": 0.0}}
#: What each world means, for the reports.
WORLD_TITLES = {
    "noisy": "Noisy humans the robots do not model (human_noise = 1 m/s², a fresh realization per draw)",
    "mismatch": "Humans that do not yield (human_repulsion = 0 in the world, 0.3 in the robots' model)",
}
#: The methods run in those worlds: the reference and the planners (the rest show nothing new there).
WORLD_METHODS = (
    "static L/L",
    "open-loop",
    "closed-loop",
    "closed-loop, team utility",
    "closed-loop, team utility, rollout",
)


def world_seed(scenario: Scenario, draw: int) -> int:
    """The noise seed of world draw ``draw`` of ``scenario`` (never the model's own realization, seed 0)."""
    return 1000 * scenario.seeds_from + draw + 1


def world_draws(
    scenario: Scenario, parameters: Mapping[str, Any], worlds: Mapping[str, tuple[Mapping[str, float], int]]
) -> list[tuple[str, Mapping[str, float], int, int]]:
    """Every ``(world, its changes, draw, noise seed)`` to run on ``scenario``: ``draws`` realizations of a
    noisy world (:func:`world_seed`), one of a deterministic one (its draws would all be the same)."""
    out = []
    for name, (changes, draws) in worlds.items():
        noisy = float({**parameters, **changes}.get("human_noise", 0.0)) > 0
        out += [(name, changes, draw, world_seed(scenario, draw)) for draw in range(draws if noisy else 1)]
    return out


def drawn_world(domain: Any, seed: int) -> Any:
    """``domain`` with its simulator's noise realization drawn from ``seed`` where the simulator is noisy
    (:class:`~egta_core.contracts.Stochastic`); a deterministic domain is returned unchanged."""
    from egta_core.contracts import Stochastic, implements

    simulator = getattr(domain, "simulator", None)
    if simulator is not None and implements(simulator, Stochastic) and bool(simulator.is_stochastic):
        domain.simulator = simulator.sample(seed)
    return domain


#: The paper's solver, run beside the run's own to measure miscoordination: plain replicator
#: dynamics from one random start, drawn from the robot's own seed.
PAPER_SOLVER = "replicator-dynamics"
PAPER_SOLVER_OPTIONS = {"starts": 1, "uniform_start": False}


def paper_solver():
    """The paper's solver as :data:`PAPER_SOLVER_OPTIONS` configure it."""
    from egta_core.api import default_host

    return default_host().solver(PAPER_SOLVER, **PAPER_SOLVER_OPTIONS)


#: Columns of ``suite.csv`` (one row per scenario, method and seed).
RUN_COLUMNS = (
    "scenario",
    "humans",
    "method",
    "seed",
    "player_1_cost",
    "player_2_cost",
    "team_cost",
    "raw_player_1_cost",
    "raw_player_2_cost",
    "raw_team_cost",
    "team_objective",
    "raw_team_objective",
    "success",
    "collisions",
    "clean",
    "min_human_distance",
    "time_to_goal",
    "switches",
    "miscoordinated",
    "replans_priced",
    "price_of_anarchy_mean",
    "price_of_anarchy_max",
    "replans_above_optimum",
)


@dataclass
class ScenarioResult:
    """What one scenario gave: its runs (``suite.csv`` rows) and its claims."""

    scenario: Scenario
    runs: list[dict[str, Any]] = field(default_factory=list)
    claims: list[dict[str, Any]] = field(default_factory=list)
    #: per method: the mean row over its runs (:func:`~.experiment.aggregate`)
    table: dict[str, dict[str, Any]] = field(default_factory=dict)
    #: ``(method, seed) -> (domain, episode)``, kept only when asked (to write each run's files)
    episodes: dict[tuple[str, int], tuple[Any, Any]] = field(default_factory=dict)
    #: ``method -> (episode, planners, summary)`` of the planned runs, kept with the episodes
    planned: dict[str, tuple] = field(default_factory=dict)
    #: the runs in the worlds that are not the model (``suite_worlds.csv`` rows: :func:`run_worlds`)
    worlds: list[dict[str, Any]] = field(default_factory=list)


def _prices(planners) -> tuple[int, float, float, int]:
    """Robot 1's replans that built the full table: ``(count, mean and max price of anarchy, how many
    selected a profile above the table's least J)``; NaNs where none did (exploration, fixed rules)."""
    prices = [r.price_of_anarchy for r in planners[0].history] if planners else []
    prices = [p for p in prices if math.isfinite(p)]
    if not prices:
        return 0, math.nan, math.nan, 0
    return len(prices), float(np.mean(prices)), float(max(prices)), sum(p > 1 + 1e-9 for p in prices)


def _run_row(scenario: Scenario, method: str, seed: int, summary: Mapping[str, Any], planners=None) -> dict:
    switches, missed = miscoordinated_switches(planners) if planners else (0, 0)
    priced, poa_mean, poa_max, above = _prices(planners)
    return {
        "scenario": scenario.name,
        "humans": scenario.humans,
        "method": method,
        "seed": seed,
        "player_1_cost": summary["scored_player_costs"][0],
        "player_2_cost": summary["scored_player_costs"][1],
        "team_cost": summary["scored_team_cost"],
        "raw_player_1_cost": summary["player_costs"][0],
        "raw_player_2_cost": summary["player_costs"][1],
        "raw_team_cost": summary["team_cost"],
        # J, the domain's declared team objective: the robots' own costs summed (effort included)
        "team_objective": float(sum(summary["scored_player_costs"])),
        "raw_team_objective": float(sum(summary["player_costs"])),
        "success": int(summary["success"]),
        "collisions": summary["collisions"],
        "clean": int(summary["success"] and summary["collisions"] == 0),
        "min_human_distance": summary["min_human_distance"],
        "time_to_goal": summary["time_to_goal"],
        "switches": switches,
        "miscoordinated": missed,
        # J of the selected profile over the look-ahead table's least J, at each of robot 1's replans
        "replans_priced": priced,
        "price_of_anarchy_mean": poa_mean,
        "price_of_anarchy_max": poa_max,
        "replans_above_optimum": above,
    }


def run_scenario(
    scenario: Scenario,
    domain_factory: Callable[..., Any],
    base: Mapping[str, float],
    solver_factory: Callable[[], Any],
    paper_solver_factory: Callable[[], Any] | None,
    *,
    random_seeds: int,
    variants: bool = True,
    keep: bool = False,
    utility: Utility = "own",
    worlds: Mapping[str, tuple[Mapping[str, float], int]] | None = None,
) -> ScenarioResult:
    """Every method on one scenario (see the module docstring).

    ``variants=False`` skips the planners without cost-to-go and with the paper's solver
    (the sensitivity analysis needs only the claims); ``keep=True`` keeps every episode;
    ``utility`` is the design of the ``open-loop`` and ``closed-loop`` planners (and their variants);
    ``worlds`` (name -> (world parameters, draws)) also runs :data:`WORLD_METHODS` in those worlds
    (:func:`run_worlds`).
    """
    parameters = scenario.parameters(base)

    def factory(**extra: Any):
        return lambda: domain_factory(**{**parameters, **extra})

    result = ScenarioResult(scenario)
    summaries: dict[str, list[dict]] = {}

    def record(method: str, seed: int, domain, episode, planners=None) -> dict:
        summary = summarize(domain, episode)
        summaries.setdefault(method, []).append(summary)
        result.runs.append(_run_row(scenario, method, seed, summary, planners))
        if keep:
            result.episodes[(method, seed)] = (domain, episode)
        return summary

    for cadence in RANDOM_CADENCES:
        method = "random" if cadence == 5 else f"random every {cadence}"
        for s in range(random_seeds):
            seed = random_seeds * scenario.seeds_from + s
            record(method, seed, *run_random(factory(), seed=seed, cadence=cadence))
    for name, roles in STATIC_PAIRS.items():
        record(name, 0, *run_static(factory(), roles))
    if variants:  # fixed rules with the roles that give way to the humans
        for name, roles in FOUR_ROLE_STATICS.items():
            record(name, 0, *run_static(factory(roles=FOUR_ROLES), roles))
    planned: dict[str, tuple] = {}
    plans: list[tuple[str, Any, Callable[[], Any], dict[str, Any], Utility]] = [
        ("open-loop", "open-loop", solver_factory, {}, utility),
        ("closed-loop", "closed-loop", solver_factory, {}, utility),
    ]
    if variants:  # the team-aligned designs: every robot J, or its marginal contribution to J
        plans += [(f"closed-loop, {u} utility", "closed-loop", solver_factory, {}, u) for u in ALIGNED]
        # and the cost-to-go as a value: the simulated cost of finishing, every robot leading (no hand weight)
        rollout = {"cost_to_go_rollout": float(ROLLOUT_STEPS), "cost_to_go": 0.0}
        plans.append(("closed-loop, team utility, rollout", "closed-loop", solver_factory, rollout, "team"))
        # and with the two roles that give way to the humans: 64 strategies a robot, explored (FOUR_ROLE_METHOD)
        plans.append((FOUR_ROLE_METHOD, "closed-loop", solver_factory, {**rollout, "roles": FOUR_ROLES}, "team"))
    if variants and parameters.get("cost_to_go", 0) != 0:
        plans += [
            ("open-loop, no cost-to-go", "open-loop", solver_factory, {"cost_to_go": 0.0}, utility),
            ("closed-loop, no cost-to-go", "closed-loop", solver_factory, {"cost_to_go": 0.0}, utility),
        ]
    if variants and paper_solver_factory is not None:
        plans += [
            (f"open-loop, {PAPER_SOLVER}", "open-loop", paper_solver_factory, {}, utility),
            (f"closed-loop, {PAPER_SOLVER}", "closed-loop", paper_solver_factory, {}, utility),
        ]
    for method, mode, solvers, extra, utility in plans:
        domain, episode, planners = run_planners(
            factory(**extra),
            mode,
            solvers,
            seed=scenario.seeds_from,
            utility=utility,
            search="best-response" if method == FOUR_ROLE_METHOD else "full",
        )
        summary = record(method, scenario.seeds_from, domain, episode, planners)
        planned[method] = (episode, planners, summary)
    result.table = {method: aggregate(method, runs) for method, runs in summaries.items()}
    result.claims = evaluate_runs(result.table, planned["open-loop"], planned["closed-loop"])
    if keep:
        result.planned = planned
    if worlds:
        result.worlds = run_worlds(scenario, domain_factory, base, solver_factory, worlds, utility=utility)
    return result


def _world_plan(method: str, utility: Utility) -> tuple[str, dict[str, float], Utility]:
    """``(mode, parameters, utility)`` of a planned method of :data:`WORLD_METHODS`."""
    if method == "closed-loop, team utility, rollout":
        return "closed-loop", {"cost_to_go_rollout": float(ROLLOUT_STEPS), "cost_to_go": 0.0}, "team"
    if method == "closed-loop, team utility":
        return "closed-loop", {}, "team"
    return method, {}, utility


def run_worlds(
    scenario: Scenario,
    domain_factory: Callable[..., Any],
    base: Mapping[str, float],
    solver_factory: Callable[[], Any],
    worlds: Mapping[str, tuple[Mapping[str, float], int]],
    *,
    utility: Utility = "own",
) -> list[dict[str, Any]]:
    """:data:`WORLD_METHODS` on one scenario in worlds that are not the robots' model.

    ``worlds`` maps a world's name to ``(changes, draws)``: the parameters the world has unlike the
    robots' model, and how many noise realizations of it to run (draw ``d`` seeded by
    :func:`world_seed`; a deterministic world runs once). The robots plan with the scenario's own
    parameters throughout. One row per (world, draw, method): ``suite.csv``'s columns and ``world``
    and ``draw``; every method of one draw meets the same world.
    """
    parameters = scenario.parameters(base)
    rows: list[dict[str, Any]] = []
    for name, changes, draw, seed in world_draws(scenario, parameters, worlds):

        def model(extra: Mapping[str, float]):
            return lambda: domain_factory(**{**parameters, **extra})

        def world(extra: Mapping[str, float], seed: int = seed, changes: Mapping[str, float] = changes):
            return lambda: drawn_world(domain_factory(**{**parameters, **extra, **changes}), seed)

        for method in WORLD_METHODS:
            if method in STATIC_PAIRS:
                domain, episode = run_static(world({}), STATIC_PAIRS[method])
                planners = None
            else:
                mode, extra, design = _world_plan(method, utility)
                domain, episode, planners = run_planners(
                    model(extra),
                    mode,  # type: ignore[arg-type]
                    solver_factory,
                    seed=scenario.seeds_from,
                    utility=design,
                    world_factory=world(extra),
                )
            row = _run_row(scenario, method, scenario.seeds_from, summarize(domain, episode), planners)
            rows.append({"world": name, "draw": draw, **row})
    return rows


#: What the forked suite workers run (set before the pool starts; fork shares it, nothing is pickled).
_JOB: dict[str, Any] = {}


def _run_job(scenario: Scenario) -> ScenarioResult:
    job = _JOB
    return run_scenario(
        scenario,
        job["domain_factory"],
        job["base"],
        job["solver_factory"],
        job["paper_solver_factory"],
        random_seeds=job["random_seeds"],
        variants=job["variants"],
        utility=job["utility"],
        worlds=job.get("worlds"),
    )


def run_suite(
    scenarios: Sequence[Scenario],
    domain_factory: Callable[..., Any],
    base: Mapping[str, float],
    solver_factory: Callable[[], Any],
    paper_solver_factory: Callable[[], Any] | None,
    *,
    random_seeds: int = 5,
    variants: bool = True,
    workers: int = 1,
    log=None,
    describe: Callable[[ScenarioResult], str] | None = None,
    utility: Utility = "own",
    worlds: Mapping[str, tuple[Mapping[str, float], int]] | None = None,
) -> list[ScenarioResult]:
    """:func:`run_scenario` on each scenario, in ``workers`` processes, a progress line per scenario on ``log``.

    Workers are forked (they inherit the factories; nothing is pickled but the scenarios
    and their results); where fork is unsafe (a threaded process, not Linux) the suite runs
    in this process. The results are in the order of ``scenarios`` whatever the workers do.
    """
    log = sys.stderr if log is None else log  # resolved per call: the stderr of the moment, not of import
    from egta_core.building.executors import forked_map

    start = time.perf_counter()
    _JOB.clear()
    _JOB.update(
        domain_factory=domain_factory,
        base=dict(base),
        solver_factory=solver_factory,
        paper_solver_factory=paper_solver_factory,
        random_seeds=random_seeds,
        variants=variants,
        utility=utility,
        worlds=worlds,
    )
    describe = describe or _describe
    results: dict[int, ScenarioResult] = {}

    def report(result: ScenarioResult) -> None:
        results[result.scenario.index] = result
        print(
            f"scenario {result.scenario.name} ({len(results)} of {len(scenarios)}): {describe(result)} "
            f"({time.perf_counter() - start:.1f} s)",
            file=log,
            flush=True,
        )

    try:
        for result in forked_map(_run_job, scenarios, workers, ordered=False):
            report(result)
    finally:
        _JOB.clear()
    order = {scenario.index: n for n, scenario in enumerate(scenarios)}
    return sorted(results.values(), key=lambda r: order[r.scenario.index])


def _describe(result: ScenarioResult) -> str:
    clean = {r["method"]: r["clean"] for r in result.runs if r["method"] in ("open-loop", "closed-loop")}
    return f"{result.scenario.humans} human(s); " + ", ".join(
        f"{method} {'arrived, no collision' if ok else 'FAILED or collided'}" for method, ok in clean.items()
    )


#: The numbers :func:`method_summary` reports per method, each with a 95 % interval.
SUMMARY_MEASURES = ("player_1_cost", "player_2_cost", "team_objective", "team_cost", "collisions", "time_to_goal")
#: The method every other is compared with, paired, and the measures compared.
REFERENCE = "static L/L"
PAIRED_MEASURES = ("team_objective", "team_cost", "time_to_goal", "min_human_distance")


def method_summary(results: Sequence[ScenarioResult]) -> list[dict[str, Any]]:
    """Per method: the mean over scenarios of each measure, with a 95 % Student-t interval (clipped at 0).

    A scenario's value is the mean over its seeds (the scenario is the unit, so seeds of one
    scenario are not counted as independent). ``time_to_goal`` averages the runs that
    arrived. ``success_rate`` and ``clean_rate`` (arrived with no collision) count runs, with an
    interval that resamples whole scenarios (:func:`~egta_core.planning.statistics.cluster_rate_interval`:
    the runs of one scenario are not independent trials).
    """
    methods: dict[str, list[dict]] = {}
    for result in results:
        for row in result.runs:
            methods.setdefault(row["method"], []).append(row)
    out = []
    for method, rows in methods.items():
        entry: dict[str, Any] = {"method": method, "scenarios": len({r["scenario"] for r in rows}), "runs": len(rows)}
        for measure in SUMMARY_MEASURES:
            per_scenario: dict[str, list[float]] = {}
            for r in rows:
                per_scenario.setdefault(r["scenario"], []).append(float(r[measure]))
            values = [float(np.nanmean(v)) if np.isfinite(v).any() else np.nan for v in per_scenario.values()]
            mean, low, high = mean_interval(values)
            low = max(low, 0.0) if np.isfinite(low) else low  # every measure is >= 0
            entry |= {measure: mean, f"{measure}_low": low, f"{measure}_high": high}
        for measure in ("success", "clean"):
            outcomes: dict[str, list[int]] = {}
            for r in rows:
                outcomes.setdefault(r["scenario"], []).append(int(r[measure]))
            rate, low, high = cluster_rate_interval(outcomes)
            entry |= {f"{measure}_rate": rate, f"{measure}_rate_low": low, f"{measure}_rate_high": high}
        planned = sum(r["switches"] for r in rows)
        missed = sum(r["miscoordinated"] for r in rows)
        entry |= {"switches": planned, "miscoordinated": missed}
        out.append(entry)
    return out


def price_summary(results: Sequence[ScenarioResult]) -> list[dict[str, Any]]:
    """Per planned method whose robots build the full table: over every replan of robot 1 in the suite,
    the mean and largest price of anarchy (J of the selection over the table's least J) and the share
    of replans that selected a profile above the least J."""
    totals: dict[str, list[float]] = {}
    for result in results:
        for row in result.runs:
            if row["replans_priced"]:
                cell = totals.setdefault(row["method"], [0, 0.0, 0.0, 0])
                cell[0] += row["replans_priced"]
                cell[1] += row["price_of_anarchy_mean"] * row["replans_priced"]
                cell[2] = max(cell[2], row["price_of_anarchy_max"])
                cell[3] += row["replans_above_optimum"]
    return [
        {"method": m, "replans": int(n), "mean": total / n, "max": top, "above": int(above) / n}
        for m, (n, total, top, above) in totals.items()
    ]


def paired_summary(
    results: Sequence[ScenarioResult], reference: str = REFERENCE, measures: Sequence[str] = PAIRED_MEASURES
) -> list[dict[str, Any]]:
    """Every method against ``reference`` on the same scenarios, one row per (method, measure).

    Each row: the mean over scenarios of ``method - reference`` with its 95 % interval (paired t when
    every scenario has one run a side, else a scenario bootstrap), scenario wins / ties / losses
    (lower is better, except ``min_human_distance``, where higher is: its sign is flipped) and the
    Wilcoxon signed-rank p (:func:`~egta_core.planning.statistics.paired_comparison`). ``suite_paired.csv``.
    """
    return paired_rows([row for result in results for row in result.runs], reference, measures)


def paired_worlds(
    results: Sequence[ScenarioResult], reference: str = REFERENCE, measures: Sequence[str] = PAIRED_MEASURES
) -> dict[str, list[dict[str, Any]]]:
    """Per world of :func:`run_worlds`: :func:`paired_rows` of its runs (a scenario's draws are its runs:
    every method met the same draws, and the interval resamples whole scenarios)."""
    by_world: dict[str, list[dict[str, Any]]] = {}
    for result in results:
        for row in result.worlds:
            by_world.setdefault(row["world"], []).append(row)
    return {world: paired_rows(rows, reference, measures) for world, rows in by_world.items()}


def paired_rows(
    rows: Sequence[Mapping[str, Any]], reference: str = REFERENCE, measures: Sequence[str] = PAIRED_MEASURES
) -> list[dict[str, Any]]:
    """:func:`paired_summary` of run rows (``suite.csv``'s columns) however they were gathered."""
    values: dict[str, dict[str, dict[str, list[float]]]] = {}
    for row in rows:
        for measure in measures:
            cell = values.setdefault(row["method"], {}).setdefault(measure, {})
            cell.setdefault(row["scenario"], []).append(float(row[measure]))
    if reference not in values:
        return []
    out = []
    for method, by_measure in values.items():
        if method == reference:
            continue
        for measure in measures:
            sign = -1.0 if measure == "min_human_distance" else 1.0  # more distance is better
            mine = {s: [sign * v for v in vs] for s, vs in by_measure[measure].items()}
            theirs = {s: [sign * v for v in vs] for s, vs in values[reference][measure].items()}
            c = paired_comparison(mine, theirs)
            out.append(
                {
                    "method": method,
                    "reference": reference,
                    "measure": measure,
                    "difference": sign * c.mean,
                    "difference_low": sign * (c.high if sign < 0 else c.low),
                    "difference_high": sign * (c.low if sign < 0 else c.high),
                    "interval": c.interval,
                    "wins": c.wins,
                    "ties": c.ties,
                    "losses": c.losses,
                    "p_value": c.p_value,
                    "scenarios": c.scenarios,
                }
            )
    return out


#: A scenario's humans cross the rod's path when one comes within this distance (m) of static L/L's rod.
CROSSING_DISTANCE = 1.5
#: The methods the crossing analysis compares with static L/L.
CROSSING_METHODS = ("closed-loop", "closed-loop, team utility, rollout", FOUR_ROLE_METHOD)


def crossing_summary(
    results: Sequence[ScenarioResult],
    methods: Sequence[str] = CROSSING_METHODS,
    reference: str = REFERENCE,
    distance: float = CROSSING_DISTANCE,
) -> dict[str, Any]:
    """Where a human crosses the rod's path (comes within ``distance`` of ``reference``'s rod): each
    method's J as a percentage change from the reference's in the same scenario, and its minimum human
    distance minus the reference's, paired over those scenarios
    (:func:`~egta_core.planning.statistics.paired_comparison`). Returns ``{"scenarios": [...], "rows":
    [...]}``, a row per method with ``j_percent`` and ``distance`` comparisons."""
    by: dict[tuple[str, str], dict[str, float]] = {}
    for result in results:
        for row in result.runs:
            by.setdefault((row["method"], row["scenario"]), row)
    crossing = [
        r.scenario.name
        for r in results
        if (reference, r.scenario.name) in by and by[(reference, r.scenario.name)]["min_human_distance"] < distance
    ]
    rows = []
    for method in methods:
        shared = [name for name in crossing if (method, name) in by]
        if not shared:
            continue
        base = {name: by[(reference, name)] for name in shared}
        mine = {name: by[(method, name)] for name in shared}
        percent = paired_comparison(
            {n: [100.0 * (mine[n]["team_objective"] / base[n]["team_objective"] - 1.0)] for n in shared},
            {n: [0.0] for n in shared},
        )
        # more distance is better: compare the negated distances, so that a win keeps the humans farther
        farther = paired_comparison(
            {n: [-float(mine[n]["min_human_distance"])] for n in shared},
            {n: [-float(base[n]["min_human_distance"])] for n in shared},
        )
        rows.append({"method": method, "reference": reference, "j_percent": percent, "distance": farther})
    return {"scenarios": crossing, "rows": rows, "distance": distance, "reference": reference}


def claim_fractions(results: Sequence[ScenarioResult]) -> list[dict[str, Any]]:
    """For each claim: in how many scenarios it applies and in how many it holds (empty for no scenarios)."""
    if not results:
        return []
    out = []
    for index, claim in enumerate(CLAIMS):
        applies = [r.claims[index] for r in results if r.claims[index]["applies"]]
        holds = sum(c["holds"] for c in applies)
        out.append({"claim": claim, "holds": holds, "applies": len(applies), "scenarios": len(results)})
    return out
