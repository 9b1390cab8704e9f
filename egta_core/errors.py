"""The exceptions egtakit raises on purpose.

Every error a user can cause (a bad file, an unknown name, a game a solver cannot
handle) is an :class:`EgtaError`; the ``egta`` command turns these into a one-line
message and exit status 2, never a traceback.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable


class EgtaError(Exception):
    """Base class of every error egtakit raises for bad input or bad use."""


class GameFormatError(EgtaError):
    """A payoff table (CSV, DataFrame, ``.nfg``, JSON) is malformed.

    Parameters
    ----------
    message : str
        What is wrong, in words a user can act on.
    source : str, optional
        The file name (or ``"DataFrame"``) the table came from.
    row : int, optional
        The line number (files) or row label (DataFrames) at fault.
    column : str, optional
        The column at fault.
    """

    def __init__(
        self,
        message: str,
        *,
        source: str | None = None,
        row: int | str | None = None,
        column: str | None = None,
    ) -> None:
        self.source = source
        self.row = row
        self.column = column
        self.detail = message
        where = []
        if source is not None:
            where.append(str(source))
        if row is not None:
            where.append(f"row {row}")
        if column is not None:
            where.append(f"column {column!r}")
        prefix = ", ".join(where)
        super().__init__(f"{prefix}: {message}" if prefix else message)


class InvalidProfileError(EgtaError):
    """A mixed profile has the wrong shape, negative entries or does not sum to one."""


class IncompleteGameError(EgtaError):
    """A game has profiles without costs (NaN) and the operation needs all of them."""


class UnknownNameError(EgtaError, KeyError):
    """A solver, domain or parameter name is not known; the message suggests close ones."""

    def __init__(self, kind: str, name: str, known: Iterable[str]) -> None:
        known = sorted(known)
        self.kind = kind
        self.name = name
        self.known = known
        close = difflib.get_close_matches(name, known, n=3, cutoff=0.5)
        message = f"unknown {kind} {name!r}"
        if close:
            message += "; did you mean " + " or ".join(repr(c) for c in close) + "?"
        elif known:
            message += "; known: " + ", ".join(known)
        else:
            message += f"; no {kind}s are installed"
        self.message = message
        super().__init__(message)

    def __str__(self) -> str:  # KeyError would quote the message
        return self.message


class DuplicateNameError(EgtaError):
    """Two plugins claim the same solver or domain name."""


class PluginLoadError(EgtaError):
    """A plugin failed to import or register (raised in strict mode only)."""


class SimulatorUnavailableError(EgtaError):
    """A simulator cannot run at all (its program does not exist or cannot be started).

    Not a per-profile failure: the build stops at the first one and says so once (exit 2),
    instead of failing and retrying every profile with the same message.
    """


class PluginBugError(EgtaError):
    """A plugin's own code failed while egtakit used it as documented (not the user's fault).

    The ``egta`` command prints :attr:`traceback_text` and the message, and exits with
    status 3, so the report can go to the plugin's authors.
    """

    def __init__(self, message: str, traceback_text: str = "") -> None:
        super().__init__(message)
        self.traceback_text = traceback_text


class InvalidCacheRowWarning(UserWarning):
    """A profile cache's stored row failed validation on read; it is not used, the profile is simulated again.

    Raised (as a warning) by a cache's ``get_many``; the builder re-issues it naming the
    profile by its label.

    Attributes
    ----------
    index : int
        Position of the profile in the ``schedules`` passed to ``get_many``.
    reason : str
        What is wrong with the row.
    """

    def __init__(self, index: int, reason: str) -> None:
        super().__init__(f"profile {index}: {reason}")
        self.index = index
        self.reason = reason


class ProfileCacheWarning(UserWarning):
    """Something about a stored profile a user should know (an invalid row that is simulated again)."""
