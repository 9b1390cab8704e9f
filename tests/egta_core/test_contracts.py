"""Each contract of egta_core.contracts: what the core does with the member, and without it."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from egta_core.building.builder import build_context, build_game, domain_source
from egta_core.building.roles import RoleSet
from egta_core.contracts import (
    GENERIC_DEFAULTS,
    Closeable,
    DeclaresConcept,
    DescribesParameters,
    Domain,
    EpisodeEnd,
    EpisodeWriter,
    Experiment,
    HasEvaluator,
    HasPlanningDefaults,
    PlanningDefaults,
    PlanningProvider,
    Preparable,
    PreparesForGame,
    ProfileCache,
    ProfileEvaluator,
    Simulator,
    SolutionConcept,
    TerminalCost,
    Versioned,
    implements,
)
from egta_core.errors import EgtaError
from egta_core.games.metagame import MetaGame
from egta_core.planning.episode import run_episode
from egta_core.planning.episode_files import write_episode
from egta_core.planning.planner import RecedingHorizonPlanner
from egta_core.solving import SolverOutput, run_solver, stream_solver
from egta_core.solving.concepts import NASH, LogitQuantalResponse
from egtakit_domains.collaborative_transport import CollaborativeTransport
from egtakit_domains.collaborative_transport.parameters import DESCRIPTIONS, TransportParameters
from egtakit_solvers.pure_equilibria import PureEquilibria

ROLES = [["a", "b"], ["a", "b"]]


class Counter:
    """Simulator: cost per step = 1 + role; state counts steps."""

    num_players = 2
    state_size = 1
    version = "counter/1"

    def __init__(self) -> None:
        self.calls = 0

    def advance(self, states, roles, steps):
        self.calls += 1
        return states + steps, (1.0 + roles) * steps


class CounterWithCostToGo(Counter):
    def terminal_cost(self, states):
        return np.full((len(states), 2), 100.0)


class Toy:
    """The smallest Domain."""

    name = "toy"
    players = ("A", "B")
    roles = RoleSet(ROLES)

    def __init__(self) -> None:
        self.simulator = Counter()
        self.parameters = {"p": 1.0}

    def initial_state(self):
        return np.zeros(1)


def test_simulator_and_profile_evaluator_are_the_two_sources():
    assert implements(Counter(), Simulator) and not implements(Counter(), ProfileEvaluator)
    with pytest.raises(EgtaError, match="neither a Simulator"):
        build_game(object(), ROLES, np.zeros(1), k=1, steps_per_role=1)


def test_terminal_cost_is_added_only_when_the_simulator_has_one():
    assert implements(CounterWithCostToGo(), TerminalCost) and not implements(Counter(), TerminalCost)
    plain, _ = build_game(Counter(), ROLES, np.zeros(1), k=1, steps_per_role=1)
    with_cost, _ = build_game(CounterWithCostToGo(), ROLES, np.zeros(1), k=1, steps_per_role=1)
    np.testing.assert_array_equal(with_cost.costs - plain.costs, 100.0)


class DictCache:
    """A user's own ProfileCache."""

    def __init__(self) -> None:
        self.store: dict = {}

    def get_many(self, context, schedules):
        found = np.array([(context, s.tobytes()) in self.store for s in schedules], dtype=bool)
        costs = np.full((len(schedules), schedules.shape[-1]), np.nan)
        for p, s in enumerate(schedules):
            if found[p]:
                costs[p] = self.store[(context, s.tobytes())]
        return found, costs

    def put_many(self, context, schedules, costs):
        for s, c in zip(schedules, costs, strict=True):
            self.store[(context, s.tobytes())] = c


def test_any_profile_cache_serves_a_rebuild():
    cache = DictCache()
    assert implements(cache, ProfileCache)
    first, _ = build_game(Counter(), ROLES, np.zeros(1), k=2, steps_per_role=1, cache=cache, cache_context="c")
    simulator = Counter()
    again, report = build_game(simulator, ROLES, np.zeros(1), k=2, steps_per_role=1, cache=cache, cache_context="c")
    assert again == first and simulator.calls == 0 and report.from_cache == 16


