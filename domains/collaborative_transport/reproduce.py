"""``egta reproduce``: the paper's scenario (Table 1), a seeded scenario suite, the claims and their sensitivity.

:func:`reproduce` writes into ``out``:

- ``costs.csv`` / ``costs.md`` — Table 1 on the paper's scenario (every method; the paper's
  numbers beside ours), and each of its runs' folders (trajectory, summary, figures);
- ``coordination.csv`` — miscoordination of independent robots, on the paper's scenario
  over ``seeds`` seed pairs and over the suite;
- ``suite.csv`` — one row per (scenario, method, seed); ``scenarios.csv`` — each suite
  scenario's parameters; ``suite_summary.csv`` / ``suite.md`` — per method, means over the
  suite with 95 % confidence intervals; ``table1.png`` — the same as a figure;
- ``suite_worlds.csv`` — the planners and static L/L in worlds that are not the robots' model (noisy
  humans, ``world_draws`` draws a scenario; humans that do not yield), paired in ``suite.md``;
- ``claims.md`` — each of the paper's claims: holds or fails on the paper's scenario, the
  fraction of suite scenarios in which it holds, and how many ±20 % parameter changes it
  survives; ``sensitivity.csv`` / ``sensitivity.png`` — those changes claim by claim.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from egta_core.atomic import write_text_atomic
from egta_core.building.executors import forked_map
from egta_core.errors import EgtaError
from egta_core.planning.utilities import Utility

from .claims import CLAIMS, OPTIMUM, OPTIMUM_NOTE, claims_markdown, selection_margin
from .experiment import (
    COORDINATION_MODES,
    PAPER_TABLE,
    ROBOT_SEED_OFFSET,
    aggregate,
    coordination_count,
    coordination_row,
    csv_text,
    markdown_table,
)
from .findings import suite_findings
from .scenarios import PAPER, Scenario, suite
from .suite import (
    FOUR_ROLE_METHOD,
    PAPER_SOLVER,
    PAPER_SOLVER_OPTIONS,
    REFERENCE,
    WORLD_TITLES,
    WORLDS,
    ScenarioResult,
    claim_fractions,
    crossing_summary,
    method_summary,
    paired_rows,
    paired_summary,
    paired_worlds,
    paper_solver,
    price_summary,
    run_scenario,
    run_suite,
)

#: Scenarios ``egta reproduce`` runs by default.
DEFAULT_SCENARIOS = 50
#: World noise draws per suite scenario in the noisy world (``--world-draws``).
DEFAULT_WORLD_DRAWS = 5
#: Random-baseline runs per suite scenario (the paper's scenario has ``--seeds``).
SUITE_RANDOM_SEEDS = 5
#: Parameters the sensitivity analysis changes by ±20 % (shorthands change both robots' values).
SENSITIVITY = (
    "rod_mass",
    "rod_drag",
    "rod_angular_drag",
    "human_attraction",
    "human_repulsion",
    "human_damping",
    "human_max_speed",
    "goal_gain",
    "velocity_damping",
    "orientation_gain",
    "orientation_damping",
    "avoidance_gain",
    "avoidance_radius",
    "weight_distance",
    "beta",
    "max_force",
    "time_cost",
    "proximity_cost",
    "control_cost",
    "terminal_speed",
    "cost_to_go",
)
SENSITIVITY_FACTORS = (0.8, 1.2)
#: Methods whose run on the paper's scenario gets an animation (random roles: seed 0); 2–5 s each.
ANIMATED = ("random", "random every 33", "open-loop", "closed-loop")


def sensitivity_scenarios(names: Sequence[str] = SENSITIVITY) -> list[Scenario]:
    """The paper's scenario with one parameter times 0.8 or 1.2 each (random seeds as the paper's scenario's)."""
    from .parameters import BOTH_ROBOTS

    out: list[Scenario] = []
    for name in names:
        for factor in SENSITIVITY_FACTORS:
            fields = BOTH_ROBOTS.get(name, (name,))
            label = f"{name} {'-' if factor < 1 else '+'}{abs(factor - 1):.0%}"
            out.append(
                Scenario("sensitivity", len(out), scales=dict.fromkeys(fields, factor), label=label, seed_index=0)
            )
    return out


