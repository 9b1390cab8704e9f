"""``egta reproduce --robots 2,4,...``: the team experiment's table, figures and CSV (see :mod:`.teams`)."""

from __future__ import annotations

import math
import sys
import time
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from egta_core.atomic import write_bytes_atomic, write_text_atomic
from egta_core.planning.statistics import mean_interval, paired_comparison, proportion_interval

from .findings import gap_closed, team_findings
from .scenarios import Scenario
from .teams import METHODS, TEAM_COLUMNS, run_team_scenario, run_team_worlds, team_jobs

_JOB: dict[str, Any] = {}


def _run(job: tuple[Scenario, int]) -> tuple[Scenario, int, list[dict[str, Any]]]:
    scenario, robots = job
    rows = run_team_scenario(scenario, robots, _JOB["base"], _JOB["domain_class"])
    if _JOB.get("worlds"):
        rows += run_team_worlds(scenario, robots, _JOB["base"], _JOB["domain_class"], _JOB["worlds"])
    return scenario, robots, rows


def run_team_experiment(
    domain_class: Callable[..., Any],
    base: Mapping[str, float],
    robots: Sequence[int],
    scenarios: int,
    *,
    workers: int = 1,
    log=None,
    worlds: Mapping[str, tuple[Mapping[str, float], int]] | None = None,
) -> list[dict[str, Any]]:
    """Every (scenario, N) job, in ``workers`` forked processes; one progress line per job; rows in job order.

    ``worlds`` (name -> (world parameters, draws)) also runs :data:`~.teams.TEAM_WORLD_METHODS` in those
    worlds (:func:`~.teams.run_team_worlds`): their rows carry ``world`` and ``draw``."""
    log = sys.stderr if log is None else log  # resolved per call: the stderr of the moment, not of import
    from egta_core.building.executors import local_pool, start_method

    jobs = team_jobs(robots, scenarios)
    _JOB.clear()
    _JOB.update(base=dict(base), domain_class=domain_class, worlds=dict(worlds or {}))
    start = time.perf_counter()
    done: dict[tuple[int, int], list[dict[str, Any]]] = {}

    def report(scenario: Scenario, n: int, rows: list[dict[str, Any]]) -> None:
        done[(scenario.index, n)] = rows
        egta = next(r for r in rows if r["method"] == "egta best-response" and "world" not in r)
        print(
            f"team of {n}, scenario {scenario.name} ({len(done)} of {len(jobs)}): egta best-response "
            f"{'arrived' if egta['success'] else 'did not arrive'}, team cost {egta['team_cost']:.1f} "
            f"({time.perf_counter() - start:.1f} s)",
            file=log,
            flush=True,
        )

    try:
        if workers > 1 and len(jobs) > 1 and start_method() == "fork":
            import concurrent.futures

            pool = local_pool(min(workers, len(jobs)))
            try:
                futures = [pool.submit(_run, job) for job in jobs]
                for future in concurrent.futures.as_completed(futures):
                    report(*future.result())
            finally:
                pool.shutdown(wait=True, cancel_futures=True)
        else:
            for job in jobs:
                report(*_run(job))
    finally:
        _JOB.clear()
    ordered = sorted(done.items(), key=lambda item: (item[0][1], item[0][0]))
    return [row for _, rows in ordered for row in rows]


