"""``write_report``: what a path holds decides the report — a game file, a reproduce run, an exploration."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from egta_core.errors import EgtaError


def report_page(path: Path, *, host: Any = None, graph_limit: int | None = None) -> Any:
    """The :class:`~egta_core.reporting.page.Page` for ``path``."""
    from egta_core.reporting import game, study

    path = Path(path)
    if path.is_dir():
        if study.is_exploration(path):
            return study.exploration_report(path)
        if study.is_study(path):
            return study.study_report(path)
        raise EgtaError(
            f"{path}: neither an egta reproduce run (egta-run.json, claims.md, suite.md or teams.md) nor an egta "
            "explore run (result.json and history.csv)"
        )
    if not path.exists():
        raise EgtaError(f"{path}: no such file or folder")
    loaded = game.load(path)
    limit = game.GRAPH_LIMIT if graph_limit is None else graph_limit
    return game.game_report(loaded, path.name, host=host, graph_limit=limit)


def write_report(path: Path, out: Path, **options: Any) -> Path:
    """Write the report of ``path`` to ``out`` (one HTML file, atomically); return ``out``."""
    from egta_core.atomic import write_text_atomic

    page = report_page(path, **options)
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    write_text_atomic(out, page.html())
    return out
