"""The solver contract, and the one place where every solver's answer is judged.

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
  (:class:`~egta_core.contracts.SolutionConcept`, default :data:`egta_core.concepts.NASH`);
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

import dataclasses
import multiprocessing
import time
import traceback
from collections.abc import Iterator, Sequence
from dataclasses import MISSING, dataclass, field, fields
from typing import Literal, Protocol, runtime_checkable

import numpy as np

from egta_core.concepts import NASH
from egta_core.contracts import (
    DeclaresConcept,
    Preparable,
    PreparesForGame,
    SolutionConcept,
    SolvesRoleSymmetric,
    StreamsAnswers,
    implements,
)
from egta_core.errors import EgtaError, InvalidProfileError
from egta_core.game import MetaGame
from egta_core.pure_scoring import OUT_OF_RANGE, SCORED, in_range, score_rows
from egta_core.rsgame import RoleSymmetricGame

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
        in the true game (:func:`egta_core.samples.bootstrap_regret`); None otherwise.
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


def solution_concept(solver: object) -> SolutionConcept:
    """The concept ``solver`` declares (:class:`~egta_core.contracts.DeclaresConcept`), else Nash."""
    if not implements(solver, DeclaresConcept):
        return NASH
    if not implements(solver.concept, SolutionConcept):
        raise EgtaError(f"solver's concept {solver.concept!r} is not a SolutionConcept (name and gap(game, profile))")
    return solver.concept


def score_counts(game: RoleSymmetricGame, counts: np.ndarray) -> Equilibrium:
    """Score a pure count profile of a role-symmetric game: each role's mean cost and regret."""
    vector = np.asarray(counts)
    regrets = game.count_regrets(vector)
    costs = game.count_costs(vector)
    shares = tuple(vector[game.role_slice(r)] / game.role_players[r] for r in range(game.num_roles))
    frozen = vector.astype(np.int64).copy()
    for array in (*shares, costs, regrets, frozen):
        array.flags.writeable = False
    regret = float(regrets.max())
    return Equilibrium(shares, costs, regrets, regret, regret / game.cost_scale, counts=frozen)


def score_in_full_game(equilibrium: Equilibrium, full_game: RoleSymmetricGame) -> Equilibrium:
    """``equilibrium`` (of a reduction of ``full_game``) with its regret in the full game.

    A mixture is scored as it is; a count profile as the full profile it stands for (counts
    times ``N_r / n_r``), NaN when that is not whole.
    """
    from egta_core.reductions import expand_counts

    if equilibrium.counts is None:
        full = full_game.regret(list(equilibrium.strategies))
    else:
        expanded = expand_counts(full_game, equilibrium.counts)
        full = float("nan") if expanded is None else float(full_game.count_regrets(expanded).max())
    return dataclasses.replace(equilibrium, full_regret=float(full))


def score_profile(game: MetaGame, profile: Sequence[np.ndarray], concept: SolutionConcept = NASH) -> Equilibrium:
    """Validate one profile and compute its expected costs, regrets and gap under ``concept``."""
    mixed = game.mixed_profile(profile)
    deviations = game.deviation_costs(mixed)
    costs = np.array([d @ m for d, m in zip(deviations, mixed, strict=True)])
    regrets = np.array([max(0.0, float(c - d.min())) for c, d in zip(costs, deviations, strict=True)])
    for array in (*mixed, costs, regrets):
        array.flags.writeable = False
    regret = float(regrets.max())
    gap = regret / game.cost_scale if concept is NASH or concept.name == "nash" else float(concept.gap(game, mixed))
    return Equilibrium(tuple(mixed), costs, regrets, regret, gap)


def deduplicate(
    equilibria: Sequence[Equilibrium], distance: float = DEDUPLICATION_DISTANCE, deadline: float | None = None
) -> list[Equilibrium]:
    """Merge profiles closer than ``distance`` (max-norm), keeping the lowest-regret one.

    The survivors keep the order in which their groups first appeared. Near-pure profiles
    (every probability within ``distance`` of 0 or 1) are merged by hashing their pure
    profile — thousands of them in linear time; the others are compared with the survivors
    near them (all survivors at once when there are few, a k-d tree's neighbours otherwise).
    Raises :class:`TimeoutError` if ``deadline`` passes.
    """
    if len(equilibria) < 2:
        return list(equilibria)
    flat = np.array([np.concatenate(e.strategies) for e in equilibria])
    regrets = np.array([e.regret for e in equilibria])
    order = np.lexsort((np.arange(len(equilibria)), regrets))  # lowest regret first, then first seen
    near_pure = (np.minimum(flat, 1.0 - flat) <= distance).all(axis=1)
    group = np.empty(len(equilibria), dtype=np.int64)  # index of the survivor each profile merged into
    by_pure: dict[bytes, int] = {}
    kept_mixed: list[int] = []
    mixed_rows = np.flatnonzero(~near_pure)
    # many mixed profiles: a k-d tree (max-norm balls) finds each one's neighbours, instead of comparing it
    # with every survivor
    tree = None
    if len(mixed_rows) > 64:
        from scipy.spatial import cKDTree

        tree = cKDTree(flat[mixed_rows])
    survivor = np.zeros(len(equilibria), dtype=bool)
    for count, k in enumerate(order):
        if deadline is not None and count % 256 == 0 and time.monotonic() > deadline:
            raise TimeoutError
        if near_pure[k]:
            key = (flat[k] > 0.5).tobytes()
            group[k] = by_pure.setdefault(key, int(k))
            continue
        if tree is not None:
            near = mixed_rows[tree.query_ball_point(flat[k], r=distance, p=np.inf)]
            candidates = near[survivor[near]]
        else:
            candidates = np.array(kept_mixed, dtype=np.int64)
        if len(candidates):
            gaps = np.abs(flat[candidates] - flat[k]).max(axis=1)
            closest = int(np.argmin(gaps))
            if gaps[closest] <= distance:
                group[k] = int(candidates[closest])
                continue
        kept_mixed.append(int(k))
        survivor[k] = True
        group[k] = k
    first_seen: dict[int, int] = {}
    for k in range(len(equilibria)):
        first_seen.setdefault(int(group[k]), k)
    return [equilibria[j] for j in sorted(first_seen, key=first_seen.__getitem__)]


