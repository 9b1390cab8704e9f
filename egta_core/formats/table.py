"""Long-format payoff tables: one row per pure profile.

Columns, for a game whose players are ``P1`` and ``P2``::

    strategy:P1, strategy:P2, cost:P1, cost:P2

- ``strategy:<player>`` holds that player's strategy label in the profile;
- ``cost:<player>`` holds that player's cost (lower is better) as a number.

The order of the ``strategy:`` columns gives the player order; each player's
strategy labels are ordered by first appearance, so a table written by
:func:`to_dataframe` (rows in row-major order, last player fastest) reads back
exactly. A row whose cost cells are all empty is a *missing* profile (as a build with
failed profiles writes it).

**Repeated rows are samples.** Several rows of one profile are that profile's cost samples (the
normal shape of sampled data: ``pd.concat`` of two runs); the game's costs are their means and it
keeps every sample (:attr:`MetaGame.samples`). A game with samples is written one row per sample,
so it reads back with them. ``strict=True`` refuses a repeated profile instead, naming both rows.

The reader is otherwise strict: a profile with no row (unless ``allow_missing``), a cost that is
not a finite number, some but not all cost cells empty, an unknown column or an empty table is an
error naming the row and column at fault.
"""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Iterable, Sequence
from pathlib import Path

import numpy as np

from egta_core.errors import GameFormatError
from egta_core.formats.files import parse_cost, read_utf8
from egta_core.games.limits import check_game_size
from egta_core.games.metagame import MetaGame

STRATEGY_PREFIX = "strategy:"
COST_PREFIX = "cost:"


def format_number(value: float) -> str:
    """Shortest text that reads back as exactly ``value`` (``repr`` of the float)."""
    if math.isnan(value):
        return ""
    return repr(float(value))


def table_rows(game: MetaGame) -> tuple[list[str], list[list[object]]]:
    """Header and rows of ``game``'s long-format table (costs as floats); one row per sample if it has samples."""
    header = [STRATEGY_PREFIX + p for p in game.players] + [COST_PREFIX + p for p in game.players]
    rows: list[list[object]] = []
    if game.samples is not None:
        counts = game.samples.counts(game.num_profiles)
        order = np.argsort(game.samples.profiles, kind="stable")
        for k in order:
            profile = np.unravel_index(int(game.samples.profiles[k]), game.shape)
            labels = [game.strategies[i][int(s)] for i, s in enumerate(profile)]
            rows.append(labels + [float(c) for c in game.samples.costs[k]])
        for flat in np.flatnonzero(counts == 0):  # profiles without a sample: missing
            profile = np.unravel_index(int(flat), game.shape)
            rows.append([game.strategies[i][int(s)] for i, s in enumerate(profile)] + [math.nan] * game.num_players)
        return header, rows
    for profile in game.profiles():
        labels = [game.strategies[i][s] for i, s in enumerate(profile)]
        rows.append(labels + [float(c) for c in game.costs[profile]])
    return header, rows


