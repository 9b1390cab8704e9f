"""Utility designs: what each robot's meta-game charges it, all from one declared team objective.

The team objective ``J`` is the domain's (:class:`~egta_core.contracts.TeamObjective`; without one,
the sum of the players' costs), evaluated by :func:`team_objective`, which checks the plugin's
answer at the boundary. From the table of every profile's costs a planner builds the game it
solves with one of three designs:

``own``
    Each robot its own cost: the paper's design. Selfish robots may free-ride (following saves
    effort while teammates pull), so an equilibrium can cost the team more than its optimum.
``team``
    Every robot pays ``J``: an identical-interest game, hence an exact potential game with
    potential ``J``. Pure equilibria exist, and the team optimum (the profile of least ``J``) is
    one of them; selecting the equilibrium of least ``J`` — what every robot does — picks it
    whenever the full table is built.
``marginal``
    Robot ``i`` pays ``J(a) - J(a_i^0, a_-i)``, its marginal contribution to the team objective
    against a *null* strategy ``a_i^0`` (Wolpert and Tumer's wonderful-life utility). The
    subtracted term does not depend on ``a_i``, so the game is again an exact potential game
    with potential ``J`` (same equilibria guarantees as ``team``), while each robot's cost
    reflects what it changes. The null strategy is every segment in the player's *null role*
    (default its last role: ``follower`` in the transport domain), a strategy already in the
    table, so nothing extra is simulated.

Each design assumes every robot can evaluate ``J`` for every profile — the same model of the
world, not communication: each robot builds the whole table from what it observes, as in the paper.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Literal

import numpy as np

from egta_core.contracts import Domain, TeamObjective, implements
from egta_core.errors import EgtaError, PluginBugError
from egta_core.games.metagame import MetaGame

if TYPE_CHECKING:
    from egta_core.planning.exploration import ProfileOracle

#: The utility designs a planner takes.
Utility = Literal["own", "team", "marginal"]
UTILITIES: tuple[Utility, ...] = ("own", "team", "marginal")


def team_objective(domain: Domain, costs: np.ndarray) -> np.ndarray:
    """The domain's team objective ``J`` of each profile: ``costs`` ``(..., N)`` -> ``(...)``.

    A domain without :class:`~egta_core.contracts.TeamObjective` gets the sum of the players'
    costs. The plugin's answer is checked before it is used: a wrong shape, dtype or a non-finite
    value where every cost was finite is the plugin's bug (:class:`PluginBugError`), never
    broadcast into a game. NaN costs (a missing profile) give NaN.
    """
    costs = np.asarray(costs, dtype=float)
    players = len(domain.roles)
    if costs.ndim < 1 or costs.shape[-1] != players:
        raise EgtaError(f"team_objective needs costs of shape (..., {players}), got {costs.shape}")
    name = domain.name
    if not implements(domain, TeamObjective):
        return costs.sum(axis=-1)
    try:
        value = domain.team_objective(costs.copy())
    except EgtaError:
        raise
    except Exception as error:
        raise PluginBugError(f"domain {name!r}: team_objective raised {type(error).__name__}: {error}") from error
    answer = np.asarray(value)
    if answer.shape != costs.shape[:-1] or not np.issubdtype(answer.dtype, np.number):
        raise PluginBugError(
            f"domain {name!r}: team_objective returned {answer.dtype} of shape {answer.shape} for costs of "
            f"shape {costs.shape}; it must return one number per profile, shape {costs.shape[:-1]}"
        )
    answer = answer.astype(float)
    known = np.isfinite(costs).all(axis=-1)
    if not np.isfinite(answer[known]).all():
        raise PluginBugError(f"domain {name!r}: team_objective returned a non-finite value for finite costs")
    return np.where(known, answer, np.nan)


def null_strategies(domain: Domain, k: int, null_role: str | None = None) -> list[int]:
    """Each player's null strategy: every one of its ``k`` segments in ``null_role`` (default: its last role)."""
    out = []
    for player, roles in enumerate(domain.roles):
        role = roles[-1] if null_role is None else null_role
        if role not in roles:
            raise EgtaError(f"null role {role!r} is not a role of player {player + 1} (its roles: {', '.join(roles)})")
        index, size = list(roles).index(role), len(roles)
        out.append(sum(index * size ** (k - 1 - d) for d in range(k)))
    return out


