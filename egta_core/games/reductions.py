"""Player reductions of role-symmetric games: hierarchical (HR) and deviation-preserving (DPR).

A reduction approximates a game of ``N_r`` players per role by a game of ``n_r <= N_r``
players per role whose costs are read from chosen profiles of the full game, so only those
profiles need simulating (Wiedenbeck & Wellman, *Scaling simulation-based game analysis
through deviation-preserving reduction*, AAMAS 2012).

- **Hierarchical (HR)**: each reduced player stands for ``N_r / n_r`` full players. The
  reduced profile ``c`` reads the full profile ``c * N / n``.
- **Deviation-preserving (DPR)**: the cost of strategy ``s`` of role ``r`` in reduced
  profile ``c`` is read from the full profile in which one player plays ``s`` and each of the
  other reduced players stands for ``(N_r - 1) / (n_r - 1)`` players of its own role and
  ``N_q / n_q`` players of any other role ``q`` — so a single player's deviation in the
  reduced game is a single player's deviation in the full game. One role: the reduced game
  needs ``S * C(n + S - 2, n - 1)`` full profiles, whatever ``N``.

egtakit computes both only where the divisions are exact and refuses the others
(:class:`ReductionError`): gameanalysis rounds the counts there, which reads costs from
profiles the reduction's argument does not cover.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Literal

import numpy as np

from egta_core.errors import EgtaError
from egta_core.games.role_symmetric import RoleSymmetricGame

Kind = Literal["dpr", "hr"]
KINDS: tuple[Kind, ...] = ("dpr", "hr")


class ReductionError(EgtaError):
    """A reduction that is not defined for these player counts (the division is not exact)."""


def _check_counts(game: RoleSymmetricGame, reduced: Sequence[int]) -> tuple[int, ...]:
    if len(reduced) != game.num_roles:
        raise ReductionError(
            f"give one reduced player count per role ({game.num_roles}: {', '.join(game.roles)}); got {len(reduced)}"
        )
    counts = []
    for role, full, n in zip(game.roles, game.role_players, reduced, strict=True):
        if int(n) != n or not 1 <= n <= full:
            raise ReductionError(f"role {role!r}: the reduced player count must be between 1 and {full}, not {n}")
        counts.append(int(n))
    return tuple(counts)


def check_reduction(game: RoleSymmetricGame, kind: Kind, reduced: Sequence[int]) -> tuple[int, ...]:
    """Validate a reduction's player counts; raise :class:`ReductionError` naming the inexact division."""
    if kind not in KINDS:
        raise ReductionError(f"unknown reduction {kind!r}; use one of {', '.join(KINDS)}")
    counts = _check_counts(game, reduced)
    for role, full, n in zip(game.roles, game.role_players, counts, strict=True):
        if kind == "hr" and full % n:
            raise ReductionError(
                f"HR of role {role!r} from {full} to {n} players is not exact ({full}/{n} is not a whole number)"
            )
        if kind == "dpr":
            if full > 1 and n == 1:
                raise ReductionError(
                    f"DPR of role {role!r} to 1 player is undefined ({full} players: a deviator needs at least one "
                    "other reduced player of its role)"
                )
            if n > 1 and (full - 1) % (n - 1):
                raise ReductionError(
                    f"DPR of role {role!r} from {full} to {n} players is not exact ({full - 1}/{n - 1} is not a "
                    "whole number)"
                )
            if game.num_roles > 1 and full % n:
                raise ReductionError(
                    f"DPR of role {role!r} from {full} to {n} players is not exact: seen from another role's "
                    f"deviator each reduced player stands for {full}/{n} players"
                )
    return counts


def _shell(game: RoleSymmetricGame, counts: Sequence[int]) -> RoleSymmetricGame:
    return RoleSymmetricGame(game.roles, counts, game.strategies, title=game.title)


def _role_of_strategy(game: RoleSymmetricGame) -> np.ndarray:
    return np.repeat(np.arange(game.num_roles), game.shape)


def _full_rows(game: RoleSymmetricGame, kind: Kind, counts: tuple[int, ...]) -> tuple[RoleSymmetricGame, np.ndarray]:
    """The reduced game's shell and, per (reduced profile, strategy), the full profile its cost is read from.

    Returns ``(shell, full)``: ``full[p, s]`` is a count vector of the full game (shape
    ``(P_reduced, S, S)``), all zeros where nobody plays ``s`` in reduced profile ``p``.
    """
    shell = _shell(game, counts)
    reduced = shell.counts
    full_players = np.array(game.role_players)
    small = np.array(counts)
    role = _role_of_strategy(game)
    width = game.num_strategies
    if kind == "hr":
        factor = (full_players // small)[role]
        expanded = reduced * factor
        full = np.repeat(expanded[:, None, :], width, axis=1)
    else:
        full = np.zeros((len(reduced), width, width), dtype=np.int64)
        for s in range(width):
            r = role[s]
            others = reduced - np.eye(width, dtype=np.int64)[s]
            factor = np.zeros(width, dtype=np.int64)
            for q in range(game.num_roles):
                if q == r:
                    factor[role == q] = (full_players[q] - 1) // (small[q] - 1) if small[q] > 1 else 0
                else:
                    factor[role == q] = full_players[q] // small[q]
            profile = others * factor
            profile[:, s] += 1
            full[:, s, :] = profile
    played = reduced > 0
    full = np.where(played[:, :, None], full, 0)
    return shell, full


def full_profiles_needed(game: RoleSymmetricGame, kind: Kind, reduced: Sequence[int]) -> np.ndarray:
    """The distinct full-game count profiles a reduction reads, shape ``(K, S)``, canonical order.

    These are the profiles to simulate when only the reduced game is wanted.
    """
    counts = check_reduction(game, kind, reduced)
    shell, full = _full_rows(game, kind, counts)
    played = shell.counts > 0
    needed = full[played]
    rows = np.unique(game.profile_indices(needed))
    return game.counts[rows].copy()


def reduce_game(game: RoleSymmetricGame, kind: Kind, reduced: Sequence[int]) -> RoleSymmetricGame:
    """The HR or DPR reduction of ``game`` to ``reduced`` players per role.

    ``game`` needs costs only for :func:`full_profiles_needed`; a reduced profile whose
    source profiles are missing is missing in the reduced game.
    """
    counts = check_reduction(game, kind, reduced)
    shell, full = _full_rows(game, kind, counts)
    played = shell.counts > 0
    costs = np.full(shell.counts.shape, np.nan)
    p_index, s_index = np.nonzero(played)
    rows = game.profile_indices(full[p_index, s_index])
    costs[p_index, s_index] = game.costs[rows, s_index]
    known = ~np.isnan(np.where(played, costs, 0.0)).any(axis=1)
    return RoleSymmetricGame(game.roles, counts, game.strategies, shell.counts[known], costs[known], title=game.title)


def expand_counts(game: RoleSymmetricGame, reduced_counts: np.ndarray) -> np.ndarray | None:
    """The full-game count profile a reduced count profile stands for (``c * N / n``), or None if not whole.

    ``game`` is the full game; ``reduced_counts`` a count vector of a reduction of it.
    """
    vector = np.asarray(reduced_counts, dtype=np.int64)
    role = _role_of_strategy(game)
    totals = np.add.reduceat(vector, list(game.role_starts[:-1]))
    full = np.array(game.role_players)
    scaled = vector * full[role]
    if (scaled % totals[role]).any():
        return None
    return scaled // totals[role]
