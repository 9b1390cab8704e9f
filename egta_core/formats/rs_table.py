"""Long-format tables of role-symmetric games: one row per count profile.

Columns, for roles ``buyers`` (strategies ``bid``, ``pass``) and ``sellers`` (``ask``)::

    count:buyers:bid, count:buyers:pass, count:sellers:ask,
    cost:buyers:bid,  cost:buyers:pass,  cost:sellers:ask

- ``count:<role>:<strategy>`` — how many of the role's players play the strategy (a whole
  number; a role's counts sum to its player count, the same in every row);
- ``cost:<role>:<strategy>`` — the cost (lower is better) of a player playing it; empty where
  the count is 0.

A row whose cost cells are all empty is a *missing* profile (``egta reduce --needed`` writes the
profiles still to simulate so).

The column order gives the role and strategy order. A count profile without a row is
missing. A table with ``count:`` columns is role-symmetric; :func:`egta_core.formats.load_any`
tells the two layouts apart by them. Errors name the file, row and column.
"""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from egta_core.errors import EgtaError, GameFormatError
from egta_core.formats.files import parse_cost, read_utf8
from egta_core.formats.table import format_number
from egta_core.games.role_symmetric import RoleSymmetricGame

if TYPE_CHECKING:
    import pandas

COUNT_PREFIX = "count:"
#: The largest player count a table may hold (counts are int64; profiles are sized before use).
MAX_COUNT = 2**62
COST_PREFIX = "cost:"


def is_role_symmetric_header(header: Sequence[str]) -> bool:
    """Whether a table header is this layout's (it has ``count:`` columns)."""
    return any(str(h).startswith(COUNT_PREFIX) for h in header)


def rs_table_rows(game: RoleSymmetricGame) -> tuple[list[str], list[list[object]]]:
    """Header and rows (known profiles only) of ``game``'s table.

    Raises
    ------
    GameFormatError
        If a role name contains ``:``: the reader splits ``count:<role>:<strategy>`` at the
        first colon after the prefix, so such a role could not be read back as written.
    """
    for role in game.roles:
        if ":" in role:
            raise GameFormatError(
                f"role {role!r} contains ':', which a count-column table cannot hold (columns are "
                "count:<role>:<strategy>, split at the first colon); rename the role or write .json",
                source="count-column table",
            )
    names = [f"{role}:{label}" for role, labels in zip(game.roles, game.strategies, strict=True) for label in labels]
    header = [COUNT_PREFIX + n for n in names] + [COST_PREFIX + n for n in names]
    rows: list[list[object]] = []
    for k in np.flatnonzero(~game.missing):
        counts = game.counts[k]
        rows.append(
            [int(c) for c in counts] + [float(c) if n else math.nan for c, n in zip(game.costs[k], counts, strict=True)]
        )
    return header, rows


def _split(column: str, prefix: str, *, source: str) -> tuple[str, str]:
    body = column[len(prefix) :]
    if ":" not in body:
        raise GameFormatError(f"column {column!r} must be {prefix}<role>:<strategy>", source=source)
    role, label = body.split(":", 1)
    if not role or not label:
        raise GameFormatError(f"column {column!r} must be {prefix}<role>:<strategy>", source=source)
    return role, label


