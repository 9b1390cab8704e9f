"""egtakit's JSON game format.

::

    {
      "format": "egtakit-metagame",
      "version": 1,
      "title": "Prisoner's dilemma",
      "players": ["P1", "P2"],
      "strategies": [["C", "D"], ["C", "D"]],
      "costs": [[[1, 1], [3, 0]], [[0, 3], [2, 2]]]
    }

``costs`` is the nested list of the cost tensor, shape ``(|S1|, ..., |SN|, N)``:
``costs[s1]...[sN][i]`` is player ``i``'s cost (lower is better). A missing profile
is ``null``. Floats are written with Python's shortest round-trip repr, so a game
reads back bit for bit.

A sampled game (:attr:`MetaGame.samples`) adds ``"samples": {"profiles": [[s1, ..., sN], ...],
"costs": [[c1, ..., cN], ...]}`` — one entry per sample, profiles as strategy indices — and its
``costs`` are their means.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from egta_core.errors import EgtaError, GameFormatError
from egta_core.formats.files import is_finite_number, read_utf8, shown
from egta_core.games.limits import check_game_size
from egta_core.games.metagame import MetaGame

FORMAT_NAME = "egtakit-metagame"
FORMAT_VERSION = 1


def game_to_dict(game: MetaGame) -> dict[str, Any]:
    """The JSON-ready dictionary of ``game``."""
    costs = game.costs.tolist()

    def nullify(value: Any) -> Any:
        if isinstance(value, list):
            return [nullify(v) for v in value]
        return None if value != value else value  # NaN -> null

    return {
        "format": FORMAT_NAME,
        "version": FORMAT_VERSION,
        "title": game.title,
        "players": list(game.players),
        "strategies": [list(s) for s in game.strategies],
        "costs": nullify(costs) if not game.is_complete else costs,
        **(
            {}
            if game.samples is None
            else {
                "samples": {
                    "profiles": [[int(i) for i in np.unravel_index(int(k), game.shape)] for k in game.samples.profiles],
                    "costs": game.samples.costs.tolist(),
                }
            }
        ),
    }


def game_from_dict(data: Any, *, source: str = "<json>") -> MetaGame:
    """Build a game from :func:`game_to_dict`'s dictionary, validating it."""
    if not isinstance(data, dict):
        raise GameFormatError("top level must be a JSON object", source=source)
    if data.get("format") != FORMAT_NAME:
        raise GameFormatError(
            f"not an egtakit game: 'format' must be {FORMAT_NAME!r}, found {data.get('format')!r}",
            source=source,
        )
    if data.get("version") != FORMAT_VERSION:
        raise GameFormatError(f"unsupported version {data.get('version')!r}", source=source)
    for key in ("players", "strategies", "costs"):
        if key not in data:
            raise GameFormatError(f"missing key {key!r}", source=source)
    unknown = set(data) - {"format", "version", "title", "players", "strategies", "costs", "samples"}
    if unknown:
        raise GameFormatError(f"unknown keys {sorted(unknown)}", source=source)

    def denull(value: Any) -> Any:
        if isinstance(value, list):
            return [denull(v) for v in value]
        if value is None:
            return float("nan")
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise GameFormatError(f"cost {value!r} is not a number", source=source)
        return value

    if isinstance(data.get("strategies"), list) and all(isinstance(s, list) for s in data["strategies"]):
        check_game_size([len(s) for s in data["strategies"]], source=source)
    try:
        costs = np.array(denull(data["costs"]), dtype=float)
    except (ValueError, RecursionError):
        raise GameFormatError("'costs' is not a rectangular nested list of numbers", source=source) from None
    players = data["players"]
    strategies = data["strategies"]
    if not isinstance(players, list) or not all(isinstance(p, str) for p in players):
        raise GameFormatError("'players' must be a list of strings", source=source)
    if not isinstance(strategies, list) or not all(
        isinstance(s, list) and all(isinstance(x, str) for x in s) for s in strategies
    ):
        raise GameFormatError("'strategies' must be a list of lists of strings", source=source)
    expected = tuple(len(s) for s in strategies) + (len(players),)
    if costs.shape != expected:
        raise GameFormatError(
            f"'costs' has shape {costs.shape}; the players and strategies need {expected}", source=source
        )
    try:
        if "samples" in data:
            sampled = data["samples"]
            if not isinstance(sampled, dict) or set(sampled) != {"profiles", "costs"}:
                raise GameFormatError("'samples' must hold 'profiles' and 'costs'", source=source)
            rows, values = _sample_rows(sampled["profiles"], sampled["costs"], costs.shape[:-1], source=source)
            game = MetaGame.from_samples(
                costs.shape[:-1], rows, values, strategies, players, str(data.get("title", ""))
            )
            if not np.allclose(game.costs, costs, rtol=1e-12, atol=0.0, equal_nan=True):
                raise GameFormatError("'costs' are not the means of 'samples'", source=source)
            return game
        return MetaGame(costs, strategies, players, str(data.get("title", "")))
    except EgtaError as error:
        if isinstance(error, GameFormatError):
            raise
        raise GameFormatError(str(error), source=source) from None


