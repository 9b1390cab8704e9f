"""The :class:`Game` contract: what every game egtakit builds, reads, solves and reports implements.

Two kinds implement it, :class:`~egta_core.games.metagame.MetaGame` (N players, a cost tensor) and
:class:`~egta_core.games.role_symmetric.RoleSymmetricGame` (players grouped in roles; its "players"
are the roles, one mixture each). The core asks a game through these members, never its class:

- what it is: ``players``, ``strategies``, ``shape``, ``num_players``, ``num_profiles``, ``title``,
  and ``role_symmetric`` (whether a profile is a count of players per strategy — solvers take such
  games through ``solve_role_symmetric`` and answer with count profiles);
- what it knows: ``is_complete`` / ``require_complete``, ``cost_scale`` (every tolerance is relative
  to it), ``samples`` and ``sampled``;
- what a mixed profile is worth: ``mixed_profile``, ``deviation_costs``, ``expected_costs``,
  ``player_regrets``, ``regret``, ``social_cost``;
- its parts: ``pure_equilibria``, ``restrict``.

**Samples.** ``samples`` is every cost sample behind the game's costs
(:class:`~egta_core.games.samples.Samples`), or None for a game of exact costs; ``sampled`` is
whether any profile has two or more samples. Only a sampled game has noise an answer can be
uncertain about: a game with one sample per profile is reported like an exact one (no bootstrap
interval and no certified bound — one sample says nothing about the spread).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any, Protocol, runtime_checkable

if TYPE_CHECKING:
    import numpy as np

    from egta_core.games.samples import Samples


@runtime_checkable
class Game(Protocol):
    """A game egtakit can solve; see the module docstring for what each member means."""

    title: str
    #: Whether a profile is a count of players per strategy (a role-symmetric game).
    role_symmetric: bool

    @property
    def players(self) -> Sequence[str]:
        """The players' names (a role-symmetric game: its roles')."""
        ...

    @property
    def strategies(self) -> Sequence[Sequence[str]]:
        """Each player's (role's) strategy labels."""
        ...

    @property
    def shape(self) -> tuple[int, ...]:
        """Number of strategies of each player (role)."""
        ...

    @property
    def num_players(self) -> int:
        """Number of players (roles): the length of a mixed profile."""
        ...

    @property
    def num_profiles(self) -> int:
        """Number of pure profiles (count profiles)."""
        ...

    @property
    def is_complete(self) -> bool:
        """Whether every profile has costs."""
        ...

    @property
    def cost_scale(self) -> float:
        """The game's cost range; every tolerance on costs or regrets is relative to it."""
        ...

    @property
    def samples(self) -> Samples | None:
        """Every cost sample behind the costs; None for exact costs."""
        ...

    @property
    def sampled(self) -> bool:
        """Whether some profile has two or more samples (so answers have an interval and a bound)."""
        ...

    def require_complete(self, purpose: str = "this operation") -> None:
        """Raise :class:`~egta_core.errors.IncompleteGameError` naming ``purpose`` if a profile lacks costs."""
        ...

    def mixed_profile(self, profile: Any) -> list[np.ndarray]:
        """``profile`` checked and as one probability vector per player (role)."""
        ...

    def deviation_costs(self, profile: Any) -> list[np.ndarray]:
        """Each player's (role's) cost of each of its strategies against ``profile``."""
        ...

    def expected_costs(self, profile: Any) -> np.ndarray:
        """Each player's (role's) expected cost under ``profile``, shape ``(num_players,)``."""
        ...

    def player_regrets(self, profile: Any) -> np.ndarray:
        """Each player's (role's) gain from its best deviation, shape ``(num_players,)``."""
        ...

    def regret(self, profile: Any) -> float:
        """The largest gain any player (role) gets by deviating from ``profile``."""
        ...

    def social_cost(self, profile: Any) -> Any:
        """The players' summed expected cost under ``profile``."""
        ...

    def pure_equilibria(self, tolerance: float = ...) -> list[Any]:
        """Every pure equilibrium (a role-symmetric game: count profiles)."""
        ...

    def restrict(self, subsets: Sequence[Sequence[int | str]]) -> Game:
        """The game on each player's (role's) subset of strategies, by index or label."""
        ...


if TYPE_CHECKING:
    from typing_extensions import TypeIs  # typing.TypeIs from Python 3.13; only the type checker reads it

    from egta_core.games.metagame import MetaGame
    from egta_core.games.role_symmetric import RoleSymmetricGame


def is_role_symmetric(game: Game) -> TypeIs[RoleSymmetricGame]:
    """Whether ``game`` counts players per strategy (asked through the protocol, not the class)."""
    return bool(game.role_symmetric)


def is_normal_form(game: Game) -> TypeIs[MetaGame]:
    """Whether ``game`` is a normal-form game: one strategy per player in a profile."""
    return not game.role_symmetric
