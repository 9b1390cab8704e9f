"""Every contract between the core and a plugin, in one place.

A plugin author implements these structurally (no base class to inherit): the core
checks them with ``isinstance(obj, Protocol)`` (all are ``runtime_checkable``), never by
probing for undeclared attributes. ``docs/reference_hooks.md`` documents each with what
the core does when an optional one is missing, and :func:`egta_core.testing.check_domain`
exercises them.

Required:

- :class:`Simulator` — a batch-first simulator (``advance``);
- :class:`Domain` — what a domain plugin's factory returns;
- :class:`~egta_core.solving.Solver` — what a solver plugin's factory returns
  (declared in :mod:`egta_core.solving`, with :class:`SolutionConcept` here);
- :class:`ProfileCache` — where built profiles are kept (``MemoryCache``, ``SQLiteCache``);
- :class:`~egta_core.exploring.contract.BestResponseOracle` — what an oracle plugin's factory returns
  (declared in :mod:`egta_core.exploring.contract`, with the table the exploration loop reads).

Optional members, each its own protocol:

==========================  ===================================  ===========================================
protocol                    member                               without it
==========================  ===================================  ===========================================
:class:`TerminalCost`       ``simulator.terminal_cost(states)``  no cost-to-go is added at the look-ahead end
:class:`Stochastic`         ``simulator.sample(seed)``           ``egta game --samples N`` (N > 1) refused
:class:`ProfileEvaluator`   ``domain.evaluator``                 the domain's ``simulator`` evaluates profiles
:class:`Closeable`          ``evaluator.close()``                nothing is closed after a build
:class:`Versioned`          ``domain.version``                   ``simulator.version`` keys the cache
:class:`TeamObjective`      ``domain.team_objective(costs)``     the team objective is the sum of the costs
:class:`EpisodeEnd`         ``domain.is_done(state)``            episodes run to the horizon
:class:`EpisodeWriter`      ``domain.write_episode(...)``        the core's generic episode files
:class:`Experiment`         ``domain.reproduce(...)``            ``egta reproduce DOMAIN`` refuses the domain
:class:`ScenarioSuite`      ``domain.default_scenarios``         ``egta reproduce --scenarios/--workers`` refused
:class:`TeamExperiment`     ``domain.reproduce_teams(...)``      ``egta reproduce --robots`` refused
:class:`PlanningDefaults`   ``domain.planning_defaults``         :data:`GENERIC_DEFAULTS`
:class:`DescribesParameters`  ``factory.parameter_info()``       ``egta domains --params`` lists no parameters
:class:`Preparable`         ``solver.prepare()``                 nothing is set up before the timed call
:class:`PreparesForGame`    ``solver.prepare_for(game)``         nothing game-specific is set up before it
:class:`DeclaresConcept`    ``solver.concept``                   answers are judged as Nash equilibria
:class:`SolvesRoleSymmetric`  ``solver.solve_role_symmetric(...)``  the solver does not take role-symmetric games
:class:`StreamsAnswers`     ``solver.solve_stream(...)``         ``stream_solver`` gives its answers at the end
==========================  ===================================  ===========================================
"""

from __future__ import annotations

import functools
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal, Protocol, TypeGuard, TypeVar, cast, runtime_checkable

if TYPE_CHECKING:
    import numpy as np

    from egta_core.games.metagame import MetaGame
    from egta_core.games.role_symmetric import RoleSymmetricGame
    from egta_core.planning.episode import Episode
    from egta_core.solving.contract import SolverOutput


@functools.cache
def protocol_members(protocol: Any) -> tuple[str, ...]:
    """The member names a protocol declares (its annotations and its public functions)."""
    names: set[str] = set()
    for klass in protocol.__mro__:
        if klass in (object, Protocol) or klass.__module__ == "typing":
            continue
        names.update(getattr(klass, "__annotations__", {}))
        names.update(name for name, value in vars(klass).items() if not name.startswith("_") and callable(value))
        names.update(name for name, value in vars(klass).items() if isinstance(value, property))
    return tuple(sorted(names))


