"""Build a meta-game by simulating every profile of role *sequences*.

With ``k`` role switches and ``T_rs`` steps per role, player ``i``'s strategies are its
roles^k (a role for each segment), labelled ``"leader>follower>leader"``. A profile
fixes every player's role in every segment; its costs are each player's cost summed
over the ``k * T_rs`` simulated steps, plus the simulator's optional cost-to-go at
the end (``simulator.terminal_cost``).

Profiles that begin with the same joint roles share their first segments, so the
builder simulates a tree: depth ``d`` holds one state per distinct prefix of ``d``
joint roles, ``J^d`` of them for ``J = |R1| * ... * |RN|``, each advanced from its
parent in one batch. That is ``J + J^2 + ... + J^k`` segment simulations instead of
``k * J^k`` (84 instead of 192 for the paper's 2 robots, 2 roles, k = 3).

Profiles already in the cache are not simulated; only the prefixes that lead to a
missing profile are.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Sequence

import numpy as np

from egta_core.cache import MemoryCache, context_key
from egta_core.errors import EgtaError
from egta_core.game import MetaGame
from egta_core.simulator import Domain, Simulator, terminal_costs

#: Largest number of states advanced in one call (bounds memory on big trees).
MAX_BATCH = 4096

ProgressCallback = Callable[[int, int], None]


def sequence_labels(roles: Sequence[str], k: int, separator: str = ">") -> list[str]:
    """Labels of all role sequences of length ``k``, first segment most significant."""
    return [separator.join(seq) for seq in itertools.product(roles, repeat=k)]


def joint_roles(sizes: Sequence[int]) -> np.ndarray:
    """Every joint role ``(J, N)``, row-major (last player fastest)."""
    return np.array(list(itertools.product(*(range(s) for s in sizes))), dtype=np.int64).reshape(-1, len(sizes))


def role_schedules(sizes: Sequence[int], k: int) -> np.ndarray:
    """Every profile's schedule ``(J^k, k, N)``: the joint role of each segment, leaf order."""
    joints = joint_roles(sizes)
    leaves = np.array(list(itertools.product(range(len(joints)), repeat=k)), dtype=np.int64).reshape(-1, k)
    return joints[leaves].astype(np.int8 if max(sizes) < 127 else np.int64)


def _leaf_costs_to_tensor(leaf_costs: np.ndarray, sizes: Sequence[int], k: int) -> np.ndarray:
    n = len(sizes)
    tensor = leaf_costs.reshape(tuple(sizes) * k + (n,))
    order = [d * n + i for i in range(n) for d in range(k)] + [k * n]
    return tensor.transpose(order).reshape(tuple(s**k for s in sizes) + (n,))


