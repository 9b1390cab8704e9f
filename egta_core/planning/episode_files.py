"""The files of one episode, for any domain: ``trajectory.csv``, ``summary.json`` and a figure.

A domain may write its own (:class:`~egta_core.contracts.EpisodeWriter`); every other
domain gets these from the core:

- ``trajectory.csv`` — one row per step: ``step``, the state before it (``state_0`` …),
  each player's role (``role:<player>``) and stage cost (``cost:<player>``); a last row
  holds the final state;
- ``summary.json`` — ``player_costs``, ``team_cost`` (their sum), ``steps``, ``roles`` (each
  switch: its step and every player's role) and ``plan_seconds``;
- ``timeline.png`` (with matplotlib) — each player's cumulative cost and role per step.

:func:`validate_summary` checks what any writer returns, so a domain's malformed summary
is a one-line error naming the domain.
"""

from __future__ import annotations

import csv
import io
import json
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from egta_core.atomic import write_bytes_atomic, write_text_atomic
from egta_core.contracts import Domain, EpisodeWriter, implements
from egta_core.errors import EgtaError
from egta_core.planning.episode import Episode

#: The one line shown where a figure was not drawn because matplotlib is missing.
NO_MATPLOTLIB = "matplotlib is not installed, so no figures were drawn; pip install 'egtakit[plots]'"


def matplotlib_available() -> bool:
    """Whether matplotlib can be imported (without importing it)."""
    import importlib.util

    try:
        return importlib.util.find_spec("matplotlib") is not None
    except (ImportError, ValueError):
        return False


def generic_summary(domain: Domain, episode: Episode) -> dict[str, Any]:
    """The core's ``summary.json`` for any domain."""
    costs = [float(c) for c in episode.player_costs]
    return {
        "player_costs": costs,
        "team_cost": float(sum(costs)),
        "steps": int(episode.steps),
        "roles": episode.switches,
        "plan_seconds": [float(s) for s in episode.plan_seconds],
    }


def trajectory_table(domain: Domain, episode: Episode) -> str:
    """``trajectory.csv`` text: state, roles and stage costs per step, then the final state."""
    players = list(domain.players)
    width = episode.states.shape[1]
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(
        ["step"]
        + [f"state_{j}" for j in range(width)]
        + [f"role:{p}" for p in players]
        + [f"cost:{p}" for p in players]
    )
    for t in range(episode.steps):
        writer.writerow(
            [t]
            + [repr(float(v)) for v in episode.states[t]]
            + [episode.role_names[i][int(r)] for i, r in enumerate(episode.roles[t])]
            + [repr(float(c)) for c in episode.costs[t]]
        )
    writer.writerow([episode.steps] + [repr(float(v)) for v in episode.states[-1]] + [""] * (2 * len(players)))
    return buffer.getvalue()


def plot_timeline(domain: Domain, episode: Episode, path: Path, title: str = "") -> None:
    """Each player's cumulative cost (top) and role at each step (bottom), as a PNG."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.ticker import MaxNLocator

    players = list(domain.players)
    steps = np.arange(episode.steps)
    figure, (top, bottom) = plt.subplots(
        2, 1, figsize=(8, 2.4 + 0.5 * len(players)), dpi=110, sharex=True, gridspec_kw={"height_ratios": [2, 1]}
    )
    # cumulative cost after each step: 0 at step 0, the sum of stage costs 0..t-1 at step t
    cumulative = np.vstack([np.zeros((1, len(players))), np.cumsum(episode.costs, axis=0)])
    for i, player in enumerate(players):
        top.plot(np.arange(episode.steps + 1), cumulative[:, i], label=player)
    top.set_ylabel("cumulative cost")
    top.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0), title="player", title_fontsize=8)
    top.set_title(title or f"{domain.name}: one episode", fontsize=10)
    all_roles = sorted({r for roles in episode.role_names for r in roles})
    colours = plt.get_cmap("tab10")
    for i in range(len(players)):
        for t in steps:
            role = episode.role_names[i][int(episode.roles[t, i])]
            bottom.barh(i, 1, left=t, color=colours(all_roles.index(role) % 10), edgecolor="none")
    bottom.set_yticks(range(len(players)), players)
    bottom.set_xlabel("step (role held from each step to the next; thin lines: role switches)")
    bottom.xaxis.set_major_locator(MaxNLocator(integer=True))
    for switch in episode.switches:
        bottom.axvline(switch["step"], color="black", linewidth=0.6, alpha=0.5)
    handles = [plt.Rectangle((0, 0), 1, 1, color=colours(k % 10)) for k in range(len(all_roles))]
    bottom.legend(
        handles, all_roles, fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0), title="role", title_fontsize=8
    )
    bottom.set_xlim(0, max(episode.steps, 1))
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", bbox_inches="tight")
    plt.close(figure)
    write_bytes_atomic(path, buffer.getvalue())


def write_generic_episode(domain: Domain, episode: Episode, out: Path, *, title: str = "") -> dict[str, Any]:
    """Write the core's episode files into ``out``; return the summary (with ``notes``)."""
    out.mkdir(parents=True, exist_ok=True)
    summary = generic_summary(domain, episode)
    write_text_atomic(out / "trajectory.csv", trajectory_table(domain, episode))
    write_text_atomic(out / "summary.json", json.dumps(summary, indent=1) + "\n")
    notes = []
    if matplotlib_available():
        plot_timeline(domain, episode, out / "timeline.png", title)
    else:
        notes.append(NO_MATPLOTLIB)
    return {**summary, "notes": notes}


def validate_summary(summary: object, domain_name: str, num_players: int) -> dict[str, Any]:
    """Check an episode summary; a malformed one is a one-line :class:`EgtaError` naming the domain."""
    where = f"domain {domain_name!r}: its write_episode returned"
    if not isinstance(summary, Mapping):
        raise EgtaError(f"{where} {type(summary).__name__}, not a dictionary (see egta_core.contracts.EpisodeWriter)")
    costs = summary.get("player_costs")
    if not isinstance(costs, Sequence) or isinstance(costs, str) or len(costs) != num_players:
        raise EgtaError(f"{where} no 'player_costs' list of {num_players} numbers (got {costs!r:.80})")
    if not all(isinstance(c, int | float) and not isinstance(c, bool) and math.isfinite(c) for c in costs):
        raise EgtaError(f"{where} 'player_costs' that are not all finite numbers: {list(costs)!r:.80}")
    for key in ("roles", "plan_seconds"):
        if not isinstance(summary.get(key), list):
            raise EgtaError(f"{where} no {key!r} list")
    notes = summary.get("notes", [])
    if not isinstance(notes, list) or not all(isinstance(n, str) for n in notes):
        raise EgtaError(f"{where} 'notes' that are not a list of strings")
    return dict(summary)


def write_episode(domain: Domain, episode: Episode, out: Path, *, title: str = "", gif: bool = True) -> dict[str, Any]:
    """The domain's own writer if it has one, else the core's; the summary is validated either way."""
    out.mkdir(parents=True, exist_ok=True)
    if implements(domain, EpisodeWriter):
        summary = domain.write_episode(episode, out, title=title, gif=gif)
    else:
        summary = write_generic_episode(domain, episode, out, title=title)
    return validate_summary(summary, domain.name, len(domain.roles))
