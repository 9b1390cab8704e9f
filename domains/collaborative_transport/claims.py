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

from egta_core.planning.planner import PlanRecord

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
    if record.result is None:  # best-response exploration keeps no full answer
        return None, 0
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

    def claim(index: int, holds: bool, evidence: str, applies: bool = True) -> None:
        out.append({"claim": CLAIMS[index], "holds": bool(holds), "applies": bool(applies), "evidence": evidence})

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
        applies=naive_collide,  # where random roles do not collide there is nothing to avoid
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


def evaluate_runs(rows: Mapping[str, Mapping[str, Any]], open_loop: tuple, closed_loop: tuple) -> list[dict[str, Any]]:
    """:func:`evaluate_claims` from the runs themselves: ``open_loop`` and ``closed_loop`` are
    ``(episode, planners, summary)`` of one planned episode each."""
    from .experiment import SETTINGS

    open_episode, open_planners, _ = open_loop
    closed_episode, _, closed_summary = closed_loop
    k, steps = SETTINGS["open-loop"]
    periods = [
        [open_episode.role_names[i][int(r)] for i, r in enumerate(open_episode.roles[t])]
        for t in range(0, min(k * steps, open_episode.steps), steps)
    ]
    return evaluate_claims(
        rows,
        open_planners[0].history[0],
        periods,
        [s["roles"] for s in closed_summary["roles"]],
        open_episode.states[:, 4],
        closed_episode.states[:, 4],
    )


def claims_markdown(
    claims: Sequence[Mapping[str, Any]],
    margin: tuple[float | None, int],
    fractions: Sequence[Mapping[str, Any]] = (),
    survival: Sequence[tuple[int, int]] = (),
    paired: Sequence[Sequence[Mapping[str, Any]]] = (),
) -> str:
    """``claims.md``: each claim on the paper's scenario (holds / fails, evidence), over the suite, under ±20 %.

    ``fractions`` come from :func:`~.suite.claim_fractions` (empty: no suite was run);
    ``survival`` is, per claim, ``(parameter changes under which it holds, changes)``; ``paired`` holds
    :func:`~.suite.paired_rows` of the suite against each reference (static L/L, the look-ahead's team
    optimum), stated in words (:mod:`.findings`) under the claims.
    """
    lines = [
        "# The paper's claims",
        "",
        "**Paper's scenario**: holds or fails on the paper's layout with egtakit's parameters. "
        + (
            f"**Suite**: in how many of the {fractions[0]['scenarios']} seeded scenarios it holds (of those where "
            "it applies: the avoidance claim needs random roles that collide). "
            if fractions
            else "No scenario suite was run. "
        )
        + (
            "**±20 %**: under how many of the one-parameter changes of the paper's scenario it still holds, "
            "of those where it applies (sensitivity.csv). **n/a**: the claim does not apply (no random run "
            "collided, so there is nothing to avoid)."
            if survival
            else ""
        ),
        "",
        "| claim | paper's scenario | suite | ±20 % | evidence (paper's scenario) |",
        "|---|---|---:|---:|---|",
    ]
    for index, c in enumerate(claims):
        suite = "–"
        if fractions:
            f = fractions[index]
            suite = f"{f['holds']} of {f['applies']} ({f['holds'] / f['applies']:.0%})" if f["applies"] else "n/a"
        survived = "–"
        if survival:
            held, applied = survival[index]
            survived = f"{held} of {applied}" if applied else "n/a"
        verdict = ("holds" if c["holds"] else "fails") if c.get("applies", True) else "n/a"
        lines.append(f"| {c['claim']} | {verdict} | {suite} | {survived} | {c['evidence']} |")
    value, count = margin
    lines += [
        "",
        "Equilibrium selection on the paper's scenario (open-loop, at step 0): "
        + (
            f"{count} pure candidate(s); the runner-up's social cost exceeds the selected one's by {value:.3f}."
            if value is not None
            else f"{count} candidate(s): no runner-up."
        ),
    ]
    for rows in paired:
        if not rows:
            continue
        from .findings import suite_findings

        reference = rows[0]["reference"]
        methods = [m for m in CLAIM_METHODS if m != reference and any(r["method"] == m for r in rows)]
        what = OPTIMUM_NOTE if reference == OPTIMUM else ""
        lines += ["", f"## Against {reference}, paired over the suite", ""]
        if what:
            lines += [what, ""]
        lines += [f"- {f}" for f in suite_findings(rows, methods)[: 2 * len(methods)]]
    return "\n".join(lines) + "\n"


#: The methods ``claims.md`` pairs with its references: the paper's planners and the aligned design.
CLAIM_METHODS = (
    "static L/L",
    "open-loop",
    "closed-loop",
    "closed-loop, team utility, rollout",
    "closed-loop, team utility, rollout, four roles",
)
#: The suite's team optimum of the look-ahead: every robot charged J, the least-J profile selected.
OPTIMUM = "closed-loop, team utility"
OPTIMUM_NOTE = (
    "`closed-loop, team utility` is the look-ahead's team optimum: every robot is charged J and selects "
    "the profile of least J over the whole table at every replan — what a central planner that sees "
    "everything would pick (with two robots the full table is every robot's to build: no central "
    "information is needed). Against it, a positive difference is what a method leaves on the table."
)