#: A returned probability below ``-NEGATIVE_TOLERANCE`` makes the profile invalid.
NEGATIVE_TOLERANCE = 1e-12
#: A returned mixture whose probabilities sum farther than this from 1 is invalid.
SUM_TOLERANCE = 1e-9


def validate_profiles(
    game: MetaGame, profiles: Sequence[Sequence[np.ndarray]]
) -> tuple[list[list[np.ndarray]], list[str]]:
    """The valid profiles (clipped at 0 and renormalised) and a reason for each invalid one.

    Valid: one finite vector per player of that player's length, no entry below
    ``-NEGATIVE_TOLERANCE``, summing to 1 within ``SUM_TOLERANCE`` — the core never trusts a
    solver's probabilities (Gambit's ``lcp`` once returned a -1e-4 probability with regret 4e-16).
    """
    stacked, reasons = _stack_valid(game, profiles)
    count = len(stacked[0]) if stacked else 0
    return [[x[k] for x in stacked] for k in range(count)], reasons


def _stack_valid(game: MetaGame, profiles: Sequence[Sequence[np.ndarray]]) -> tuple[list[np.ndarray], list[str]]:
    """:func:`validate_profiles` as one ``(K_valid, |S_i|)`` array per player, checked all at once."""
    players = game.num_players
    if not profiles:
        return [np.empty((0, n)) for n in game.shape], []
    reasons: dict[int, str] = {}
    stacked: list[np.ndarray] = []
    try:  # the usual case, every entry of the right shape: one array per player, no loop over profiles
        if any(len(p) != players for p in profiles):
            raise ValueError
        for i, n in enumerate(game.shape):
            x = np.array([p[i] for p in profiles], dtype=float)
            if x.shape != (len(profiles), n):
                raise ValueError
            stacked.append(x)
        shaped = list(range(len(profiles)))
        quick = _all_valid(stacked)
        if quick is not None:  # every profile valid: checked with a handful of calls for all players at once
            return quick, []
    except (ValueError, TypeError):
        shaped = []
        for k, profile in enumerate(profiles):
            if len(profile) != players:
                reasons[k] = f"profile {k}: {len(profile)} strategies for {players} players"
                continue
            for i, (entry, size) in enumerate(zip(profile, game.shape, strict=True)):
                if np.shape(entry) != (size,):
                    reasons[k] = f"profile {k}: player {game.players[i]!r} has shape {np.shape(entry)}, not ({size},)"
                    break
            else:
                shaped.append(k)
        stacked = [
            np.array([profiles[k][i] for k in shaped], dtype=float).reshape(len(shaped), n)
            for i, n in enumerate(game.shape)
        ]
    bad = np.zeros(len(shaped), dtype=bool)
    for i, x in enumerate(stacked):
        finite = np.isfinite(x).all(axis=1)
        lowest = np.where(finite, x.min(axis=1, initial=np.inf), -np.inf)
        sums = x.sum(axis=1)
        for row in np.flatnonzero(~bad & ((lowest < -NEGATIVE_TOLERANCE) | (np.abs(sums - 1.0) > SUM_TOLERANCE))):
            who = f"profile {shaped[row]}: player {game.players[i]!r}"
            if not finite[row]:
                reasons[shaped[row]] = f"{who} has a non-finite probability"
            elif lowest[row] < -NEGATIVE_TOLERANCE:
                reasons[shaped[row]] = f"{who} has probability {lowest[row]:.3g} < 0"
            else:
                reasons[shaped[row]] = f"{who}'s probabilities sum to {sums[row]:.12g}"
            bad[row] = True
    keep = ~bad
    out = []
    for x in stacked:
        if bad.any():
            x = x[keep]
        if (x < 0).any() or (np.abs(x.sum(axis=1) - 1.0) > 0).any():
            x = np.clip(x, 0.0, None)
            x /= x.sum(axis=1, keepdims=True)
        out.append(x)
    return out, [reasons[k] for k in sorted(reasons)]


def _all_valid(stacked: list[np.ndarray]) -> list[np.ndarray] | None:
    """The arrays, clipped and renormalised, if every row of every player is valid; else None.

    A handful of calls for all players at once: a NaN makes the least entry NaN and an infinity
    makes a sum infinite, so both fail the two comparisons without a separate finiteness check.
    """
    flat = np.concatenate(stacked, axis=1) if len(stacked) > 1 else stacked[0]
    if not flat.size:
        return None
    starts = [0]
    for x in stacked[:-1]:
        starts.append(starts[-1] + x.shape[1])
    lowest = float(flat.min())
    error = float(np.abs(np.add.reduceat(flat, starts, axis=1) - 1.0).max())
    if not (lowest >= -NEGATIVE_TOLERANCE and error <= SUM_TOLERANCE):
        return None
    if lowest >= 0 and error == 0:
        return stacked
    out = []
    for x in stacked:
        x = np.clip(x, 0.0, None)
        x /= x.sum(axis=1, keepdims=True)
        out.append(x)
    return out


