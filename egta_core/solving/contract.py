"""The solver contract: what a solver plugin is, and what it returns.

A solver is any object with

- ``name: str`` and ``summary: str`` (one line, shown by ``egta solvers``);
- ``supports(game) -> bool``: whether it applies (2-player only, say);
- ``requirement: str``: what ``supports`` demands, in words (for the "unsupported"
  message);
- ``solve(game, *, seed, deadline) -> SolverOutput``: candidate mixed profiles;
- optionally ``prepare()``: one-off set-up (imports), run before the timed call
  (:class:`~egta_core.contracts.Preparable`), and ``prepare_for(game)``: set-up that depends
  on the game, run after it (:class:`~egta_core.contracts.PreparesForGame`);
- optionally ``concept``: the solution concept it computes
  (:class:`~egta_core.contracts.SolutionConcept`, default :data:`egta_core.solving.concepts.NASH`);
  ``converged`` is judged by that concept's gap, and Nash regret is reported for all.

``seed`` is an int for every random choice; ``deadline`` is a
:func:`time.monotonic` value (or ``None``) the solver should stop by. A solver that
cannot watch the clock itself sets ``checks_deadline = False``; :func:`run_solver`
then runs it in a child process it can stop.

Solvers never score themselves: :func:`run_solver` computes each profile's regret
and expected costs on the game, de-duplicates, and returns a :class:`SolverResult`,
so every solver is compared on the same footing.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Literal, Protocol, runtime_checkable

if TYPE_CHECKING:
    import numpy as np

    from egta_core.games.metagame import MetaGame

#: What :attr:`SolverResult.status` may be.
Status = Literal["ok", "not-converged", "timeout", "unsupported", "error"]
STATUSES: tuple[Status, ...] = ("ok", "not-converged", "timeout", "unsupported", "error")

#: Two equilibria closer than this (max-norm over all probabilities) are one.
DEDUPLICATION_DISTANCE = 1e-6
#: Default tolerance on regret for calling a profile an equilibrium.
EQUILIBRIUM_TOLERANCE = 1e-6


@dataclass
class SolverOutput:
    """What a solver returns: candidate profiles, before the core judges them.

    Attributes
    ----------
    profiles : list of mixed profiles
        Each a list of ``N`` probability vectors.
    converged : bool
        Whether the solver met its own stopping criterion (exact solvers: True).
    notes : list of str
        Warnings a user should see (non-convergence, degenerate game, ...).
    """

    profiles: list[list[np.ndarray]]
    converged: bool = True
    notes: list[str] = field(default_factory=list)
    #: Role-symmetric games only: pure count profiles (one count vector over all strategies each).
    count_profiles: list[np.ndarray] = field(default_factory=list)
    #: Joint distributions over pure profiles (each of shape ``game.shape``), for concepts whose answers
    #: are not products of mixtures (correlated equilibria).
    joint: list[np.ndarray] = field(default_factory=list)
    #: Pure answers in their cheap form: a ``(K, N)`` integer array, row ``k`` holding each player's
    #: strategy index (the one-hot profiles it stands for need not be built). The core checks each
    #: row is in range, de-duplicates and scores them by indexing the cost tensor.
    pure: np.ndarray | None = None

    @property
    def is_empty(self) -> bool:
        """Whether the output holds no answer at all (no profile, pure row, count profile or joint)."""
        return not (self.profiles or self.count_profiles or self.joint or (self.pure is not None and len(self.pure)))

    def all_profiles(self, shape: Sequence[int]) -> list[list[np.ndarray]]:
        """``profiles`` followed by the one-hot profile of every row of ``pure`` (for a game of ``shape``)."""
        if self.pure is None or not len(self.pure):
            return list(self.profiles)
        import numpy as np

        eyes = [np.eye(n) for n in shape]
        rows = np.asarray(self.pure).tolist()
        return list(self.profiles) + [[eyes[i][k] for i, k in enumerate(row)] for row in rows]


@runtime_checkable
class Solver(Protocol):
    """Structural type of a solver plugin; see the module docstring."""

    name: str
    summary: str
    requirement: str
    checks_deadline: bool

    def supports(self, game: MetaGame) -> bool:
        """Whether this solver can solve ``game``."""
        ...

    def solve(self, game: MetaGame, *, seed: int, deadline: float | None) -> SolverOutput:
        """Candidate equilibria of ``game``."""
        ...
