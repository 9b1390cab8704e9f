"""Planning without the full game: best-response exploration of pure role-sequence profiles.

A team of ``N`` robots with ``R`` roles and ``k`` switches has ``(R^k)^N`` profiles — 4,096 for
four robots, 10^9 for ten (``R = 2, k = 3``). Robots differ in their state (where each holds
the payload), so the game is not symmetric and a role-symmetric reduction would not be exact.
Instead this module explores the game one pure profile at a time, in the spirit of EGTA's
*quiesce* (restricted games grown by best responses, each candidate confirmed against every
unilateral deviation):

1. start from a profile (every robot on its first strategy — "lead throughout" — and every
   robot on its last, "follow throughout");
2. simulate the profile and **all** ``N (R^k - 1)`` unilateral deviations from it (one batch
   through the build engine, :func:`egta_core.building.builder.evaluate_unit`, prefix sharing inside
   it, cached under the build's own key);
3. if no player gains more than the tolerance by deviating, the profile is a **confirmed pure
   Nash equilibrium of the full game** — every deviation was simulated, none helps;
4. otherwise the player with the largest gain moves to its best response (ties: lowest player,
   then lowest strategy) and the search goes on, until confirmed, a profile repeats (a
   best-response cycle) or ``max_rounds`` pass.

Selection is the planner's rule restricted to what was seen: the confirmed equilibrium of least
social cost (rounded as :func:`egta_core.planning.planner.select_equilibrium` rounds), then the
lexicographically smallest profile; if none was confirmed, the visited profile of least regret
(an ε-equilibrium whose ε is measured exactly, since all its deviations were simulated). No
random number enters, so robots observing the same state select the same profile.

Cost per replan: about ``rounds * N (R^k - 1)`` profiles — linear in ``N`` — against the full
game's ``(R^k)^N``.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np

from egta_core.building.builder import build_context, domain_source, evaluate_profiles, profile_leaves
from egta_core.contracts import Domain, ProfileCache, ProfileEvaluator, Simulator
from egta_core.errors import EgtaError
from egta_core.games.arrays import unilateral_deviations

#: A profile counts as an equilibrium when no player gains more than this times the costs' scale.
DEFAULT_TOLERANCE = 1e-9
#: Best-response moves per start before the search gives up (it then keeps its least-regret profile).
DEFAULT_MAX_ROUNDS = 40


@dataclass
class Exploration:
    """What one exploration found.

    Attributes
    ----------
    profile : tuple of int
        The selected pure profile: each player's strategy (role-sequence) index.
    costs : numpy.ndarray
        Each player's cost there, ``(N,)``.
    player_regrets : numpy.ndarray
        Each player's gain from its best unilateral deviation there (all simulated), ``(N,)``.
    confirmed : list of tuple of int
        Every confirmed pure equilibrium found.
    profiles_evaluated : int
        Distinct profiles whose costs the search used.
    profiles_simulated : int
        Of those, how many were simulated now (the rest came from the cache).
    rounds : int
        Profiles whose deviations were checked, over all starts.
    """

    profile: tuple[int, ...]
    costs: np.ndarray
    player_regrets: np.ndarray
    confirmed: list[tuple[int, ...]] = field(default_factory=list)
    profiles_evaluated: int = 0
    profiles_simulated: int = 0
    rounds: int = 0

    @property
    def regret(self) -> float:
        """The largest gain of any player from deviating (0 at a confirmed equilibrium)."""
        return float(self.player_regrets.max())

    @property
    def is_confirmed(self) -> bool:
        """Whether the selected profile is a confirmed equilibrium."""
        return self.profile in self.confirmed


class ProfileOracle:
    """Costs of chosen pure profiles of a domain's role-sequence game, simulated on demand.

    Profiles are tuples of strategy indices (player ``i``'s strategy encodes its role in each of
    the ``k`` segments, first segment most significant, as in the full game's labels). Costs are
    kept per exploration and, when ``cache`` is given, in the profile cache under the same key a
    full build of this state would use. ``source`` replaces the domain's simulator (one noise
    realization of it, say) and then needs its own ``cache_context`` to be cached. Profiles are evaluated
    by the build engine (:func:`~egta_core.building.builder.evaluate_profiles`): cached rows checked,
    failures retried ``retries`` times; a profile that still fails raises :class:`EgtaError` naming it.
    ``executor`` (with its ``parallelism``) simulates them in other processes, as a build does.
    """

    def __init__(
        self,
        domain: Domain,
        state: np.ndarray,
        *,
        k: int,
        steps_per_role: int,
        cache: ProfileCache | None = None,
        source: Simulator | ProfileEvaluator | None = None,
        cache_context: str | None = None,
        retries: int = 2,
        executor: Any = None,
        parallelism: int = 1,
    ) -> None:
        self.source = domain_source(domain) if source is None else source
        self.roles = [list(r) for r in domain.roles]
        self.retries = int(retries)
        self.executor, self.parallelism = executor, int(parallelism)
        self.state = np.asarray(state, dtype=float)
        self.k = int(k)
        self.steps_per_role = int(steps_per_role)
        self.sizes = [len(r) for r in domain.roles]
        self.num_players = len(self.sizes)
        self.strategies = [size**self.k for size in self.sizes]
        self.cache = cache
        if cache is not None and cache_context is None:
            if source is not None:
                raise EgtaError("a replaced source needs its own cache_context (the domain's key is not its key)")
            cache_context = build_context(domain, self.state, steps_per_role)
        self.context = cache_context
        self._known: dict[tuple[int, ...], np.ndarray] = {}
        self.simulated = 0

    def leaves(self, profiles: np.ndarray) -> np.ndarray:
        """The build engine's leaf index of each profile ``(P, N)`` (:func:`~.builder.profile_leaves`)."""
        return profile_leaves(profiles, self.sizes, self.k)

    def costs(self, profiles: Sequence[tuple[int, ...]]) -> np.ndarray:
        """Costs ``(P, N)`` of the profiles, simulating those not seen before."""
        wanted = [p if type(p) is tuple else tuple(int(s) for s in p) for p in profiles]
        missing = sorted({p for p in wanted if p not in self._known})
        if missing:
            leaves = self.leaves(np.array(missing))
            order = np.argsort(leaves)
            leaves = leaves[order]
            ordered = [missing[j] for j in order]
            values, report = evaluate_profiles(
                self.source,
                self.roles,
                self.state,
                leaves,
                k=self.k,
                steps_per_role=self.steps_per_role,
                cache=self.cache,
                cache_context=self.context,
                retries=self.retries,
                executor=self.executor,
                parallelism=self.parallelism,
            )
            if report.failed:
                label, message = next(iter(report.failed.items()))
                raise EgtaError(
                    f"exploration could not evaluate {len(report.failed)} of {len(leaves)} profiles after "
                    f"{self.retries} retries: {label}: {message}"
                )
            self.simulated += report.simulated
            block = np.array(values, dtype=float)  # one copy; each profile keeps a row of it
            for profile, value in zip(ordered, block, strict=True):
                self._known[profile] = value
        return np.array([self._known[p] for p in wanted])

    @property
    def evaluated(self) -> int:
        """Distinct profiles whose costs are known to this oracle."""
        return len(self._known)


