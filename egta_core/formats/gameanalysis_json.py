"""gameanalysis's JSON game format, for role-symmetric games.

gameanalysis (8.x) writes::

    {
      "type": "game.1",
      "players": {"buyers": 4, "sellers": 3},
      "strategies": {"buyers": ["bid", "pass"], "sellers": ["ask", "hold"]},
      "profiles": [
        {"buyers": [["bid", 3, 0.41], ["pass", 1, 0.25]], "sellers": [["ask", 3, -0.2]]},
        ...
      ]
    }

Each profile maps a role to ``[strategy, count, payoff]`` triples for the strategies someone
plays. **Payoffs are higher-is-better**; egtakit stores their negation as costs, on reading
and on writing. A sample game (``"type": "samplegame.1"``) gives a list of payoff samples in
place of each payoff; it is read as the mean of its samples (a note says so). Profiles the
file does not list are missing.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from egta_core.errors import EgtaError, GameFormatError
from egta_core.formats.files import is_finite_number, shown
from egta_core.games.role_symmetric import RoleSymmetricGame

GAME_TYPE = "game.1"
SAMPLE_GAME_TYPE = "samplegame.1"


def is_gameanalysis(data: Any) -> bool:
    """Whether a parsed JSON document looks like a gameanalysis game (``players`` maps roles to counts)."""
    return isinstance(data, dict) and isinstance(data.get("players"), dict) and isinstance(data.get("strategies"), dict)


def game_from_gameanalysis(data: Any, *, source: str = "<json>") -> RoleSymmetricGame:
    """A :class:`RoleSymmetricGame` from a parsed gameanalysis document (payoffs negated to costs)."""
    if not is_gameanalysis(data):
        raise GameFormatError("not a gameanalysis game: 'players' and 'strategies' must map roles", source=source)
    kind = data.get("type", GAME_TYPE)
    if not isinstance(kind, str) or kind.split(".")[0] not in ("game", "samplegame", "emptygame"):
        raise GameFormatError(f"unsupported gameanalysis type {kind!r} (game.1 or samplegame.1)", source=source)
    players = data["players"]
    strategies = data["strategies"]
    if list(players) != list(strategies):
        raise GameFormatError(
            f"'players' has roles {list(players)} but 'strategies' has {list(strategies)}", source=source
        )
    roles = list(players)
    for role in roles:
        count = players[role]
        if isinstance(count, bool) or not isinstance(count, int) or count < 1:
            raise GameFormatError(f"role {role!r}: player count {count!r} is not a whole number >= 1", source=source)
        labels = strategies[role]
        if not isinstance(labels, list) or not labels or not all(isinstance(s, str) for s in labels):
            raise GameFormatError(f"role {role!r}: strategies must be a non-empty list of strings", source=source)
    try:
        shell = RoleSymmetricGame(roles, [players[r] for r in roles], [strategies[r] for r in roles])
    except EgtaError as error:
        raise GameFormatError(str(error), source=source) from None
    column = {
        (role, label): shell.role_starts[r] + j
        for r, role in enumerate(roles)
        for j, label in enumerate(shell.strategies[r])
    }
    profiles = data.get("profiles", [])
    if not isinstance(profiles, list):
        raise GameFormatError("'profiles' must be a list", source=source)
    counts = np.zeros((len(profiles), shell.num_strategies), dtype=np.int64)
    payoffs = np.full((len(profiles), shell.num_strategies), np.nan)
    for k, profile in enumerate(profiles):
        where = f"profile {k}"
        if not isinstance(profile, dict):
            raise GameFormatError(f"{where} is not an object mapping roles", source=source)
        for role, entries in profile.items():
            if role not in players:
                raise GameFormatError(f"{where}: unknown role {role!r}", source=source)
            if not isinstance(entries, list):
                raise GameFormatError(
                    f"{where}, role {role!r}: expected a list of [strategy, count, payoff]", source=source
                )
            for entry in entries:
                if not isinstance(entry, list) or len(entry) != 3:
                    raise GameFormatError(
                        f"{where}, role {role!r}: {entry!r} is not [strategy, count, payoff]", source=source
                    )
                label, count, payoff = entry
                if (role, label) not in column:
                    raise GameFormatError(f"{where}: role {role!r} has no strategy {label!r}", source=source)
                if isinstance(count, bool) or not isinstance(count, int) or count < 0:
                    raise GameFormatError(f"{where}: count {count!r} of {label!r} is not a whole number", source=source)
                if count > players[role]:
                    raise GameFormatError(
                        f"{where}: role {role!r} has {players[role]} players, the counts give {shown(count)}",
                        source=source,
                    )
                index = column[role, label]
                if counts[k, index]:
                    raise GameFormatError(f"{where}: strategy {label!r} is listed twice", source=source)
                counts[k, index] = count
                payoffs[k, index] = _payoff(payoff, where=f"{where}, strategy {label!r}", source=source)
    try:
        # a count of zero carries no payoff (gameanalysis never writes one)
        return RoleSymmetricGame(
            roles, shell.role_players, shell.strategies, counts, -np.where(counts > 0, payoffs, np.nan), title=""
        )
    except EgtaError as error:
        raise GameFormatError(str(error), source=source) from None


def _payoff(value: Any, *, where: str, source: str) -> float:
    if isinstance(value, list):  # a sample game: the mean of a flat list of samples
        if not value:
            raise GameFormatError(f"{where}: no payoff samples", source=source)
        for sample in value:
            if isinstance(sample, list) or sample is None:
                raise GameFormatError(
                    f"{where}: payoff sample {shown(sample)} is not a number (samples are a flat list of numbers)",
                    source=source,
                )
        return float(np.mean([_number(v, where=where, source=source) for v in value]))
    if value is None:
        return math.nan
    return _number(value, where=where, source=source)


def _number(value: Any, *, where: str, source: str) -> float:
    if not is_finite_number(value):
        raise GameFormatError(f"{where}: payoff {shown(value)} is not a finite number", source=source)
    return float(value)


def game_to_gameanalysis(game: RoleSymmetricGame) -> dict[str, Any]:
    """The gameanalysis ``game.1`` document of ``game`` (costs negated to payoffs; missing profiles left out)."""
    profiles = []
    for k in np.flatnonzero(~game.missing):
        row = game.counts[k]
        entry: dict[str, list[list[Any]]] = {}
        for r, role in enumerate(game.roles):
            part = game.role_slice(r)
            entry[role] = [
                [game.strategies[r][j], int(row[part.start + j]), -float(game.costs[k, part.start + j]) + 0.0]
                for j in range(game.shape[r])
                if row[part.start + j]
            ]
        profiles.append(entry)
    return {
        "players": dict(zip(game.roles, game.role_players, strict=True)),
        "strategies": {role: list(labels) for role, labels in zip(game.roles, game.strategies, strict=True)},
        "profiles": profiles,
        "type": GAME_TYPE,
    }


def dumps_gameanalysis(game: RoleSymmetricGame) -> str:
    """The gameanalysis JSON text of ``game``."""
    return json.dumps(game_to_gameanalysis(game), indent=1) + "\n"


def loads_gameanalysis(text: str, *, source: str = "<json>") -> RoleSymmetricGame:
    """Parse gameanalysis JSON text."""
    from egta_core.formats.json_file import parse_json

    return game_from_gameanalysis(parse_json(text, source=source), source=source)


def is_sample_game(path: str | Path) -> bool:
    """Whether a gameanalysis file is a sample game (read as means)."""
    try:
        data = json.loads(Path(path).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return False
    return is_gameanalysis(data) and str(data.get("type", "")).startswith("samplegame")
