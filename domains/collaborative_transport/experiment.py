"""The paper's experiment (Section V-B, Table 1): random, open-loop and closed-loop roles."""

from __future__ import annotations

import csv
import io
import math
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

from egta_core.atomic import write_text_atomic
from egta_core.contracts import Mode
from egta_core.episode import run_episode
from egta_core.planner import RecedingHorizonPlanner, miscoordinated_switches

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


def run_planners(domain_factory, mode: Mode, solver_factory, *, seed: int = 0, horizon: int = HORIZON):
    """One episode of ``mode``; each robot its own planner, domain model and seed. Returns the planners too."""
    domain = domain_factory()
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
        )
        for i in range(2)
    ]
    return domain, run_episode(domain, planners, horizon=horizon, steps_per_role=steps), planners


def run_method(domain_factory, mode: Mode, solver_factory, *, seed: int = 0, horizon: int = HORIZON):
    """One episode of ``mode``, each robot with its own planner and its own seed (see :func:`run_planners`)."""
    domain, episode, _ = run_planners(domain_factory, mode, solver_factory, seed=seed, horizon=horizon)
    return domain, episode


def coordination_rows(domain_factory, solvers: dict, *, seeds: int) -> list[dict]:
    """Miscoordination of independent robots: for each solver and planning mode, over ``seeds`` seed pairs.

    Robot 1 plans with seed ``s``, robot 2 with ``s + ROBOT_SEED_OFFSET``, for ``s`` in ``range(seeds)``.
    """
    rows = []
    for label, factory in solvers.items():
        for mode in ("open-loop", "closed-loop"):
            switches = bad = 0
            for s in range(seeds):
                _, _, planners = run_planners(domain_factory, mode, factory, seed=s)
                planned, missed = miscoordinated_switches(planners)
                switches += planned
                bad += missed
            rows.append(
                {
                    "solver": label,
                    "mode": mode,
                    "seed_pairs": seeds,
                    "switches": switches,
                    "miscoordinated": bad,
                    "rate": bad / switches if switches else 0.0,
                }
            )
    return rows


#: The static-role baselines: each fixed role pair held for the whole run.
STATIC_PAIRS = {"static L/L": (0, 0), "static L/F": (0, 1), "static F/L": (1, 0), "static F/F": (1, 1)}
#: Redraw cadences of the random baseline: those of the planners it is compared with.
RANDOM_CADENCES = (5, 33)


def run_static(domain_factory, roles: tuple[int, int], *, horizon: int = HORIZON):
    """One episode in which each robot holds one role throughout."""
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


