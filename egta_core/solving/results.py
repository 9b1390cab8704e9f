"""What the core returns for a solver's answer: each profile scored (:class:`Equilibrium`) and the
verdict on the whole run (:class:`SolverResult`)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from egta_core.solving.contract import Status


@dataclass(frozen=True)
class Equilibrium:
    """One mixed profile, scored by the core.

    Attributes
    ----------
    strategies : tuple of numpy.ndarray
        One probability vector per player, in the game's label order.
    costs : numpy.ndarray
        Each player's expected cost, shape ``(N,)``.
    player_regrets : numpy.ndarray
        Each player's gain from its best deviation, shape ``(N,)``.
    regret : float
        ``max(player_regrets)`` (Nash regret, whatever the solver's concept).
    concept_gap : float
        The gap under the solver's solution concept; for Nash, ``regret`` divided by the game's
        cost range (:attr:`MetaGame.cost_scale`), so it does not change when costs are scaled.
    counts : numpy.ndarray or None
        Role-symmetric games: the count profile of a pure answer (``strategies`` then hold each
        role's shares, counts divided by the role's players); None for mixtures.
    full_regret : float
        Regret in the full game when the game solved is a reduction of it
        (``run_solver(..., full_game=...)``); NaN otherwise.
    regret_interval : tuple of float or None
        A sampled game (:attr:`MetaGame.samples`): the bootstrap percentile interval of the regret
        in the true game (:func:`egta_core.games.samples.bootstrap_regret`); None otherwise.
    regret_bound : float
        A sampled game: ``regret + 2 epsilon``, a bound on the true regret that holds with the
        result's confidence (:attr:`SolverResult.epsilon`, Hoeffding); NaN otherwise.
    joint : numpy.ndarray or None
        A joint answer (:attr:`SolverOutput.joint`, correlated equilibria): the distribution over pure
        profiles, shape ``game.shape``. Then ``strategies`` are its marginals, ``costs`` the expected
        costs under it, and ``regret`` / ``player_regrets`` the Nash regret of the product of the
        marginals (0 only if that product is a Nash equilibrium); ``concept_gap`` is the concept's.

    In a role-symmetric game the "players" are the roles: one entry of ``strategies``,
    ``costs`` (per player of the role) and ``player_regrets`` per role.
    """

    strategies: tuple[np.ndarray, ...]
    costs: np.ndarray
    player_regrets: np.ndarray
    regret: float
    concept_gap: float = float("nan")
    counts: np.ndarray | None = None
    full_regret: float = float("nan")
    regret_interval: tuple[float, float] | None = None
    regret_bound: float = float("nan")
    joint: np.ndarray | None = None

    @property
    def is_pure(self) -> bool:
        """Whether every player puts all its weight on one strategy (a count profile is pure)."""
        if self.counts is not None:
            return True
        return all(np.isclose(s.max(), 1.0, atol=1e-9) for s in self.strategies)

    def pure_profile(self) -> tuple[int, ...]:
        """The most likely strategy of each player."""
        return tuple(int(np.argmax(s)) for s in self.strategies)


@dataclass
class SolverResult:
    """A solver's judged answer on one game.

    ``status`` is one of :data:`STATUSES`: ``"ok"``, ``"not-converged"``, ``"timeout"``,
    ``"unsupported"``, ``"error"``; ``concept`` names the solution concept the answers
    were judged by (``"nash"`` unless the solver declares another).
    """

    solver: str
    equilibria: list[Equilibrium]
    converged: bool
    seconds: float
    status: Status = "ok"
    message: str = ""
    notes: list[str] = field(default_factory=list)
    concept: str = "nash"
    #: A sampled game: the bound on every mean cost's error (Hoeffding) at ``confidence``; NaN otherwise.
    epsilon: float = float("nan")
    #: The confidence of ``epsilon`` and of each equilibrium's ``regret_interval``.
    confidence: float = float("nan")