def score_profiles(
    game: MetaGame, profiles: Sequence[Sequence[np.ndarray]], concept: SolutionConcept = NASH
) -> list[Equilibrium]:
    """Score valid profiles in one batch: pure ones by indexing the cost tensor, mixed ones by one
    batched contraction per player (see :func:`score_profile` for one profile)."""
    if not profiles:
        return []
    game.require_complete("scoring profiles")
    stacked = [np.array([p[i] for p in profiles], dtype=float) for i in range(game.num_players)]
    return _score_stacked(game, stacked, concept)


def _score_stacked(game: MetaGame, stacked: list[np.ndarray], concept: SolutionConcept) -> list[Equilibrium]:
    """:func:`score_profiles` on one ``(K, |S_i|)`` array per player."""
    count = len(stacked[0])
    if not count:
        return []
    owned = [np.array(x) for x in stacked]
    if all(float(x.max(axis=1).min()) == 1.0 for x in stacked):  # every profile pure: scored by indexing
        rows = np.stack([np.argmax(x, axis=1) for x in stacked], axis=1)
        _, costs, regrets, worst = score_rows(game.costs, game.flat_strides, rows)
        return _equilibria(game, owned, costs, regrets, concept, worst)
    from egta_core.game import deviation_costs

    players = len(stacked)
    costs = np.empty((count, players))
    regrets = np.empty((count, players))
    for i, (d, x) in enumerate(zip(deviation_costs(game.costs, stacked), stacked, strict=True)):
        costs[:, i] = (d * x).sum(axis=1)
        regrets[:, i] = d.min(axis=1)
    np.subtract(costs, regrets, out=regrets)
    np.maximum(regrets, 0.0, out=regrets)
    return _equilibria(game, owned, costs, regrets, concept)


def _equilibria(
    game: MetaGame,
    owned: list[np.ndarray],
    costs: np.ndarray,
    regrets: np.ndarray,
    concept: SolutionConcept,
    largest: np.ndarray | None = None,
) -> list[Equilibrium]:
    """One :class:`Equilibrium` per row, sharing read-only arrays (rows are views: no copy per profile);
    ``largest``: each row's largest regret, if known."""
    for array in (*owned, costs, regrets):
        array.flags.writeable = False  # a view of a read-only array stays read-only
    worst = (regrets.max(axis=1) if largest is None else largest).tolist()
    if concept is NASH or concept.name == "nash":
        scale = game.cost_scale
        gaps = [regret / scale for regret in worst]
    else:
        gaps = [float(concept.gap(game, [x[k] for x in owned])) for k in range(len(worst))]
    return [
        _scored(strategies, cost, regret, largest, gap)
        for strategies, cost, regret, largest, gap in zip(
            zip(*owned, strict=True), costs, regrets, worst, gaps, strict=True
        )
    ]


_EQUILIBRIUM_DEFAULTS = {f.name: f.default for f in fields(Equilibrium) if f.default is not MISSING}


def _scored(
    strategies: tuple[np.ndarray, ...], costs: np.ndarray, regrets: np.ndarray, regret: float, gap: float
) -> Equilibrium:
    """``Equilibrium(strategies, costs, regrets, regret, gap)`` without the frozen dataclass's per-field
    ``object.__setattr__`` (a quarter of the time; many answers are scored per replan)."""
    equilibrium = object.__new__(Equilibrium)
    state = equilibrium.__dict__
    state.update(_EQUILIBRIUM_DEFAULTS)
    state["strategies"] = strategies
    state["costs"] = costs
    state["player_regrets"] = regrets
    state["regret"] = regret
    state["concept_gap"] = gap
    return equilibrium


def _pure_rows(game: MetaGame, pure: np.ndarray | None) -> tuple[np.ndarray, list[str]]:
    """:attr:`SolverOutput.pure` as a C-contiguous int64 ``(K, N)`` array, or no rows and the reason.

    Only the form is checked here; the range (every index names a strategy) is checked where the
    rows are scored (:func:`egta_core.pure_scoring.score_rows`) or by :func:`_in_range`.
    """
    players = game.num_players
    if pure is None:
        return np.empty((0, players), dtype=np.int64), []
    array = pure if type(pure) is np.ndarray else np.asarray(pure)
    if array.ndim != 2 or array.shape[1] != players:
        return np.empty((0, players), dtype=np.int64), [
            f"the pure answers have shape {array.shape}, not (K, {players})"
        ]
    if array.dtype.kind not in "iu":
        if array.dtype.kind != "f" or not np.isfinite(array).all() or (array != np.round(array)).any():
            return np.empty((0, players), dtype=np.int64), ["the pure answers are not whole strategy indices"]
    if array.dtype != np.int64 or not array.flags.c_contiguous:
        array = np.ascontiguousarray(array, dtype=np.int64)  # huge unsigned indices turn negative: out of range
    return array, []