def reproduce(
    domain_class: Callable[..., Any],
    base: Mapping[str, float],
    solver_factory: Callable[[], Any],
    out: Path,
    *,
    seeds: int = 20,
    scenarios: int = DEFAULT_SCENARIOS,
    workers: int = 1,
    gif: bool = True,
    sensitivity: bool = True,
    log=None,
    utility: Utility = "own",
    world_draws: int = DEFAULT_WORLD_DRAWS,
) -> list[dict]:
    """Run the whole experiment (see the module docstring); returns the rows of Table 1 (the paper's scenario).

    Parameters
    ----------
    domain_class : callable
        Builds a domain from parameters by name (``CollaborativeTransport``).
    base : mapping
        Every parameter of the run (the defaults with ``--param`` overrides); scenarios
        are applied on top.
    solver_factory : callable
        A new solver for each robot's planner.
    seeds : int
        Random-baseline runs, and seed pairs for the coordination count, on the paper's scenario.
    scenarios : int
        Suite size (0: the paper's scenario only).
    out : Path
        The output folder (created).
    workers : int
        Processes for the suite and the sensitivity runs.
    gif : bool
        Write an animation of each :data:`ANIMATED` method's run (random roles: seed 0).
    sensitivity : bool
        Run the ±20 % changes of the paper's scenario.
    log : file
        Where progress lines go.
    utility : {"own", "team", "marginal"}
        The utility design of the ``open-loop`` and ``closed-loop`` planners (the paper's: ``own``); the
        suite's aligned methods keep their own designs.
    world_draws : int
        Noise draws per scenario of the suite's noisy world (:data:`~.suite.WORLDS`); 0 runs no world
        that is not the model.
    """
    if world_draws < 0:
        raise EgtaError(f"--world-draws must be 0 or more, got {world_draws}")
    log = sys.stderr if log is None else log  # resolved per call: the stderr of the moment, not of import
    out.mkdir(parents=True, exist_ok=True)
    start = time.perf_counter()
    notes: set[str] = set()
    probe = solver_factory()
    paper_factory = None if probe.name == PAPER_SOLVER else paper_solver

    # 1. the paper's scenario: Table 1; 2. independent robots on it, seed pair by seed pair. Every run's files
    # and every seed pair are tasks, run in the workers (the figures are most of this part's time)
    paper = run_scenario(
        PAPER, domain_class, base, solver_factory, paper_factory, random_seeds=seeds, keep=True, utility=utility
    )
    solvers = {f"{PAPER_SOLVER} (the paper's)": paper_solver, f"{probe.name} (this run's)": solver_factory}
    if paper_factory is None:
        solvers = {f"{PAPER_SOLVER} (this run's)": solver_factory}
    files: list[tuple] = []
    announced: list[bool] = []  # a progress line for each method's single or first run
    for method, seed in paper.episodes:
        single = sum(1 for m, _ in paper.episodes if m == method) == 1
        title = f"{method}" + ("" if single else f" (seed {seed})")
        # a figure for each method's single or first run (the random baselines' other seeds: CSV and JSON)
        files.append(
            (
                "files",
                (method, seed),
                out / _folder(method, seed),
                title,
                gif and seed == 0 and method in ANIMATED,
                single or seed == 0,
            )
        )
        announced.append(single or seed == 0)
    pairs = [("pair", label, mode, s) for label in solvers for mode in COORDINATION_MODES for s in range(seeds)]
    _PAPER_JOB.update(
        episodes=paper.episodes, domain_factory=lambda: domain_class(**base), solvers=solvers, utility=utility
    )
    counts: list[tuple[int, int]] = []
    try:
        for n, result in enumerate(forked_map(_paper_task, [*files, *pairs], workers)):
            if n >= len(files):
                counts.append(result)
                continue
            notes.update(result.get("notes", []))
            if announced[n]:
                (method, _), folder = files[n][1], files[n][2]
                print(f"{method}: {_run_line(result)}; wrote {folder}/", file=log, flush=True)
    finally:
        _PAPER_JOB.clear()
    rows = [_with_paper(row) for row in paper.table.values()]
    write_text_atomic(out / "costs.csv", csv_text(rows))
    coordination = []
    for label in solvers:
        for planning in COORDINATION_MODES:
            mine = [count for task, count in zip(pairs, counts, strict=True) if task[1:3] == (label, planning)]
            row = coordination_row(label, planning, mine)
            coordination.append({"scope": f"paper's scenario, {seeds} seed pairs", **row})

    # 3. the suite
    results: list[ScenarioResult] = []
    summary_rows: list[dict] = []
    if scenarios:
        chosen = suite(scenarios)
        print(f"scenario suite: {scenarios} scenarios, {workers} worker(s)", file=log, flush=True)
        results = run_suite(
            chosen,
            domain_class,
            base,
            solver_factory,
            paper_factory,
            random_seeds=SUITE_RANDOM_SEEDS,
            workers=workers,
            log=log,
            utility=utility,
            worlds={name: (changes, world_draws) for name, changes in WORLDS.items()} if world_draws else None,
        )
        runs = [row for result in results for row in result.runs]
        write_text_atomic(out / "suite.csv", csv_text(runs))
        write_text_atomic(out / "scenarios.csv", csv_text([_scenario_row(s, base) for s in chosen]))
        summary_rows = method_summary(results)
        paired = paired_summary(results)
        write_text_atomic(out / "suite_summary.csv", csv_text(summary_rows))
        write_text_atomic(out / "suite_paired.csv", csv_text(paired))
        worlds = paired_worlds(results)
        if worlds:
            world_runs = [row for result in results for row in result.worlds]
            write_text_atomic(out / "suite_worlds.csv", csv_text(world_runs))
        crossing = crossing_summary(results)
        shown = {REFERENCE, *FINDING_METHODS} - {OPTIMUM}
        optimum = [r for r in paired_rows(runs, OPTIMUM) if r["method"] in shown]
        write_text_atomic(
            out / "suite.md",
            suite_markdown(
                summary_rows, scenarios, paired, worlds, world_draws, crossing, price_summary(results), optimum
            ),
        )
        for label in solvers:
            methods = ("open-loop", "closed-loop")
            if label.startswith(PAPER_SOLVER) and paper_factory is not None:
                methods = (f"open-loop, {PAPER_SOLVER}", f"closed-loop, {PAPER_SOLVER}")
            by_method = {r["method"]: r for r in summary_rows}
            for mode, method in zip(("open-loop", "closed-loop"), methods, strict=True):
                row = by_method[method]
                coordination.append(
                    {
                        "scope": f"suite, {scenarios} scenarios",
                        "solver": label,
                        "mode": mode,
                        "seed_pairs": scenarios,
                        "switches": row["switches"],
                        "miscoordinated": row["miscoordinated"],
                        "rate": row["miscoordinated"] / row["switches"] if row["switches"] else 0.0,
                    }
                )
    write_text_atomic(out / "coordination.csv", csv_text(coordination))
    for row in coordination:
        print(
            f"independent seeds ({row['scope']}), {row['solver']}, {row['mode']}: {row['miscoordinated']} of "
            f"{row['switches']} switches miscoordinated",
            file=log,
            flush=True,
        )

    # 4. sensitivity of the claims on the paper's scenario
    perturbed: list[ScenarioResult] = []
    if sensitivity:
        changes = sensitivity_scenarios()
        print(f"sensitivity: {len(changes)} parameter changes of the paper's scenario", file=log, flush=True)
        perturbed = run_suite(
            changes,
            domain_class,
            base,
            solver_factory,
            None,
            random_seeds=seeds,
            variants=False,
            workers=workers,
            log=log,
            describe=_claims_line,
            utility=utility,
        )
        write_text_atomic(out / "sensitivity.csv", csv_text(_sensitivity_rows(perturbed)))

    # 5. claims, figures, tables
    margin = selection_margin(paper.planned["open-loop"][1][0].history[0])
    all_runs = [row for result in results for row in result.runs]
    references = [paired_rows(all_runs, reference) for reference in (REFERENCE, OPTIMUM)] if results else []
    write_text_atomic(
        out / "claims.md",
        claims_markdown(paper.claims, margin, claim_fractions(results), _survival(perturbed), references),
    )
    for claim in paper.claims:
        print(f"claim {'holds' if claim['holds'] else 'fails'} on the paper's scenario: {claim['claim']}", file=log)
    from egta_core.planning.episode_files import matplotlib_available

    if matplotlib_available():
        from .suite_figures import plot_sensitivity, plot_table1

        if summary_rows:
            plot_table1(summary_rows, out / "table1.png", scenarios)
        if perturbed:
            plot_sensitivity(paper.claims, perturbed, out / "sensitivity.png")
    write_text_atomic(
        out / "costs.md",
        markdown_table(rows) + _coordination_markdown(coordination) + (_suite_pointer(scenarios) if scenarios else ""),
    )
    for note in sorted(notes):
        print(f"note: {note}", file=log)
    print(f"wrote {out}/costs.md, claims.md, suite.md and the rest in {time.perf_counter() - start:.1f} s", file=log)
    return rows