class Evaluator:
    def __init__(self) -> None:
        self.closed = 0

    def evaluate(self, state, schedules, steps_per_role):
        return schedules.sum(axis=1).astype(float), [None] * len(schedules)

    def close(self):
        self.closed += 1


def test_a_domain_evaluator_is_preferred_to_its_simulator():
    domain = Toy()
    assert implements(domain, Domain) and not implements(domain, HasEvaluator)
    assert domain_source(domain) is domain.simulator
    domain.evaluator = Evaluator()
    assert implements(domain, HasEvaluator) and implements(domain.evaluator, Closeable)
    assert domain_source(domain) is domain.evaluator


def test_the_cache_key_uses_the_domains_version_if_it_declares_one():
    domain = Toy()
    assert not implements(domain, Versioned)
    key = build_context(domain, np.zeros(1), 1)
    domain.simulator.version = "counter/2"
    assert build_context(domain, np.zeros(1), 1) != key  # without a domain version: the simulator's
    domain.version = "toy/1"
    assert implements(domain, Versioned)
    key = build_context(domain, np.zeros(1), 1)
    domain.simulator.version = "counter/3"
    assert build_context(domain, np.zeros(1), 1) == key  # the domain's version rules


def test_episodes_end_early_only_for_a_domain_with_is_done():
    domain = Toy()
    assert not implements(domain, EpisodeEnd)
    assert run_episode(domain, [lambda s, t: 0] * 2, horizon=10, steps_per_role=2).steps == 10
    domain.is_done = lambda state: bool(state[0] >= 4)
    assert implements(domain, EpisodeEnd)
    assert run_episode(domain, [lambda s, t: 0] * 2, horizon=10, steps_per_role=2).steps == 4


def test_a_domains_own_episode_writer_is_used_and_its_summary_checked(tmp_path):
    domain = Toy()
    episode = run_episode(domain, [lambda s, t: 0] * 2, horizon=3, steps_per_role=1)
    assert not implements(domain, EpisodeWriter)
    generic = write_episode(domain, episode, tmp_path / "generic")
    assert generic["player_costs"] == [3.0, 3.0] and (tmp_path / "generic" / "trajectory.csv").exists()

    def own(episode, out, *, title="", gif=True):
        (out / "mine.txt").write_text("x")
        return {"player_costs": [1.0, 2.0], "roles": [], "plan_seconds": [], "notes": ["mine"]}

    domain.write_episode = own
    assert implements(domain, EpisodeWriter)
    assert write_episode(domain, episode, tmp_path / "own")["notes"] == ["mine"]
    assert (tmp_path / "own" / "mine.txt").exists() and not (tmp_path / "own" / "trajectory.csv").exists()
    domain.write_episode = lambda episode, out, **options: {"player_costs": [1.0]}
    with pytest.raises(EgtaError, match=r"domain .toy.*player_costs"):
        write_episode(domain, episode, tmp_path / "bad")


def test_the_transport_domain_declares_its_optional_members():
    domain = CollaborativeTransport()
    for protocol in (Experiment, EpisodeWriter, EpisodeEnd, HasPlanningDefaults):
        assert implements(domain, protocol), protocol.__name__
    assert implements(CollaborativeTransport, DescribesParameters)
    assert not implements(Toy(), Experiment)


def test_planning_defaults_per_use_and_the_generic_fallback():
    defaults = PlanningDefaults(k=2, steps_per_role={"game": 7, "closed-loop": 3}, horizon=50)
    assert defaults.steps_for("closed-loop") == 3 and defaults.steps_for("open-loop") == 7
    assert GENERIC_DEFAULTS.steps_for("game") == 1 and GENERIC_DEFAULTS.horizon == 100


