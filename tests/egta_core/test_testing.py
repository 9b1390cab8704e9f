import numpy as np
import pytest

from egta_core.errors import EgtaError
from egta_core.solving import SolverOutput
from egta_core.testing import ConformanceError, SimulatorCheckError, check_simulator, check_solver, plugin_checks
from egtakit_domains.collaborative_transport import CollaborativeTransport
from tests.egta_core.building.test_builder import Counter as BaseCounter


class Counter(BaseCounter):
    def advance(self, states, roles, steps):
        if roles.shape != (len(states), 2):
            raise EgtaError("roles must have shape (B, 2)")
        return super().advance(states, roles, steps)


def test_builtin_simulators_pass_the_conformance_check():
    domain = CollaborativeTransport()
    check_simulator(domain.simulator, domain.initial_state())
    check_simulator(Counter(), np.zeros(3), [2, 3])


def test_a_simulator_whose_batch_differs_from_singles_fails():
    class Leaky(Counter):
        def advance(self, states, roles, steps):
            new, costs = super().advance(states, roles, steps)
            return new, costs + len(states)  # depends on the batch size

    with pytest.raises(SimulatorCheckError, match="batch = loop of singles"):
        check_simulator(Leaky(), np.zeros(3), [2, 3])


def test_a_nondeterministic_simulator_fails():
    class Noisy(Counter):
        rng = np.random.default_rng(0)

        def advance(self, states, roles, steps):
            new, costs = super().advance(states, roles, steps)
            return new, costs + self.rng.random(costs.shape)

    with pytest.raises(SimulatorCheckError, match="determinism"):
        check_simulator(Noisy(), np.zeros(3), [2, 3])


def test_wrong_cost_shape_fails():
    class Flat(Counter):
        def advance(self, states, roles, steps):
            new, costs = super().advance(states, roles, steps)
            return new, costs.sum(axis=1)

    with pytest.raises(SimulatorCheckError, match="shapes"):
        check_simulator(Flat(), np.zeros(3), [2, 3])


def test_a_simulator_that_crashes_on_bad_input_fails_the_kit():
    with pytest.raises(ConformanceError, match="bad input"):
        check_simulator(BaseCounter(), np.zeros(3), [2, 3])


class UniformSolver:
    """Returns the uniform profile: valid, but not an equilibrium."""

    name = "uniform"
    summary = "the uniform profile"
    requirement = "any game"
    checks_deadline = True

    def supports(self, game):
        return True

    def solve(self, game, *, seed, deadline):
        game.require_complete("uniform")
        return SolverOutput([[np.full(n, 1.0 / n) for n in game.shape]], converged=False)


def test_a_well_behaved_solver_passes():
    check_solver(UniformSolver())


def test_a_solver_returning_non_distributions_fails():
    class Broken(UniformSolver):
        def solve(self, game, *, seed, deadline):
            return SolverOutput([[np.ones(n) for n in game.shape]])

    with pytest.raises(ConformanceError, match="valid profiles"):
        check_solver(Broken())


def test_a_solver_that_maximises_costs_is_caught_on_the_prisoners_dilemma():
    class SignError(UniformSolver):
        def solve(self, game, *, seed, deadline):
            game.require_complete("sign error")
            return SolverOutput([[np.eye(n)[0] for n in game.shape]], converged=True)  # always cooperate

    with pytest.raises(ConformanceError, match="prisoner's dilemma"):
        check_solver(SignError())


def test_a_random_solver_without_seed_fails_determinism():
    class Unseeded(UniformSolver):
        rng = np.random.default_rng()

        def solve(self, game, *, seed, deadline):
            game.require_complete("unseeded")
            return SolverOutput([[self.rng.dirichlet(np.ones(n)) for n in game.shape]], converged=False)

    with pytest.raises(ConformanceError, match="determinism under a seed"):
        check_solver(Unseeded())


def test_each_check_has_its_own_name_for_the_test_ids():
    names = [name for name, _ in plugin_checks(UniformSolver())]
    assert "check_solver_valid_profiles" in names and len(set(names)) == len(names)


# ------------------------------------------------------------------ sample(seed) and bounded checks
class Jitter(Counter):
    """A noisy counter: ``sample(seed)`` scales every cost by a factor drawn from the seed."""

    is_stochastic = True

    def __init__(self, scale: float = 1.0):
        super().__init__()
        self.scale = scale

    def advance(self, states, roles, steps):
        new, costs = super().advance(states, roles, steps)
        return new, costs * self.scale

    def sample(self, seed):
        return type(self)(1.0 + np.random.default_rng(seed).random())


class IgnoresItsSeed(Jitter):
    def sample(self, seed):
        return type(self)(1.0 + np.random.default_rng().random())  # a fresh realization every call


class SeededFromHash(Jitter):
    def sample(self, seed):
        return type(self)(1.0 + (hash(f"noise-{seed}") % 1000) / 1000)  # stable in one process only


class SamplesAnotherThing(Jitter):
    def sample(self, seed):
        return {"seed": seed}


def test_a_noisy_simulator_whose_sample_is_seeded_passes():
    check_simulator(Jitter(), np.zeros(3), [2, 3])


@pytest.mark.parametrize(
    ("simulator", "message"),
    [
        (IgnoresItsSeed, "twice gave different numbers"),
        (SeededFromHash, "other numbers in another process"),
        (SamplesAnotherThing, "returned dict, not a simulator"),
    ],
    ids=["ignores its seed", "seeded from hash(str)", "returns another class"],
)
def test_a_sample_that_does_not_fix_its_realization_fails(simulator, message):
    with pytest.raises(SimulatorCheckError, match=message):
        check_simulator(simulator(), np.zeros(3), [2, 3])


def test_batch_equals_singles_simulates_a_bounded_sample_of_rows_alone_unless_asked_for_all():
    from egta_core.testing import SINGLES_SAMPLE, SimulatorCase, check_simulator_batch_equals_singles

    case = SimulatorCase(Counter(), np.zeros(3), [10, 10])  # 100 joint roles
    check_simulator_batch_equals_singles(case)
    assert case.simulator.calls == 1 + SINGLES_SAMPLE
    everything = SimulatorCase(Counter(), np.zeros(3), [10, 10])
    check_simulator_batch_equals_singles(everything, singles=None)
    assert everything.simulator.calls == 1 + 100


def test_check_domain_runs_the_simulator_checks_before_the_episode_check():
    from egta_core.testing import check_domain

    class Broken(CollaborativeTransport):
        pass

    domain = Broken()

    class TeamCosts:
        def __init__(self, inner):
            self.inner = inner

        def __getattr__(self, name):
            return getattr(self.inner, name)

        def advance(self, states, roles, steps):
            new, costs = self.inner.advance(states, roles, steps)
            return new, costs.sum(axis=1)

    domain.simulator = TeamCosts(domain.simulator)
    with pytest.raises(SimulatorCheckError, match="costs of shape"):
        check_domain(domain)
