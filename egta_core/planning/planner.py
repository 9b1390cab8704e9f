"""The receding-horizon role planner: one instance per robot, no communication.

At each role switch a robot's planner builds the meta-game of role sequences from the
state it observes (:mod:`egta_core.building.builder`), solves it, selects one equilibrium by the
rule below, and returns only *its own* role. Every robot runs its own copy, with its
own cache; because the rule is deterministic, copies given the same state, domain,
solver and seed select the same equilibrium and so agree on who does what.

**Selection rule** (documented; the same on every robot):

1. candidates are the equilibria the solver returned with regret ≤ ``tolerance``
   (1e-6) times the game's cost range; if there are none, the lowest-regret profile it returned;
2. prefer pure profiles to mixed ones;
3. then the lowest social cost (sum of every player's expected cost), compared after
   rounding to 1e-9 of the largest expected cost so that floating-point noise cannot split
   robots (relative, so scaling every cost changes no choice);
4. then the lexicographically smallest profile of strategy indices (most likely
   strategy of each player).

If the selected profile is mixed, each robot draws its own strategy from its own
mixed strategy with a generator seeded by ``(seed, step, player)``. Robots then draw
independently, so a mixed equilibrium can leave both in the same role: coordination
is guaranteed only by pure equilibria (the tests show both cases).

**Why independent robots agree.** Nothing random is shared: each robot has its own seed.
With a solver that returns *every* pure equilibrium (``pure-equilibria``,
``pure-then-replicator``), the candidate set — and so the selected profile — depends only on
the game, which every robot builds identically from the state it observes; the seed never
enters. A solver whose answer depends on its random start (replicator dynamics from a
seeded start, the paper's) lets two robots select different equilibria.
:func:`miscoordinated_switches` counts the switches at which that happened.

**Search.** ``search="full"`` (default) builds the whole meta-game (``(R^k)^N`` profiles) and
solves it; ``search="best-response"`` explores pure profiles only, confirming each candidate
against every unilateral deviation (:mod:`egta_core.planning.exploration`) — linear in the team size, for
teams whose full game is too large; ``search="explore"`` runs the exploration loop
(:func:`~egta_core.exploring.loop.double_oracle`: populations grown by exhaustive best
responses, restricted games solved by its seed-free default meta-solver, stopped when no robot gains
more than 1e-9 of the costs' scale — a certificate for the whole game, mixed equilibria included);
``search="auto"`` is ``full`` up to :data:`AUTO_FULL_LIMIT` profiles and ``best-response`` beyond.
None of them takes a seed, so robots agree either way.

**Noise.** With a noisy simulator (:class:`~egta_core.contracts.Stochastic`) each robot estimates
its meta-game from ``samples`` seeded noise realizations. ``sample_seeds="shared"`` (default) seeds
them from the observation alone — :func:`observation_seed` hashes the state rounded to 1e-6 and the
step — so robots that observe the same state draw the same samples, build the same game and select
the same profile; ``"own"`` seeds them from the robot's own seed and the step (independent samples:
robots may select different profiles). The solver's answers on a sampled game get the certified
bound only (no bootstrap: ``bootstrap=0``), which keeps a replan cheap.

Modes: ``closed-loop`` replans at every switch (every ``steps_per_role`` steps) and
takes the first role of its sequence; ``open-loop`` plans once at step 0 and follows
its whole sequence (holding the last role to the horizon); ``random`` takes a uniform
role at each switch from a generator seeded by ``(seed, player)`` (the paper's baseline).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from egta_core.building.builder import build_domain_game, build_domain_metagame, domain_source, sample_seed
from egta_core.building.cache import MemoryCache
from egta_core.contracts import MODES, Domain, Mode, Stochastic, implements
from egta_core.errors import EgtaError
from egta_core.games.metagame import MetaGame
from egta_core.planning.exploration import DEFAULT_TOLERANCE, ProfileOracle, explore
from egta_core.planning.selection import select_equilibrium
from egta_core.planning.utilities import (
    UTILITIES,
    Utility,
    UtilityOracle,
    expected_objective,
    null_strategies,
    team_objective,
    utility_game,
)
from egta_core.solving.contract import Solver
from egta_core.solving.results import Equilibrium, SolverResult
from egta_core.solving.running import run_solver

#: How a planner finds its equilibrium: the whole meta-game, best-response exploration of pure profiles, or
#: the exploration loop (double oracle / PSRO, :mod:`egta_core.exploring`).
Search = Literal["full", "best-response", "explore", "auto"]
SEARCHES: tuple[Search, ...] = ("full", "best-response", "explore", "auto")
#: ``search="auto"`` builds the full game up to this many profiles (8^4: four robots, two roles, k = 3).
AUTO_FULL_LIMIT = 4096
#: Where a noisy planner's samples come from.
SampleSeeds = Literal["shared", "own"]


def observation_seed(state: np.ndarray, step: int) -> int:
    """A seed every robot computes alike from what it observes: the state rounded to 1e-6 and the step."""
    import hashlib

    rounded = np.round(np.asarray(state, dtype=float), 6) + 0.0  # + 0.0: -0.0 and 0.0 hash alike
    digest = hashlib.sha256(rounded.tobytes() + int(step).to_bytes(8, "little", signed=True)).digest()
    return int.from_bytes(digest[:4], "little")


def miscoordinated_switches(planners: list[RecedingHorizonPlanner]) -> tuple[int, int]:
    """``(switches planned, switches miscoordinated)`` over the planners' histories.

    A switch is *coordinated* when every robot planned at it, all selected profiles have
    the same most likely pure profile ``P`` (a pure selection is its own ``P``), and every
    robot took its part of ``P``: the roles they took form the profile they all selected.
    Otherwise it is miscoordinated — different selections, or a mixed selection whose
    independent draws left the robots outside ``P``.
    """
    by_step = [{record.step: record for record in planner.history} for planner in planners]
    steps = sorted(set().union(*by_step))
    bad = 0
    for step in steps:
        records = [history.get(step) for history in by_step]
        if any(r is None for r in records):
            bad += 1
            continue
        chosen = {r.selected.pure_profile() for r in records if r is not None}
        if len(chosen) != 1:
            bad += 1
            continue
        (profile,) = chosen
        taken = all(
            r is not None and r.strategy == profile[planner.player]
            for r, planner in zip(records, planners, strict=True)
        )
        bad += not taken
    return len(steps), bad


@dataclass
class PlanRecord:
    """What one replan produced (kept for inspection and the summary).

    ``game`` and ``result`` are the full meta-game and the solver's answer (``search="full"``);
    ``None`` for best-response exploration, which records how many profiles it simulated.
    """

    step: int
    game: MetaGame | None
    result: SolverResult | None
    selected: Equilibrium
    strategy: int
    seconds: float
    profiles_simulated: int = 0
    #: ``J`` of the selected profile (in expectation when mixed) and the least ``J`` of the full
    #: table (NaN for exploration, which does not build it)
    objective: float = math.nan
    best_objective: float = math.nan

    @property
    def price_of_anarchy(self) -> float:
        """``J`` of the selected profile over the table's least ``J`` (NaN unless the least is positive)."""
        if not math.isfinite(self.best_objective) or self.best_objective <= 0:
            return math.nan
        return self.objective / self.best_objective