def game_from_rows(
    header: Sequence[str],
    rows: Iterable[tuple[int | str, Sequence[object]]],
    *,
    source: str,
    title: str = "",
    allow_missing: bool = False,
    strict: bool = False,
) -> MetaGame:
    """Build a game from a header and ``(row_id, values)`` pairs, validating strictly.

    Parameters
    ----------
    header : sequence of str
        Column names.
    rows : iterable of (row id, values)
        ``row id`` is what error messages call the row (a line number or index label).
    source : str
        File name or ``"DataFrame"``, for error messages.
    title : str
        The game's title.
    allow_missing : bool
        Accept tables that lack some profiles (they become NaN) instead of refusing them.
    strict : bool
        Refuse a profile given on more than one row (by default such rows are its samples).
    """
    header = [str(h) for h in header]
    if not header:
        raise GameFormatError("the table is empty: no header", source=source)
    players, cost_columns = [], {}
    for position, name in enumerate(header):
        if name.startswith(STRATEGY_PREFIX):
            player = name[len(STRATEGY_PREFIX) :]
            if not player or player in players:
                raise GameFormatError("empty or repeated player name", source=source, column=name)
            players.append(player)
        elif name.startswith(COST_PREFIX):
            player = name[len(COST_PREFIX) :]
            if player in cost_columns:
                raise GameFormatError("repeated cost column", source=source, column=name)
            cost_columns[player] = position
        else:
            raise GameFormatError(
                f"unknown column; expected '{STRATEGY_PREFIX}<player>' and '{COST_PREFIX}<player>' columns only",
                source=source,
                column=name,
            )
    if not players:
        raise GameFormatError(f"no '{STRATEGY_PREFIX}<player>' columns", source=source)
    for player in players:
        if player not in cost_columns:
            raise GameFormatError(
                f"player {player!r} has a strategy column but no '{COST_PREFIX}{player}' column",
                source=source,
            )
    for player in cost_columns:
        if player not in players:
            raise GameFormatError(
                f"cost column for player {player!r}, who has no '{STRATEGY_PREFIX}{player}' column",
                source=source,
                column=COST_PREFIX + player,
            )
    strategy_positions = [header.index(STRATEGY_PREFIX + p) for p in players]
    cost_positions = [cost_columns[p] for p in players]
    labels: list[dict[str, int]] = [{} for _ in players]
    entries: dict[tuple[int, ...], tuple[int | str, list[float]]] = {}
    extra: list[tuple[tuple[int, ...], list[float]]] = []  # further samples of profiles already seen
    count = 0
    for row_id, values in rows:
        count += 1
        if len(values) != len(header):
            raise GameFormatError(f"has {len(values)} fields, the header has {len(header)}", source=source, row=row_id)
        profile = []
        for i, pos in enumerate(strategy_positions):
            label = values[pos]
            label = "" if label is None or (isinstance(label, float) and math.isnan(label)) else str(label)
            if label == "":
                raise GameFormatError("empty strategy label", source=source, row=row_id, column=header[pos])
            profile.append(labels[i].setdefault(label, len(labels[i])))
        costs = []
        raws = [values[pos] for pos in cost_positions]
        if all(_is_blank(raw) for raw in raws):  # a profile written without costs: missing (NaN)
            costs = [math.nan] * len(raws)
            raws = []
        for pos, raw in zip(cost_positions, raws, strict=False):
            costs.append(parse_cost(raw, source=source, row=row_id, column=header[pos]))
        key = tuple(profile)
        if key in entries:
            first, first_costs = entries[key]
            if strict:
                raise GameFormatError(
                    f"duplicate profile {_describe(key, labels, players)}, first given at row {first} "
                    "(without the strict check, repeated rows are read as samples)",
                    source=source,
                    row=row_id,
                )
            if math.isnan(costs[0]):
                continue  # a missing row beside sampled ones adds nothing
            if math.isnan(first_costs[0]):
                entries[key] = (row_id, costs)
            else:
                extra.append((key, costs))
            continue
        entries[key] = (row_id, costs)
    if count == 0:
        raise GameFormatError("the table has a header but no rows", source=source)
    shape = tuple(len(d) for d in labels)
    check_game_size(shape, source=source)  # distinct labels can ask for far more profiles than there are rows
    tensor = np.full(shape + (len(players),), np.nan)
    for key, (_, costs) in entries.items():
        tensor[key] = costs
    strategies = [list(d) for d in labels]
    known = [(key, costs) for key, (_, costs) in entries.items() if not math.isnan(costs[0])]
    if not allow_missing and len(entries) != int(np.prod(shape)):  # a row without costs is a known missing profile
        missing = np.argwhere(np.isnan(tensor[..., 0]))
        first_missing = tuple(int(k) for k in missing[0])
        raise GameFormatError(
            f"{len(missing)} of {int(np.prod(shape))} profiles are missing, the first "
            f"{_describe(first_missing, labels, players)}",
            source=source,
        )
    if extra:  # some profile was sampled more than once: keep every sample
        sampled = known + extra
        return MetaGame.from_samples(
            shape, [key for key, _ in sampled], [costs for _, costs in sampled], strategies, players, title
        )
    return MetaGame(tensor, strategies, players, title)


