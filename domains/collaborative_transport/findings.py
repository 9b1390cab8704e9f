"""Comparative sentences written from the paired statistics of a run, never by hand.

Every comparison the reports state in words — "closed loop is significantly lower than static L/L on J
in 46 of 50 scenarios" — is built here from a paired row (:func:`~.suite.paired_rows`,
:func:`~.team_report.paired_teams`), so a statement that stops holding changes with the run that
shows it (and the docs runner, which compares each page's commands with their output, notices).

A difference is *significant* when its 95 % interval excludes 0. Lower is better for J, the team
cost and the time to goal; for the minimum human distance higher is (the humans kept farther).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

#: How each paired measure is named in a sentence, its digits and unit.
MEASURES = {
    "team_objective": ("J", 1, ""),
    "team_cost": ("the team cost", 1, ""),
    "time_to_goal": ("the time to goal", 2, " s"),
    "min_human_distance": ("the minimum human distance", 2, " m"),
}


def verdict(measure: str, low: float, high: float) -> str:
    """``significantly lower`` / ``significantly higher`` (``farther`` / ``closer`` for the human
    distance) when the interval ``[low, high]`` excludes 0, else ``no significant difference``."""
    if not (math.isfinite(low) and math.isfinite(high)):
        return "no interval (fewer than two scenarios)"
    up, down = ("farther", "closer") if measure == "min_human_distance" else ("higher", "lower")
    if high < 0:
        return f"significantly {down}"
    if low > 0:
        return f"significantly {up}"
    return "no significant difference (the interval contains 0)"


def sentence(
    method: str,
    reference: str,
    measure: str,
    difference: float,
    low: float,
    high: float,
    wins: int,
    ties: int,
    losses: int,
    scenarios: int,
    p_value: float = math.nan,
) -> str:
    """One comparison in words: the difference with its interval, the counts, the Wilcoxon p and the verdict.

    ``wins`` count the scenarios where ``method`` is better (lower, or farther for the human distance).
    The verdict follows the interval of the mean difference; the counts and the p of the signed-rank
    test say how consistent the difference is from scenario to scenario (one large scenario can widen
    the interval of a method that is better in every scenario).
    """
    name, digits, unit = MEASURES.get(measure, (measure, 2, ""))
    interval = f" [{low:.{digits}f}, {high:.{digits}f}]" if math.isfinite(low) and math.isfinite(high) else ""
    better = "farther" if measure == "min_human_distance" else "lower"
    p_text = (
        ""
        if not math.isfinite(p_value)
        else (f", Wilcoxon p {p_value:.3f}" if p_value >= 0.001 else ", Wilcoxon p < 0.001")
    )
    return (
        f"{method} − {reference}, {name}: {difference:+.{digits}f}{unit}{interval}; {better} in {wins} of "
        f"{scenarios} scenarios ({ties} tied, {losses} {'closer' if better == 'farther' else 'higher'}{p_text}): "
        f"{verdict(measure, low, high)}."
    )


def suite_findings(
    paired: Sequence[Mapping[str, Any]],
    methods: Sequence[str],
    measures: Sequence[str] = ("team_objective", "team_cost"),
) -> list[str]:
    """Sentences for ``methods`` from :func:`~.suite.paired_rows` rows (one per method and measure),
    then the method of least mean J difference among all paired."""
    rows = {(r["method"], r["measure"]): r for r in paired}
    out = []
    for method in methods:
        for measure in measures:
            r = rows.get((method, measure))
            if r is None or not math.isfinite(r["difference"]):
                continue
            out.append(
                sentence(
                    method,
                    r["reference"],
                    measure,
                    r["difference"],
                    r["difference_low"],
                    r["difference_high"],
                    r["wins"],
                    r["ties"],
                    r["losses"],
                    r["scenarios"],
                    r.get("p_value", math.nan),
                )
            )
    on_j = [r for r in paired if r["measure"] == "team_objective" and math.isfinite(r["difference"])]
    if on_j:
        best = min(on_j, key=lambda r: (r["difference"], r["method"]))
        out.append(f"Least J of all methods: {best['method']} ({best['difference']:+.1f} against {best['reference']}).")
    return out


def team_findings(paired: Sequence[Mapping[str, Any]], methods: Sequence[str]) -> list[str]:
    """Sentences for ``methods`` at each team size from :func:`~.team_report.paired_teams` rows."""
    out = []
    for r in paired:
        if r["method"] not in methods:
            continue
        for measure in ("team_objective", "team_cost"):
            difference = r[f"{measure}_difference"]
            if not math.isfinite(difference):
                continue
            out.append(
                f"N = {r['robots']}: "
                + sentence(
                    r["method"],
                    r["reference"],
                    measure,
                    difference,
                    r[f"{measure}_low"],
                    r[f"{measure}_high"],
                    r[f"{measure}_wins"],
                    r[f"{measure}_ties"],
                    r[f"{measure}_losses"],
                    r["scenarios"],
                    r.get(f"{measure}_p", math.nan),
                )
            )
    return out


def gap_closed(method_j: float, reference_j: float, optimum_j: float) -> float | None:
    """The fraction of the gap between the reference's J and the optimum's that ``method_j`` closes
    (1: at the optimum; 0: no better than the reference); ``None`` where the optimum is no better."""
    gap = reference_j - optimum_j
    if not gap > 0:
        return None
    return (reference_j - method_j) / gap