def summarize_teams(rows: Sequence[Mapping[str, Any]]) -> list[dict[str, Any]]:
    """Per (N, method): mean team cost with a 95 % t interval, success and clean rates (Wilson), replan time."""
    groups: dict[tuple[int, str], list[Mapping[str, Any]]] = {}
    for row in rows:
        groups.setdefault((int(row["robots"]), str(row["method"])), []).append(row)
    out = []
    for (n, method), group in sorted(groups.items(), key=lambda item: (item[0][0], METHODS.index(item[0][1]))):
        mean, low, high = mean_interval([float(r["team_cost"]) for r in group])
        own, own_low, own_high = mean_interval([float(r["team_objective"]) for r in group])
        success, s_low, s_high = proportion_interval(sum(int(r["success"]) for r in group), len(group))
        clean, c_low, c_high = proportion_interval(sum(int(r["clean"]) for r in group), len(group))
        replan = [float(r["median_replan_ms"]) for r in group if math.isfinite(float(r["median_replan_ms"]))]
        profiles = [float(r["profiles_per_replan"]) for r in group if math.isfinite(float(r["profiles_per_replan"]))]
        compared = sum(int(r["compared_switches"]) for r in group)
        agree = (
            sum(float(r["agree_profile"]) * int(r["compared_switches"]) for r in group) / compared
            if compared
            else math.nan
        )
        agree_first = (
            sum(float(r["agree_first_roles"]) * int(r["compared_switches"]) for r in group) / compared
            if compared
            else math.nan
        )
        misses = [r["miscoordinated"] for r in group if isinstance(r["miscoordinated"], int)]
        out.append(
            {
                "robots": n,
                "method": method,
                "scenarios": len(group),
                "team_cost": mean,
                "team_cost_low": max(low, 0.0) if math.isfinite(low) else low,
                "team_cost_high": high,
                "team_objective": own,
                "team_objective_low": max(own_low, 0.0) if math.isfinite(own_low) else own_low,
                "team_objective_high": own_high,
                "success_rate": success,
                "success_low": s_low,
                "success_high": s_high,
                "clean_rate": clean,
                "clean_low": c_low,
                "clean_high": c_high,
                "collisions": float(np.mean([r["collisions"] for r in group])),
                "median_replan_ms": float(np.median(replan)) if replan else math.nan,
                "profiles_per_replan": float(np.median(profiles)) if profiles else math.nan,
                "miscoordinated": int(sum(misses)) if misses else None,
                "agree_profile": agree,
                "agree_first_roles": agree_first,
                "compared_switches": compared,
            }
        )
    return out


#: The baseline every team method is paired with, per team size.
TEAM_REFERENCE = "static leaders"


def paired_teams(rows: Sequence[Mapping[str, Any]], reference: str = TEAM_REFERENCE) -> list[dict[str, Any]]:
    """Per (N, method): ``method - reference`` on the same scenarios for J and the team cost
    (:func:`~egta_core.planning.statistics.paired_comparison`; one run a scenario: a paired t)."""
    values: dict[tuple[int, str], dict[str, dict[str, list[float]]]] = {}
    for row in rows:
        cell = values.setdefault((int(row["robots"]), str(row["method"])), {})
        for measure in ("team_objective", "team_cost"):
            cell.setdefault(measure, {}).setdefault(str(row["scenario"]), []).append(float(row[measure]))
    out = []
    for (n, method), measures in sorted(values.items(), key=lambda item: (item[0][0], METHODS.index(item[0][1]))):
        base = values.get((n, reference))
        if method == reference or base is None:
            continue
        entry: dict[str, Any] = {"robots": n, "method": method, "reference": reference}
        for measure, by_scenario in measures.items():
            c = paired_comparison(by_scenario, base[measure])
            entry |= {
                f"{measure}_difference": c.mean,
                f"{measure}_low": c.low,
                f"{measure}_high": c.high,
                f"{measure}_wins": c.wins,
                f"{measure}_ties": c.ties,
                f"{measure}_losses": c.losses,
                f"{measure}_p": c.p_value,
                "scenarios": c.scenarios,
            }
        out.append(entry)
    return out