def test_every_transport_parameter_is_described():
    assert set(DESCRIPTIONS) == {f.name for f in dataclasses.fields(TransportParameters)}
    info = CollaborativeTransport.parameter_info()
    assert [p.name for p in info] == TransportParameters.names() and all(p.description for p in info)


class Prepared(PureEquilibria):
    def __init__(self) -> None:
        super().__init__()
        self.events: list[str] = []

    def prepare(self) -> None:
        self.events.append("prepare")

    def solve(self, game, *, seed=0, deadline=None):
        self.events.append("solve")
        return super().solve(game, seed=seed, deadline=deadline)


def test_prepare_runs_once_before_the_timed_solve(pd_game):
    solver = Prepared()
    assert implements(solver, Preparable)
    run_solver(solver, pd_game)
    assert solver.events == ["prepare", "solve"]


class PreparedForGame(Prepared):
    def prepare_for(self, game) -> None:
        self.events.append(f"prepare_for {game.shape}")


def test_prepare_for_gets_the_game_after_prepare_and_before_the_timed_solve(pd_game):
    solver = PreparedForGame()
    assert implements(solver, PreparesForGame) and not implements(Prepared(), PreparesForGame)
    run_solver(solver, pd_game)
    assert solver.events == ["prepare", "prepare_for (2, 2)", "solve"]
    solver.events.clear()
    list(stream_solver(solver, pd_game))
    assert solver.events == ["prepare", "prepare_for (2, 2)", "solve"]


def _logit_qre(game: MetaGame, temperature: float) -> list[np.ndarray]:
    concept = LogitQuantalResponse(temperature)
    profile = [np.full(n, 1.0 / n) for n in game.shape]
    for _ in range(5000):
        profile = [0.5 * x + 0.5 * r for x, r in zip(profile, concept.response(game, profile), strict=True)]
    return profile


class LogitSolver:
    """Returns the logit QRE of the game at temperature 1 (found by damped fixed-point iteration)."""

    name = "logit"
    summary = "logit QRE"
    requirement = "any complete game"
    checks_deadline = True

    def __init__(self, declare: bool = True) -> None:
        if declare:
            self.concept = LogitQuantalResponse(1.0)

    def supports(self, game):
        return True

    def solve(self, game, *, seed=0, deadline=None):
        return SolverOutput([_logit_qre(game, 1.0)], converged=True)


def test_a_solver_is_judged_by_the_concept_it_declares(pd_game):
    solver = LogitSolver()
    assert implements(solver, DeclaresConcept) and implements(solver.concept, SolutionConcept)
    result = run_solver(solver, pd_game)
    (answer,) = result.equilibria
    assert result.concept == "logit-qre" and result.converged and result.status == "ok"
    assert answer.concept_gap < 1e-9 and answer.regret > 0.1  # not a Nash equilibrium, and reported so
    as_nash = run_solver(LogitSolver(declare=False), pd_game)
    assert not implements(LogitSolver(declare=False), DeclaresConcept)
    assert as_nash.concept == NASH.name and not as_nash.converged and "not an equilibrium" in as_nash.notes[-1]


def test_the_qre_gap_does_not_change_when_costs_are_scaled(pd_game):
    concept = LogitQuantalResponse(0.5)
    profile = _logit_qre(pd_game, 0.5)
    scaled = MetaGame(pd_game.costs * 1e6, pd_game.strategies)
    assert concept.gap(pd_game, profile) < 1e-9 and concept.gap(scaled, profile) < 1e-9


def test_planning_time_is_recorded_only_for_planning_providers():
    domain = Toy()
    planners = [RecedingHorizonPlanner(Toy(), i, solver=PureEquilibria(), k=1, steps_per_role=2) for i in range(2)]
    assert all(implements(p, PlanningProvider) for p in planners)
    assert len(run_episode(domain, planners, horizon=6, steps_per_role=2).plan_seconds) == 3
    assert run_episode(domain, [lambda s, t: 0] * 2, horizon=6, steps_per_role=2).plan_seconds == []
