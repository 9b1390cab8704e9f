"""The report of an ``egta reproduce`` folder (the default run or ``--robots``), and of an exploration run."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path
from typing import Any

from egta_core.reporting.markdown import to_html
from egta_core.reporting.page import Page, escape, figure, image, table
from egta_core.reporting.svg import line_chart

#: The Markdown pages of a run, in the order the report shows them, with their section headings.
PAGES = (
    ("claims.md", "Claims"),
    ("costs.md", "Cost table"),
    ("suite.md", "Scenario suite"),
    ("teams.md", "Teams"),
)
#: Episode folders shown with their pictures at most (the rest listed in a table).
EPISODE_PICTURES = 60


def is_study(folder: Path) -> bool:
    """Whether ``folder`` is an ``egta reproduce`` run (its manifest, or one of its pages)."""
    return (folder / "egta-run.json").is_file() or any((folder / name).is_file() for name, _ in PAGES)


def is_exploration(folder: Path) -> bool:
    """Whether ``folder`` is an ``egta explore`` run."""
    return (folder / "result.json").is_file() and (folder / "history.csv").is_file()


def study_report(folder: Path) -> Page:
    """The page for an ``egta reproduce`` folder."""
    manifest = _json(folder / "egta-run.json")
    kind = "team run" if (folder / "teams.md").is_file() else "case study"
    page = Page(f"egta reproduce — {kind}", f"The run in {folder.name}/: its tables, claims, figures and episodes.")
    page.add("Run", _settings(manifest, folder))
    for name, heading in PAGES:
        path = folder / name
        if path.is_file():
            page.add(heading, to_html(path.read_text(encoding="utf-8"), folder))
    figures = sorted(p for p in folder.glob("*.png"))
    if figures:
        page.add("Figures", "".join(image(p, p.stem.replace("_", " "), p.name) for p in figures))
    page.add("Episodes", _episodes(folder))
    return page


def _json(path: Path) -> dict[str, Any]:
    if not path.is_file():
        return {}
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except json.JSONDecodeError as error:
        from egta_core.errors import EgtaError

        raise EgtaError(f"{path}: not valid JSON ({error})") from error


def _settings(manifest: dict[str, Any], folder: Path) -> str:
    if not manifest:
        return '<p class="note">No egta-run.json in the folder: the run\'s command and timing are not known.</p>'
    rows: list[list[object]] = [["command", " ".join(manifest.get("command", []))]]
    for key, value in (manifest.get("settings") or {}).items():
        rows.append([key, value if not isinstance(value, list) else ", ".join(str(v) for v in value)])
    if "seconds" in manifest:
        rows.append(["wall time", f"{manifest['seconds']:.1f} s"])
    if "finished" in manifest:
        rows.append(["finished", manifest["finished"]])
    for key, value in (manifest.get("machine") or {}).items():
        rows.append([key, value])
    rows.append(["files written", len(manifest.get("files", []))])
    return table(["setting", "value"], rows, sortable=False)


def _episodes(folder: Path) -> str:
    episodes = sorted(p.parent for p in folder.glob("*/summary.json"))
    if not episodes:
        return '<p class="note">No episode folders (each holds summary.json).</p>'
    rows: list[list[object]] = []
    pictures: list[str] = []
    for episode in episodes:
        summary = _json(episode / "summary.json")
        costs = summary.get("player_costs") or []
        rows.append(
            [
                episode.name,
                ", ".join(f"{c:.4g}" for c in costs),
                _number(summary.get("team_cost")),
                "yes" if summary.get("success") else "no",
                summary.get("collisions", "—"),
                _number(summary.get("min_human_distance")),
            ]
        )
        picture = episode / "trajectory.png"
        if picture.is_file() and len(pictures) < EPISODE_PICTURES:
            pictures.append(
                f"<details><summary>{escape(episode.name)}</summary>"
                + image(picture, f"trajectory of {episode.name}", f"{episode.name}: the payload's path and the humans'")
                + "</details>"
            )
    body = table(["episode", "robots' costs", "team cost", "success", "collisions", "min human distance (m)"], rows)
    if pictures:
        body += "<h3>Trajectories</h3><p>Open an episode to see its picture.</p>" + "".join(pictures)
        if len(pictures) < len(episodes):
            body += f'<p class="note">Pictures of the first {len(pictures)} episodes with one.</p>'
    return body


def _number(value: Any) -> str:
    return "—" if value is None else f"{float(value):.4g}"


def exploration_report(folder: Path) -> Page:
    """The page for an ``egta explore`` run: its stop, gain against iterations and cells, populations."""
    result = _json(folder / "result.json")
    with (folder / "history.csv").open(newline="", encoding="utf-8") as handle:
        history = list(csv.DictReader(handle))
    certified = result.get("certified")
    stop = result.get("stop", "?")
    lead = f"Stopped: {stop}" + (
        " — a certificate: the answer is an ε-equilibrium of the whole game." if certified else " — no certificate."
    )
    page = Page(f"egta explore — {folder.name}", lead)
    regret = result.get("regret")
    facts = [
        ["stop", stop],
        ["certified", "yes" if certified else "no"],
        ["oracle", result.get("oracle", "exhaustive") + ("" if result.get("oracle_exhaustive", True) else " (local)")],
        ["ε", result.get("epsilon")],
        ["iterations", result.get("iterations")],
        [
            "cells read",
            f"{result.get('cells', 0):,} of {result.get('total_cells', 0):,} ({result.get('cells_fraction', 0):.1%})",
        ],
        ["largest gain at the end", result.get("largest_gain")],
        ["regret in the whole game", "not computed" if regret is None else regret],
    ]
    if result.get("noise_bound"):
        facts.append(["sampling error bound", result["noise_bound"]])
    if "simulated" in result:
        facts.append(["profiles simulated (not from the cache)", result["simulated"]])
    page.add("Result", table(["", "value"], facts, sortable=False))
    iterations = [float(r["iteration"]) for r in history]
    cells = [float(r["cells"]) for r in history]
    gains = [float(r["largest_gain"]) for r in history]
    floor = [max(g, 1e-16) for g in gains]
    page.add(
        "Gain",
        figure(
            line_chart(
                [("largest gain", iterations, floor)],
                x_label="iteration",
                y_label="largest gain (cost units)",
                log_y=True,
            ),
            "The largest best-response gain of any player at each iteration (log scale; a gain of 0 drawn at 1e-16). "
            "The double oracle is not monotone: the gain can rise between iterations.",
        )
        + figure(
            line_chart(
                [("largest gain", cells, floor)],
                x_label="cells read (simulations)",
                y_label="largest gain (cost units)",
                log_y=True,
            ),
            "The same gains against the cells read so far — what exploring cost.",
        ),
    )
    sizes = [[int(v) for v in r["population"].split("/")] for r in history]
    players = list((result.get("population") or {}).keys()) or [
        f"P{i + 1}" for i in range(len(sizes[0]) if sizes else 0)
    ]
    series = [(p, iterations, [float(s[i]) for s in sizes]) for i, p in enumerate(players)] if sizes else []
    page.add(
        "Populations",
        figure(
            line_chart(series, x_label="iteration", y_label="population size (strategies)"),
            "Each player's population when the iteration began.",
        )
        + table(
            ["player", "population"],
            [[p, ", ".join(map(str, s))] for p, s in (result.get("population") or {}).items()],
            sortable=False,
        ),
    )
    rows = [[p, s, f"{q:.6g}"] for p, mix in (result.get("equilibrium") or {}).items() for s, q in mix.items()]
    body = table(["player", "strategy", "probability"], rows)
    evaluation = result.get("evaluation")
    if evaluation:
        regret = evaluation.get("regret")
        body += (
            f"<p>The evaluation solver {escape(evaluation['solver'])}'s answer on the final restricted game has regret "
            + escape("not computed" if regret is None else f"{regret:.3g}")
            + " in the whole game.</p>"
        )
    page.add("Equilibrium", body)
    return page


def numbers_ok(value: Any) -> bool:
    """Whether ``value`` is a finite number (helper for callers formatting optional fields)."""
    return isinstance(value, int | float) and math.isfinite(value)