def reproduce(
    domain_factory, solver_factory, out: Path, *, seeds: int = 20, gif: bool = True, log=sys.stderr
) -> list[dict]:
    """Run the experiment, write ``costs.csv``, ``coordination.csv``, ``costs.md`` and every run's files under ``out``.

    Methods: random roles redrawn every 5 and every 33 steps (``seeds`` runs each), the four
    static role pairs, open-loop and closed-loop planning. Every run is scored with
    :func:`~.report.failure_penalty` if it does not reach the goal. Returns the rows of the table.
    """
    from .report import write_episode

    out.mkdir(parents=True, exist_ok=True)
    rows = []
    notes: set[str] = set()
    start = time.perf_counter()

    def record(name: str, runs: list[dict]) -> None:
        rows.append(_row(name, runs))

    def write(domain, episode, folder: Path, title: str) -> dict:
        summary = write_episode(domain, episode, folder, title=title, gif=gif)
        notes.update(summary.get("notes", []))
        return summary

    for cadence in RANDOM_CADENCES:
        runs = []
        for seed in range(seeds):
            domain, episode = run_random(domain_factory, seed=seed, cadence=cadence)
            folder = out / (f"random-seed{seed}" if cadence == 5 else f"random{cadence}-seed{seed}")
            summary = write(domain, episode, folder, f"random roles every {cadence} steps (seed {seed})")
            runs.append(summary)
            print(
                f"random every {cadence} steps, seed {seed} ({seed + 1} of {seeds}): costs "
                f"{np.round(summary['scored_player_costs'], 1).tolist()}, success {summary['success']}; "
                f"wrote {folder}/",
                file=log,
                flush=True,
            )
        record("random" if cadence == 5 else f"random every {cadence}", runs)
    for name, roles in STATIC_PAIRS.items():
        domain, episode = run_static(domain_factory, roles)
        folder = out / name.replace(" ", "-").replace("/", "")
        summary = write(domain, episode, folder, name)
        record(name, [summary])
        print(
            f"{name}: costs {np.round(summary['scored_player_costs'], 1).tolist()}, success {summary['success']}",
            file=log,
            flush=True,
        )
    base = domain_factory()
    kept: dict[str, tuple] = {}

    def without_cost_to_go():  # the paper's model: the planners see only the stage costs
        return type(base)(**{**base.parameters, "cost_to_go": 0.0})

    plans: list[tuple[Mode, Any, str]] = [
        ("open-loop", domain_factory, "open-loop"),
        ("closed-loop", domain_factory, "closed-loop"),
        ("open-loop", without_cost_to_go, "open-loop, no cost-to-go"),
        ("closed-loop", without_cost_to_go, "closed-loop, no cost-to-go"),
    ]
    for mode, factory, label in plans:
        if label.endswith("no cost-to-go") and base.parameters.get("cost_to_go") == 0:
            continue  # already the paper's model
        domain, episode, planners = run_planners(factory, mode, solver_factory)
        summary = write(domain, episode, out / label.replace(", ", "-").replace(" ", "-"), label)
        record(label, [summary])
        kept[label] = (episode, planners, summary)
        print(
            f"{label}: costs {np.round(summary['player_costs'], 1).tolist()}, team {summary['team_cost']:.1f}, "
            f"success {summary['success']}, roles "
            f"{' '.join(''.join(r[0].upper() for r in s['roles']) for s in summary['roles'])}",
            file=log,
            flush=True,
        )
    from egta_core.api import default_host

    probe = solver_factory()
    solvers = {"replicator-dynamics (the paper's)": lambda: default_host().solver("replicator-dynamics")}
    if probe.name != "replicator-dynamics":
        solvers[f"{probe.name} (this run's)"] = solver_factory
    coordination = coordination_rows(domain_factory, solvers, seeds=seeds)
    for row in coordination:
        print(
            f"independent seeds, {row['solver']}, {row['mode']}: {row['miscoordinated']} of {row['switches']} "
            "switches miscoordinated",
            file=log,
            flush=True,
        )
    from .claims import claims_markdown, evaluate_claims, selection_margin

    by_method = {r["method"]: r for r in rows}
    open_episode, open_planners, _ = kept["open-loop"]
    closed_episode, _, closed_summary = kept["closed-loop"]
    k, steps = SETTINGS["open-loop"]
    periods = [
        [open_episode.role_names[i][int(r)] for i, r in enumerate(open_episode.roles[t])]
        for t in range(0, min(k * steps, open_episode.steps), steps)
    ]
    claims = evaluate_claims(
        by_method,
        open_planners[0].history[0],
        periods,
        [s["roles"] for s in closed_summary["roles"]],
        open_episode.states[:, 4],
        closed_episode.states[:, 4],
    )
    write_text_atomic(out / "claims.md", claims_markdown(claims, selection_margin(open_planners[0].history[0])))
    for c in claims:
        print(f"claim {'holds' if c['holds'] else 'fails'}: {c['claim']}", file=log, flush=True)
    write_text_atomic(out / "costs.csv", _csv(rows))
    write_text_atomic(out / "coordination.csv", _csv(coordination))
    write_text_atomic(out / "costs.md", _markdown(rows) + _coordination_markdown(coordination))
    for note in sorted(notes):
        print(f"note: {note}", file=log)
    print(
        f"wrote {out}/costs.csv, coordination.csv, costs.md and figures in {time.perf_counter() - start:.1f} s",
        file=log,
    )
    return rows


def _row(method: str, runs: list[dict]) -> dict:
    paper = PAPER_TABLE.get(method, (math.nan, math.nan, math.nan))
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
        "paper_player_1_cost": paper[0],
        "paper_player_2_cost": paper[1],
        "paper_team_cost": paper[2],
    }


def _csv(rows: list[dict]) -> str:
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=list(rows[0]), lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)
    return buffer.getvalue()


def _markdown(rows: list[dict]) -> str:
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


def _coordination_markdown(rows: list[dict]) -> str:
    lines = [
        "",
        "## Independent robots",
        "",
        f"Each robot plans with its own seed (robot 1: s, robot 2: s + {ROBOT_SEED_OFFSET}, s = 0 … "
        f"{rows[0]['seed_pairs'] - 1}); a switch is miscoordinated when the robots did not select the same "
        "pure profile.",
        "",
        "| solver | mode | switches | miscoordinated | rate |",
        "|---|---|---:|---:|---:|",
    ]
    for r in rows:
        lines.append(f"| {r['solver']} | {r['mode']} | {r['switches']} | {r['miscoordinated']} | {r['rate']:.1%} |")
    return "\n".join(lines) + "\n"
