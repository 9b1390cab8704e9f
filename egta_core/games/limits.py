"""Size limits checked before memory is spent.

A game file declares its size (players × strategies) before its numbers; a build's size
follows from its roles and ``k``. Both are checked against a limit *before* anything is
allocated, so a 61-byte file cannot ask for 7 GB:

- :data:`MAX_GAME_ENTRIES` — profiles × players of a game read from a file (default 50
  million, 400 MB of costs); override with ``EGTA_MAX_GAME_ENTRIES``;
- :data:`MAX_BUILD_PROFILES` — profiles of one build (default 10 million); ``egta game
  --force`` or ``EGTA_MAX_BUILD_PROFILES`` go past it;
- :data:`MAX_PLAYERS` — numpy's array dimension limit less the player axis.
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence

import numpy as np

from egta_core.errors import EgtaError, GameFormatError

ENTRIES_VARIABLE = "EGTA_MAX_GAME_ENTRIES"
PROFILES_VARIABLE = "EGTA_MAX_BUILD_PROFILES"
MAX_GAME_ENTRIES = 50_000_000
MAX_BUILD_PROFILES = 10_000_000
#: A cost tensor has one axis per player plus one; numpy 2 allows 64 dimensions (numpy 1: 32).
MAX_PLAYERS = (64 if int(np.__version__.split(".")[0]) >= 2 else 32) - 1


def _limit(variable: str, default: int) -> int:
    text = os.environ.get(variable, "").strip()
    if not text:
        return default
    try:
        value = int(text)
    except ValueError:
        raise EgtaError(f"{variable}={text!r} is not a whole number") from None
    if value < 1:
        raise EgtaError(f"{variable} must be at least 1, got {value}")
    return value


def check_game_size(strategy_counts: Sequence[int], *, source: str) -> None:
    """Refuse, in one line, a game whose declared size is beyond the limits (before it is allocated)."""
    players = len(strategy_counts)
    if players > MAX_PLAYERS:
        raise GameFormatError(
            f"{players} players; egtakit handles at most {MAX_PLAYERS} (numpy's limit)", source=source
        )
    entries = math.prod(int(c) for c in strategy_counts) * players
    limit = _limit(ENTRIES_VARIABLE, MAX_GAME_ENTRIES)
    if entries > limit:
        raise GameFormatError(
            f"the game declares {entries:,} costs (players x profiles), above the limit of {limit:,} "
            f"({entries * 8 / 2**30:,.1f} GiB); set {ENTRIES_VARIABLE} to raise it",
            source=source,
        )


def check_build_size(profiles: int, players: int, k: int, *, force: bool = False, samples: int = 1) -> None:
    """Refuse a build of more simulated profiles (profiles x samples) than the limit unless ``force``
    (estimated memory in the message)."""
    limit = _limit(PROFILES_VARIABLE, MAX_BUILD_PROFILES)
    total = profiles * samples
    if total > limit and not force:
        memory = total * (k * players + 3 * 8 * players)  # schedules, costs, tensor
        what = f"k={k} gives {profiles:,} profiles" + (f" x {samples:,} samples = {total:,}" if samples > 1 else "")
        raise EgtaError(
            f"{what} (about {memory / 2**30:,.1f} GiB to build), above the limit of {limit:,}; use a smaller --k"
            f"{' or fewer --samples' if samples > 1 else ''}, or --force (or {PROFILES_VARIABLE}) to go past it"
        )
