"""The report of a game file: its size, cost heatmaps, the default solvers' answers, the response graph."""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from egta_core.reporting.page import Page, escape, figure, table
from egta_core.reporting.svg import graph, heatmap

#: The largest side a heatmap is drawn for (cells beyond: a sentence instead).
HEATMAP_SIDE = 100
#: The most pure profiles a response graph is drawn for (``egta report --graph-limit``).
GRAPH_LIMIT = 256
#: The most edges drawn; beyond, only each profile's best-response edges.
EDGE_LIMIT = 2500


def game_report(game: Any, name: str, *, host: Any = None, graph_limit: int = GRAPH_LIMIT, seed: int = 0) -> Page:
    """The page for ``game`` (any game egtakit reads), titled by its file ``name``."""
    from egta_core.games.protocol import is_role_symmetric

    symmetric = is_role_symmetric(game)
    page = Page(f"Game {name}", _lead(game, symmetric))
    page.add("The game", _summary(game, symmetric))
    page.add("Costs", _costs(game, symmetric))
    page.add("Equilibria", _equilibria(game, symmetric, host, seed))
    page.add("Response graph", _response_graph(game, symmetric, graph_limit))
    return page


def _lead(game: Any, symmetric: bool) -> str:
    if symmetric:
        roles = ", ".join(
            f"{r} ({n} players, {s} strategies)"
            for r, n, s in zip(game.roles, game.role_players, game.shape, strict=True)
        )
        return f"A role-symmetric game: {roles}. Costs: lower is better."
    shape = " × ".join(str(s) for s in game.shape)
    return f"A normal-form game of {game.num_players} players, {shape} strategies. Costs: lower is better."


def _summary(game: Any, symmetric: bool) -> str:
    rows: list[list[object]] = []
    if symmetric:
        for r, role in enumerate(game.roles):
            rows.append([role, game.role_players[r], game.shape[r], ", ".join(game.strategies[r])])
        headers = ["role", "players", "strategies", "labels"]
        missing = int(np.asarray(game.missing).sum())
    else:
        for i, player in enumerate(game.players):
            labels = ", ".join(game.strategies[i][:12]) + (" …" if game.shape[i] > 12 else "")
            rows.append([player, game.shape[i], labels])
        headers = ["player", "strategies", "labels"]
        missing = len(game.missing_profiles())
    facts = [
        f"{game.num_profiles:,} profiles" + (" (count profiles)" if symmetric else ""),
        f"{missing:,} missing" if missing else "none missing",
    ]
    if game.sampled:
        counts = game.samples.counts(game.num_profiles)
        known = counts[counts > 0]
        facts.append(
            f"sampled: {int(known.min())}–{int(known.max())} samples a profile (median {int(np.median(known))})"
        )
    finite = game.costs[np.isfinite(game.costs)]
    if finite.size:
        facts.append(f"costs from {finite.min():.4g} to {finite.max():.4g}")
    return f"<p>{escape('; '.join(facts))}.</p>" + table(headers, rows, sortable=False)


def _costs(game: Any, symmetric: bool) -> str:
    if symmetric:
        return _role_costs(game)
    n = game.num_players
    parts = []
    if n == 1:
        return (
            "<p>"
            + escape(
                "One player: "
                + ", ".join(f"{s} {c:.4g}" for s, c in zip(game.strategies[0], game.costs[:, 0], strict=True))
            )
            + "</p>"
        )
    for i in range(n):
        j = (i + 1) % n if n > 2 else 1 - i
        rows_player, cols_player = (i, j) if i < j else (j, i)
        if max(game.shape[rows_player], game.shape[cols_player]) > HEATMAP_SIDE:
            parts.append(
                f'<p class="note">{escape(game.players[i])}: {game.shape[rows_player]} × {game.shape[cols_player]} is '
                f"larger than the {HEATMAP_SIDE} × {HEATMAP_SIDE} a heatmap is drawn for.</p>"
            )
            continue
        values = game.costs[..., i]
        others = [k for k in range(n) if k not in (rows_player, cols_player)]
        if others:
            values = (
                np.nanmean(values, axis=tuple(others)) if np.isfinite(values).any() else values.mean(axis=tuple(others))
            )
        if rows_player > cols_player:
            values = values.T
        caption = (
            f"{game.players[i]}'s cost (lower is better) by {game.players[rows_player]}'s strategy (rows) and "
            f"{game.players[cols_player]}'s (columns)"
        )
        if others:
            caption += ", averaged over " + ", ".join(game.players[k] for k in others) + " playing each strategy alike"
        caption += "; a crossed white cell is a missing profile."
        parts.append(
            figure(
                heatmap(
                    values.tolist(),
                    list(game.strategies[rows_player]),
                    list(game.strategies[cols_player]),
                    row_label=game.players[rows_player],
                    column_label=game.players[cols_player],
                    value_label=f"cost of {game.players[i]}",
                ),
                caption,
            )
        )
    return "".join(parts)


