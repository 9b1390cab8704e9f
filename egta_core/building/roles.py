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

__all__ = ["Domain", "RoleSet", "Simulator", "advance", "check_costs", "plugin_name", "terminal_costs"]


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


def plugin_name(obj: object) -> str:
    """How an error names a plugin's object: its class, with its module (``mypkg.sim.Walker``)."""
    kind = type(obj)
    return f"{kind.__module__}.{kind.__qualname__}"


def check_costs(owner: object, member: str, costs: object, rows: int, players: int) -> np.ndarray:
    """``costs`` as a float ``(rows, players)`` array, or a :class:`~egta_core.errors.PluginBugError` naming the
    plugin, the member and both shapes.

    Checked before any arithmetic: NumPy would broadcast a ``(B,)`` array of team costs into every player's
    column (a wrong game, not an error). Non-finite values pass: a failed profile, which the engine retries.
    """
    from egta_core.errors import PluginBugError

    try:
        array = np.asarray(costs)
    except Exception as error:  # a ragged list, an object that is no array
        raise PluginBugError(f"{plugin_name(owner)}.{member} returned costs numpy cannot read: {error}") from None
    if array.shape != (rows, players):
        raise PluginBugError(
            f"{plugin_name(owner)}.{member} returned costs of shape {array.shape}; expected (B, N) = "
            f"({rows}, {players}) for a batch of {rows} and {players} players"
        )
    if array.dtype.kind not in "fiu":
        raise PluginBugError(f"{plugin_name(owner)}.{member} returned costs of dtype {array.dtype}, not numbers")
    return array.astype(float, copy=False)


def advance(simulator: Simulator, states: np.ndarray, roles: np.ndarray, steps: int) -> tuple[np.ndarray, np.ndarray]:
    """``simulator.advance(states, roles, steps)`` with its answer checked at the boundary: states
    ``(B, state_size)`` and costs ``(B, N)`` numbers, or a :class:`~egta_core.errors.PluginBugError` (a
    plugin's bug: never retried, never a game). Every caller in the core advances through here."""
    from egta_core.errors import PluginBugError

    answer = simulator.advance(states, roles, steps)
    try:
        new_states, costs = answer
    except (TypeError, ValueError):
        raise PluginBugError(
            f"{plugin_name(simulator)}.advance returned {type(answer).__name__}, not a pair (states, costs)"
        ) from None
    batch = len(states)
    new_states = np.asarray(new_states)
    if new_states.shape != (batch, np.shape(states)[1]) or new_states.dtype.kind not in "fiu":
        raise PluginBugError(
            f"{plugin_name(simulator)}.advance returned states of shape {new_states.shape} ({new_states.dtype}); "
            f"expected (B, state_size) = ({batch}, {np.shape(states)[1]}) numbers"
        )
    return new_states.astype(float, copy=False), check_costs(simulator, "advance", costs, batch, simulator.num_players)


def terminal_costs(simulator: Simulator, states: np.ndarray) -> np.ndarray:
    """The simulator's cost-to-go estimate at the end of a look-ahead, ``(B, N)`` (zeros if it has none),
    checked like :func:`advance`'s costs."""
    players = simulator.num_players
    if not implements(simulator, TerminalCost):
        return np.zeros((len(states), players))
    return check_costs(simulator, "terminal_cost", simulator.terminal_cost(states), len(states), players)
