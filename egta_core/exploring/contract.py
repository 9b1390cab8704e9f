"""The two contracts of the exploration loop: the table it reads and the oracle that proposes strategies.

The loop (:func:`egta_core.exploring.loop.double_oracle`) never reads a cost itself: it asks
an :class:`ExplorableTable` for the game restricted to the populations and for a player's expected cost
of chosen strategies against the others' mixture, and it asks a :class:`BestResponseOracle` which
strategy to try next. Whatever the oracle claims, the loop measures the proposed strategy's gain
through the table (the simulator), and it certifies an equilibrium of the whole game only when the
oracle declares itself ``exhaustive`` (it searched every strategy).

Tables built in: :class:`~egta_core.exploring.tables.CountingTable` (a complete game file),
:class:`~egta_core.exploring.tables.DomainTable` (a domain's role-sequence game, simulated as read),
:class:`~egta_core.exploring.tables.RoleSymmetricTable` (a role-symmetric game: one population per
role) and :class:`~egta_core.exploring.tables.FunctionTable` (strategies are parameter vectors of a
cost function: an open strategy set that grows as oracles add to it). Oracles built in:
``exhaustive`` and ``parametric`` (:mod:`egta_core.exploring.oracles`); a plugin adds its own through
the ``egta_register_oracles`` hook.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, Protocol, runtime_checkable

import numpy as np


@runtime_checkable
class ExplorableTable(Protocol):
    """What the loop reads: a game it may look at only through restricted games and deviation values."""

    #: player (or role) names
    players: tuple[str, ...]

    @property
    def strategies(self) -> tuple[tuple[str, ...], ...]:
        """Each player's strategy labels, every strategy known so far."""
        ...

    @property
    def shape(self) -> tuple[int, ...]:
        """Each player's number of strategies known so far (an open table grows)."""
        ...

    @property
    def total_cells(self) -> int:
        """Profiles of the largest game the table can evaluate (an open table: over the strategies so far)."""
        ...

    @property
    def cells(self) -> int:
        """Distinct profiles read so far (each one a simulation, or a cache hit)."""
        ...

    @property
    def scale(self) -> float:
        """The largest absolute cost read so far (ties are relative to it)."""
        ...

    @property
    def noise_bound(self) -> float:
        """A bound on every cost's sampling error read so far (0 for exact costs); widens the stop's band."""
        ...

    def restricted(self, populations: Sequence[Sequence[int]]) -> Any:
        """The game in which player ``i`` may use only ``populations[i]`` (in that order): a solver's input."""
        ...

    def values(self, player: int, mixed: Sequence[np.ndarray], candidates: Sequence[int]) -> np.ndarray:
        """Player ``player``'s expected cost of each of ``candidates`` while the others play ``mixed``."""
        ...

    def regret(self, mixed: Sequence[np.ndarray]) -> float:
        """The regret of ``mixed`` in the largest game the table can evaluate (NaN when it cannot)."""
        ...


@runtime_checkable
class BestResponseOracle(Protocol):
    """Proposes a player's next strategy against the others' restricted equilibrium.

    ``best_response`` returns a strategy index of ``table`` (an oracle on an open table may first add the
    strategy it found, with ``table.add``), or ``None`` when it has nothing to propose. Ties should go to
    ``population`` (a strategy already in it): at gain 0 an argmax is not a new strategy. The loop
    measures the proposal's gain through ``table``, never trusting a value the oracle computed.
    """

    #: the registry name
    name: str
    #: True when the oracle searches every strategy of the table (only then is a stop a certificate)
    exhaustive: bool

    def best_response(
        self, table: ExplorableTable, player: int, mixed: Sequence[np.ndarray], population: Sequence[int]
    ) -> int | None:
        """Player ``player``'s best strategy against ``mixed`` (one full-length vector per player)."""
        ...


__all__ = ["BestResponseOracle", "ExplorableTable"]