#: What the paper-scenario tasks read in a forked worker (set by :func:`reproduce` around its ``forked_map``).
_PAPER_JOB: dict[str, Any] = {}


def _paper_task(task: tuple) -> Any:
    """One task of the paper's scenario: ``("files", key, folder, title, gif, figure)`` writes a run's files and returns
    its summary; ``("pair", solver, mode, seed)`` plans one seed pair and returns its coordination count."""
    from .report import write_episode

    if task[0] == "files":
        _, key, folder, title, gif, figure = task
        domain, episode = _PAPER_JOB["episodes"][key]
        return write_episode(domain, episode, folder, title=title, gif=gif, figure=figure)
    _, label, mode, seed = task
    return coordination_count(
        _PAPER_JOB["domain_factory"],
        mode,
        _PAPER_JOB["solvers"][label],
        seed=seed,
        utility=_PAPER_JOB.get("utility", "own"),
    )


def _folder(method: str, seed: int) -> str:
    """The run folder's name: ``random-seed3``, ``random33-seed3``, ``static-LF``, ``open-loop-no-cost-to-go``."""
    if method == "random":
        return f"random-seed{seed}"
    if method.startswith("random every "):
        return f"random{method.rsplit(' ', 1)[1]}-seed{seed}"
    return method.replace(", ", "-").replace(" ", "-").replace("/", "")