def utility_game(game: MetaGame, utility: Utility, objective: np.ndarray, null: Sequence[int] = ()) -> MetaGame:
    """The game a robot solves under ``utility``, from ``game`` (each player's own costs) and ``J``.

    ``objective`` is ``J`` of every profile, shape ``game.shape``; ``null`` each player's null
    strategy (``marginal`` only). ``own`` returns ``game`` itself; the others a game of the same
    strategies without samples (the planner solves the transformed means).
    """
    if utility not in UTILITIES:
        raise EgtaError(f"unknown utility {utility!r}; use one of {', '.join(UTILITIES)}")
    if utility == "own":
        return game
    objective = np.asarray(objective, dtype=float)
    if objective.shape != game.shape:
        raise EgtaError(f"the team objective has shape {objective.shape}; the game needs {game.shape}")
    n = game.num_players
    if utility == "team":
        costs = np.repeat(objective[..., None], n, axis=-1)
    else:
        if len(null) != n:
            raise EgtaError(f"marginal utility needs one null strategy per player ({n}), got {len(null)}")
        columns = []
        for i, a0 in enumerate(null):
            if not 0 <= a0 < game.shape[i]:
                raise EgtaError(f"null strategy {a0} of player {i + 1} is outside its {game.shape[i]} strategies")
            without = np.take(objective, [a0], axis=i)  # J(a_i^0, a_-i), broadcast over a_i
            columns.append(objective - without)
        costs = np.stack(columns, axis=-1)
    title = f"{game.title} ({utility} utility)" if game.title else f"{utility} utility"
    return MetaGame(costs, game.strategies, game.players, title)


def expected_objective(objective: np.ndarray, strategies: Sequence[np.ndarray]) -> float:
    """``J`` in expectation under independent mixed strategies (one probability vector per player)."""
    value = np.asarray(objective, dtype=float)
    for axis in range(len(strategies) - 1, -1, -1):
        value = np.tensordot(value, np.asarray(strategies[axis], dtype=float), axes=([axis], [0]))
    return float(value)


class UtilityOracle:
    """A :class:`~egta_core.planning.exploration.ProfileOracle` seen through a utility design.

    ``costs(profiles)`` gives each player's utility-design cost of each profile (``marginal`` asks
    the oracle for the null-substituted profiles too: exploration does not have the whole table);
    ``objective(profiles)`` gives ``J``, for selection.
    """

    def __init__(self, oracle: ProfileOracle, domain: Domain, utility: Utility, null: Sequence[int] = ()) -> None:
        if utility not in UTILITIES:
            raise EgtaError(f"unknown utility {utility!r}; use one of {', '.join(UTILITIES)}")
        self.oracle, self.domain, self.utility, self.null = oracle, domain, utility, list(null)
        self.strategies = oracle.strategies
        self.num_players = oracle.num_players

    @property
    def evaluated(self) -> int:
        """Distinct profiles the underlying oracle knows."""
        return self.oracle.evaluated

    @property
    def simulated(self) -> int:
        """Profiles the underlying oracle simulated."""
        return self.oracle.simulated

    def objective(self, profiles: Sequence[tuple[int, ...]]) -> np.ndarray:
        """``J`` of each profile ``(P,)``."""
        return team_objective(self.domain, self.oracle.costs(profiles))

    def costs(self, profiles: Sequence[tuple[int, ...]]) -> np.ndarray:
        """Each player's cost under the design, ``(P, N)``."""
        own = self.oracle.costs(profiles)
        if self.utility == "own":
            return own
        objective = team_objective(self.domain, own)
        n = self.num_players
        if self.utility == "team":
            return np.repeat(objective[:, None], n, axis=1)
        out = np.empty((len(profiles), n))
        for i, a0 in enumerate(self.null):
            swapped = [tuple(p[:i]) + (a0,) + tuple(p[i + 1 :]) for p in profiles]
            out[:, i] = objective - self.objective(swapped)
        return out