_P = TypeVar("_P")


def implements(obj: object, protocol: type[_P]) -> TypeGuard[_P]:
    """``isinstance(obj, protocol)`` for a runtime-checkable protocol, without typing's per-call cost.

    Like ``isinstance`` on a ``runtime_checkable`` protocol, it checks that every declared
    member is present (not its signature); used on hot paths such as every replan's build.
    """
    for name in protocol_members(cast(Any, protocol)):
        if not hasattr(obj, name):
            return False
    return True


#: The planner's modes.
Mode = Literal["closed-loop", "open-loop", "random"]
MODES: tuple[Mode, ...] = ("closed-loop", "open-loop", "random")


# --------------------------------------------------------------------------- simulation
@runtime_checkable
class Simulator(Protocol):
    """A batch-first, deterministic simulator of a dynamic game.

    Attributes
    ----------
    num_players : int
        ``N``.
    state_size : int
        Length ``n`` of a state vector.
    version : str
        Changes whenever the simulator's numbers could change; part of every cache key.
    """

    num_players: int
    state_size: int
    version: str

    def advance(self, states: np.ndarray, roles: np.ndarray, steps: int) -> tuple[np.ndarray, np.ndarray]:
        """Advance ``states (B, n)`` by ``steps`` with ``roles (B, N)`` held; return ``(states, costs (B, N))``."""
        ...


@runtime_checkable
class TerminalCost(Protocol):
    """Optional on a :class:`Simulator`: a cost-to-go estimate at the end of a look-ahead."""

    def terminal_cost(self, states: np.ndarray) -> np.ndarray:
        """Each player's cost-to-go from ``states (B, n)``, shape ``(B, N)``."""
        ...


@runtime_checkable
class Stochastic(Protocol):
    """Optional on a :class:`Simulator`: its numbers depend on noise, and ``sample(seed)`` fixes one realization.

    ``sample(seed)`` returns a deterministic :class:`Simulator` for one realization of the noise,
    drawn from ``seed`` alone; every profile simulated with it sees the same noise at the same
    time (common random numbers across profiles), so prefix sharing stays exact within a sample.
    The builder draws sample ``s`` of a build seeded ``seed`` from ``sample(sample_seed(seed, s))``.
    ``is_stochastic`` says whether samples differ at all (a noise level of 0 makes them equal, and
    the builder then refuses more than one).
    """

    is_stochastic: bool

    def sample(self, seed: int) -> Simulator:
        """A deterministic simulator of one noise realization."""
        ...


@runtime_checkable
class ProfileEvaluator(Protocol):
    """Evaluates whole profiles (no shared prefixes): an external program, a remote service.

    A domain offers one as ``domain.evaluator`` when it has no batch-first simulator
    (the ``json-lines`` domain). It must pickle if builds run through ``--workers`` or Dask.
    """

    def evaluate(
        self, state: np.ndarray, schedules: np.ndarray, steps_per_role: int
    ) -> tuple[np.ndarray, Sequence[str | None]]:
        """Costs ``(P, N)`` of ``schedules (P, k, N)`` from ``state``, and one error (or None) per profile.

        A profile whose error is not None, or whose costs are not finite, is retried and
        then reported as failed; it is never stored.
        """
        ...


@runtime_checkable
class Closeable(Protocol):
    """Optional on a :class:`ProfileEvaluator`: release programs or connections after a build."""

    def close(self) -> None:
        """Release every resource; called once when the build ends (also on errors)."""
        ...


