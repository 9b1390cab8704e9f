"""The one place where a solver's answer is judged: validated, scored on the game, de-duplicated.

The core never trusts a solver's numbers: every returned profile is checked to be a
distribution, its expected costs and regrets are computed here on the game, near-equal
answers are merged keeping the lowest-regret one (:func:`deduplicate`), and sampled games get
their confidence (:func:`egta_core.games.samples.bootstrap_regret`). :func:`judge` turns one
:class:`~egta_core.solving.contract.SolverOutput` into a
:class:`~egta_core.solving.results.SolverResult`; :mod:`egta_core.solving.running` and
:mod:`egta_core.solving.streaming` are its two front ends.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Sequence
from dataclasses import MISSING, fields

import numpy as np

from egta_core.contracts import DeclaresConcept, SolutionConcept, implements
from egta_core.errors import EgtaError, InvalidProfileError
from egta_core.games.metagame import MetaGame
from egta_core.games.protocol import is_normal_form, is_role_symmetric
from egta_core.games.pure_profiles import OUT_OF_RANGE, SCORED, in_range, score_rows
from egta_core.games.role_symmetric import RoleSymmetricGame
from egta_core.jit import njit
from egta_core.solving.concepts import NASH
from egta_core.solving.contract import DEDUPLICATION_DISTANCE, Solver, SolverOutput, Status
from egta_core.solving.results import Equilibrium, SolverResult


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
    from egta_core.games.reductions import expand_counts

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
    from egta_core.games.metagame import deviation_costs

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
    rows are scored (:func:`egta_core.games.pure_profiles.score_rows`) or by :func:`_in_range`.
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
    if is_role_symmetric(game):  # role mixtures: one at a time, by the game's own methods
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
    if not is_role_symmetric(game):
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


def failed_result(
    solver: Solver, concept: SolutionConcept, status: Status, seconds: float, message: str
) -> SolverResult:
    return SolverResult(solver.name, [], False, seconds, status=status, concept=concept.name, message=message)


def judge(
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
    quick = _one_two_player_answer(game, output) if full_game is None and concept is NASH else None
    invalid: list[str] = []
    if quick is not None:
        equilibria = quick
    else:
        scored = _score_answers(solver, game, output, seconds, start, concept, time_limit, full_game)
        if isinstance(scored, SolverResult):
            return scored  # refused: the reason is in it
        equilibria, invalid = scored
    return _verdict(
        solver,
        game,
        output,
        equilibria,
        invalid,
        seconds=seconds,
        start=start,
        concept=concept,
        time_limit=time_limit,
        tolerance=tolerance,
        seed=seed,
        bootstrap=bootstrap,
        confidence=confidence,
    )


@njit(cache=True)
def _score_two_players(costs, x, y):  # pragma: no cover - compiled
    """``[valid, cost 1, cost 2, regret 1, regret 2]`` of the mixed profile ``(x, y)``; ``valid`` is 1 only for
    two exact distributions (no negative entry, each summing to 1.0 exactly)."""
    m, n = x.shape[0], y.shape[0]
    out = np.zeros(5)
    lowest, sum_x, sum_y = 0.0, 0.0, 0.0
    for i in range(m):
        lowest = min(lowest, x[i])
        sum_x += x[i]
    for j in range(n):
        lowest = min(lowest, y[j])
        sum_y += y[j]
    if lowest < 0.0 or sum_x != 1.0 or sum_y != 1.0:
        return out
    own_1, best_1 = 0.0, np.inf
    for i in range(m):
        value = 0.0
        for j in range(n):
            value += costs[i, j, 0] * y[j]
        own_1 += value * x[i]
        best_1 = min(best_1, value)
    own_2, best_2 = 0.0, np.inf
    for j in range(n):
        value = 0.0
        for i in range(m):
            value += x[i] * costs[i, j, 1]
        own_2 += value * y[j]
        best_2 = min(best_2, value)
    out[0] = 1.0
    out[1], out[2] = own_1, own_2
    out[3], out[4] = max(own_1 - best_1, 0.0), max(own_2 - best_2, 0.0)
    return out


def _score_answers(
    solver: Solver,
    game: MetaGame | RoleSymmetricGame,
    output: SolverOutput,
    seconds: float,
    start: float,
    concept: SolutionConcept,
    time_limit: float | None,
    full_game: RoleSymmetricGame | None,
) -> tuple[list[Equilibrium], list[str]] | SolverResult:
    """Every answer validated, scored and de-duplicated — ``(equilibria, reasons for the invalid ones)`` — or
    the failed result that refuses the output."""
    role_symmetric = is_role_symmetric(game)
    invalid: list[str] = []
    stacked: list[np.ndarray] | None = None
    if role_symmetric and output.pure is not None and len(output.pure):
        return failed_result(
            solver,
            concept,
            "error",
            seconds,
            f"{solver.name} returned pure rows for a role-symmetric game (count profiles)",
        )
    if not role_symmetric:
        if output.count_profiles:
            return failed_result(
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
            return failed_result(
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
                        return failed_result(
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
        return failed_result(
            solver,
            concept,
            "timeout",
            time.perf_counter() - start,
            f"scoring {len(output.profiles)} profiles did not finish within the {time_limit:g} s limit",
        )
    except InvalidProfileError as error:
        return failed_result(solver, concept, "error", seconds, f"{solver.name} returned an invalid profile: {error}")
    return equilibria, invalid


def _one_two_player_answer(game: MetaGame | RoleSymmetricGame, output: SolverOutput) -> list[Equilibrium] | None:
    """The common case scored in a handful of calls: one mixed answer of a two-player normal-form game,
    already a distribution to the last bit. Anything else (None) takes the general path, which says what
    is wrong with an answer it refuses."""
    if (
        len(output.profiles) != 1
        or (output.pure is not None and len(output.pure))
        or output.joint
        or output.count_profiles
        or not isinstance(game, MetaGame)
        or game.num_players != 2
    ):
        return None
    profile = output.profiles[0]
    if len(profile) != 2:
        return None
    x, y = profile
    m, n = game.shape
    if not (type(x) is np.ndarray and type(y) is np.ndarray and x.shape == (m,) and y.shape == (n,)):
        return None
    if x.dtype != np.float64 or y.dtype != np.float64:
        return None
    scored = _score_two_players(game.costs, x, y)
    if scored[0] != 1.0:
        return None  # clipping, renormalising or refusing: the general path's work
    scored.flags.writeable = False  # its views below are read-only too
    own, regrets = scored[1:3], scored[3:5]
    both = np.concatenate((x, y))  # the answer's own copy of the profile, read-only
    both.flags.writeable = False
    x, y = both[:m], both[m:]
    worst = float(max(scored[3], scored[4]))
    return [_scored((x, y), own, regrets, worst, worst / game.cost_scale)]


def _verdict(
    solver: Solver,
    game: MetaGame | RoleSymmetricGame,
    output: SolverOutput,
    equilibria: list[Equilibrium],
    invalid: list[str],
    *,
    seconds: float,
    start: float,
    concept: SolutionConcept,
    time_limit: float | None,
    tolerance: float,
    seed: int,
    bootstrap: int | None,
    confidence: float,
) -> SolverResult:
    """The result of scored answers: converged or not (by the concept's gap), the notes, the confidence."""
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
    if is_normal_form(game) and game.sampled:
        deadline = None if time_limit is None else start + time_limit
        _add_confidence(result, game, seed=seed, bootstrap=bootstrap, confidence=confidence, deadline=deadline)
    elif game.samples is not None and equilibria:
        result.notes.append(
            "every profile has a single sample: no regret interval or certified bound (one sample says nothing "
            "about the noise; build with --samples N, N > 1)"
        )
    return result


#: The most memory the bootstrap's resampled means may take.
MAX_BOOTSTRAP_BYTES = 2 * 2**30


def _add_confidence(
    result: SolverResult,
    game: MetaGame,
    *,
    seed: int,
    bootstrap: int | None,
    confidence: float,
    deadline: float | None = None,
) -> None:
    """Each answer's bootstrap regret interval and certified bound (:mod:`egta_core.games.samples`).

    The resampled means are drawn once and every answer is scored against the same draws. The
    bootstrap counts against the solver's time limit (``deadline``, on the ``perf_counter`` clock):
    answers it does not reach in time keep their certified bound and get no interval, with a note.
    """
    from egta_core.games.samples import DEFAULT_BOOTSTRAP, hoeffding_epsilon, regret_interval, resampled_means

    if not 0 < confidence < 1:
        raise EgtaError(f"confidence must be strictly between 0 and 1, got {confidence!r}")
    draws = DEFAULT_BOOTSTRAP if bootstrap is None else int(bootstrap)
    memory = draws * game.num_profiles * game.num_players * 8  # the resampled means, allocated at once
    if memory > MAX_BOOTSTRAP_BYTES:
        raise EgtaError(
            f"bootstrap: {draws:,} resamples of {game.num_profiles:,} profiles need {memory / 2**30:,.1f} GiB "
            f"(at most {MAX_BOOTSTRAP_BYTES / 2**30:g} GiB); use fewer (--bootstrap B, default {DEFAULT_BOOTSTRAP})"
        )
    epsilon = hoeffding_epsilon(game, confidence=confidence)
    assert game.samples is not None  # checked by the caller
    late = deadline is not None and time.perf_counter() >= deadline
    means = (
        resampled_means(game.samples, game.num_profiles, draws, seed)
        if draws and result.equilibria and not late
        else None
    )
    scored = []
    skipped = 0
    for e in result.equilibria:
        interval = None
        if draws:
            if means is None or (deadline is not None and time.perf_counter() >= deadline):
                skipped += 1
            else:
                interval = regret_interval(game, e.strategies, means, confidence=confidence)
        scored.append(dataclasses.replace(e, regret_interval=interval, regret_bound=e.regret + 2 * epsilon))
    result.equilibria = scored
    if skipped:
        result.notes.append(
            f"the time limit passed before the bootstrap reached {skipped} of {len(scored)} answers: they have the "
            "certified bound but no interval (raise --time-limit, or lower --bootstrap)"
        )
    assert game.samples is not None  # checked by the caller
    single = int((game.samples.counts(game.num_profiles) == 1).sum())
    if single and draws:
        result.notes.append(
            f"{single} of {game.num_profiles} profiles have a single sample: the bootstrap sees no noise there"
        )
    result.epsilon = epsilon
    result.confidence = confidence


def check_full_game(game: MetaGame | RoleSymmetricGame, full_game: RoleSymmetricGame) -> None:
    if not is_role_symmetric(game) or not is_role_symmetric(full_game):
        raise EgtaError("a full game is for scoring a reduced role-symmetric game: both must be role-symmetric")
    if game.roles != full_game.roles or game.strategies != full_game.strategies:
        raise EgtaError("the full game must have the reduced game's roles and strategies")
    if any(n > full for n, full in zip(game.role_players, full_game.role_players, strict=True)):
        raise EgtaError(
            f"the full game has {list(full_game.role_players)} players per role, fewer than the reduced game's "
            f"{list(game.role_players)}"
        )
    full_game.require_complete("scoring in the full game")