def _role_costs(game: Any) -> str:
    from egta_core.cli.common import count_text

    counts, costs = np.asarray(game.counts), np.asarray(game.costs)
    shown = min(len(counts), 200)
    labels = [
        " | ".join(count_text(counts[p, game.role_slice(r)], game.strategies[r]) for r in range(game.num_roles))
        for p in range(shown)
    ]
    columns = [f"{game.roles[r]}: {s}" for r in range(game.num_roles) for s in game.strategies[r]]
    body = figure(
        heatmap(
            costs[:shown].tolist(),
            labels,
            columns,
            row_label="count profile",
            column_label="strategy",
            value_label="cost",
        ),
        "A player's cost on each strategy in each count profile (lower is better); a crossed white cell: nobody plays "
        "that strategy there, or the profile is missing.",
    )
    if shown < len(counts):
        body += f'<p class="note">The first {shown} of {len(counts):,} count profiles.</p>'
    return body


def _equilibria(game: Any, symmetric: bool, host: Any, seed: int) -> str:
    from egta_core.api import default_host, default_solvers, run_many
    from egta_core.cli.common import count_text, support_text

    if not game.is_complete:
        return '<p class="note">The game has missing profiles: solvers need every profile (egta game fills them).</p>'
    host = host or default_host()
    names = default_solvers(game, host)
    results = run_many(game, names, seed=seed, time_limit=20.0, host=host)
    sampled = game.sampled
    headers = (
        ["solver", "answer", "costs", "regret"]
        + (["regret 95% CI", "certified ≤"] if sampled else [])
        + ["seconds", "status"]
    )
    rows: list[Sequence[object]] = []
    for result in results:
        if not result.equilibria:
            rows.append(
                [str(result.solver), "—", "—", "—"]
                + (["—", "—"] if sampled else [])
                + [f"{result.seconds:.4f}", result.status]
            )
        for e in result.equilibria[:20]:
            if symmetric and e.counts is not None:
                answer = " | ".join(
                    count_text(e.counts[game.role_slice(r)], game.strategies[r]) for r in range(game.num_roles)
                )
            else:
                answer = "; ".join(support_text(s, game.strategies[i]) for i, s in enumerate(e.strategies))
            extra = []
            if sampled:
                interval = e.regret_interval
                extra = [
                    "—" if interval is None else f"[{interval[0]:.2e}, {interval[1]:.2e}]",
                    "—" if math.isnan(e.regret_bound) else f"{e.regret_bound:.2e}",
                ]
            rows.append(
                [
                    result.solver,
                    answer,
                    ", ".join(f"{c:.4g}" for c in e.costs),
                    f"{e.regret:.2e}",
                    *extra,
                    f"{result.seconds:.4f}",
                    result.status,
                ]
            )
    intro = (
        f"<p>The default solvers for this game ({escape(', '.join(names))}, as <code>egta solve</code> runs them), "
        "each answer with its regret (the most a player gains by deviating)"
        + (", its bootstrap interval over the samples and the certified bound" if sampled else "")
        + ".</p>"
    )
    return intro + table(headers, rows)