def _out_of_range(game: MetaGame, rows: np.ndarray, bad: np.ndarray) -> list[str]:
    """A reason for each row marked in ``bad``."""
    return [
        f"pure answer {k}: {rows[k].tolist()} names a strategy outside the game's {list(game.shape)}"
        for k in np.flatnonzero(bad)
    ]


def _in_range(game: MetaGame, rows: np.ndarray) -> tuple[np.ndarray, list[str]]:
    """The rows that name a strategy of every player, and a reason for each other row."""
    within = in_range(rows, game.shape)
    if within.all():
        return rows, []
    return rows[within], _out_of_range(game, rows, ~within)


#: Read-only one-hot vectors by game shape: a pure answer's strategies (shared, never copied per answer).
_UNIT_VECTORS: dict[tuple[int, ...], list[list[np.ndarray]]] = {}


def _units(shape: tuple[int, ...]) -> list[list[np.ndarray]]:
    """Per player, its ``|S_i|`` one-hot vectors, read-only (made once per shape)."""
    units = _UNIT_VECTORS.get(shape)
    if units is None:
        units = []
        for n in shape:
            eye = np.eye(n)
            eye.flags.writeable = False
            units.append(list(eye))
        _UNIT_VECTORS[shape] = units
    return units


def _score_pure_rows(game: MetaGame, rows: np.ndarray, concept: SolutionConcept) -> tuple[list[Equilibrium], list[str]]:
    """Score pure rows (:func:`_pure_rows`) in one pass: out-of-range rows dropped with a reason each,
    repeated rows merged (the first kept); an :class:`Equilibrium` per remaining row."""
    status, costs, regrets, worst = score_rows(game.costs, game.flat_strides, rows, merge=True)
    reasons: list[str] = []
    if len(costs) < len(rows):  # some row out of range or repeated
        reasons = _out_of_range(game, rows, status == OUT_OF_RANGE)
        rows = rows[status == SCORED]
    if not len(rows):
        return [], reasons
    costs.flags.writeable = False  # its rows are views: read-only too
    regrets.flags.writeable = False
    largest = worst.tolist()
    units = _units(game.shape)
    strategies: list[tuple[np.ndarray, ...]]
    if len(units) == 2:  # the common case without the generic loop's tuple building
        first, second = units
        strategies = [(first[a], second[b]) for a, b in rows.tolist()]
    else:
        strategies = [tuple(map(list.__getitem__, units, row)) for row in rows.tolist()]
    if concept is NASH or concept.name == "nash":
        scale = game.cost_scale
        gaps = [regret / scale for regret in largest]
    else:
        gaps = [float(concept.gap(game, list(profile))) for profile in strategies]
    return [
        _scored(profile, cost, regret, top, gap)
        for profile, cost, regret, top, gap in zip(strategies, costs, regrets, largest, gaps, strict=True)
    ], reasons


def _distinct(equilibria: list[Equilibrium], distance: float = DEDUPLICATION_DISTANCE) -> list[Equilibrium]:
    """Joint answers with no earlier one within ``distance`` (max-norm over the joint distribution)."""
    kept: list[Equilibrium] = []
    for e in equilibria:
        assert e.joint is not None
        if not any(np.abs(e.joint - k.joint).max() <= distance for k in kept if k.joint is not None):
            kept.append(e)
    return kept


def _validate_joint(game: MetaGame, joints: Sequence[np.ndarray]) -> tuple[list[np.ndarray], list[str]]:
    """Joint distributions that are valid (shape, finite, >= -1e-12, sum 1 within 1e-9), clipped; and reasons."""
    valid, reasons = [], []
    for k, entry in enumerate(joints):
        joint = np.asarray(entry, dtype=float)
        if joint.shape != game.shape:
            reasons.append(f"joint distribution {k} has shape {joint.shape}, not {game.shape}")
        elif not np.isfinite(joint).all():
            reasons.append(f"joint distribution {k} has a non-finite probability")
        elif joint.min() < -NEGATIVE_TOLERANCE:
            reasons.append(f"joint distribution {k} has probability {joint.min():.3g} < 0")
        elif abs(joint.sum() - 1.0) > SUM_TOLERANCE:
            reasons.append(f"joint distribution {k}'s probabilities sum to {joint.sum():.12g}")
        else:
            clipped = np.clip(joint, 0.0, None)
            valid.append(clipped / clipped.sum())
    return valid, reasons


def score_joint(game: MetaGame, joint: np.ndarray, concept: SolutionConcept) -> Equilibrium:
    """Score a joint distribution: its marginals' Nash regret, its expected costs, the concept's gap."""
    players = game.num_players
    marginals = [joint.sum(axis=tuple(j for j in range(players) if j != i)) for i in range(players)]
    product = _score_stacked(game, [m[None, :] for m in marginals], NASH)[0]
    costs = np.array([float((joint * game.costs[..., i]).sum()) for i in range(players)])
    frozen = joint.copy()
    for array in (costs, frozen):
        array.flags.writeable = False
    gap = float(concept.gap(game, frozen))  # type: ignore[arg-type]  # joint concepts take the distribution itself
    return dataclasses.replace(product, costs=costs, concept_gap=gap, joint=frozen)