def paired_markdown(paired: Sequence[Mapping[str, Any]], *, title: str = "Paired against", intro: str = "") -> str:
    """The paired table of ``teams.md`` (and of each world that is not the model, with its ``title`` and ``intro``)."""
    if not paired:
        return ""
    lines = [
        "",
        f"## {title} {paired[0]['reference']}",
        "",
        intro
        or f"Each method minus {paired[0]['reference']} at the same N on the same scenarios: the mean difference "
        "with its 95 % paired-t interval, wins / ties / losses over scenarios and the Wilcoxon signed-rank p "
        "(below 0 is better).",
        "",
        "| robots | method | J | team cost |",
        "|---:|---|---:|---:|",
    ]
    for r in paired:
        cells = []
        for measure in ("team_objective", "team_cost"):
            low, high, p = r[f"{measure}_low"], r[f"{measure}_high"], r[f"{measure}_p"]
            interval = f" [{low:.1f}, {high:.1f}]" if math.isfinite(low) else ""
            p_text = "–" if not math.isfinite(p) else (f"{p:.3f}" if p >= 0.001 else "<0.001")
            cells.append(
                f"{r[f'{measure}_difference']:+.1f}{interval}, {r[f'{measure}_wins']}/{r[f'{measure}_ties']}/"
                f"{r[f'{measure}_losses']}, p {p_text}"
            )
        lines.append(f"| {r['robots']} | {r['method']} | " + " | ".join(cells) + " |")
    found = team_findings(paired, TEAM_FINDING_METHODS)
    if found:
        lines += ["", "In words (written from the table):", ""] + [f"- {f}" for f in found]
    return "\n".join(lines) + "\n"


#: The central references of J: the optimum over the whole table (N <= 4), a central search beyond.
CENTRAL_REFERENCES = ("central optimum (J)", "central search (J)")


def central_markdown(rows: Sequence[Mapping[str, Any]]) -> str:
    """``teams.md``'s tables of the decentralized planners and static leaders against each central
    reference of J, at the team sizes where it ran (a positive difference: what the method leaves)."""
    shown = {TEAM_REFERENCE, *TEAM_FINDING_METHODS} - set(CENTRAL_REFERENCES)
    text = ""
    for reference in CENTRAL_REFERENCES:
        paired = [r for r in paired_teams(rows, reference) if r["method"] in shown]
        if paired:
            text += paired_markdown(
                paired,
                intro=f"Each method minus {reference} at the same N on the same scenarios (where {reference} ran): "
                "what a decentralized planner leaves to a central one that sees everything; differences, "
                "intervals and counts as above.",
            )
    return text


#: The team methods whose paired comparisons ``teams.md`` states in words.
TEAM_FINDING_METHODS = (
    "egta best-response",
    "egta best-response, team utility",
    "egta best-response, marginal utility",
    "egta explore, team utility, rollout, four roles",
    "central optimum (J)",
)
#: The decentralized designs whose share of the gap to the central optimum ``teams.md`` reports.
ALIGNED_TEAM_METHODS = (
    "egta best-response, team utility",
    "egta best-response, marginal utility",
    "egta explore, team utility, rollout, four roles",
)


def gap_lines(summary: Sequence[Mapping[str, Any]], reference: str = TEAM_REFERENCE) -> list[str]:
    """Per N where the central optimum ran: how much of the gap in mean J between ``reference`` and the
    central optimum each aligned decentralized design closes (:func:`~.findings.gap_closed`; above 100 %: it
    beats the two-role optimum, as roles the optimum does not have can)."""
    means = {(int(s["robots"]), s["method"]): float(s["team_objective"]) for s in summary}
    out = []
    for n in sorted({int(s["robots"]) for s in summary}):
        optimum, base = means.get((n, "central optimum (J)")), means.get((n, reference))
        if optimum is None or base is None:
            continue
        for method in ALIGNED_TEAM_METHODS:
            aligned = means.get((n, method))
            if aligned is None:
                continue
            share = gap_closed(aligned, base, optimum)
            if share is None:
                out.append(
                    f"N = {n}: the central optimum's mean J ({optimum:.1f}) is no lower than {reference}' "
                    f"({base:.1f}): there is no gap to close."
                )
                break
            if share > 1.0:
                why = (
                    "the optimum is over the leader and follower roles only, which this design is not limited to"
                    if "four roles" in method
                    else "the optimum is each replan's least J over its look-ahead, not the whole episode's"
                )
                out.append(
                    f"N = {n}: {method} ends below the central optimum: mean J {aligned:.1f} against its "
                    f"{optimum:.1f} ({reference}: {base:.1f}) — {why}."
                )
                continue
            out.append(
                f"N = {n}: {method} closes {share:.0%} of the gap in mean J between {reference} "
                f"({base:.1f}) and the central optimum ({optimum:.1f}), at {aligned:.1f}."
            )
    return out


