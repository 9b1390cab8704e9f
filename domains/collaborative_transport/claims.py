"""The paper's claims about its case study, each checked on a run of the experiment.

:func:`evaluate_claims` takes what :func:`~.experiment.reproduce` measured on one scenario
and says, claim by claim, whether it holds and on what evidence; ``egta reproduce`` writes
the result to ``claims.md``. Costs are the scored ones (failure penalty included).
"""

from __future__ import annotations

import itertools
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from egta_core.planner import PlanRecord

CLAIMS = (
    "open-loop beats random roles (redrawn every 33 steps) for each robot and for the team",
    "closed-loop beats random roles (redrawn every 5 steps) for each robot and for the team",
    "closed-loop is better than open-loop for each robot",
    "open-loop is better than closed-loop for the team",
    "the open-loop equilibrium is pure, with one leader and one follower in each period",
    "the planners avoid the humans where naive (random) roles collide",
    "closed-loop keeps the rod level by switching roles",
)


def _costs(row: Mapping[str, Any]) -> tuple[float, float, float]:
    return row["player_1_cost"], row["player_2_cost"], row["team_cost"]


def selection_margin(record: PlanRecord, tolerance: float = 1e-6) -> tuple[float | None, int]:
    """Social cost of the runner-up candidate minus the selected one's, and how many candidates there were."""
    candidates = [e for e in record.result.equilibria if e.concept_gap <= tolerance]
    pure = [e for e in candidates if e.is_pure] or candidates
    costs = sorted(float(e.costs.sum()) for e in pure)
    if len(costs) < 2:
        return None, len(costs)
    return costs[1] - costs[0], len(costs)


def evaluate_claims(
    rows: Mapping[str, Mapping[str, Any]],
    open_loop_plan: PlanRecord,
    open_loop_roles: Sequence[Sequence[str]],
    closed_loop_roles: Sequence[Sequence[str]],
    open_loop_angles: np.ndarray,
    closed_loop_angles: np.ndarray,
) -> list[dict[str, Any]]:
    """Each of :data:`CLAIMS` with ``holds`` (bool) and ``evidence`` (the numbers behind it).

    ``rows`` are the experiment's table rows by method; ``*_roles`` each switch's roles (one
    name per robot); ``*_angles`` the rod angle at every step (rad).
    """
    random33, random5 = _costs(rows["random every 33"]), _costs(rows["random"])
    open_loop, closed_loop = _costs(rows["open-loop"]), _costs(rows["closed-loop"])
    out = []

    def claim(index: int, holds: bool, evidence: str) -> None:
        out.append({"claim": CLAIMS[index], "holds": bool(holds), "evidence": evidence})

    def triple(values: tuple[float, float, float]) -> str:
        return " / ".join(f"{v:.2f}" for v in values)

    claim(
        0,
        all(o < r for o, r in zip(open_loop, random33, strict=True)),
        f"open-loop {triple(open_loop)} vs random/33 {triple(random33)} (robot 1 / robot 2 / team)",
    )
    claim(
        1,
        all(c < r for c, r in zip(closed_loop, random5, strict=True)),
        f"closed-loop {triple(closed_loop)} vs random/5 {triple(random5)}",
    )
    claim(
        2,
        closed_loop[0] < open_loop[0] and closed_loop[1] < open_loop[1],
        f"robot 1 {closed_loop[0]:.2f} vs {open_loop[0]:.2f}, robot 2 {closed_loop[1]:.2f} vs {open_loop[1]:.2f}",
    )
    claim(3, open_loop[2] < closed_loop[2], f"team {open_loop[2]:.2f} (open) vs {closed_loop[2]:.2f} (closed)")
    one_each = all(sorted(roles) == ["follower", "leader"] for roles in open_loop_roles)
    claim(
        4,
        open_loop_plan.selected.is_pure and one_each,
        f"pure: {open_loop_plan.selected.is_pure}; roles per period: "
        + ", ".join("/".join(r[0].upper() for r in roles) for roles in open_loop_roles),
    )
    planners_clean = rows["open-loop"]["collisions"] == 0 and rows["closed-loop"]["collisions"] == 0
    naive_collide = rows["random"]["collisions"] > 0 or rows["random every 33"]["collisions"] > 0
    claim(
        5,
        planners_clean and naive_collide,
        f"collisions per run: open-loop {rows['open-loop']['collisions']:g}, closed-loop "
        f"{rows['closed-loop']['collisions']:g}, random/5 {rows['random']['collisions']:g}, "
        f"random/33 {rows['random every 33']['collisions']:g}",
    )
    changes = sum(a != b for a, b in itertools.pairwise(closed_loop_roles))
    differentiated = sum(len(set(roles)) > 1 for roles in closed_loop_roles)
    level = float(np.abs(closed_loop_angles).max()) <= float(np.abs(open_loop_angles).max())
    claim(
        6,
        changes > 0 and differentiated > 0 and level,
        f"closed-loop role changes {changes}, switches with one leader and one follower {differentiated} of "
        f"{len(closed_loop_roles)}; largest rod angle {np.degrees(np.abs(closed_loop_angles).max()):.1f}° "
        f"(open-loop {np.degrees(np.abs(open_loop_angles).max()):.1f}°)",
    )
    return out


def claims_markdown(claims: Sequence[Mapping[str, Any]], margin: tuple[float | None, int]) -> str:
    """``claims.md``: each claim, holds or fails on this scenario, and its evidence."""
    lines = [
        "# The paper's claims, on this run's scenario",
        "",
        "One scenario (the paper's layout, egtakit's parameters): each claim holds or fails here. "
        "The fraction of a seeded scenario suite in which each holds is not measured yet (no suite).",
        "",
        "| claim | here | evidence |",
        "|---|---|---|",
    ]
    for c in claims:
        lines.append(f"| {c['claim']} | {'holds' if c['holds'] else 'fails'} | {c['evidence']} |")
    value, count = margin
    lines += [
        "",
        "Equilibrium selection on this scenario (open-loop, at step 0): "
        + (
            f"{count} pure candidate(s); the runner-up's social cost exceeds the selected one's by {value:.3f}."
            if value is not None
            else f"{count} candidate(s): no runner-up."
        ),
    ]
    return "\n".join(lines) + "\n"
