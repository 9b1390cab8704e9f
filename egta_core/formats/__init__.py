"""Reading and writing meta-games: CSV / pandas tables, Gambit ``.nfg``, JSON.

:func:`load_game` and :func:`save_game` pick the format by file suffix.
"""

from __future__ import annotations

from pathlib import Path

from egta_core.atomic import write_text_atomic
from egta_core.errors import GameFormatError
from egta_core.formats.json_file import dumps_json, loads_json, read_json
from egta_core.formats.nfg import dumps_nfg, loads_nfg, read_nfg
from egta_core.formats.table import dumps_csv, from_dataframe, loads_csv, read_csv, to_dataframe
from egta_core.game import MetaGame

SUFFIXES = (".csv", ".nfg", ".json")

__all__ = [
    "SUFFIXES",
    "dumps_csv",
    "dumps_json",
    "dumps_nfg",
    "from_dataframe",
    "load_game",
    "loads_csv",
    "loads_json",
    "loads_nfg",
    "read_csv",
    "read_json",
    "read_nfg",
    "save_game",
    "to_dataframe",
]


def _suffix(path: Path) -> str:
    suffix = path.suffix.lower()
    if suffix not in SUFFIXES:
        raise GameFormatError(
            f"unknown file type {suffix or '(no suffix)'!r}; use one of {', '.join(SUFFIXES)}",
            source=str(path),
        )
    return suffix


def load_game(path: str | Path) -> MetaGame:
    """Read a game from a ``.csv``, ``.nfg`` or ``.json`` file, by suffix."""
    path = Path(path)
    suffix = _suffix(path)
    if not path.exists():
        raise GameFormatError("no such file", source=str(path))
    if suffix == ".csv":
        return read_csv(path)
    if suffix == ".nfg":
        return read_nfg(path)
    return read_json(path)


def save_game(game: MetaGame, path: str | Path) -> None:
    """Write ``game`` to ``path`` (format by suffix), atomically."""
    path = Path(path)
    suffix = _suffix(path)
    if suffix == ".csv":
        text = dumps_csv(game)
    elif suffix == ".nfg":
        text = dumps_nfg(game, comment=game.comment)
    else:
        text = dumps_json(game)
    write_text_atomic(path, text)
