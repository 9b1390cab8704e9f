import numpy as np

from egta_core.solving import run_solver
from egta_core.solving.iterative import IterativeSolver, batch_regrets
from tests.conftest import matching_pennies, prisoners_dilemma


class StandStill(IterativeSolver):
    """Dynamics that never move: shows what the wrapper does on its own."""

    name = "stand-still"

    def start(self, game, rng):
        return self.initial_profiles(game, rng)

    def step(self, game, state, iteration):
        return state

    def current(self, state):
        return state


def test_batch_regrets_match_the_game(pd_game):
    batch = [np.array([[1.0, 0.0], [0.0, 1.0]]), np.array([[1.0, 0.0], [0.0, 1.0]])]
    assert batch_regrets(np.asarray(pd_game.costs), batch).tolist() == [1.0, 0.0]


def test_first_start_is_uniform_and_starts_are_seeded():
    solver = StandStill(starts=3)
    game = prisoners_dilemma()
    a = solver.initial_profiles(game, np.random.default_rng(1))
    b = solver.initial_profiles(game, np.random.default_rng(1))
    assert a[0][0].tolist() == [0.5, 0.5]
    np.testing.assert_array_equal(a[0], b[0])


def test_non_convergence_is_reported_with_the_best_point():
    result = run_solver(StandStill(max_iterations=50, starts=4), prisoners_dilemma(), seed=0)
    assert result.status == "not-converged"
    assert len(result.equilibria) == 1
    assert "did not converge within the 50 iterations" in result.notes[0]


def test_uniform_start_at_equilibrium_converges_at_once():
    result = run_solver(StandStill(max_iterations=10, starts=1), matching_pennies())
    assert result.converged and result.equilibria[0].regret == 0.0


def test_time_limit_stops_the_loop():
    class Slow(StandStill):
        def step(self, game, state, iteration):
            import time

            time.sleep(0.01)
            return state

    result = run_solver(Slow(max_iterations=10**6, check_every=1), prisoners_dilemma(), time_limit=0.2)
    assert result.seconds < 5
    assert "time limit" in result.notes[0]


def test_a_stalled_run_stops_early_and_says_so():
    result = run_solver(StandStill(max_iterations=100_000, stall_iterations=200, check_every=10), prisoners_dilemma())
    assert result.status == "not-converged"
    assert "no 1 % improvement in the last 200" in result.notes[0]