class CostOracle(Protocol):
    """What :func:`explore` asks of an oracle (:class:`ProfileOracle` is one; so is a utility design's)."""

    @property
    def strategies(self) -> Sequence[int]:
        """Each player's number of strategies."""
        ...

    @property
    def num_players(self) -> int:
        """Players."""
        ...

    def costs(self, profiles: Sequence[tuple[int, ...]]) -> np.ndarray:
        """Each player's cost of each profile, ``(P, N)``."""
        ...

    @property
    def evaluated(self) -> int:
        """Distinct profiles known."""
        ...

    @property
    def simulated(self) -> int:
        """Profiles simulated."""
        ...


def explore(
    oracle: CostOracle,
    starts: Sequence[tuple[int, ...]] | None = None,
    *,
    tolerance: float = DEFAULT_TOLERANCE,
    max_rounds: int = DEFAULT_MAX_ROUNDS,
    objective: Callable[[Sequence[tuple[int, ...]]], np.ndarray] | None = None,
) -> Exploration:
    """Best-response exploration from each start; see the module docstring.

    Parameters
    ----------
    oracle : CostOracle
        Evaluates profiles (a :class:`ProfileOracle`, or one seen through a utility design).
    starts : sequence of profiles, optional
        Default: every player on its first strategy, then every player on its last.
    tolerance : float
        A player gaining at most ``tolerance`` times the largest absolute cost seen does not move.
    max_rounds : int
        Profiles checked per start, at most.
    objective : callable, optional
        ``objective(profiles) -> (P,)``: the team objective the choice among confirmed profiles
        minimises (default: the sum of the oracle's costs).
    """
    strategies = oracle.strategies
    n = oracle.num_players
    if starts is None:
        starts = [tuple([0] * n), tuple(s - 1 for s in strategies)]
    checked: dict[tuple[int, ...], np.ndarray] = {}  # profile -> player regrets (every deviation simulated)
    confirmed: list[tuple[int, ...]] = []
    rounds = 0
    for start in starts:
        profile = tuple(int(s) for s in start)
        path: set[tuple[int, ...]] = set()
        for _ in range(max_rounds):
            if profile in path:
                break  # a best-response cycle
            path.add(profile)
            groups = unilateral_deviations(profile, strategies)
            deviations = [d for group in groups for d in group]
            costs = oracle.costs([profile, *deviations])
            rounds += profile not in checked
            here = costs[0]
            best = here.copy()
            best_strategy = list(profile)
            j = 1
            for i, group in enumerate(groups):  # player i's deviations, in order: the first of the least wins
                for deviation in group:
                    if costs[j, i] < best[i]:
                        best[i] = costs[j, i]
                        best_strategy[i] = deviation[i]
                    j += 1
            gains = np.maximum(here - best, 0.0)
            checked[profile] = gains
            scale = max(1e-300, float(np.abs(costs).max()))
            if gains.max() <= tolerance * scale:
                if profile not in confirmed:
                    confirmed.append(profile)
                break
            mover = int(np.argmax(gains))  # the first of the largest gains
            profile = profile[:mover] + (best_strategy[mover],) + profile[mover + 1 :]
    pool = confirmed or list(checked)
    pool_costs = oracle.costs(pool)
    scale = max(1e-300, float(np.abs(pool_costs).max()))
    team = pool_costs.sum(axis=1) if objective is None else np.asarray(objective(pool), dtype=float)
    team_scale = scale if objective is None else max(1e-300, float(np.abs(team).max()))
    rank = {profile: round(float(value) / team_scale, 9) for profile, value in zip(pool, team, strict=True)}

    def key(item: tuple[tuple[int, ...], np.ndarray]) -> tuple:
        profile, _ = item
        regret = 0.0 if confirmed else round(float(checked[profile].max()) / scale, 9)
        return (regret, rank[profile], profile)

    chosen, chosen_costs = min(zip(pool, pool_costs, strict=True), key=key)
    return Exploration(
        profile=chosen,
        costs=np.array(chosen_costs),
        player_regrets=checked[chosen],
        confirmed=confirmed,
        profiles_evaluated=oracle.evaluated,
        profiles_simulated=oracle.simulated,
        rounds=rounds,
    )
