"""Reading and writing a game by its file's suffix (and, for CSV, its header): one entry point for every format."""

from __future__ import annotations

import csv
import io
from pathlib import Path

from egta_core.atomic import write_text_atomic
from egta_core.errors import GameFormatError
from egta_core.formats.files import SUFFIXES, read_utf8
from egta_core.formats.gameanalysis_json import dumps_gameanalysis, game_from_gameanalysis, is_gameanalysis
from egta_core.formats.json_file import dumps_json, game_from_dict, parse_json
from egta_core.formats.nfg import dumps_nfg, read_nfg
from egta_core.formats.rs_table import dumps_rs_csv, is_role_symmetric_header, loads_rs_csv
from egta_core.formats.table import dumps_csv, loads_csv
from egta_core.games.metagame import MetaGame
from egta_core.games.role_symmetric import RoleSymmetricGame

#: Either kind of game a file can hold.
AnyGame = MetaGame | RoleSymmetricGame

__all__ = ["AnyGame", "load_game", "loads_json", "nfg_comment", "save_game"]


def _suffix(path: Path) -> str:
    suffix = path.suffix.lower()
    if suffix not in SUFFIXES:
        raise GameFormatError(
            f"unknown file type {suffix or '(no suffix)'!r}; use one of {', '.join(SUFFIXES)}",
            source=str(path),
        )
    return suffix


def loads_json(text: str, *, source: str = "<json>") -> AnyGame:
    """Parse JSON text: an egtakit game, or a gameanalysis role-symmetric game."""
    data = parse_json(text, source=source)
    if is_gameanalysis(data):
        return game_from_gameanalysis(data, source=source)
    return game_from_dict(data, source=source)


def load_game(path: str | Path, *, strict: bool = False) -> AnyGame:
    """Read a game from a ``.csv``, ``.nfg`` or ``.json`` file, by suffix (and layout, see the module).

    ``strict``: refuse a CSV profile given on more than one row (by default such rows are samples).
    """
    path = Path(path)
    suffix = _suffix(path)
    if not path.exists():
        raise GameFormatError("no such file", source=str(path))
    if suffix == ".nfg":
        return read_nfg(path)
    text = read_utf8(path, byte_order_mark=suffix == ".csv")  # read once, whatever the layout
    if suffix == ".csv":
        first = next(csv.reader(io.StringIO(text)), [])
        if is_role_symmetric_header(first):
            return loads_rs_csv(text, source=str(path))
        return loads_csv(text, source=str(path), title=path.stem, strict=strict)
    return loads_json(text, source=str(path))


def save_game(game: AnyGame, path: str | Path) -> None:
    """Write ``game`` to ``path`` (format by suffix), atomically.

    A role-symmetric game goes to ``.json`` in gameanalysis's format, to ``.csv`` in the
    count-column layout, and to ``.nfg`` as its full normal form (when that is small enough).
    """
    path = Path(path)
    suffix = _suffix(path)
    if isinstance(game, RoleSymmetricGame):
        if suffix == ".csv":
            text = dumps_rs_csv(game)
        elif suffix == ".json":
            text = dumps_gameanalysis(game)
        else:
            text = dumps_nfg(game.to_metagame(), comment=game.title)
        write_text_atomic(path, text)
        return
    if suffix == ".csv":
        text = dumps_csv(game)
    elif suffix == ".nfg":
        text = dumps_nfg(game, comment=nfg_comment(game))
    else:
        text = dumps_json(game)
    write_text_atomic(path, text)


def nfg_comment(game: MetaGame) -> str:
    """The comment a ``.nfg`` file of ``game`` carries; for a sampled game it says the payoffs are means."""
    if game.samples is None:
        return game.comment
    note = f"payoffs are the means of {len(game.samples)} samples; .nfg keeps no samples"
    return f"{game.comment} ({note})" if game.comment else note