def _csv(rows: Sequence[Mapping[str, Any]], columns: Sequence[str] = TEAM_COLUMNS) -> str:
    import csv
    import io

    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(columns)
    for row in rows:
        writer.writerow(["" if isinstance(row[c], float) and math.isnan(row[c]) else row[c] for c in columns])
    return buffer.getvalue()


def _cell(value: float, digits: int = 1) -> str:
    return "-" if value is None or (isinstance(value, float) and math.isnan(value)) else f"{value:.{digits}f}"


def markdown(summary: Sequence[Mapping[str, Any]]) -> str:
    """The table of ``teams.md``."""
    lines = [
        "| robots | method | team cost [95 % CI] | J: robots' own costs, summed [95 % CI] | success | clean "
        "| collisions | replan ms (median) "
        "| profiles / replan | miscoordinated | agrees with full game |",
        "|---:|---|---|---|---:|---:|---:|---:|---:|---:|---|",
    ]
    for s in summary:
        agree = (
            f"{100 * s['agree_profile']:.0f} % profiles, {100 * s['agree_first_roles']:.0f} % roles "
            f"({s['compared_switches']} switches)"
            if s["compared_switches"]
            else ""
        )
        lines.append(
            f"| {s['robots']} | {s['method']} | {s['team_cost']:.1f} [{s['team_cost_low']:.1f}, "
            f"{s['team_cost_high']:.1f}] | {s['team_objective']:.1f} [{s['team_objective_low']:.1f}, "
            f"{s['team_objective_high']:.1f}] | {100 * s['success_rate']:.0f} % | {100 * s['clean_rate']:.0f} % "
            f"| {s['collisions']:.2f} | {_cell(s['median_replan_ms'], 2)} | {_cell(s['profiles_per_replan'], 0)} "
            f"| {'' if s['miscoordinated'] is None else s['miscoordinated']} | {agree} |"
        )
    return "\n".join(lines) + "\n"


