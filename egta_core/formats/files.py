"""Reading a game file's text: one place for the errors every reader reports alike."""

from __future__ import annotations

import math
from pathlib import Path

from egta_core.errors import GameFormatError

#: The file types egtakit reads and writes, by suffix.
SUFFIXES = (".csv", ".nfg", ".json")


def read_utf8(path: str | Path, *, byte_order_mark: bool = False) -> str:
    """The file's text, newlines as written (a ``"\r"`` inside a quoted label is data); a one-line
    :class:`GameFormatError` naming the file if it is unreadable or not UTF-8. ``byte_order_mark``: drop a
    leading UTF-8 BOM (spreadsheets write one before CSV)."""
    path = Path(path)
    if path.exists() and not path.is_file():  # a FIFO or /dev/zero would be read for ever
        raise GameFormatError("not a regular file (a folder, a pipe or a device)", source=str(path))
    try:
        with open(path, encoding="utf-8-sig" if byte_order_mark else "utf-8", newline="") as stream:
            return stream.read()
    except UnicodeDecodeError:
        raise GameFormatError("not a UTF-8 text file", source=str(path)) from None
    except OSError as error:
        raise GameFormatError(f"cannot read: {error.strerror}", source=str(path)) from None


def parse_cost(raw: object, *, source: str, row: int | str, column: str) -> float:
    """One cost cell of a table as a finite float; a one-line :class:`GameFormatError` naming the file, row
    and column otherwise (blank, a boolean, not a number, NaN or an infinity). Every table reader parses
    its cost cells here."""
    try:
        if isinstance(raw, bool) or (isinstance(raw, str) and not raw.strip()):
            raise ValueError
        value = float(raw.strip() if isinstance(raw, str) else raw)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise GameFormatError(f"cost {raw!r} is not a number", source=source, row=row, column=column) from None
    if not math.isfinite(value):
        raise GameFormatError(
            f"cost {raw!r} is not finite (NaN and inf are refused)", source=source, row=row, column=column
        )
    return value


def is_finite_number(value: object) -> bool:
    """Whether a parsed JSON value is a finite number: an int or float (not a bool) within a float's range."""
    if isinstance(value, bool) or not isinstance(value, int | float):
        return False
    try:
        return math.isfinite(float(value))
    except OverflowError:  # an int beyond a float
        return False


def shown(value: object, limit: int = 40) -> str:
    """``repr(value)``, cut to ``limit`` characters for an error message."""
    text = repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."