def _score_and_merge(
    game: MetaGame, profiles: Sequence[Sequence[np.ndarray]], concept: SolutionConcept, deadline: float | None
) -> list[Equilibrium]:
    """Score every profile in batches and de-duplicate, checking ``deadline`` (raises TimeoutError)."""
    scored: list[Equilibrium] = []
    if isinstance(game, RoleSymmetricGame):  # role mixtures: one at a time, by the game's own methods
        for count, profile in enumerate(profiles):
            if deadline is not None and count % 64 == 0 and time.monotonic() > deadline:
                raise TimeoutError
            scored.append(score_profile(game, profile, concept))
        return deduplicate(scored, deadline=deadline)
    stacked, _ = _stack_valid(game, profiles)  # run_solver has reported the invalid ones already
    return _merge_stacked(game, stacked, concept, deadline)


def _merge_stacked(
    game: MetaGame, stacked: list[np.ndarray], concept: SolutionConcept, deadline: float | None
) -> list[Equilibrium]:
    """Score validated profiles (one array per player) in batches of 4096, then de-duplicate."""
    scored: list[Equilibrium] = []
    batch = 4096
    for start in range(0, len(stacked[0]), batch):
        if deadline is not None and start and time.monotonic() > deadline:
            raise TimeoutError
        scored += _score_stacked(game, [x[start : start + batch] for x in stacked], concept)
    return deduplicate(scored, deadline=deadline)


def _score_output(
    game: MetaGame | RoleSymmetricGame, output: SolverOutput, concept: SolutionConcept, deadline: float | None
) -> list[Equilibrium]:
    """Score a solver's mixtures and (role-symmetric games) count profiles."""
    if not isinstance(game, RoleSymmetricGame):
        if output.count_profiles:
            raise InvalidProfileError("count profiles are for role-symmetric games only")
        return _score_and_merge(game, output.profiles, concept, deadline)
    scored = [score_counts(game, c) for c in _unique_counts(output.count_profiles)]
    return scored + _score_and_merge(game, output.profiles, concept, deadline)  # type: ignore[arg-type]


def _unique_counts(counts: Sequence[np.ndarray]) -> list[np.ndarray]:
    seen: dict[bytes, np.ndarray] = {}
    for vector in counts:
        array = np.asarray(vector)
        if array.size and (array != np.round(array)).any():
            raise InvalidProfileError(f"a count profile must hold whole numbers; got {array.tolist()}")
        seen.setdefault(array.astype(np.int64).tobytes(), array.astype(np.int64))
    return list(seen.values())


def _call(solver: Solver, game: MetaGame | RoleSymmetricGame, seed: int, deadline: float | None) -> SolverOutput:
    if isinstance(game, RoleSymmetricGame):
        return solver.solve_role_symmetric(game, seed=seed, deadline=deadline)  # type: ignore[attr-defined]
    return solver.solve(game, seed=seed, deadline=deadline)


def _child(solver: Solver, game: MetaGame | RoleSymmetricGame, seed: int, connection) -> None:
    try:
        output = _call(solver, game, seed, None)
        connection.send(("ok", output))
    except EgtaError as error:
        connection.send(("egta-error", str(error)))
    except BaseException as error:  # report anything, the parent decides
        connection.send(("error", f"{type(error).__name__}: {error}\n{traceback.format_exc()}"))
    finally:
        connection.close()


def _solve_in_child(
    solver: Solver, game: MetaGame | RoleSymmetricGame, seed: int, time_limit: float
) -> SolverOutput | None:
    """Run ``solver`` in a forked process; None if it did not finish in ``time_limit``."""
    context = multiprocessing.get_context("fork")
    receive, send = context.Pipe(duplex=False)
    process = context.Process(target=_child, args=(solver, game, seed, send), daemon=True)
    process.start()
    send.close()
    try:
        if not receive.poll(time_limit):
            return None
        try:
            kind, payload = receive.recv()
        except EOFError:
            raise RuntimeError(f"solver {solver.name!r} died (exit code {process.exitcode})") from None
    finally:
        if process.is_alive():
            process.kill()
        process.join()
        receive.close()
    if kind == "ok":
        return payload
    if kind == "egta-error":
        raise EgtaError(payload)
    raise RuntimeError(payload)