def _sample_rows(profiles: Any, costs: Any, shape: tuple[int, ...], *, source: str) -> tuple[np.ndarray, np.ndarray]:
    """Validate ``samples``' lists cell by cell: whole indices in range, finite numeric costs.

    ``np.array`` alone would read 0.9 as strategy 0, ``true`` as 1 and ``"3"`` as a cost.
    """
    n = len(shape)
    if not isinstance(profiles, list) or not isinstance(costs, list) or len(profiles) != len(costs):
        raise GameFormatError(
            "'samples' must hold two lists of equal length: 'profiles' (N strategy indices each) and "
            "'costs' (N costs each)",
            source=source,
        )
    for k, (profile, cost) in enumerate(zip(profiles, costs, strict=True)):
        where = f"samples[{k}]"
        if not isinstance(profile, list) or len(profile) != n:
            raise GameFormatError(f"{where}: profile {profile!r} is not a list of {n} strategy indices", source=source)
        for player, index in enumerate(profile):
            if isinstance(index, bool) or not isinstance(index, int):
                raise GameFormatError(
                    f"{where}: strategy index {index!r} of player {player + 1} is not a whole number", source=source
                )
            if not 0 <= index < shape[player]:
                raise GameFormatError(
                    f"{where}: strategy index {index} of player {player + 1} is outside 0..{shape[player] - 1}",
                    source=source,
                )
        if not isinstance(cost, list) or len(cost) != n:
            raise GameFormatError(f"{where}: costs {cost!r} are not a list of {n} numbers", source=source)
        for player, value in enumerate(cost):
            if isinstance(value, bool) or not isinstance(value, int | float):
                raise GameFormatError(f"{where}: cost {value!r} of player {player + 1} is not a number", source=source)
            if not is_finite_number(value):
                raise GameFormatError(
                    f"{where}: cost {shown(value)} of player {player + 1} is not finite", source=source
                )
    rows = np.array(profiles, dtype=np.int64).reshape(-1, n)
    values = np.array(costs, dtype=float).reshape(-1, n)
    return rows, values


def dumps_json(game: MetaGame) -> str:
    """The JSON text of ``game``."""
    return json.dumps(game_to_dict(game), indent=1) + "\n"


def parse_json(text: str, *, source: str = "<json>") -> Any:
    """``json.loads`` with its failures as one-line :class:`GameFormatError` naming ``source`` (and the line)."""

    def whole(digits: str) -> int:
        value = int(digits)
        if len(digits) > 300:
            try:
                float(value)
            except OverflowError:
                raise GameFormatError(
                    f"the number {digits[:12]}... ({len(digits)} digits) is beyond the range of a float", source=source
                ) from None
        return value

    try:
        return json.loads(text, parse_int=whole)
    except json.JSONDecodeError as error:
        raise GameFormatError(f"not valid JSON: {error.msg}", source=source, row=error.lineno) from None
    except RecursionError:
        raise GameFormatError("nested too deeply to be a game", source=source) from None
    except ValueError as error:  # Python's own limit on digits in an integer literal
        raise GameFormatError(f"not a usable number: {error}", source=source) from None


def loads_json(text: str, *, source: str = "<json>") -> MetaGame:
    """Parse egtakit JSON text into a game."""
    return game_from_dict(parse_json(text, source=source), source=source)


def read_json(path: str | Path) -> MetaGame:
    """Read an egtakit JSON game file."""
    return loads_json(read_utf8(path), source=str(path))