def _run_line(summary: Mapping[str, Any]) -> str:
    roles = " ".join("".join(r[0].upper() for r in s["roles"]) for s in summary["roles"])
    return (
        f"costs {np.round(summary['scored_player_costs'], 1).tolist()}, team {summary['scored_team_cost']:.1f}, "
        f"success {summary['success']}, collisions {summary['collisions']}, roles {roles}"
    )


def _with_paper(row: Mapping[str, Any]) -> dict:
    paper = PAPER_TABLE.get(row["method"], (float("nan"),) * 3)
    return {
        **row,
        "paper_player_1_cost": paper[0],
        "paper_player_2_cost": paper[1],
        "paper_team_cost": paper[2],
    }


#: Columns of ``scenarios.csv`` after ``scenario``: the layout, each human's start and goal, each robot's weights.
SCENARIO_COLUMNS = (
    "humans",
    "start_x",
    "start_y",
    "start_angle",
    "goal_x",
    "goal_y",
    *(f"human{h}_{end}_{axis}" for h in (1, 2, 3) for end in ("start", "goal") for axis in "xy"),
    *(f"robot{i}_{name}" for name in ("time_cost", "proximity_cost", "control_cost", "max_force") for i in (1, 2)),
)


def _scenario_row(scenario: Scenario, base: Mapping[str, float]) -> dict:
    """The scenario's parameters; an absent human's columns are empty."""
    parameters = scenario.parameters(base)
    row: dict[str, Any] = {"scenario": scenario.name}
    for name in SCENARIO_COLUMNS:
        absent = name.startswith("human") and name[5].isdigit() and int(name[5]) > scenario.humans
        row[name] = "" if absent else parameters[name]
    return row


