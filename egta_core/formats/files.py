"""Reading a game file's text: one place for the errors every reader reports alike."""

from __future__ import annotations

from pathlib import Path

from egta_core.errors import GameFormatError

#: The file types egtakit reads and writes, by suffix.
SUFFIXES = (".csv", ".nfg", ".json")


def read_utf8(path: str | Path) -> str:
    """The file's text; a one-line :class:`GameFormatError` naming it if it is unreadable or not UTF-8."""
    path = Path(path)
    try:
        return path.read_text(encoding="utf-8")
    except UnicodeDecodeError:
        raise GameFormatError("not a UTF-8 text file", source=str(path)) from None
    except OSError as error:
        raise GameFormatError(f"cannot read: {error.strerror}", source=str(path)) from None
