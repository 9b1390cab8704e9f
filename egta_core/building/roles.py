"""What a domain provides: a batch-first simulator and each player's roles.

Array conventions:

- a *state* is a float vector of length ``state_size``; a batch of states is an array
  ``(B, state_size)``. A domain whose episodes end early keeps a done flag inside the
  state and makes finished states absorbing (unchanged, zero cost);
- *roles* are integer indices into each player's role list; a batch of joint roles is an
  ``(B, N)`` integer array;
- :meth:`Simulator.advance` moves every state of a batch ``steps`` steps forward with each
  player holding its role, and returns the new states and each player's accumulated
  cost, ``(B, N)``, lower is better.

The protocols themselves live in :mod:`egta_core.contracts` (re-exported here). The builder
(:mod:`egta_core.building.builder`), not the domain, enumerates profiles and batches them;
:func:`egta_core.testing.check_simulator` checks a simulator against this contract.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from egta_core.contracts import Domain, Simulator, TerminalCost, implements

__all__ = ["Domain", "RoleSet", "Simulator", "terminal_costs"]


class RoleSet(tuple):
    """Each player's own role names: ``RoleSet([["leader", "follower"], ["scout"]])``.

    A tuple of tuples of strings, validated: every player has at least one role and no
    repeated names. Players may have different roles and different numbers of them.
    """

    def __new__(cls, roles: Sequence[Sequence[str]]) -> RoleSet:
        from egta_core.errors import EgtaError

        players = tuple(tuple(str(r) for r in player_roles) for player_roles in roles)
        if not players:
            raise EgtaError("a role set needs at least one player")
        for i, player_roles in enumerate(players):
            if not player_roles:
                raise EgtaError(f"player {i + 1} has no roles")
            if len(set(player_roles)) != len(player_roles):
                raise EgtaError(f"player {i + 1} has repeated role names: {list(player_roles)}")
        return super().__new__(cls, players)

    @property
    def sizes(self) -> tuple[int, ...]:
        """Number of roles of each player."""
        return tuple(len(r) for r in self)


def terminal_costs(simulator: Simulator, states: np.ndarray) -> np.ndarray:
    """The simulator's cost-to-go estimate at the end of a look-ahead, ``(B, N)`` (zeros if it has none)."""
    if not implements(simulator, TerminalCost):
        return np.zeros((len(states), simulator.num_players))
    return np.asarray(simulator.terminal_cost(states), dtype=float)