def _claims_line(result: ScenarioResult) -> str:
    held = sum(c["holds"] for c in result.claims)
    return f"{result.scenario.label}: {held} of {len(result.claims)} claims hold"


def _sensitivity_rows(results: Sequence[ScenarioResult]) -> list[dict]:
    rows = []
    for result in results:
        row: dict[str, Any] = {"change": result.scenario.label}
        for index, claim in enumerate(result.claims):
            row[f"claim {index + 1}"] = "holds" if claim["holds"] else ("fails" if claim["applies"] else "n/a")
        rows.append(row)
    return rows


def _survival(results: Sequence[ScenarioResult]) -> list[tuple[int, int]]:
    """Per claim: (changes under which it holds, changes under which it applies) — a claim that does
    not apply under a change (no random run collided) is not counted against it."""
    if not results:
        return []
    out = []
    for i in range(len(CLAIMS)):
        applies = [r.claims[i] for r in results if r.claims[i]["applies"]]
        out.append((sum(c["holds"] for c in applies), len(applies)))
    return out


def _interval(row: Mapping[str, Any], key: str, digits: int = 1) -> str:
    mean, low, high = row[key], row[f"{key}_low"], row[f"{key}_high"]
    if not np.isfinite(mean):
        return "–"
    if not np.isfinite(low):
        return f"{mean:.{digits}f}"
    return f"{mean:.{digits}f} [{low:.{digits}f}, {high:.{digits}f}]"