def rs_game_from_rows(
    header: Sequence[str], rows: Sequence[tuple[int | str, Sequence[object]]], *, source: str, title: str = ""
) -> RoleSymmetricGame:
    """Build a role-symmetric game from a header and ``(row id, values)`` pairs, validating each cell."""
    header = [str(h) for h in header]
    count_columns = [h for h in header if h.startswith(COUNT_PREFIX)]
    cost_columns = [h for h in header if h.startswith(COST_PREFIX)]
    unknown = [h for h in header if h not in count_columns and h not in cost_columns]
    if unknown:
        raise GameFormatError(
            f"unknown column {unknown[0]!r} (a role-symmetric table has only count:<role>:<strategy> and "
            "cost:<role>:<strategy> columns)",
            source=source,
        )
    if len(set(header)) != len(header):
        duplicate = next(h for h in header if header.count(h) > 1)
        raise GameFormatError(f"column {duplicate!r} appears twice", source=source)
    names = [_split(h, COUNT_PREFIX, source=source) for h in count_columns]
    cost_names = [_split(h, COST_PREFIX, source=source) for h in cost_columns]
    if sorted(names) != sorted(cost_names):
        missing = sorted(set(names) ^ set(cost_names))[0]
        raise GameFormatError(
            f"strategy {missing[1]!r} of role {missing[0]!r} needs both a count: and a cost: column", source=source
        )
    roles: list[str] = []
    labels: dict[str, list[str]] = {}
    for role, label in names:
        if role not in labels:
            roles.append(role)
            labels[role] = []
        labels[role].append(label)
    if not rows:
        raise GameFormatError("the table has no rows: the player counts cannot be read", source=source)
    order = [(r, s) for r in roles for s in labels[r]]
    count_at = [header.index(COUNT_PREFIX + f"{r}:{s}") for r, s in order]
    cost_at = [header.index(COST_PREFIX + f"{r}:{s}") for r, s in order]
    counts = np.zeros((len(rows), len(order)), dtype=np.int64)
    costs = np.full((len(rows), len(order)), np.nan)
    for k, (row_id, values) in enumerate(rows):
        if len(values) != len(header):
            raise GameFormatError(f"{len(values)} cells, the header has {len(header)}", source=source, row=row_id)
        for j, (position, cost_position) in enumerate(zip(count_at, cost_at, strict=True)):
            counts[k, j] = _whole(values[position], source=source, row=row_id, column=header[position])
            costs[k, j] = _number(values[cost_position], source=source, row=row_id, column=header[cost_position])
        if np.isnan(costs[k]).all():
            continue  # a missing profile
        for j, cost_position in enumerate(cost_at):
            if counts[k, j] > 0 and math.isnan(costs[k, j]):
                raise GameFormatError(
                    f"{counts[k, j]} players play {order[j][1]!r} but its cost is empty",
                    source=source,
                    row=row_id,
                    column=header[cost_position],
                )
    starts = np.cumsum([0] + [len(labels[r]) for r in roles])
    players = [int(counts[0, starts[r] : starts[r + 1]].sum()) for r in range(len(roles))]
    for k, (row_id, _) in enumerate(rows):
        for r, role in enumerate(roles):
            total = int(counts[k, starts[r] : starts[r + 1]].sum())
            if total != players[r]:
                raise GameFormatError(
                    f"role {role!r} has {total} players here but {players[r]} in the first row",
                    source=source,
                    row=row_id,
                )
    known = ~np.isnan(costs).all(axis=1)
    try:
        return RoleSymmetricGame(roles, players, [labels[r] for r in roles], counts[known], costs[known], title)
    except EgtaError as error:
        raise GameFormatError(str(error), source=source) from None


def _whole(value: object, *, source: str, row: int | str, column: str) -> int:
    text = str(value).strip() if value is not None else ""
    shown = text if len(text) <= 30 else text[:27] + "..."
    try:
        number = int(text)  # exact, however many digits ("9007199254740993" is not rounded)
    except ValueError:
        try:
            decimal = float(text)
        except ValueError:
            raise GameFormatError(
                f"count {shown!r} is not a whole number", source=source, row=row, column=column
            ) from None
        if not math.isfinite(decimal) or decimal != int(decimal):
            raise GameFormatError(
                f"count {shown!r} is not a whole number >= 0", source=source, row=row, column=column
            ) from None
        number = int(decimal)
    if number < 0:
        raise GameFormatError(f"count {shown!r} is not a whole number >= 0", source=source, row=row, column=column)
    if number > MAX_COUNT:
        raise GameFormatError(
            f"count {shown!r} is more players than egtakit can count (at most {MAX_COUNT:,})",
            source=source,
            row=row,
            column=column,
        )
    return number


def _number(value: object, *, source: str, row: int | str, column: str) -> float:
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return math.nan
    if not str(value).strip():  # a blank cost: nobody plays that strategy, or the profile is missing
        return math.nan
    return parse_cost(value, source=source, row=row, column=column)


def dumps_rs_csv(game: RoleSymmetricGame) -> str:
    """The CSV text of ``game``'s table (floats in shortest round-trip form)."""
    header, rows = rs_table_rows(game)
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(header)
    for row in rows:
        writer.writerow([format_number(v) if isinstance(v, float) else v for v in row])
    return buffer.getvalue()


def loads_rs_csv(text: str, *, source: str = "<csv>") -> RoleSymmetricGame:
    """Parse a role-symmetric CSV table."""
    reader = csv.reader(io.StringIO(text))
    lines = list(reader)
    if not lines:
        raise GameFormatError("the table is empty: no header", source=source)
    return rs_game_from_rows(
        lines[0], [(number + 2, values) for number, values in enumerate(lines[1:]) if values], source=source
    )


def read_rs_csv(path: str | Path) -> RoleSymmetricGame:
    """Read a role-symmetric CSV file."""
    return loads_rs_csv(read_utf8(path, byte_order_mark=True), source=str(path))


def rs_to_dataframe(game: RoleSymmetricGame) -> pandas.DataFrame:
    """The table as a DataFrame (count columns as integers, costs as floats, NaN where nobody plays)."""
    import pandas

    header, rows = rs_table_rows(game)
    frame = pandas.DataFrame(rows, columns=header)
    for column in header:
        if column.startswith(COUNT_PREFIX):
            frame[column] = frame[column].astype("int64")
    return frame


def rs_from_dataframe(frame: pandas.DataFrame, *, title: str = "") -> RoleSymmetricGame:
    """A role-symmetric game from a DataFrame in this layout (row labels name the row in errors)."""
    rows = [(label, list(values)) for label, values in zip(frame.index, frame.itertuples(index=False), strict=True)]
    return rs_game_from_rows(list(frame.columns), rows, source="DataFrame", title=title)
