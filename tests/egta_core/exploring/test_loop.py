"""The double-oracle loop on tables built in the tests from their rules (no solver's answer trusted)."""

import itertools

import numpy as np
import pytest

from egta_core.errors import EgtaError
from egta_core.exploring import double_oracle
from egta_core.games.metagame import MetaGame


def zero_sum(payoff_to_first: np.ndarray) -> MetaGame:
    """Costs of a two-player zero-sum game from the first player's payoffs."""
    payoff = np.asarray(payoff_to_first, dtype=float)
    return MetaGame(np.stack([-payoff, payoff], axis=-1))


def kuhn_poker() -> np.ndarray:
    """Kuhn poker as a 64 x 64 normal form: the first player's expected payoff of every pure pair.

    Cards J < Q < K, one each, ante 1. The first player checks or bets 1; after check the second
    checks (showdown for 1) or bets 1, and the first then folds (-1) or calls (showdown for 2); after a
    bet the second folds (+1) or calls (showdown for 2). A pure strategy is a bit per information set:
    the first player's (card, bet at first?) and (card, call after check-bet?), the second's (card, bet
    after check?) and (card, call after bet?) — 2^6 each."""

    def bits(index):
        return [(index >> b) & 1 for b in range(6)]

    payoff = np.zeros((64, 64))
    for a, b in itertools.product(range(64), repeat=2):
        first, second = bits(a), bits(b)
        total = 0.0
        for c1, c2 in itertools.permutations(range(3), 2):
            win = 1 if c1 > c2 else -1
            if first[c1]:  # bet
                total += win * 2 if second[3 + c2] else 1
            elif second[c2]:  # check, bet
                total += win * 2 if first[3 + c1] else -1
            else:  # check, check
                total += win
        payoff[a, b] = total / 6
    return payoff


def nash_conv(game: MetaGame, strategies) -> float:
    return float(game.player_regrets(strategies).sum())


def test_rock_paper_scissors_takes_three_iterations_to_the_uniform_equilibrium():
    run = double_oracle(zero_sum([[0, 1, -1], [-1, 0, 1], [1, -1, 0]]), epsilon=1e-9)
    assert run.iterations == 3 and run.stop == "converged" and run.certified
    for mixed in run.strategies:
        np.testing.assert_allclose(mixed, [1 / 3] * 3, atol=1e-9)
    assert run.regret <= 1e-9 and run.cells == 9


def test_kuhn_poker_is_solved_from_one_pure_strategy_each_within_ten_iterations():
    payoff = kuhn_poker()
    game = zero_sum(payoff)
    uniform = [np.full(64, 1 / 64)] * 2
    assert nash_conv(game, uniform) == pytest.approx(11 / 12)  # the game is Kuhn poker
    run = double_oracle(game, epsilon=1e-10, starts=[[0], [0]])
    assert run.stop == "converged" and run.iterations <= 10
    assert nash_conv(game, run.strategies) <= 1e-9
    value = float(run.strategies[0] @ payoff @ run.strategies[1])
    assert value == pytest.approx(-1 / 18, abs=1e-9)
    assert run.cells < 64 * 64 and [len(p) for p in run.populations] < [64, 64]


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_a_gaussian_zero_sum_game_converges_on_part_of_the_table(seed):
    payoff = np.random.default_rng(seed).standard_normal((50, 50))
    run = double_oracle(zero_sum(payoff), epsilon=1e-9)
    assert run.stop == "converged" and run.regret <= 1e-8
    assert all(len(p) < 50 for p in run.populations)
    history = [step.population_sizes for step in run.history]
    assert all(a <= b for a, b in itertools.pairwise(history))  # populations only grow


def test_a_three_player_general_sum_game_ends_within_epsilon_of_an_equilibrium_of_the_whole_game():
    rng = np.random.default_rng(7)
    costs = rng.uniform(0, 1, (5, 5, 5, 3))
    costs[..., 0] += rng.uniform(0, 1, (5, 1, 1))  # some structure, no pure equilibrium guaranteed
    run = double_oracle(MetaGame(costs), epsilon=1e-3)
    assert run.stop in ("converged", "stalled")
    if run.certified:
        assert run.regret <= 1e-3 + 1e-12  # the certificate: gains were measured against every strategy


def test_budgets_stop_the_loop_and_say_so():
    payoff = np.random.default_rng(3).standard_normal((40, 40))
    run = double_oracle(zero_sum(payoff), epsilon=0.0, max_iterations=2)
    assert run.stop == "iterations" and run.iterations == 2 and not run.certified
    run = double_oracle(zero_sum(payoff), epsilon=0.0, max_cells=50)
    assert run.stop == "cells" and run.cells >= 50
    assert run.summary(zero_sum(payoff))["stop"] == "cells"


def test_bad_settings_are_refused_in_one_line():
    game = zero_sum([[0, 1], [1, 0]])
    with pytest.raises(EgtaError, match="epsilon must be a number >= 0"):
        double_oracle(game, epsilon=-1)
    with pytest.raises(EgtaError, match=r"start strategies must be in 0\.\.1"):
        double_oracle(game, epsilon=0, starts=[[0], [5]])
    incomplete = np.zeros((2, 2, 2))
    incomplete[0, 0] = np.nan
    with pytest.raises(EgtaError, match="complete"):
        double_oracle(MetaGame(incomplete), epsilon=0)


def _sampled_rps(samples_per_profile: int, noise: float) -> MetaGame:
    rng = np.random.default_rng(11)
    payoff = np.array([[0, 1, -1], [-1, 0, 1], [1, -1, 0]], dtype=float)
    profiles, costs = [], []
    for a, b in itertools.product(range(3), repeat=2):
        for _ in range(samples_per_profile):
            draw = rng.uniform(-noise, noise)
            profiles.append((a, b))
            costs.append((-payoff[a, b] + draw, payoff[a, b] - draw))
    return MetaGame.from_samples((3, 3), profiles, costs)


def test_on_a_sampled_game_no_certificate_while_the_gain_lies_within_the_noise_band():
    few = double_oracle(_sampled_rps(4, 0.5), epsilon=0.05)
    assert few.noise_bound > 0.05 and few.stop == "noise" and not few.certified
    many = double_oracle(_sampled_rps(40000, 0.01), epsilon=0.05)
    assert many.noise_bound < 0.025 and many.stop == "converged" and many.certified
