"""Figures of the suite: Table 1 with 95 % intervals, and which claims survive each ±20 % change."""

from __future__ import annotations

import io
import textwrap
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from egta_core.atomic import write_bytes_atomic

from .claims import CLAIMS

#: Bar colours of the three costs (no role colour is reused).
COST_COLOURS = {"player_1_cost": "#8c564b", "player_2_cost": "#e377c2", "team_cost": "#17becf"}


def _save(fig, path: Path) -> None:
    import matplotlib.pyplot as plt

    buffer = io.BytesIO()
    fig.savefig(buffer, format="png")
    plt.close(fig)
    write_bytes_atomic(path, buffer.getvalue())


def plot_table1(rows: Sequence[Mapping[str, Any]], path: Path, scenarios: int) -> None:
    """Each method's mean scored costs over the suite with 95 % intervals (log scale), and its clean rate."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (costs, rates) = plt.subplots(
        2, 1, figsize=(11, 7.2), dpi=110, sharex=True, gridspec_kw={"height_ratios": [3, 1.4]}, constrained_layout=True
    )
    x = np.arange(len(rows))
    width = 0.26
    for k, (key, colour) in enumerate(COST_COLOURS.items()):
        means = np.array([r[key] for r in rows])
        low = np.array([r[f"{key}_low"] for r in rows])
        high = np.array([r[f"{key}_high"] for r in rows])
        error = np.maximum(np.vstack([np.nan_to_num(means - low), np.nan_to_num(high - means)]), 0.0)
        costs.bar(x + (k - 1) * width, means, width, yerr=error, capsize=2, color=colour, label=key.replace("_", " "))
    costs.set_yscale("log")
    costs.set_ylabel("scored cost (log scale)")
    costs.set_title(
        f"Table 1 over the seeded suite: mean of {scenarios} scenarios, 95 % t-intervals; "
        "a run that never arrives pays the failure penalty",
        fontsize=10,
    )
    costs.grid(axis="y", alpha=0.3, which="both")
    costs.legend(fontsize=8, loc="upper left")
    for k, (key, colour, label) in enumerate(
        (("success_rate", "#2ca02c", "arrived"), ("clean_rate", "#7f7f7f", "arrived, no collision"))
    ):
        value = np.array([r[key] for r in rows])
        error = np.vstack(
            [value - np.array([r[f"{key}_low"] for r in rows]), np.array([r[f"{key}_high"] for r in rows]) - value]
        )
        rates.bar(x + (k - 0.5) * 0.38, value, 0.38, yerr=np.maximum(error, 0.0), capsize=2, color=colour, label=label)
    rates.axhline(0.95, color="black", lw=0.8, ls="--")
    rates.set_ylim(0, 1.05)
    rates.set_ylabel("fraction of runs")
    rates.legend(fontsize=8, loc="lower left", title="95 % Wilson intervals; dashed: 95 %", title_fontsize=7)
    rates.set_xticks(x, [r["method"].replace(", ", ",\n") for r in rows], rotation=35, ha="right", fontsize=8)
    _save(fig, path)


def plot_sensitivity(paper_claims: Sequence[Mapping[str, Any]], results: Sequence[Any], path: Path) -> None:
    """A grid: one row per ±20 % parameter change (the defaults first), one column per claim; holds / fails / n/a."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import ListedColormap
    from matplotlib.patches import Patch

    labels = ["defaults (the paper's scenario)"] + [r.scenario.label for r in results]
    claims = [paper_claims] + [r.claims for r in results]
    grid = np.array([[2 if c["holds"] else (1 if c["applies"] else 0) for c in row] for row in claims])
    fig, ax = plt.subplots(figsize=(9.5, 0.22 * len(labels) + 2.6), dpi=110, constrained_layout=True)
    colours = ["#d9d9d9", "#d62728", "#2ca02c"]
    ax.imshow(grid, cmap=ListedColormap(colours), vmin=0, vmax=2, aspect="auto")
    ax.set_yticks(range(len(labels)), labels, fontsize=7)
    ax.set_xticks(range(len(CLAIMS)), [f"{i + 1}" for i in range(len(CLAIMS))])
    ax.set_xlabel("claim (claims.md lists them in this order)")
    ax.axhline(0.5, color="black", lw=1)
    held = grid[1:] == 2
    ax.set_title(
        "Which of the paper's claims survive each one-parameter change of ±20 %\n"
        + "  ".join(f"{i + 1}: {int(held[:, i].sum())}/{len(results)}" for i in range(len(CLAIMS))),
        fontsize=9,
    )
    ax.legend(
        handles=[
            Patch(color=colours[2], label="holds"),
            Patch(color=colours[1], label="fails"),
            Patch(color=colours[0], label="n/a"),
        ],
        loc="upper left",
        bbox_to_anchor=(1.01, 1.0),
        fontsize=8,
        frameon=False,
    )
    ax.text(
        1.01,
        0.0,
        "\n".join(textwrap.fill(f"{i + 1}. {claim}", 34) for i, claim in enumerate(CLAIMS)),
        transform=ax.transAxes,
        fontsize=7,
        va="bottom",
    )
    _save(fig, path)