def run_solver(
    solver: Solver,
    game: MetaGame | RoleSymmetricGame,
    *,
    seed: int = 0,
    time_limit: float | None = None,
    tolerance: float = EQUILIBRIUM_TOLERANCE,
    full_game: RoleSymmetricGame | None = None,
    bootstrap: int | None = None,
    confidence: float = 0.95,
) -> SolverResult:
    """Run one solver on one game under a time limit and judge its answer.

    Parameters
    ----------
    solver : Solver
        Any object following the :class:`Solver` protocol.
    game : MetaGame or RoleSymmetricGame
        Must be complete. A role-symmetric game goes to the solver's ``solve_role_symmetric``
        (:class:`~egta_core.contracts.SolvesRoleSymmetric`); a solver without it is
        ``"unsupported"``.
    seed : int
        Seed for every random choice the solver makes.
    time_limit : float, optional
        Seconds. Solvers that watch the clock stop themselves and report their best
        point; the others run in a child process and are stopped (status
        ``"timeout"``).
    tolerance : float
        Gap at or below which a profile counts as a solution — for Nash, regret relative
        to the game's cost range (scaling every cost changes no verdict); a solver that
        claims convergence but returns a profile with a larger gap is reported as not
        converged.
    full_game : RoleSymmetricGame, optional
        When ``game`` is a reduction of it: every answer also gets its regret there
        (:attr:`Equilibrium.full_regret`).
    bootstrap : int, optional
        A sampled game: bootstrap resamples for each answer's regret interval, seeded by ``seed``
        (default :data:`egta_core.samples.DEFAULT_BOOTSTRAP`; 0 skips the intervals but keeps the
        Hoeffding bound); samples are resampled jointly as draws among profiles with as many
        (:func:`egta_core.samples.resampled_means`). Ignored for a game without samples.
    confidence : float
        Level of the intervals and of the certified bound (default 0.95).

    Returns
    -------
    SolverResult
    """
    game.require_complete(f"solver {solver.name!r}")
    concept = solution_concept(solver)

    def failed(status: Status, seconds: float, message: str) -> SolverResult:
        return SolverResult(solver.name, [], False, seconds, status=status, concept=concept.name, message=message)

    role_symmetric = isinstance(game, RoleSymmetricGame)
    if role_symmetric and not implements(solver, SolvesRoleSymmetric):
        return failed("unsupported", 0.0, f"{solver.name} does not take role-symmetric games")
    if role_symmetric and concept.name != "nash":
        return failed("unsupported", 0.0, f"{solver.name}: only Nash answers are judged on role-symmetric games")
    if full_game is not None:
        _check_full_game(game, full_game)
    if not role_symmetric and not solver.supports(game):  # type: ignore[arg-type]
        return failed("unsupported", 0.0, f"{solver.name} does not support this game ({solver.requirement})")
    _prepare(solver, game)  # imports and set-up, outside the timed call and before any fork
    start = time.perf_counter()
    try:
        if time_limit is not None and not solver.checks_deadline:
            output = _solve_in_child(solver, game, seed, time_limit)
            if output is None:
                return failed(
                    "timeout",
                    time.perf_counter() - start,
                    f"{solver.name} did not return within {time_limit:g} s and was stopped",
                )
        else:
            deadline = None if time_limit is None else time.monotonic() + time_limit
            output = _call(solver, game, seed, deadline)
    except EgtaError as error:
        return failed("error", time.perf_counter() - start, str(error))
    except Exception as error:  # a plugin's bug must not take the other solvers down
        return failed("error", time.perf_counter() - start, f"{type(error).__name__}: {error}".strip().splitlines()[0])
    seconds = time.perf_counter() - start
    return _judge(
        solver,
        game,
        output,
        seconds=seconds,
        start=start,
        concept=concept,
        time_limit=time_limit,
        tolerance=tolerance,
        full_game=full_game,
        seed=seed,
        bootstrap=bootstrap,
        confidence=confidence,
    )


def _prepare(solver: Solver, game: MetaGame | RoleSymmetricGame) -> None:
    """The solver's set-up before the timed call: ``prepare()``, then ``prepare_for(game)``, where declared."""
    if implements(solver, Preparable):
        solver.prepare()
    if implements(solver, PreparesForGame):
        solver.prepare_for(game)


def _failed(solver: Solver, concept: SolutionConcept, status: Status, seconds: float, message: str) -> SolverResult:
    return SolverResult(solver.name, [], False, seconds, status=status, concept=concept.name, message=message)