def _is_blank(raw: object) -> bool:
    return raw is None or (isinstance(raw, str) and raw.strip() == "") or (isinstance(raw, float) and math.isnan(raw))


def _describe(profile: tuple[int, ...], labels: list[dict[str, int]], players: list[str]) -> str:
    names = [list(d) for d in labels]
    return "(" + ", ".join(f"{p}={names[i][s]}" for i, (p, s) in enumerate(zip(players, profile, strict=True))) + ")"


# ------------------------------------------------------------------------- CSV
def read_csv(path: str | Path, *, allow_missing: bool = False, strict: bool = False) -> MetaGame:
    """Read a long-format CSV payoff table; see the module docstring for the columns."""
    path = Path(path)
    text = read_utf8(path, byte_order_mark=True)
    return loads_csv(text, source=str(path), title=path.stem, allow_missing=allow_missing, strict=strict)


def loads_csv(
    text: str, *, source: str = "<csv>", title: str = "", allow_missing: bool = False, strict: bool = False
) -> MetaGame:
    """Parse CSV text; row numbers in errors are file line numbers (header = 1)."""
    reader = csv.reader(io.StringIO(text))
    try:
        header = next(reader)
    except StopIteration:
        raise GameFormatError("the file is empty", source=source) from None
    except csv.Error as error:
        raise GameFormatError(f"not valid CSV: {error}", source=source, row=1) from None

    def numbered() -> Iterable[tuple[int, list[str]]]:
        try:
            for values in reader:
                if not values or all(v == "" for v in values):
                    continue  # blank lines are not profiles (a label " " with no costs is a missing profile)
                yield reader.line_num, values
        except csv.Error as error:
            raise GameFormatError(f"not valid CSV: {error}", source=source, row=reader.line_num) from None

    return game_from_rows(header, numbered(), source=source, title=title, allow_missing=allow_missing, strict=strict)


def dumps_csv(game: MetaGame) -> str:
    """The long-format CSV text of ``game`` (costs written so they read back exactly)."""
    header, rows = table_rows(game)
    buffer = io.StringIO()
    texts = header + [label for labels in game.strategies for label in labels]
    # csv quotes fields holding "\n", but not "\r" when lines end in "\n": quote everything then
    carriage_return = any("\r" in text for text in texts)
    writer = csv.writer(buffer, lineterminator="\n", quoting=csv.QUOTE_ALL if carriage_return else csv.QUOTE_MINIMAL)
    writer.writerow(header)
    n = game.num_players
    for row in rows:
        writer.writerow(row[:n] + [format_number(float(c)) for c in row[n:]])  # type: ignore[arg-type]
    return buffer.getvalue()


# ------------------------------------------------------------------- DataFrame
def to_dataframe(game: MetaGame):  # -> pandas.DataFrame (pandas imported lazily)
    """The long-format table of ``game`` as a pandas DataFrame.

    Strategy columns are strings, cost columns float64; one row per profile in
    row-major order (last player fastest). Missing profiles have NaN costs.
    """
    import pandas as pd

    header, rows = table_rows(game)
    frame = pd.DataFrame(rows, columns=header)
    n = game.num_players
    for column in header[:n]:
        frame[column] = frame[column].astype(str)
    for column in header[n:]:
        frame[column] = frame[column].astype("float64")
    return frame


def from_dataframe(frame, *, title: str = "", allow_missing: bool = False, strict: bool = False) -> MetaGame:
    """Read a long-format pandas DataFrame (see the module docstring for the columns).

    Errors name the row by its index label.
    """
    header = [str(c) for c in frame.columns]
    if frame.shape[0] == 0 and not header:
        raise GameFormatError("the DataFrame is empty", source="DataFrame")
    rows = (
        (label, list(values))
        for label, values in zip(frame.index, frame.itertuples(index=False, name=None), strict=True)
    )
    return game_from_rows(header, rows, source="DataFrame", title=title, allow_missing=allow_missing, strict=strict)