def _pure_graph(
    game: Any, symmetric: bool
) -> tuple[list[str], list[tuple[int, int, float]], list[tuple[float, float]]]:
    """Profiles, profitable deviations (from, to, gain) and a layout."""
    from egta_core.cli.common import count_text

    if symmetric:
        counts, costs = np.asarray(game.counts), np.asarray(game.costs)
        labels = [
            " | ".join(count_text(c[game.role_slice(r)], game.strategies[r]) for r in range(game.num_roles))
            for c in counts
        ]
        edges = []
        for p, row in enumerate(counts):
            for r in range(game.num_roles):
                block = game.role_slice(r)
                for s in range(block.start, block.stop):
                    if row[s] == 0:
                        continue
                    for t in range(block.start, block.stop):
                        if t == s:
                            continue
                        moved = row.copy()
                        moved[s] -= 1
                        moved[t] += 1
                        q = int(game.profile_indices(moved[None])[0])
                        gain = costs[p, s] - costs[q, t]
                        if gain > 1e-9 * game.cost_scale:
                            edges.append((p, q, float(gain)))
        n = len(labels)
        layout = [
            (0.5 + 0.5 * math.cos(2 * math.pi * k / n), 0.5 + 0.5 * math.sin(2 * math.pi * k / n)) for k in range(n)
        ]
        return labels, edges, layout
    profiles = list(np.ndindex(*game.shape))
    index = {profile: k for k, profile in enumerate(profiles)}
    labels = [" / ".join(game.strategies[i][s] for i, s in enumerate(profile)) for profile in profiles]
    edges = []
    for profile in profiles:
        here = game.costs[profile]
        for i in range(game.num_players):
            for s in range(game.shape[i]):
                if s == profile[i]:
                    continue
                other = profile[:i] + (s,) + profile[i + 1 :]
                gain = here[i] - game.costs[other][i]
                if gain > 1e-9 * game.cost_scale:
                    edges.append((index[profile], index[other], float(gain)))
    if game.num_players == 2:
        rows, cols = game.shape
        layout = [((b + 0.5) / cols, (a + 0.5) / rows) for a, b in profiles]
    else:
        n = len(profiles)
        layout = [
            (0.5 + 0.5 * math.cos(2 * math.pi * k / n), 0.5 + 0.5 * math.sin(2 * math.pi * k / n)) for k in range(n)
        ]
    return labels, edges, layout


def sink_components(count: int, edges: list[tuple[int, int]]) -> list[list[int]]:
    """The strongly connected components no edge leaves (pure equilibria are the one-node ones)."""
    from scipy.sparse import csr_matrix
    from scipy.sparse.csgraph import connected_components

    if count == 0:
        return []
    rows = [a for a, _ in edges]
    cols = [b for _, b in edges]
    adjacency = csr_matrix((np.ones(len(edges)), (rows, cols)), shape=(count, count))
    _, component = connected_components(adjacency, directed=True, connection="strong")
    leaving = {int(component[a]) for a, b in edges if component[a] != component[b]}
    groups: dict[int, list[int]] = {}
    for node, c in enumerate(component):
        groups.setdefault(int(c), []).append(node)
    return sorted((members for c, members in groups.items() if c not in leaving), key=lambda m: m[0])


def _response_graph(game: Any, symmetric: bool, limit: int) -> str:
    if not game.is_complete:
        return '<p class="note">The game has missing profiles: the response graph needs every profile.</p>'
    if game.num_profiles > limit:
        return (
            f'<p class="note">{game.num_profiles:,} pure profiles is more than the {limit} a response graph is drawn '
            "for here (egta report --graph-limit N raises it).</p>"
        )
    labels, weighted, layout = _pure_graph(game, symmetric)
    edges = [(a, b) for a, b, _ in weighted]
    sinks = sink_components(len(labels), edges)
    drawn = edges
    note = ""
    if len(edges) > EDGE_LIMIT:
        best: dict[tuple[int, int], tuple[float, int]] = {}
        for a, b, gain in weighted:
            key = (a, 0)
            if key not in best or gain > best[key][0]:
                best[key] = (gain, b)
        drawn = [(a, b) for (a, _), (_, b) in best.items()]
        note = (
            f" {len(edges):,} profitable deviations are too many to draw: each profile's most profitable one is drawn."
        )
    highlighted = {v for c in sinks for v in c}
    body = figure(
        graph(layout, labels, drawn, highlighted),
        "Each pure profile a node"
        + (
            " (rows: the first player's strategy, columns: the second's)"
            if not symmetric and game.num_players == 2
            else ""
        )
        + "; an arrow for each profitable unilateral deviation; orange nodes are in sink components, which no "
        "deviation leaves (a one-node sink is a pure equilibrium). Hover a node or an arrow for its profiles." + note,
    )
    rows = [
        [k + 1, len(c), "; ".join(labels[v] for v in c[:6]) + (" …" if len(c) > 6 else "")] for k, c in enumerate(sinks)
    ]
    return body + table(["sink", "profiles", "members"], rows, sortable=False)


def load(path: Path) -> Any:
    """The game in ``path`` (any format egtakit reads)."""
    from egta_core.formats import load_game

    return load_game(path)