def _judge(
    solver: Solver,
    game: MetaGame | RoleSymmetricGame,
    output: SolverOutput,
    *,
    seconds: float,
    start: float,
    concept: SolutionConcept,
    time_limit: float | None,
    tolerance: float,
    full_game: RoleSymmetricGame | None,
    seed: int,
    bootstrap: int | None,
    confidence: float,
) -> SolverResult:
    """Validate, score and de-duplicate one solver output: the core's verdict (see :func:`run_solver`)."""

    role_symmetric = isinstance(game, RoleSymmetricGame)
    invalid: list[str] = []
    stacked: list[np.ndarray] | None = None
    if role_symmetric and output.pure is not None and len(output.pure):
        return _failed(
            solver,
            concept,
            "error",
            seconds,
            f"{solver.name} returned pure rows for a role-symmetric game (count profiles)",
        )
    if not role_symmetric:
        if output.count_profiles:
            return _failed(
                solver,
                concept,
                "error",
                seconds,
                f"{solver.name} returned count profiles for a game that is not role-symmetric",
            )
        rows, invalid = _pure_rows(game, output.pure)  # type: ignore[arg-type]
        if output.profiles or not len(rows):
            stacked, bad_profiles = _stack_valid(game, output.profiles)  # type: ignore[arg-type]
            invalid += bad_profiles
            if len(rows):  # pure rows beside mixtures: one batch, so one de-duplication over both
                rows, bad_rows = _in_range(game, rows)  # type: ignore[arg-type]
                invalid += bad_rows
                stacked = [
                    np.vstack([x, np.eye(n)[rows[:, i]]])
                    for i, (x, n) in enumerate(zip(stacked, game.shape, strict=True))
                ]
                rows = rows[:0]
        joints, bad_joints = _validate_joint(game, output.joint) if output.joint else ([], [])  # type: ignore[arg-type]
        invalid += bad_joints
        if invalid and not len(rows) and not (stacked and len(stacked[0])) and not joints:
            return _failed(
                solver, concept, "error", seconds, f"{solver.name} returned only invalid profiles ({invalid[0]})"
            )
    # scoring and de-duplication run under the limit too: what is left of it, and at least a
    # quarter of it (a solver that stops at its deadline still gets its answer scored)
    deadline = None if time_limit is None else time.monotonic() + max(time_limit - seconds, 0.25 * time_limit)
    try:
        if not role_symmetric:
            equilibria: list[Equilibrium] = []
            if len(rows):
                equilibria, bad_rows = _score_pure_rows(game, rows, concept)  # type: ignore[arg-type]
                if bad_rows:
                    invalid += bad_rows
                    if not equilibria and not (stacked and len(stacked[0])) and not joints:
                        return _failed(
                            solver,
                            concept,
                            "error",
                            seconds,
                            f"{solver.name} returned only invalid profiles ({invalid[0]})",
                        )
            if stacked is not None:
                equilibria += _merge_stacked(game, stacked, concept, deadline)  # type: ignore[arg-type]
            if joints:
                equilibria += _distinct([score_joint(game, j, concept) for j in joints])  # type: ignore[arg-type]
        else:
            equilibria = _score_output(game, output, concept, deadline)
        if full_game is not None:
            equilibria = [score_in_full_game(e, full_game) for e in equilibria]
    except TimeoutError:
        return _failed(
            solver,
            concept,
            "timeout",
            time.perf_counter() - start,
            f"scoring {len(output.profiles)} profiles did not finish within the {time_limit:g} s limit",
        )
    except InvalidProfileError as error:
        return _failed(solver, concept, "error", seconds, f"{solver.name} returned an invalid profile: {error}")
    converged = bool(output.converged) and all(e.concept_gap <= tolerance for e in equilibria)
    notes = list(output.notes)
    if invalid:
        shown = "; ".join(invalid[:3]) + (f"; and {len(invalid) - 3} more" if len(invalid) > 3 else "")
        notes.append(f"{solver.name} returned {len(invalid)} invalid profile(s), dropped: {shown}")
    if output.converged and not converged:
        worst = max(e.concept_gap for e in equilibria)
        if concept.name == "nash":
            notes.append(
                f"returned a profile with regret {worst * game.cost_scale:.3g} "
                f"({worst:.3g} of the cost range > {tolerance:g}): not an equilibrium"
            )
        else:
            notes.append(f"returned a profile with {concept.name} gap {worst:.3g} > {tolerance:g}: not a solution")
    status: Status = "ok" if converged else "not-converged"
    if not equilibria:
        notes.append("found no equilibrium")
    result = SolverResult(solver.name, equilibria, converged, seconds, status=status, notes=notes, concept=concept.name)
    if isinstance(game, MetaGame) and game.samples is not None:
        _add_confidence(result, game, seed=seed, bootstrap=bootstrap, confidence=confidence)
    return result


def _add_confidence(
    result: SolverResult, game: MetaGame, *, seed: int, bootstrap: int | None, confidence: float
) -> None:
    """Each answer's bootstrap regret interval and certified bound (:mod:`egta_core.samples`)."""
    from egta_core.samples import DEFAULT_BOOTSTRAP, bootstrap_regret, hoeffding_epsilon

    if not 0 < confidence < 1:
        raise EgtaError(f"confidence must be strictly between 0 and 1, got {confidence!r}")
    draws = DEFAULT_BOOTSTRAP if bootstrap is None else int(bootstrap)
    epsilon = hoeffding_epsilon(game, confidence=confidence)
    scored = []
    for e in result.equilibria:
        interval = (
            bootstrap_regret(game, e.strategies, draws=draws, seed=seed, confidence=confidence) if draws else None
        )
        scored.append(dataclasses.replace(e, regret_interval=interval, regret_bound=e.regret + 2 * epsilon))
    result.equilibria = scored
    assert game.samples is not None  # checked by the caller
    single = int((game.samples.counts(game.num_profiles) == 1).sum())
    if single and draws:
        result.notes.append(
            f"{single} of {game.num_profiles} profiles have a single sample: the bootstrap sees no noise there"
        )
    result.epsilon = epsilon
    result.confidence = confidence


def _check_full_game(game: MetaGame | RoleSymmetricGame, full_game: RoleSymmetricGame) -> None:
    if not isinstance(game, RoleSymmetricGame) or not isinstance(full_game, RoleSymmetricGame):
        raise EgtaError("a full game is for scoring a reduced role-symmetric game: both must be role-symmetric")
    if game.roles != full_game.roles or game.strategies != full_game.strategies:
        raise EgtaError("the full game must have the reduced game's roles and strategies")
    if any(n > full for n, full in zip(game.role_players, full_game.role_players, strict=True)):
        raise EgtaError(
            f"the full game has {list(full_game.role_players)} players per role, fewer than the reduced game's "
            f"{list(game.role_players)}"
        )
    full_game.require_complete("scoring in the full game")


def run_solvers(
    solvers: Sequence[Solver],
    game: MetaGame,
    *,
    seed: int = 0,
    time_limit: float | None = None,
    tolerance: float = EQUILIBRIUM_TOLERANCE,
) -> list[SolverResult]:
    """:func:`run_solver` for each solver, in order; one solver's failure never stops the rest."""
    return [run_solver(s, game, seed=seed, time_limit=time_limit, tolerance=tolerance) for s in solvers]


