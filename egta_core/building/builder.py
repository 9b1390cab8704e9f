"""Build a meta-game by simulating every profile of role *sequences* — one engine, several front ends.

With ``k`` role switches and ``T_rs`` steps per role, player ``i``'s strategies are its
roles^k (a role for each segment), labelled ``"leader>follower>leader"``. A profile
fixes every player's role in every segment; its costs are each player's cost summed
over the ``k * T_rs`` simulated steps, plus the simulator's optional cost-to-go at
the end (:class:`~egta_core.contracts.TerminalCost`).

**The prefix tree.** Profiles that begin with the same joint roles share their first
segments, so a batch-first simulator is run over a tree: depth ``d`` holds one state per
distinct prefix of ``d`` joint roles, each advanced from its parent in one batch —
``J + J^2 + ... + J^k`` segment simulations instead of ``k * J^k`` for
``J = |R1| * ... * |RN|`` (84 instead of 192 for the paper's 2 robots, 2 roles, k = 3).

**Work units.** The engine cuts the missing leaves of the tree into *units*: runs of
whole sub-trees (leaves are in lexicographic order, so a sub-tree is a contiguous run),
at most ``unit_size`` profiles each. A unit is simulated with prefix sharing inside it
(only its few shared top prefixes are simulated again by another unit), in this process
or by any :class:`concurrent.futures.Executor` (a process pool, Dask). A domain without a
batch-first simulator evaluates a unit's profiles with its
:class:`~egta_core.contracts.ProfileEvaluator` instead.

**Nothing lost, nothing wrong.** Each finished unit is written to the cache at once, so a
killed build rerun with the same cache simulates only what had not finished. A profile
whose evaluation raises, times out or gives NaN/inf is retried ``retries`` times, alone,
then reported by its label in the :class:`BuildReport`; its costs stay NaN and the game is
incomplete — the same in every mode. **One cache key**: :func:`build_context`.
"""

from __future__ import annotations

import concurrent.futures
import functools
import itertools
import math
import time
import warnings
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field
from typing import cast

import numpy as np

from egta_core.building.cache import context_key
from egta_core.building.roles import advance, check_costs, terminal_costs
from egta_core.contracts import (
    Domain,
    HasEvaluator,
    ProfileCache,
    ProfileEvaluator,
    Simulator,
    Stochastic,
    Versioned,
    implements,
)
from egta_core.errors import (
    EgtaError,
    InvalidCacheRowWarning,
    PluginBugError,
    ProfileCacheWarning,
    SimulatorUnavailableError,
)
from egta_core.games.limits import check_build_size, check_game_size
from egta_core.games.metagame import MetaGame

#: Largest number of states advanced in one simulator call (bounds memory on big trees).
MAX_BATCH = 4096
#: Most profiles in one unit of work (each unit is committed to the cache when done).
IN_PROCESS_UNIT = 4096
#: A tree this small is built as one unit in process (a replan's 64 profiles, say).
SMALL_TREE = 256
#: Units a larger in-process build is cut into, so a kill loses at most about 1/64 of it.
IN_PROCESS_UNITS = 64
#: Units per worker when an executor runs the build (load balance against per-unit overhead).
UNITS_PER_WORKER = 4

ProgressCallback = Callable[[int, int], None]
ProfileSource = Simulator | ProfileEvaluator


def sequence_labels(roles: Sequence[str], k: int, separator: str = ">") -> list[str]:
    """Labels of all role sequences of length ``k``, first segment most significant."""
    return [separator.join(seq) for seq in itertools.product(roles, repeat=k)]


def joint_roles(sizes: Sequence[int]) -> np.ndarray:
    """Every joint role ``(J, N)``, row-major (last player fastest); read-only, built once per ``sizes``."""
    return _joint_roles(tuple(int(s) for s in sizes))


@functools.lru_cache(maxsize=64)
def _joint_roles(sizes: tuple[int, ...]) -> np.ndarray:
    # the column of player i counts through its roles every prod(sizes[i+1:]) rows
    grid = np.indices(sizes, dtype=np.int64).reshape(len(sizes), -1).T.copy()
    grid.flags.writeable = False  # shared between builds
    return grid