def build_metagame(
    simulator: Simulator,
    roles: Sequence[Sequence[str]],
    state: np.ndarray,
    *,
    k: int,
    steps_per_role: int,
    players: Sequence[str] | None = None,
    cache: MemoryCache | None = None,
    cache_context: str | None = None,
    progress: ProgressCallback | None = None,
    title: str = "",
) -> MetaGame:
    """The meta-game of role sequences from ``state``; see the module docstring.

    Parameters
    ----------
    simulator : Simulator
        Batch-first simulator of the dynamic game.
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
    cache : MemoryCache, optional
        Profile cache to read first and fill; needs ``cache_context``.
    cache_context : str, optional
        :func:`egta_core.cache.context_key` of this build.
    progress : callable, optional
        Called as ``progress(profiles_done, profiles_total)`` after each batch.
    title : str
        The game's title.

    Returns
    -------
    MetaGame
        Player ``i`` has ``|R_i|^k`` strategies labelled ``"r1>r2>...>rk"``.
    """
    if k < 1 or steps_per_role < 1:
        raise EgtaError(f"k and steps per role must be at least 1 (got k={k}, steps per role={steps_per_role})")
    if cache is not None and cache_context is None:
        raise EgtaError("a cache needs a cache_context (egta_core.cache.context_key)")
    sizes = [len(r) for r in roles]
    n_players = len(sizes)
    if n_players != simulator.num_players:
        raise EgtaError(f"{n_players} role lists for a {simulator.num_players}-player simulator")
    state = np.asarray(state, dtype=float)
    if state.shape != (simulator.state_size,):
        raise EgtaError(f"start state has shape {state.shape}, the simulator needs ({simulator.state_size},)")
    joints = joint_roles(sizes)
    n_joint = len(joints)
    n_leaves = n_joint**k
    schedules = role_schedules(sizes, k)
    leaf_costs = np.full((n_leaves, n_players), np.nan)
    missing = np.ones(n_leaves, dtype=bool)
    if cache is not None:
        found, cached = cache.get_many(cache_context, schedules)
        leaf_costs[found] = cached[found]
        missing = ~found
    total = n_leaves
    done = n_leaves - int(missing.sum())
    if progress is not None:
        progress(done, total)
    if missing.any():
        parent_states = state[None, :]
        parent_costs = np.zeros((1, n_players))
        parent_row = np.zeros(1, dtype=np.int64)  # prefix id -> row in parent_states
        for depth in range(1, k + 1):
            needed = np.flatnonzero(missing.reshape(n_joint**depth, -1).any(axis=1))
            rows = parent_row[needed // n_joint]
            child_states = np.empty((len(needed), state.size))
            child_costs = np.empty((len(needed), n_players))
            for begin in range(0, len(needed), MAX_BATCH):
                part = slice(begin, begin + MAX_BATCH)
                new_states, costs = simulator.advance(
                    parent_states[rows[part]], joints[needed[part] % n_joint], steps_per_role
                )
                child_states[part] = new_states
                child_costs[part] = parent_costs[rows[part]] + costs
                if progress is not None and depth == k:
                    progress(done + min(begin + MAX_BATCH, len(needed)), total)
            row_of = np.full(n_joint**depth, -1, dtype=np.int64)
            row_of[needed] = np.arange(len(needed))
            parent_states, parent_costs, parent_row = child_states, child_costs, row_of
        parent_costs = parent_costs + terminal_costs(simulator, parent_states)
        leaves = np.flatnonzero(missing)
        leaf_costs[leaves] = parent_costs[parent_row[leaves]]
        if not np.isfinite(leaf_costs[leaves]).all():
            bad = leaves[~np.isfinite(leaf_costs[leaves]).all(axis=1)]
            raise EgtaError(f"the simulator returned NaN or inf costs for {len(bad)} profile(s)")
        if cache is not None:
            cache.put_many(cache_context, schedules[leaves], leaf_costs[leaves])
    tensor = _leaf_costs_to_tensor(leaf_costs, sizes, k)
    strategies = [sequence_labels(r, k) for r in roles]
    return MetaGame(tensor, strategies, players, title)


def build_metagame_naive(
    simulator: Simulator,
    roles: Sequence[Sequence[str]],
    state: np.ndarray,
    *,
    k: int,
    steps_per_role: int,
    players: Sequence[str] | None = None,
) -> MetaGame:
    """The same game, simulating each profile on its own from ``state`` (a reference; slow)."""
    sizes = [len(r) for r in roles]
    schedules = role_schedules(sizes, k)
    leaf_costs = np.empty((len(schedules), len(sizes)))
    for p, schedule in enumerate(schedules):
        current = np.asarray(state, dtype=float)[None, :]
        total = np.zeros((1, len(sizes)))
        for segment in schedule:
            current, costs = simulator.advance(current, segment[None, :].astype(np.int64), steps_per_role)
            total = total + costs
        leaf_costs[p] = (total + terminal_costs(simulator, current))[0]
    tensor = _leaf_costs_to_tensor(leaf_costs, sizes, k)
    return MetaGame(tensor, [sequence_labels(r, k) for r in roles], players)


def build_domain_metagame(
    domain: Domain,
    state: np.ndarray | None = None,
    *,
    k: int,
    steps_per_role: int,
    cache: MemoryCache | None = None,
    progress: ProgressCallback | None = None,
) -> MetaGame:
    """:func:`build_metagame` for a registered domain, with its cache key worked out."""
    state = domain.initial_state() if state is None else np.asarray(state, dtype=float)
    context = None
    if cache is not None:
        context = context_key(domain.name, domain.parameters, domain.simulator.version, state, steps_per_role)
    return build_metagame(
        domain.simulator,
        domain.roles,
        state,
        k=k,
        steps_per_role=steps_per_role,
        players=domain.players,
        cache=cache,
        cache_context=context,
        progress=progress,
        title=f"{domain.name} role sequences, k={k}, steps per role={steps_per_role}",
    )