def plot(summary: Sequence[Mapping[str, Any]], out: Path) -> list[str]:
    """``team_cost.png`` (J and the team cost against N, 95 % intervals) and ``replan_time.png`` (log axes);
    the names written."""
    import io

    import matplotlib
    import matplotlib.ticker

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    palette = (
        "#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b",
        "#e377c2", "#7f7f7f", "#bcbd22", "#17becf", "#aec7e8", "#ffbb78",
    )  # fmt: skip
    colours = {method: palette[k % len(palette)] for k, method in enumerate(METHODS)}
    # the baselines dashed with open markers, the planners solid: no two methods look alike
    baseline = ("assignment", "random", "static")
    styles: dict[str, dict[str, Any]] = {
        method: {"ls": "--", "mfc": "white"} if method.startswith(baseline) else {"ls": "-"} for method in METHODS
    }
    written = []
    fig, axes = plt.subplots(1, 2, figsize=(11.0, 4.6), dpi=120, constrained_layout=True)
    for ax, key, label in (
        (axes[0], "team_objective", "J: robots' own costs summed"),
        (axes[1], "team_cost", "team cost (the paper's)"),
    ):
        for k, method in enumerate(METHODS):
            rows = [s for s in summary if s["method"] == method]
            if not rows:
                continue
            x = np.array([s["robots"] for s in rows], dtype=float) + (k - len(METHODS) / 2) * 0.05
            y = np.array([s[key] for s in rows])
            error = np.array([[s[key] - s[f"{key}_low"] for s in rows], [s[f"{key}_high"] - s[key] for s in rows]])
            ax.errorbar(
                x, y, yerr=error, marker="o", ms=3, capsize=2, color=colours[method], label=method, **styles[method]
            )
        ax.set_xlabel("robots N")
        ax.set_yscale("log")  # a team that fails to arrive costs ten times one that does
        ax.set_ylabel("mean over scenarios, 95 % CI (log)")
        ax.set_title(label, fontsize=9)
        ax.set_xticks(sorted({s["robots"] for s in summary}))
        ax.grid(alpha=0.3)
    axes[1].legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1.0), frameon=False)
    fig.suptitle("By team size (scored: a run that does not arrive pays the failure penalty)", fontsize=10)
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png")
    plt.close(fig)
    write_bytes_atomic(out / "team_cost.png", buffer.getvalue())
    written.append("team_cost.png")
    fig, ax = plt.subplots(figsize=(7.2, 4.4), dpi=120, constrained_layout=True)
    for method in METHODS:
        rows = [s for s in summary if s["method"] == method and math.isfinite(s["median_replan_ms"])]
        if rows:
            ax.plot(
                [s["robots"] for s in rows],
                [s["median_replan_ms"] for s in rows],
                marker="o",
                color=colours[method],
                label=method,
                **styles[method],
            )
    ax.axhline(50, color="black", lw=0.8, ls="--", label="50 ms (goal at N = 10)")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ticks = sorted({s["robots"] for s in summary})
    ax.set_xticks(ticks, [str(t) for t in ticks])
    ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    ax.set_xlabel("robots N (log)")
    ax.set_ylabel("median replan time of the slowest robot, ms (log)")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    ax.set_title(
        "Replan time by team size (from the experiment's runs; benchmarks/teams.py times it alone)", fontsize=9
    )
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png")
    plt.close(fig)
    write_bytes_atomic(out / "replan_time.png", buffer.getvalue())
    written.append("replan_time.png")
    return written


def write_team_experiment(rows: Sequence[Mapping[str, Any]], out: Path) -> list[str]:
    """Write ``teams.csv``, ``teams.md`` and the figures to ``out``; the names written."""
    from egta_core.planning.episode_files import matplotlib_available

    from .suite import WORLD_TITLES

    out.mkdir(parents=True, exist_ok=True)
    worlds: dict[str, list[Mapping[str, Any]]] = {}
    for row in rows:
        if "world" in row:
            worlds.setdefault(str(row["world"]), []).append(row)
    rows = [row for row in rows if "world" not in row]
    summary = summarize_teams(rows)
    write_text_atomic(out / "teams.csv", _csv(rows))
    sections = ""
    for world, world_rows in worlds.items():
        draws = len({r["draw"] for r in world_rows})
        how = (
            f"{draws} world draws a scenario, the same for every method; the interval resamples whole scenarios"
            if draws > 1
            else "one run a scenario"
        )
        sections += paired_markdown(
            paired_teams(world_rows),
            title=f"{WORLD_TITLES.get(world, world)}: paired against",
            intro=f"The robots plan with the model of the tables above; the world differs ({how}). Differences, "
            "intervals and counts as in the paired table above.",
        )
    write_text_atomic(
        out / "teams.md",
        "# Teams: EGTA planners against the baselines\n\n"
        "Closed loop (k = 3, a switch every 5 steps), the evaluation suite's scenarios with `robots = N`; "
        "`assignment (oracle)` is a central solver that sees every robot's cost (no robot has that alone).\n\n"
        + markdown(summary)
        + paired_markdown(paired_teams(rows))
        + "".join(f"- {line}\n" for line in gap_lines(summary))
        + central_markdown(rows)
        + sections,
    )
    written = ["teams.csv", "teams.md"]
    if worlds:
        columns = ("world", "draw", *TEAM_COLUMNS)
        world_rows = [r for rs in worlds.values() for r in rs]
        write_text_atomic(out / "teams_worlds.csv", _csv(world_rows, columns))
        written.append("teams_worlds.csv")
    if matplotlib_available():
        written += plot(summary, out)
    return written