def _schedule_dtype(sizes: Sequence[int]) -> type[np.signedinteger]:
    return np.int8 if max(sizes) < 127 else np.int64


def role_schedules(sizes: Sequence[int], k: int) -> np.ndarray:
    """Every profile's schedule ``(J^k, k, N)``: the joint role of each segment, leaf order (read-only)."""
    return _role_schedules(tuple(int(s) for s in sizes), int(k))


@functools.lru_cache(maxsize=64)
def _role_schedules(sizes: tuple[int, ...], k: int) -> np.ndarray:
    schedules = schedules_of(np.arange(math.prod(sizes) ** k, dtype=np.int64), sizes, k)
    schedules.flags.writeable = False  # shared between builds
    return schedules


def schedules_of(leaves: np.ndarray, sizes: Sequence[int], k: int) -> np.ndarray:
    """The schedules ``(P, k, N)`` of the leaves with these indices (without building all of them)."""
    joints = joint_roles(sizes)
    n_joint = len(joints)
    digits = np.empty((len(leaves), k), dtype=np.int64)
    rest = np.asarray(leaves, dtype=np.int64)
    for d in range(k - 1, -1, -1):
        digits[:, d] = rest % n_joint
        rest = rest // n_joint
    return joints[digits].astype(_schedule_dtype(sizes))