@dataclass
class RecedingHorizonPlanner:
    """One robot's role planner.

    Parameters
    ----------
    domain : Domain
        The robot's model of the world (simulator, roles).
    player : int
        Which player this robot is (0-based).
    solver : Solver, optional
        Needed for the ``closed-loop`` and ``open-loop`` modes.
    k : int
        Role switches looked ahead.
    steps_per_role : int
        ``T_rs``.
    mode : {"closed-loop", "open-loop", "random"}
    seed : int
        Seeds the solver, mixed-strategy draws and the random baseline.
    time_limit : float, optional
        Per-solve time limit in seconds.
    cache : MemoryCache, optional
        This robot's own profile cache (a new one by default).
    search : {"full", "best-response", "explore", "auto"}
        Build and solve the whole meta-game, explore pure profiles, or run the exploration loop (see the
        module docstring; ``solver`` is then unused).
    samples : int
        Noise realizations per replan with a noisy simulator (ignored otherwise).
    sample_seeds : {"shared", "own"}
        Seed them from the observation (default) or from this robot's own seed.
    utility : {"own", "team", "marginal"}
        What the robot's game charges each player (:mod:`egta_core.planning.utilities`): its own cost
        (the paper's, default), the domain's team objective ``J``, or its marginal contribution to ``J``.
        Selection is by least ``J`` whatever the design.
    null_role : str, optional
        ``marginal``: the role of each player's null strategy (default: its last role).
    """

    domain: Domain
    player: int
    solver: Solver | None = None
    k: int = 3
    steps_per_role: int = 5
    mode: Mode = "closed-loop"
    seed: int = 0
    time_limit: float | None = None
    cache: MemoryCache | None = None
    search: Search = "full"
    samples: int = 1
    sample_seeds: SampleSeeds = "shared"
    utility: Utility = "own"
    null_role: str | None = None
    history: list[PlanRecord] = field(default_factory=list)

    def __post_init__(self) -> None:
        if self.mode not in MODES:
            raise EgtaError(f"unknown mode {self.mode!r}; use one of {', '.join(MODES)}")
        if self.search not in SEARCHES:
            raise EgtaError(f"unknown search {self.search!r}; use one of {', '.join(SEARCHES)}")
        if self.search == "auto":
            profiles = 1
            for role_set in self.domain.roles:
                profiles *= len(role_set) ** self.k
            self.search = "full" if profiles <= AUTO_FULL_LIMIT else "best-response"
        if self.mode != "random" and self.solver is None and self.search == "full":
            raise EgtaError(f"mode {self.mode!r} needs a solver")
        if not 0 <= self.player < len(self.domain.roles):
            raise EgtaError(f"player {self.player} does not exist (the domain has {len(self.domain.roles)})")
        if self.k < 1 or self.steps_per_role < 1:
            raise EgtaError("k and steps per role must be at least 1")
        if self.cache is None:
            self.cache = MemoryCache()
        self._sequence: list[int] = []
        self._random = np.random.default_rng([self.seed, self.player])
        if self.samples < 1:
            raise EgtaError(f"samples must be at least 1, got {self.samples}")
        if self.sample_seeds not in ("shared", "own"):
            raise EgtaError(f"unknown sample_seeds {self.sample_seeds!r}; use shared or own")
        self._noise: bool | None = None  # whether the domain's simulator is noisy, found at the first plan
        if self.utility not in UTILITIES:
            raise EgtaError(f"unknown utility {self.utility!r}; use one of {', '.join(UTILITIES)}")
        self._null = null_strategies(self.domain, self.k, self.null_role) if self.utility == "marginal" else []
        if self.samples > 1:  # never silently one realization
            source = domain_source(self.domain)
            if not (implements(source, Stochastic) and bool(source.is_stochastic)):
                raise EgtaError(
                    f"domain {self.domain.name!r} is deterministic with these parameters: every sample would be "
                    "the same, so samples must be 1"
                )
            if self.search in ("best-response", "explore"):
                raise EgtaError(
                    f"samples > 1 needs search='full': {self.search} search evaluates one noise realization"
                )

    @property
    def roles(self) -> tuple[str, ...]:
        """This robot's role names."""
        return tuple(self.domain.roles[self.player])

    def _explore(self, state: np.ndarray, step: int, start: float) -> list[int]:
        base = ProfileOracle(self.domain, state, k=self.k, steps_per_role=self.steps_per_role, cache=self.cache)
        oracle = UtilityOracle(base, self.domain, self.utility, self._null)
        found = explore(oracle, objective=None if self.utility == "own" else oracle.objective)
        sizes = [len(r) ** self.k for r in self.domain.roles]
        strategies = tuple(_frozen(np.eye(size)[s]) for size, s in zip(sizes, found.profile, strict=True))
        scale = max(1e-300, float(np.abs(found.costs).max()))
        selected = Equilibrium(
            strategies, _frozen(found.costs), _frozen(found.player_regrets), found.regret, found.regret / scale
        )
        strategy = found.profile[self.player]
        seconds = time.perf_counter() - start
        chosen = float(oracle.objective([found.profile])[0])
        self.history.append(
            PlanRecord(step, None, None, selected, strategy, seconds, found.profiles_simulated, objective=chosen)
        )
        size = len(self.roles)
        return [(strategy // size ** (self.k - 1 - d)) % size for d in range(self.k)]

    def _explore_loop(self, state: np.ndarray, step: int, start: float) -> list[int]:
        import itertools

        from egta_core.exploring.loop import double_oracle
        from egta_core.exploring.tables import CostOracleTable

        base = ProfileOracle(self.domain, state, k=self.k, steps_per_role=self.steps_per_role, cache=self.cache)
        oracle = UtilityOracle(base, self.domain, self.utility, self._null)
        table = CostOracleTable(oracle, players=list(self.domain.players))
        first = tuple([0] * oracle.num_players)
        scale = max(1e-300, float(np.abs(oracle.costs([first])).max()))
        run = double_oracle(table, epsilon=DEFAULT_TOLERANCE * scale, max_iterations=200, seed=0)
        strategies = run.strategies
        supports = [np.flatnonzero(m > 0) for m in strategies]
        profiles = [tuple(int(s) for s in p) for p in itertools.product(*supports)]
        weights = np.array([math.prod(float(strategies[i][s]) for i, s in enumerate(p)) for p in profiles])
        costs = weights @ oracle.costs(profiles)
        gains = np.array(run.history[-1].gains)
        selected = Equilibrium(
            tuple(_frozen(m) for m in strategies),
            _frozen(costs),
            _frozen(gains),
            float(gains.max()),
            float(gains.max()) / max(1e-300, float(np.abs(costs).max())),
        )
        mixed = strategies[self.player]
        if selected.is_pure:
            strategy = int(np.argmax(mixed))
        else:
            strategy = int(np.random.default_rng([self.seed, step, self.player]).choice(len(mixed), p=mixed))
        objective = float(weights @ oracle.objective(profiles))
        self.history.append(
            PlanRecord(
                step, None, None, selected, strategy, time.perf_counter() - start, base.simulated, objective=objective
            )
        )
        size = len(self.roles)
        return [(strategy // size ** (self.k - 1 - d)) % size for d in range(self.k)]

    def _plan(self, state: np.ndarray, step: int) -> list[int]:
        start = time.perf_counter()
        if self.search == "best-response":
            return self._explore(state, step, start)
        if self.search == "explore":
            return self._explore_loop(state, step, start)
        if self._noise is None:
            source = domain_source(self.domain)
            self._noise = implements(source, Stochastic) and bool(source.is_stochastic)
        if self._noise:
            noise_seed = (
                observation_seed(state, step) if self.sample_seeds == "shared" else sample_seed(self.seed, step)
            )
            game, _ = build_domain_game(
                self.domain,
                state,
                k=self.k,
                steps_per_role=self.steps_per_role,
                cache=self.cache,
                samples=self.samples,
                seed=noise_seed,
            )
        else:
            game = build_domain_metagame(
                self.domain, state, k=self.k, steps_per_role=self.steps_per_role, cache=self.cache
            )
        assert self.solver is not None  # checked in __post_init__ for the planning modes
        objective = team_objective(self.domain, game.costs)
        solved = utility_game(game, self.utility, objective, self._null)
        result = run_solver(self.solver, solved, seed=self.seed, time_limit=self.time_limit, bootstrap=0)
        selected = select_equilibrium(result, objective=None if self.utility == "own" else objective)
        mixed = selected.strategies[self.player]
        if selected.is_pure:
            strategy = int(np.argmax(mixed))
        else:
            draw = np.random.default_rng([self.seed, step, self.player])
            strategy = int(draw.choice(len(mixed), p=mixed))
        seconds = time.perf_counter() - start
        known = objective[np.isfinite(objective)]
        self.history.append(
            PlanRecord(
                step,
                game,
                result,
                selected,
                strategy,
                seconds,
                game.num_profiles,
                objective=expected_objective(objective, selected.strategies),
                best_objective=float(known.min()) if known.size else math.nan,
            )
        )
        size = len(self.roles)
        # strategy index -> role per segment, first segment most significant
        return [(strategy // size ** (self.k - 1 - d)) % size for d in range(self.k)]

    def role(self, state: np.ndarray, step: int) -> int:
        """This robot's role index for the steps from ``step`` to the next switch.

        Call it at every switch (``step`` a multiple of ``steps_per_role``).
        """
        segment = step // self.steps_per_role
        if self.mode == "random":
            return int(self._random.integers(len(self.roles)))
        if self.mode == "closed-loop" or (self.mode == "open-loop" and not self._sequence):
            if self.mode == "closed-loop":
                return self._plan(state, step)[0]
            self._sequence = self._plan(state, step)
        return self._sequence[min(segment, self.k - 1)]

    __call__ = role

    def plan_report(self, step: int) -> dict[str, float] | None:
        """The team objective of the plan made at ``step``: ``objective`` (``J`` of the selected profile),
        ``best_objective`` (the table's least ``J``; NaN for exploration) and ``price_of_anarchy``
        (:class:`~egta_core.contracts.ReportsPlans`); ``None`` if no plan was made then."""
        if not self.replanned_at(step):
            return None
        record = self.history[-1]
        return {
            "objective": record.objective,
            "best_objective": record.best_objective,
            "price_of_anarchy": record.price_of_anarchy,
        }

    def replanned_at(self, step: int) -> bool:
        """Whether this planner ran a plan at ``step`` (:class:`~egta_core.contracts.PlanningProvider`)."""
        return self.mode != "random" and bool(self.history) and self.history[-1].step == step


def _frozen(array: np.ndarray) -> np.ndarray:
    array = np.array(array, dtype=float)
    array.flags.writeable = False
    return array