@runtime_checkable
class ProfileCache(Protocol):
    """Where built profiles are kept: ``(context key, role schedule) -> costs (N,)``."""

    def get_many(self, context: str, schedules: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Look up ``schedules (P, k, N)``; return ``(found (P,) bool, costs (P, N))`` (NaN where not found)."""
        ...

    def put_many(self, context: str, schedules: np.ndarray, costs: np.ndarray) -> None:
        """Store the finite ``costs (P, N)`` of ``schedules (P, k, N)`` (committed when it returns)."""
        ...


# --------------------------------------------------------------------------- domains
@runtime_checkable
class Domain(Protocol):
    """What a domain plugin's factory returns.

    Attributes
    ----------
    name : str
        The registry name.
    roles : sequence of sequence of str
        ``roles[i]`` are player ``i``'s role names (a :class:`~egta_core.building.roles.RoleSet`).
    players : sequence of str
        Player names.
    parameters : Mapping[str, Any]
        Every parameter that changes the numbers (part of every cache key).
    simulator : Simulator or None
        The batch-first simulator; ``None`` for a domain that offers a
        :class:`ProfileEvaluator` as ``evaluator`` instead.
    """

    name: str
    roles: Sequence[Sequence[str]]
    players: Sequence[str]
    simulator: Simulator | None

    @property
    def parameters(self) -> Mapping[str, Any]:
        """Every parameter (part of each cache key)."""
        ...

    def initial_state(self) -> np.ndarray:
        """The state at time 0, shape ``(n,)``."""
        ...


@runtime_checkable
class HasEvaluator(Protocol):
    """Optional on a :class:`Domain`: evaluate profiles with ``evaluator`` rather than ``simulator``."""

    evaluator: ProfileEvaluator


@runtime_checkable
class TeamObjective(Protocol):
    """Optional on a :class:`Domain`: the team's objective ``J``, one number per profile.

    ``team_objective(costs)``: ``costs`` ``(..., N)`` are the players' own costs of some
    profiles; returns ``(...)``, lower is better. Planners with a team-aligned utility
    (:mod:`egta_core.planning.utilities`) and every report use it; the core checks its answer
    (:func:`egta_core.planning.utilities.team_objective`). Without it: the sum of the costs.
    """

    def team_objective(self, costs: np.ndarray) -> np.ndarray:
        """``J`` of each profile, shape ``costs.shape[:-1]``."""
        ...


@runtime_checkable
class Versioned(Protocol):
    """Optional on a :class:`Domain`: its own version string for the cache key."""

    version: str


@runtime_checkable
class EpisodeEnd(Protocol):
    """Optional on a :class:`Domain`: episodes may end before the horizon."""

    def is_done(self, state: np.ndarray) -> bool:
        """Whether the episode is over at ``state (n,)``."""
        ...


@runtime_checkable
class EpisodeWriter(Protocol):
    """Optional on a :class:`Domain`: its own episode files and summary.

    The summary must hold at least what :func:`egta_core.planning.episode_files.validate_summary`
    checks: ``player_costs`` (one finite number per player), ``roles`` (the switches) and
    ``plan_seconds``; ``team_cost``, ``success`` and ``collisions`` are shown when present.
    An optional ``notes`` list of strings is printed by ``egta plan``.
    """

    def write_episode(self, episode: Episode, out: Path, *, title: str = "", gif: bool = True) -> dict[str, Any]:
        """Write the episode's files into the folder ``out`` (it exists) and return its summary."""
        ...


@runtime_checkable
class Experiment(Protocol):
    """Optional on a :class:`Domain`: a whole experiment, run by ``egta reproduce DOMAIN``."""

    def reproduce(self, solver_factory: Any, out: Path, *, seeds: int = 20, gif: bool = True) -> list[dict[str, Any]]:
        """Run it with solvers from ``solver_factory()``; write into ``out``, including ``out/costs.md``."""
        ...


@runtime_checkable
class ScenarioSuite(Protocol):
    """Optional on an :class:`Experiment` domain: its experiment runs a seeded scenario suite.

    Declaring ``default_scenarios`` promises that ``reproduce`` also accepts the keywords
    ``scenarios: int`` (suite size; 0 runs none) and ``workers: int`` (processes); ``egta
    reproduce`` passes ``--scenarios`` (default: ``default_scenarios``) and ``--workers``.
    """

    default_scenarios: int


@runtime_checkable
class TeamExperiment(Protocol):
    """Optional on a :class:`Domain`: an experiment over team sizes, run by ``egta reproduce --robots``."""

    def reproduce_teams(
        self, out: Path, *, robots: Sequence[int], scenarios: int | None = None, workers: int = 1
    ) -> list[dict[str, Any]]:
        """Run every method on ``scenarios`` scenarios for each team size in ``robots``; write into ``out``."""
        ...


@dataclass(frozen=True)
class PlanningDefaults:
    """A domain's defaults for ``egta game`` and ``egta plan``.

    Attributes
    ----------
    k : int
        Role switches looked ahead.
    steps_per_role : Mapping[str, int]
        ``T_rs`` per use: ``"game"`` (``egta game``) and each planner mode; a missing key
        takes ``"game"``'s value.
    horizon : int
        Episode length in steps.
    """

    k: int = 3
    steps_per_role: Mapping[str, int] = field(default_factory=lambda: {"game": 1})
    horizon: int = 100

    def steps_for(self, use: str) -> int:
        """``T_rs`` for ``use`` (``"game"`` or a mode)."""
        return int(self.steps_per_role.get(use, self.steps_per_role.get("game", 1)))


#: What the core uses for a domain that declares no :class:`PlanningDefaults`.
GENERIC_DEFAULTS = PlanningDefaults()


@runtime_checkable
class HasPlanningDefaults(Protocol):
    """Optional on a :class:`Domain`: ``planning_defaults`` (see :class:`PlanningDefaults`)."""

    planning_defaults: PlanningDefaults


@dataclass(frozen=True)
class ParameterInfo:
    """One domain parameter, for ``egta domains --params DOMAIN``.

    Attributes
    ----------
    name : str
        As given to ``--param name=value``.
    default : object
        The default value (``None``: required).
    unit : str
        Its unit (``""`` for none).
    description : str
        What it means, in one line.
    """

    name: str
    default: Any
    unit: str
    description: str


@runtime_checkable
class DescribesParameters(Protocol):
    """Optional on a domain *factory* (the registered class): describe its parameters without building it."""

    def parameter_info(self) -> Sequence[ParameterInfo]:
        """Every parameter the factory accepts."""
        ...


# --------------------------------------------------------------------------- solvers
@runtime_checkable
class Preparable(Protocol):
    """Optional on a solver: one-off set-up (imports) run before the timed call and any fork."""

    def prepare(self) -> None:
        """Set up; called once per :func:`~egta_core.solving.run_solver` call."""
        ...


@runtime_checkable
class PreparesForGame(Protocol):
    """Optional on a solver: set-up that depends on the game, run before the timed call and any fork.

    ``vertex-enumeration`` switches compiled code on here for a game big enough to pay for loading it
    (:mod:`egta_core.jit`), so numba's one-off load counts neither in the solver's seconds nor against
    its time limit.
    """

    def prepare_for(self, game: Any) -> None:
        """Set up for ``game``; called once per :func:`~egta_core.solving.run_solver` call, after ``prepare``."""
        ...


@runtime_checkable
class SolutionConcept(Protocol):
    """What a solver computes, and the measure its answers are judged by.

    A solver declares it as ``solver.concept`` (default: :data:`egta_core.solving.concepts.NASH`).
    :func:`~egta_core.solving.run_solver` calls ``gap`` on every returned profile; an
    answer *converged* when its gap is at most the tolerance. Nash regret is reported for
    every profile whatever the concept.
    """

    @property
    def name(self) -> str:
        """The concept's name (``"nash"``, ``"logit-qre"``, ...)."""
        ...

    def gap(self, game: MetaGame, profile: Sequence[np.ndarray]) -> float:
        """How far ``profile`` is from satisfying the concept (0 exactly at a solution).

        A concept whose answers are joint distributions (:class:`~egta_core.solving.concepts.CorrelatedEquilibrium`)
        receives the distribution itself, an array of shape ``game.shape``, for answers a solver returned
        in ``SolverOutput.joint``.
        """
        ...


@runtime_checkable
class DeclaresConcept(Protocol):
    """Optional on a solver: ``concept``, the :class:`SolutionConcept` it computes (default Nash)."""

    concept: SolutionConcept


@runtime_checkable
class StreamsAnswers(Protocol):
    """Optional on a solver: it reports its answers in parts while it runs.

    :func:`~egta_core.solving.stream_solver` iterates ``solve_stream`` and scores each part as it
    comes (the same checks as :func:`~egta_core.solving.run_solver`), so a long enumeration shows
    its first answers at once. Each part is a :class:`~egta_core.solving.SolverOutput` of *new*
    answers; every part's ``converged`` must be true for the run to count as converged, and the
    solver says in the last part's notes why it stopped early. A solver with it must watch
    ``deadline`` (``checks_deadline = True``): a streamed run is never moved to a child process.
    """

    def solve_stream(self, game: MetaGame, *, seed: int, deadline: float | None) -> Iterator[SolverOutput]:
        """Yield the answers in parts as they are found."""
        ...


@runtime_checkable
class SolvesRoleSymmetric(Protocol):
    """Optional on a solver: it solves :class:`~egta_core.games.role_symmetric.RoleSymmetricGame` games too.

    :func:`~egta_core.solving.run_solver` calls ``solve_role_symmetric`` for a role-symmetric
    game (``solve`` is for normal-form games only). The output's ``profiles`` are role
    mixtures (one probability vector per role, every player of a role playing it) and its
    ``count_profiles`` pure count profiles (one count vector over all strategies each); the
    core scores both in the role-symmetric game. A solver without it is reported as
    ``unsupported`` on role-symmetric games.
    """

    def solve_role_symmetric(self, game: RoleSymmetricGame, *, seed: int, deadline: float | None) -> Any:
        """A :class:`~egta_core.solving.SolverOutput` of role mixtures and/or count profiles."""
        ...


@runtime_checkable
class PlanningProvider(Protocol):
    """A role provider that plans (:class:`~egta_core.planning.planner.RecedingHorizonPlanner`).

    :func:`~egta_core.planning.episode.run_episode` records a switch's planning time only for
    providers that follow this protocol and replanned at that switch.
    """

    mode: str

    def replanned_at(self, step: int) -> bool:
        """Whether this provider ran a plan at ``step``."""
        ...


@runtime_checkable
class ReportsPlans(Protocol):
    """A planning provider that says how good its last plan was for the team.

    :func:`~egta_core.planning.episode.run_episode` stores, at each switch, every such provider's
    ``plan_report(step)`` that is not ``None`` under the switch's ``"plans"`` (so it reaches
    ``summary.json``): :class:`~egta_core.planning.planner.RecedingHorizonPlanner` reports the team
    objective ``J`` of its selected profile, the least ``J`` of its table and their ratio, the price of
    anarchy.
    """

    def plan_report(self, step: int) -> Mapping[str, float] | None:
        """Numbers about the plan made at ``step`` (``None``: no plan then)."""
        ...


__all__ = [
    "GENERIC_DEFAULTS",
    "MODES",
    "Closeable",
    "DeclaresConcept",
    "DescribesParameters",
    "Domain",
    "EpisodeEnd",
    "EpisodeWriter",
    "Experiment",
    "HasEvaluator",
    "HasPlanningDefaults",
    "Mode",
    "ParameterInfo",
    "PlanningDefaults",
    "PlanningProvider",
    "Preparable",
    "PreparesForGame",
    "ProfileCache",
    "ProfileEvaluator",
    "ReportsPlans",
    "Simulator",
    "SolutionConcept",
    "SolvesRoleSymmetric",
    "Stochastic",
    "StreamsAnswers",
    "TeamExperiment",
    "TeamObjective",
    "TerminalCost",
    "Versioned",
    "implements",
    "protocol_members",
]