class SolverStream:
    """A solver's answers as it finds them, each scored by the core: iterate, then read :attr:`result`.

    ``stream_solver(solver, game, ...)`` (this class under the name that reads as what it does) takes
    :func:`run_solver`'s parameters. Iterating yields every new :class:`Equilibrium` as soon as the
    solver reports it (validated, scored and de-duplicated against those yielded before); when the
    iteration ends, :attr:`result` holds the :class:`SolverResult` of the whole run — every answer in
    the order found, ``converged`` False and a note when a time limit cut the solver short.

    A solver with ``solve_stream`` (:class:`~egta_core.contracts.StreamsAnswers`, e.g.
    ``vertex-enumeration``) reports batches while it runs, so a long enumeration shows its first
    equilibria at once and a time limit keeps those found so far; any other solver's answers come when
    it returns (:func:`run_solver`, which also takes role-symmetric and sampled games and ``full_game``
    / ``bootstrap``, as its parameters say). Answers are checked, scored and de-duplicated part by part.

    Examples
    --------
    >>> from egta_core.plugins import load_plugins
    >>> from egta_core.game import MetaGame
    >>> import numpy as np
    >>> chicken = MetaGame(np.array([[[0, 0], [1, -1]], [[-1, 1], [10, 10]]], dtype=float))
    >>> stream = stream_solver(load_plugins().solver("vertex-enumeration"), chicken, time_limit=5)
    >>> sorted(e.pure_profile() for e in stream if e.is_pure)
    [(0, 1), (1, 0)]
    >>> stream.result.status, len(stream.result.equilibria)
    ('ok', 3)
    """

    def __init__(
        self,
        solver: Solver,
        game: MetaGame | RoleSymmetricGame,
        *,
        seed: int = 0,
        time_limit: float | None = None,
        tolerance: float = EQUILIBRIUM_TOLERANCE,
        full_game: RoleSymmetricGame | None = None,
        bootstrap: int | None = None,
    ) -> None:
        self.solver, self.game = solver, game
        self.seed, self.time_limit, self.tolerance = seed, time_limit, tolerance
        self.full_game, self.bootstrap = full_game, bootstrap
        #: The whole run's verdict once the iteration has ended; None before.
        self.result: SolverResult | None = None

    @property
    def streams(self) -> bool:
        """Whether answers come as found (the solver has ``solve_stream`` and watches its deadline), or at the end."""
        return (
            bool(self.solver.checks_deadline)
            and implements(self.solver, StreamsAnswers)
            and isinstance(self.game, MetaGame)
            and self.game.samples is None  # a sampled game's confidence intervals come with run_solver
            and self.full_game is None
        )

    def __iter__(self) -> Iterator[Equilibrium]:
        solver, game = self.solver, self.game
        if not self.streams:
            self.result = run_solver(
                solver,
                game,
                seed=self.seed,
                time_limit=self.time_limit,
                tolerance=self.tolerance,
                full_game=self.full_game,
                bootstrap=self.bootstrap,
            )
            yield from self.result.equilibria
            return
        assert isinstance(game, MetaGame)  # streamed runs take normal-form games (see streams)
        game.require_complete(f"solver {solver.name!r}")
        concept = solution_concept(solver)
        if not solver.supports(game):
            message = f"{solver.name} does not support this game ({solver.requirement})"
            self.result = _failed(solver, concept, "unsupported", 0.0, message)
            return
        _prepare(solver, game)
        start = time.perf_counter()
        deadline = None if self.time_limit is None else time.monotonic() + self.time_limit
        kept: list[Equilibrium] = []
        seen = np.empty((16, sum(game.shape)))  # the kept answers' joint strategies, grown by doubling
        notes: list[str] = []
        converged = True
        parts = solver.solve_stream(game, seed=self.seed, deadline=deadline)  # type: ignore[attr-defined]
        while True:
            try:
                part = next(parts, None)
            except Exception as error:  # as run_solver: a plugin's bug is a verdict, not a crash
                message = str(error) if isinstance(error, EgtaError) else f"{type(error).__name__}: {error}"
                self.result = _failed(solver, concept, "error", time.perf_counter() - start, message.splitlines()[0])
                self.result.equilibria = kept
                return
            if part is None:
                break
            judged = _judge(
                solver,
                game,
                part,
                seconds=time.perf_counter() - start,
                start=start,
                concept=concept,
                time_limit=self.time_limit,
                tolerance=self.tolerance,
                full_game=None,
                seed=self.seed,
                bootstrap=None,
                confidence=0.95,
            )
            converged = converged and bool(part.converged)
            notes += [n for n in (*([judged.message] if judged.message else []), *judged.notes) if n not in notes]
            for equilibrium in judged.equilibria:
                flat = np.concatenate(equilibrium.strategies)
                earlier = seen[: len(kept)]
                if len(kept) and np.abs(earlier - flat).max(axis=1).min() <= DEDUPLICATION_DISTANCE:
                    continue  # another part reported it already
                if len(kept) == len(seen):
                    seen = np.concatenate([seen, np.empty_like(seen)])
                seen[len(kept)] = flat
                kept.append(equilibrium)
                yield equilibrium
        seconds = time.perf_counter() - start
        notes = [n for n in notes if n != "found no equilibrium"] + ([] if kept else ["found no equilibrium"])
        judged_ok = converged and all(e.concept_gap <= self.tolerance for e in kept)
        status: Status = "ok" if judged_ok else "not-converged"
        self.result = SolverResult(
            solver.name, kept, judged_ok, seconds, status=status, notes=notes, concept=concept.name
        )


#: Each answer of a solver as soon as it is found, judged as :func:`run_solver` judges it: a :class:`SolverStream`.
stream_solver = SolverStream