def profile_leaves(profiles: np.ndarray, sizes: Sequence[int], k: int) -> np.ndarray:
    """The leaf index of each game profile ``(P, N)`` (player ``i``'s strategy, a role sequence over
    ``sizes[i]`` roles, first segment most significant): ``sum_d joint_d * J^(k-1-d)``, ``joint_d`` the
    segment's roles row-major over players — the order :func:`leaf_costs_to_tensor` undoes."""
    profiles = np.asarray(profiles, dtype=np.int64).reshape(-1, len(sizes))
    place = np.array([math.prod(sizes[i + 1 :]) for i in range(len(sizes))], dtype=np.int64)
    joints = math.prod(sizes)
    leaves = np.zeros(len(profiles), dtype=np.int64)
    for d in range(k):
        roles = np.stack([(profiles[:, i] // sizes[i] ** (k - 1 - d)) % sizes[i] for i in range(len(sizes))], axis=1)
        leaves = leaves * joints + roles @ place
    return leaves


def leaf_costs_to_tensor(leaf_costs: np.ndarray, sizes: Sequence[int], k: int) -> np.ndarray:
    """Reorder leaf-order costs ``(J^k, N)`` into the cost tensor ``(|R1|^k, ..., |RN|^k, N)``."""
    n = len(sizes)
    tensor = leaf_costs.reshape(tuple(sizes) * k + (n,))
    order = [d * n + i for i in range(n) for d in range(k)] + [k * n]
    return tensor.transpose(order).reshape(tuple(s**k for s in sizes) + (n,))


def profile_label(schedule: np.ndarray, roles: Sequence[Sequence[str]], separator: str = ">") -> str:
    """``(leader>follower, follower>leader)``: each player's role sequence."""
    return (
        "("
        + ", ".join(separator.join(roles[i][int(r)] for r in schedule[:, i]) for i in range(schedule.shape[1]))
        + ")"
    )


# --------------------------------------------------------------------------- one unit
def simulate_leaves(
    simulator: Simulator, state: np.ndarray, sizes: Sequence[int], k: int, steps_per_role: int, leaves: np.ndarray
) -> np.ndarray:
    """Costs ``(P, N)`` of the leaves ``(P,)`` (sorted, distinct), simulating their prefix tree once."""
    n_joint = math.prod(sizes)
    joints = joint_roles(sizes)
    n_players = len(sizes)
    parent_ids = np.zeros(1, dtype=np.int64)
    parent_states = np.asarray(state, dtype=float)[None, :]
    parent_costs = np.zeros((1, n_players))
    for depth in range(1, k + 1):
        ids = leaves // n_joint ** (k - depth)
        keep = np.ones(len(ids), dtype=bool)
        keep[1:] = ids[1:] != ids[:-1]  # leaves are sorted, so equal prefixes are adjacent
        ids = ids[keep]
        rows = np.searchsorted(parent_ids, ids // n_joint)
        child_states = np.empty((len(ids), parent_states.shape[1]))
        child_costs = np.empty((len(ids), n_players))
        for begin in range(0, len(ids), MAX_BATCH):
            part = slice(begin, begin + MAX_BATCH)
            new_states, costs = advance(
                simulator, parent_states[rows[part]], joints[ids[part] % n_joint], steps_per_role
            )
            child_states[part] = new_states
            child_costs[part] = parent_costs[rows[part]] + costs
        parent_ids, parent_states, parent_costs = ids, child_states, child_costs
    return parent_costs + terminal_costs(simulator, parent_states)


def evaluate_unit(
    source: ProfileSource, state: np.ndarray, sizes: Sequence[int], k: int, steps_per_role: int, leaves: np.ndarray
) -> tuple[np.ndarray, list[str | None]]:
    """What a worker runs: costs ``(P, N)`` and one error (or None) per leaf of one unit.

    Module-level, so it pickles. A raising simulator fails every profile of the unit
    (each is then retried alone); it never takes the build down.
    """
    n_players = len(sizes)
    try:
        if implements(source, Simulator):
            return simulate_leaves(source, state, sizes, k, steps_per_role, leaves), [None] * len(leaves)
        evaluator = cast(ProfileEvaluator, source)
        costs, errors = evaluator.evaluate(state, schedules_of(leaves, sizes, k), steps_per_role)
        errors = list(errors)
        if len(errors) != len(leaves):
            errors = (errors + ["the evaluator returned no result for this profile"] * len(leaves))[: len(leaves)]
        return check_costs(evaluator, "evaluate", costs, len(leaves), n_players), errors
    except (PluginBugError, SimulatorUnavailableError):  # a plugin's bug, or nothing could run: never retried
        raise
    except Exception as error:  # a simulator's failure becomes a per-profile failure, retried
        message = f"{type(error).__name__}: {error}"
        return np.full((len(leaves), n_players), np.nan), [message] * len(leaves)


def plan_units(leaves: np.ndarray, n_joint: int, k: int, unit_size: int) -> list[np.ndarray]:
    """Cut sorted leaf indices into units of whole sub-trees, at most ``unit_size`` leaves each."""
    if len(leaves) == 0:
        return []
    unit_size = max(1, int(unit_size))
    if len(leaves) <= unit_size:  # one unit (a replan's whole tree): nothing to cut
        return [leaves]
    depth = 0
    while depth < k and n_joint ** (k - depth) > unit_size:
        depth += 1
    subtree = n_joint ** (k - depth)  # the largest sub-tree that fits in a unit
    groups = np.split(leaves, np.flatnonzero(np.diff(leaves // subtree)) + 1)
    units: list[np.ndarray] = []
    current: list[np.ndarray] = []
    count = 0
    for group in groups:
        if count and count + len(group) > unit_size:
            units.append(np.concatenate(current))
            current, count = [], 0
        current.append(group)
        count += len(group)
    if current:
        units.append(np.concatenate(current))
    return units


def default_unit_size(pending: int, parallel: bool, parallelism: int, shares_prefixes: bool) -> int:
    """Profiles per unit when none is given.

    Through an executor: :data:`UNITS_PER_WORKER` units per worker. In process: a profile
    evaluator (an external program: slow per profile) commits every profile; a batch
    simulator builds a small tree (≤ :data:`SMALL_TREE` profiles, every replan) as one unit
    and a larger one in about :data:`IN_PROCESS_UNITS` units, so a killed build loses at most
    one unit's work. Never more than :data:`IN_PROCESS_UNIT` profiles.
    """
    if parallel:
        return max(1, min(IN_PROCESS_UNIT, -(-pending // (UNITS_PER_WORKER * max(1, parallelism)))))
    if not shares_prefixes:
        return 1
    if pending <= SMALL_TREE:
        return max(1, pending)
    return max(1, min(IN_PROCESS_UNIT, -(-pending // IN_PROCESS_UNITS)))


# --------------------------------------------------------------------------- the engine
@dataclass
class BuildReport:
    """What a build did.

    Attributes
    ----------
    total : int
        Profiles in the game.
    from_cache, simulated, retried : int
        Profiles read from the cache, simulated successfully, and retry attempts.
    units : int
        Units of work run (first attempts).
    failed : dict
        Profile label -> last error, for profiles that failed for good (NaN in the game).
    seconds : float
        Wall time of the build.
    """

    total: int
    from_cache: int = 0
    simulated: int = 0
    retried: int = 0
    units: int = 0
    failed: dict[str, str] = field(default_factory=dict)
    seconds: float = 0.0

    def summary(self) -> str:
        """One line for the command line."""
        return (
            f"{self.total} profiles: {self.from_cache} from the cache, {self.simulated} simulated in "
            f"{self.units} units{f', {self.retried} retries' if self.retried else ''}, {len(self.failed)} failed, "
            f"{self.seconds:.2f} s"
        )


def _run_units(
    source: ProfileSource,
    state: np.ndarray,
    sizes: Sequence[int],
    k: int,
    steps_per_role: int,
    units: list[np.ndarray],
    executor: concurrent.futures.Executor | None,
) -> Iterator[tuple[np.ndarray, tuple[np.ndarray, list[str | None]]]]:
    if executor is None:
        for unit in units:
            yield unit, evaluate_unit(source, state, sizes, k, steps_per_role, unit)
        return
    futures = {executor.submit(evaluate_unit, source, state, sizes, k, steps_per_role, u): u for u in units}
    try:
        for future in concurrent.futures.as_completed(futures):
            unit = futures[future]
            try:
                result = future.result()
            except (PluginBugError, SimulatorUnavailableError):
                raise
            except Exception as error:  # a worker died or the task could not run
                message = f"{type(error).__name__}: {error}"
                result = (np.full((len(unit), len(sizes)), np.nan), [message] * len(unit))
            yield unit, result
    finally:
        for future in futures:
            future.cancel()


def evaluate_profiles(
    source: ProfileSource,
    roles: Sequence[Sequence[str]],
    state: np.ndarray,
    leaves: np.ndarray,
    *,
    k: int,
    steps_per_role: int,
    cache: ProfileCache | None = None,
    cache_context: str | None = None,
    executor: concurrent.futures.Executor | None = None,
    parallelism: int = 1,
    unit_size: int | None = None,
    retries: int = 2,
    progress: ProgressCallback | None = None,
) -> tuple[np.ndarray, BuildReport]:
    """The one profile-evaluation engine: costs ``(L, N)`` of the profiles ``leaves`` (leaf indices of the
    role-sequence tree, distinct, in any order), for every front end — a full build, exploration, adaptive sampling.

    Cached rows are read first and checked (an invalid row is re-simulated, with a
    :class:`~egta_core.errors.ProfileCacheWarning` naming the profile; a non-finite value is never used);
    the rest is cut into units of whole sub-trees and simulated (here or through ``executor``), each
    finished unit stored in ``cache`` at once; a profile that fails is retried ``retries`` times alone,
    then reported by its label in the :class:`BuildReport` with its costs left NaN.
    """
    sizes = [len(r) for r in roles]
    leaves = np.asarray(leaves, dtype=np.int64)
    is_sorted = bool(len(leaves) < 2 or (leaves[1:] > leaves[:-1]).all())  # a full build's are
    order = np.arange(len(leaves)) if is_sorted else np.argsort(leaves, kind="stable")  # units: runs of sorted leaves
    sorted_leaves = leaves if is_sorted else leaves[order]
    if not is_sorted and len(leaves) > 1 and not (sorted_leaves[1:] > sorted_leaves[:-1]).all():
        raise EgtaError("evaluate_profiles needs distinct profiles (a leaf is given twice)")
    every = is_sorted and len(leaves) == math.prod(sizes) ** k and (not len(leaves) or leaves[-1] == len(leaves) - 1)
    # the schedules are for the cache and the failure labels: a full build's come from a table made once
    schedules = role_schedules(sizes, k) if every else schedules_of(sorted_leaves, sizes, k)
    costs = np.full((len(leaves), len(sizes)), np.nan)  # in sorted order until the end
    report = BuildReport(total=len(leaves))
    missing = np.ones(len(leaves), dtype=bool)
    if cache is not None and len(leaves):
        if cache_context is None:
            raise EgtaError("a cache needs a cache_context (egta_core.building.builder.build_context)")
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            found, cached = cache.get_many(cache_context, schedules)
        for warning in caught:
            if isinstance(warning.message, InvalidCacheRowWarning):
                label = profile_label(schedules[warning.message.index], roles)
                warnings.warn(
                    f"the cached row of profile {label} is invalid ({warning.message.reason}); simulating it again",
                    ProfileCacheWarning,
                    stacklevel=3,
                )
            else:
                warnings.warn_explicit(warning.message, warning.category, warning.filename, warning.lineno)
        found = np.asarray(found, dtype=bool) & np.isfinite(cached).all(axis=1)  # never a non-finite value
        costs[found] = cached[found]
        missing = ~found
        report.from_cache = int(found.sum())
    done = report.from_cache
    if progress is not None:
        progress(done, len(leaves))
    pending = sorted_leaves[missing]
    if unit_size is None:
        unit_size = default_unit_size(len(pending), executor is not None, parallelism, implements(source, Simulator))
    units = plan_units(pending, math.prod(sizes), k, unit_size)
    report.units = len(units)
    attempts: dict[int, int] = {}
    errors: dict[int, str] = {}
    while units:
        again: list[np.ndarray] = []
        for unit, (unit_costs, unit_errors) in _run_units(source, state, sizes, k, steps_per_role, units, executor):
            good = np.isfinite(unit_costs).all(axis=1)
            if any(e is not None for e in unit_errors):
                good &= np.array([e is None for e in unit_errors], dtype=bool)
            for row in np.flatnonzero(~good):
                leaf = int(unit[row])
                errors[leaf] = unit_errors[row] or f"non-finite costs {unit_costs[row].tolist()}"
                attempts[leaf] = attempts.get(leaf, 0) + 1
                if attempts[leaf] <= retries:
                    again.append(unit[row : row + 1])
            kept = unit[good]
            if len(kept):
                rows = np.searchsorted(sorted_leaves, kept)  # where each kept leaf sits
                costs[rows] = unit_costs[good]
                if errors:  # a retried profile that now succeeded
                    for leaf in kept:
                        errors.pop(int(leaf), None)
                if cache is not None:
                    assert cache_context is not None
                    cache.put_many(cache_context, schedules[rows], unit_costs[good])
            report.simulated += len(kept)
            done += len(kept)
            if progress is not None:
                progress(done, len(leaves))
        report.retried += len(again)
        units = again  # retries go one profile at a time, so one bad profile cannot sink others
    for leaf, message in sorted(errors.items()):
        report.failed[profile_label(schedules[int(np.searchsorted(sorted_leaves, leaf))], roles)] = message
    if is_sorted:
        return costs, report
    out = np.empty_like(costs)
    out[order] = costs
    return out, report


def sample_context(context: str, seed: int, sample: int) -> str:
    """The cache key of sample ``sample`` of a build seeded ``seed`` whose key is ``context`` (each sample
    is its own noise realization, so its own entry)."""
    import hashlib

    return hashlib.sha256(f"{context}|sample|{seed}|{sample}".encode()).hexdigest()


def build_game(
    source: ProfileSource,
    roles: Sequence[Sequence[str]],
    state: np.ndarray,
    *,
    k: int,
    steps_per_role: int,
    players: Sequence[str] | None = None,
    cache: ProfileCache | None = None,
    cache_context: str | None = None,
    executor: concurrent.futures.Executor | None = None,
    parallelism: int = 1,
    unit_size: int | None = None,
    retries: int = 2,
    progress: ProgressCallback | None = None,
    title: str = "",
    force: bool = False,
    profiles: np.ndarray | None = None,
) -> tuple[MetaGame, BuildReport]:
    """The meta-game of role sequences from ``state``; see the module docstring.

    Parameters
    ----------
    source : Simulator or ProfileEvaluator
        A batch-first simulator (prefix sharing) or a whole-profile evaluator.
    roles : sequence of sequence of str
        Player ``i``'s role names.
    state : numpy.ndarray
        Start state, shape ``(n,)``.
    k : int
        Number of segments (role switches) in a strategy.
    steps_per_role : int
        Steps ``T_rs`` each role is held.
    players : sequence of str, optional
        Player names for the game.
    cache : ProfileCache, optional
        Read first; every finished unit is stored at once. Needs ``cache_context``.
    cache_context : str, optional
        This build's key, from :func:`build_context` (or :func:`egta_core.building.cache.context_key`).
    executor : concurrent.futures.Executor, optional
        Where units run; ``None`` runs them here, one after another.
    parallelism : int
        Workers behind ``executor`` (sets the default unit size).
    unit_size : int, optional
        Profiles per unit; default :func:`default_unit_size`.
    retries : int
        Extra attempts for a failed profile (each alone in its unit).
    progress : callable, optional
        ``progress(profiles_done, profiles_total)`` at the start and after every unit.
    title : str
        The game's title.
    force : bool
        Build even beyond :data:`egta_core.games.limits.MAX_BUILD_PROFILES` profiles.
    profiles : numpy.ndarray, optional
        ``(P, N)`` strategy indices: simulate only these profiles (``egta game --profiles``); every
        other profile of the game is missing. Default: all.

    Returns
    -------
    (MetaGame, BuildReport)
        Player ``i`` has ``|R_i|^k`` strategies labelled ``"r1>r2>...>rk"``; the game has NaN
        (is incomplete) exactly where the report lists failed profiles (and, with ``profiles``,
        where it was not asked for).
    """
    start = time.perf_counter()
    if k < 1 or steps_per_role < 1:
        raise EgtaError(f"k and steps per role must be at least 1 (got k={k}, steps per role={steps_per_role})")
    if retries < 0:
        raise EgtaError(f"retries must be >= 0, got {retries}")
    if cache is not None and cache_context is None:
        raise EgtaError("a cache needs a cache_context (egta_core.building.builder.build_context)")
    sizes = [len(r) for r in roles]
    n_players = len(sizes)
    state = np.asarray(state, dtype=float)
    if implements(source, Simulator):
        if n_players != source.num_players:
            raise EgtaError(f"{n_players} role lists for a {source.num_players}-player simulator")
        if state.shape != (source.state_size,):
            raise EgtaError(f"start state has shape {state.shape}, the simulator needs ({source.state_size},)")
    elif not implements(source, ProfileEvaluator):
        raise EgtaError(
            f"{type(source).__name__} is neither a Simulator (advance) nor a ProfileEvaluator (evaluate); "
            "see egta_core.contracts"
        )
    n_leaves = math.prod(sizes) ** k
    if profiles is None:
        check_build_size(n_leaves, n_players, k, force=force)  # before a schedule is made
        leaves = np.arange(n_leaves, dtype=np.int64)
    else:
        check_game_size([s**k for s in sizes], source="the game")  # the tensor is dense
        profiles = np.asarray(profiles, dtype=np.int64).reshape(-1, n_players)
        bounds = np.array([s**k for s in sizes])
        if ((profiles < 0) | (profiles >= bounds)).any():
            raise EgtaError(f"a profile's strategy index is outside the game ({' x '.join(map(str, bounds))})")
        leaves = np.unique(profile_leaves(profiles, sizes, k))
        check_build_size(len(leaves), n_players, k, force=force)
    costs, report = evaluate_profiles(
        source,
        roles,
        state,
        leaves,
        k=k,
        steps_per_role=steps_per_role,
        cache=cache,
        cache_context=cache_context,
        executor=executor,
        parallelism=parallelism,
        unit_size=unit_size,
        retries=retries,
        progress=progress,
    )
    report.seconds = time.perf_counter() - start
    if profiles is not None:
        every = np.full((n_leaves, n_players), np.nan)
        every[leaves] = costs
        costs = every
    tensor = leaf_costs_to_tensor(costs, sizes, k)
    game = MetaGame(tensor, [sequence_labels(r, k) for r in roles], players, title)
    return game, report


# --------------------------------------------------------------------------- front ends
def build_metagame(
    simulator: ProfileSource,
    roles: Sequence[Sequence[str]],
    state: np.ndarray,
    *,
    k: int,
    steps_per_role: int,
    players: Sequence[str] | None = None,
    cache: ProfileCache | None = None,
    cache_context: str | None = None,
    progress: ProgressCallback | None = None,
    title: str = "",
) -> MetaGame:
    """:func:`build_game` in this process, returning only the game (incomplete where profiles failed)."""
    game, _ = build_game(
        simulator,
        roles,
        state,
        k=k,
        steps_per_role=steps_per_role,
        players=players,
        cache=cache,
        cache_context=cache_context,
        progress=progress,
        title=title,
    )
    return game


def domain_source(domain: Domain) -> ProfileSource:
    """What evaluates a domain's profiles: its ``evaluator`` if it has one, else its ``simulator``."""
    if implements(domain, HasEvaluator) and domain.evaluator is not None:
        return domain.evaluator
    if domain.simulator is None:
        raise EgtaError(f"domain {domain.name!r} has neither a simulator nor an evaluator")
    return domain.simulator


def build_context(domain: Domain, state: np.ndarray, steps_per_role: int) -> str:
    """The one cache key of a domain build: name, parameters, version, start state, steps per role.

    The version is the domain's own ``version`` (:class:`~egta_core.contracts.Versioned`)
    when it declares one, else its simulator's.
    """
    if implements(domain, Versioned):
        version = domain.version
    else:
        source = domain_source(domain)
        version = source.version if implements(source, Simulator) else ""
    if not version:
        raise EgtaError(f"domain {domain.name!r} declares no version (its cache entries could go stale)")
    return context_key(domain.name, domain.parameters, version, state, steps_per_role)


def sample_seed(seed: int, sample: int) -> int:
    """The noise seed of sample ``sample`` of a build seeded ``seed`` (:class:`~egta_core.contracts.Stochastic`)."""
    return int(np.random.SeedSequence([int(seed), int(sample)]).generate_state(1, dtype=np.uint32)[0])


def build_domain_game(
    domain: Domain,
    state: np.ndarray | None = None,
    *,
    k: int,
    steps_per_role: int,
    cache: ProfileCache | None = None,
    executor: concurrent.futures.Executor | None = None,
    parallelism: int = 1,
    unit_size: int | None = None,
    retries: int = 2,
    progress: ProgressCallback | None = None,
    force: bool = False,
    samples: int = 1,
    seed: int = 0,
    profiles: np.ndarray | None = None,
) -> tuple[MetaGame, BuildReport]:
    """:func:`build_game` for a registered domain, with its source and cache key worked out.

    ``profiles`` ``(P, N)``: simulate only these (every other profile is missing), as
    ``egta game --profiles FILE`` does for the profiles ``egta reduce --needed`` lists.

    ``samples > 1``, or any build with a noisy (:class:`~egta_core.contracts.Stochastic`)
    simulator: build once per noise realization ``sample(sample_seed(seed, s))``, ``s = 0 ..
    samples - 1``, and return the game of their means with every sample kept
    (:attr:`MetaGame.samples`). Each sample has its own cache key
    (the build's and ``(seed, s)``), so a rebuild with more samples simulates only the new ones.
    """
    state = domain.initial_state() if state is None else np.asarray(state, dtype=float)
    if samples < 1:
        raise EgtaError(f"samples must be at least 1, got {samples}")
    wanted = math.prod(len(r) for r in domain.roles) ** k if profiles is None else len(profiles)
    # every sample is a build of its own: refuse the whole before the first one starts
    check_build_size(wanted, len(domain.roles), k, force=force, samples=samples)
    source = domain_source(domain)
    if samples > 1 or (implements(source, Stochastic) and source.is_stochastic):
        # a noisy simulator is always built from seeded realizations (never the world's own noise)
        return _build_samples(
            domain,
            state,
            k=k,
            steps_per_role=steps_per_role,
            cache=cache,
            executor=executor,
            parallelism=parallelism,
            unit_size=unit_size,
            retries=retries,
            progress=progress,
            force=force,
            samples=samples,
            seed=seed,
            profiles=profiles,
        )
    return build_game(
        domain_source(domain),
        domain.roles,
        state,
        k=k,
        steps_per_role=steps_per_role,
        players=domain.players,
        cache=cache,
        cache_context=None if cache is None else build_context(domain, state, steps_per_role),
        executor=executor,
        parallelism=parallelism,
        unit_size=unit_size,
        retries=retries,
        progress=progress,
        title=f"{domain.name} role sequences, k={k}, steps per role={steps_per_role}",
        force=force,
        profiles=profiles,
    )


def _build_samples(
    domain: Domain, state: np.ndarray, *, samples: int, seed: int, progress, **options
) -> tuple[MetaGame, BuildReport]:

    source = domain_source(domain)
    if not implements(source, Stochastic):
        raise EgtaError(
            f"domain {domain.name!r} is deterministic (its simulator has no sample(seed)): one sample per profile "
            "is exact, so --samples must be 1"
        )
    if not source.is_stochastic:
        raise EgtaError(
            f"domain {domain.name!r} is deterministic with these parameters (no noise): every sample would be the "
            "same, so --samples must be 1"
        )
    base = build_context(domain, state, options["steps_per_role"]) if options["cache"] is not None else None
    games: list[MetaGame] = []
    total = BuildReport(total=0)
    for s in range(samples):
        context = None if base is None else sample_context(base, seed, s)

        def step_progress(done: int, count: int, s: int = s) -> None:
            if progress is not None:
                progress(s * count + done, samples * count)

        game, report = build_game(
            source.sample(sample_seed(seed, s)),
            domain.roles,
            state,
            players=domain.players,
            cache_context=context,
            progress=step_progress,
            title=f"{domain.name} role sequences, k={options['k']}, steps per role={options['steps_per_role']}, "
            f"{samples} samples (seed {seed})",
            **options,
        )
        games.append(game)
        total.total += report.total
        total.from_cache += report.from_cache
        total.simulated += report.simulated
        total.retried += report.retried
        total.units += report.units
        total.seconds += report.seconds
        total.failed.update({f"sample {s}: {label}": message for label, message in report.failed.items()})
    shape = games[0].shape
    profiles = np.array(list(np.ndindex(*shape)), dtype=np.int64).reshape(-1, len(shape))
    rows, values = [], []
    for game in games:
        flat = game.costs.reshape(-1, len(shape))
        known = np.isfinite(flat).all(axis=1)  # a failed profile contributes no sample
        rows.append(profiles[known])
        values.append(flat[known])
    sampled = MetaGame.from_samples(
        shape, np.concatenate(rows), np.concatenate(values), games[0].strategies, games[0].players, games[0].title
    )
    return sampled, total


def build_domain_metagame(
    domain: Domain,
    state: np.ndarray | None = None,
    *,
    k: int,
    steps_per_role: int,
    cache: ProfileCache | None = None,
    progress: ProgressCallback | None = None,
) -> MetaGame:
    """:func:`build_domain_game` in this process, returning only the game."""
    game, _ = build_domain_game(domain, state, k=k, steps_per_role=steps_per_role, cache=cache, progress=progress)
    return game


def build_metagame_naive(
    simulator: Simulator,
    roles: Sequence[Sequence[str]],
    state: np.ndarray,
    *,
    k: int,
    steps_per_role: int,
    players: Sequence[str] | None = None,
) -> MetaGame:
    """The same game, simulating each profile on its own from ``state`` (a reference for tests; slow)."""
    sizes = [len(r) for r in roles]
    schedules = role_schedules(sizes, k)
    leaf_costs = np.empty((len(schedules), len(sizes)))
    for p, schedule in enumerate(schedules):
        current = np.asarray(state, dtype=float)[None, :]
        total = np.zeros((1, len(sizes)))
        for segment in schedule:
            current, costs = advance(simulator, current, segment[None, :].astype(np.int64), steps_per_role)
            total = total + costs
        leaf_costs[p] = (total + terminal_costs(simulator, current))[0]
    tensor = leaf_costs_to_tensor(leaf_costs, sizes, k)
    return MetaGame(tensor, [sequence_labels(r, k) for r in roles], players)