def suite_markdown(
    rows: Sequence[Mapping[str, Any]],
    scenarios: int,
    paired: Sequence[Mapping[str, Any]] = (),
    worlds: Mapping[str, Sequence[Mapping[str, Any]]] | None = None,
    world_draws: int = DEFAULT_WORLD_DRAWS,
    crossing: Mapping[str, Any] | None = None,
    prices: Sequence[Mapping[str, Any]] = (),
    optimum: Sequence[Mapping[str, Any]] = (),
) -> str:
    """``suite.md``: each method's means over the suite with 95 % intervals, then each method paired
    against :data:`~.suite.REFERENCE` on the same scenarios (``paired``: :func:`~.suite.paired_summary`),
    then the same in each world that is not the model (``worlds``: :func:`~.suite.paired_worlds`)."""
    lines = [
        f"# Every method over the seeded suite ({scenarios} scenarios)",
        "",
        "Two objectives, both scored (failure penalty included): **J**, the team objective the domain declares "
        "and the aligned planners optimise — the robots' own costs summed (time, proximity and control "
        "effort) — and the paper's **team cost** (time and proximity, no effort). Each is the mean over "
        "scenarios with a 95 % Student-t interval (clipped at 0; a "
        f"scenario's value is the mean over its seeds; random roles: {SUITE_RANDOM_SEEDS} seeds a scenario). "
        "Success and clean (arrived with no collision) rates pool the runs, with an interval that resamples "
        "whole scenarios. Time to goal: seconds, over the runs that arrived. Miscoordinated: switches at which "
        "the two robots, each with its own seed, did not select one pure profile.",
        "",
        "| method | player 1 cost | player 2 cost | J | team cost | success | clean | collisions | "
        "time to goal (s) | miscoordinated |",
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for r in rows:
        rate = f"{r['success_rate']:.0%} [{r['success_rate_low']:.0%}, {r['success_rate_high']:.0%}]"
        clean = f"{r['clean_rate']:.0%} [{r['clean_rate_low']:.0%}, {r['clean_rate_high']:.0%}]"
        missed = f"{r['miscoordinated']} of {r['switches']}" if r["switches"] else "–"
        lines.append(
            f"| {r['method']} | {_interval(r, 'player_1_cost')} | {_interval(r, 'player_2_cost')} | "
            f"{_interval(r, 'team_objective')} | {_interval(r, 'team_cost')} | {rate} | {clean} | "
            f"{_interval(r, 'collisions', 2)} | {_interval(r, 'time_to_goal', 2)} | {missed} |"
        )
    if paired:
        lines += _paired_markdown(paired)
    if optimum:
        lines += _paired_markdown(optimum, intro=OPTIMUM_NOTE)
    if crossing:
        lines += _crossing_markdown(crossing, scenarios)
    if prices:
        lines += [
            "",
            "## Price of anarchy",
            "",
            "At each replan of robot 1 that built the whole look-ahead table: J of the selected profile over the "
            "table's least J (1: the team optimum of the look-ahead). Exploring planners do not build the table "
            "and are not listed.",
            "",
            "| method | replans | mean | largest | replans above the least J |",
            "|---|---:|---:|---:|---:|",
        ]
        lines += [
            f"| {p['method']} | {p['replans']} | {p['mean']:.4f} | {p['max']:.4f} | {p['above']:.0%} |" for p in prices
        ]
    for world, rows_of_world in (worlds or {}).items():
        if not rows_of_world:
            continue
        draws = world_draws if world == "noisy" else 1
        note = (
            f"{draws} world draws a scenario, the same draws for every method; a scenario's value is the mean "
            "over its draws, and the interval resamples whole scenarios"
            if draws > 1
            else "one run a scenario"
        )
        lines += _paired_markdown(
            rows_of_world,
            title=f"{WORLD_TITLES.get(world, world)}: paired against",
            intro=f"The robots plan with the model of the table above; the world differs ({note}). Differences, "
            "intervals and counts as in the paired table above.",
        )
    return "\n".join(lines) + "\n"


#: The methods whose paired comparisons ``suite.md`` states in words (:mod:`.findings`).
FINDING_METHODS = (
    "open-loop",
    "closed-loop",
    "closed-loop, team utility",
    "closed-loop, team utility, rollout",
    FOUR_ROLE_METHOD,
)


def _paired_markdown(
    paired: Sequence[Mapping[str, Any]], *, title: str = "Paired against", intro: str = ""
) -> list[str]:
    reference = paired[0]["reference"]
    measures = ("team_objective", "team_cost", "time_to_goal", "min_human_distance")
    titles = ("J", "team cost", "time to goal (s)", "min. human distance (m)")
    by_method: dict[str, dict[str, Mapping[str, Any]]] = {}
    for row in paired:
        by_method.setdefault(row["method"], {})[row["measure"]] = row
    lines = [
        "",
        f"## {title} {reference}",
        "",
        intro
        or f"Each method minus {reference} on the same scenarios: the mean difference with its 95 % interval "
        "(paired t over scenarios with one run a side; a bootstrap over whole scenarios where a scenario has "
        "several runs), then wins / ties / losses over scenarios and the Wilcoxon signed-rank p. Below 0 "
        "is better for J, team cost and time to goal; for the human distance, above 0 is (a win keeps the "
        "humans farther).",
        "",
        "| method | " + " | ".join(titles) + " |",
        "|---|" + "---:|" * len(titles),
    ]
    for method, rows in by_method.items():
        cells = []
        for measure in measures:
            r = rows.get(measure)
            if r is None or not np.isfinite(r["difference"]):
                cells.append("–")
                continue
            digits = 2 if measure in ("time_to_goal", "min_human_distance") else 1
            interval = (
                f" [{r['difference_low']:.{digits}f}, {r['difference_high']:.{digits}f}]"
                if np.isfinite(r["difference_low"])
                else ""
            )
            p = r["p_value"]
            p_text = "–" if not np.isfinite(p) else (f"{p:.3f}" if p >= 0.001 else "<0.001")
            cells.append(f"{r['difference']:+.{digits}f}{interval}, {r['wins']}/{r['ties']}/{r['losses']}, p {p_text}")
        lines.append(f"| {method} | " + " | ".join(cells) + " |")
    found = suite_findings(paired, [m for m in FINDING_METHODS if m in by_method])
    if found:
        lines += ["", "In words (written from the table):", ""] + [f"- {f}" for f in found]
    return lines


def _crossing_markdown(crossing: Mapping[str, Any], scenarios: int) -> list[str]:
    """The crossing section of ``suite.md`` (:func:`~.suite.crossing_summary`), in words."""
    reference, names = crossing["reference"], crossing["scenarios"]
    lines = [
        "",
        "## Where a human crosses the rod's path",
        "",
        f"The {len(names)} of {scenarios} scenarios in which a human comes within {crossing['distance']:g} m of "
        f"{reference}'s rod. Each method's J as a change from {reference}'s in the same scenario (mean of the "
        "per-scenario percentages, paired-t 95 % interval), and its minimum human distance against "
        f"{reference}'s (higher keeps the humans farther):",
        "",
    ]
    for row in crossing["rows"]:
        j, d = row["j_percent"], row["distance"]
        if not np.isfinite(j.mean):
            continue
        j_interval = f" [{j.low:+.1f}, {j.high:+.1f}]" if np.isfinite(j.low) else ""
        d_interval = f" [{-d.high:+.2f}, {-d.low:+.2f}]" if np.isfinite(d.low) else ""
        lines.append(
            f"- {row['method']}: J {j.mean:+.1f} %{j_interval} of {reference}'s, lower in {j.wins} of {j.scenarios}; "
            f"minimum human distance {-d.mean:+.2f} m{d_interval}, farther in {d.wins}, closer in {d.losses}."
        )
    return lines


def _coordination_markdown(rows: Sequence[Mapping[str, Any]]) -> str:
    lines = [
        "",
        "## Independent robots",
        "",
        f"Each robot plans with its own seed (robot 1: s, robot 2: s + {ROBOT_SEED_OFFSET}); a switch is "
        "miscoordinated when the robots did not select the same pure profile. The paper's solver: "
        f"{PAPER_SOLVER} with "
        + ", ".join(f"{k}={v}" for k, v in PAPER_SOLVER_OPTIONS.items())
        + " (one random start per robot).",
        "",
        "| where | solver | mode | switches | miscoordinated | rate |",
        "|---|---|---|---:|---:|---:|",
    ]
    for r in rows:
        lines.append(
            f"| {r['scope']} | {r['solver']} | {r['mode']} | {r['switches']} | {r['miscoordinated']} | "
            f"{r['rate']:.1%} |"
        )
    return "\n".join(lines) + "\n"


def _suite_pointer(scenarios: int) -> str:
    return f"\nThe suite of {scenarios} scenarios: suite.md (means with 95 % intervals), suite.csv, claims.md.\n"


__all__ = ["DEFAULT_SCENARIOS", "SENSITIVITY", "aggregate", "reproduce", "sensitivity_scenarios", "suite_markdown"]
