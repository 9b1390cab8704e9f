"""Sampled games: samples are data (CSV, DataFrame, JSON, .nfg), and every answer says how sure it is."""

import json

import numpy as np
import pytest

from egta_core.api import compare, solve
from egta_core.errors import GameFormatError, InvalidProfileError
from egta_core.formats import dumps_json, from_dataframe, load_game, loads_csv, loads_json, save_game, to_dataframe
from egta_core.games.metagame import MetaGame
from egta_core.games.samples import bootstrap_regret, hoeffding_epsilon, resampled_means

HEADER = "strategy:A,strategy:B,cost:A,cost:B\n"
PD = [[[1, 1], [3, 0]], [[0, 3], [2, 2]]]  # a prisoner's dilemma in costs: (1, 1) is the equilibrium


def noisy_game(true_costs, samples, noise, seed):
    """Every profile sampled ``samples`` times with Gaussian noise of sd ``noise``."""
    true_costs = np.asarray(true_costs, dtype=float)
    shape = true_costs.shape[:-1]
    rng = np.random.default_rng(seed)
    profiles = np.repeat(np.array(list(np.ndindex(*shape))), samples, axis=0)
    costs = true_costs[tuple(profiles.T)] + rng.normal(0.0, noise, size=(len(profiles), len(shape)))
    return MetaGame.from_samples(shape, profiles, costs)


def test_means_counts_and_spread_per_profile_and_player():
    game = MetaGame.from_samples((2, 1), [[0, 0], [0, 0], [1, 0]], [[1.0, 2.0], [3.0, 6.0], [5.0, 5.0]])
    assert game.costs[0, 0].tolist() == [2.0, 4.0] and game.costs[1, 0].tolist() == [5.0, 5.0]
    assert game.sample_counts.tolist() == [[2], [1]]
    np.testing.assert_allclose(game.sample_spread[0, 0], [np.sqrt(2), np.sqrt(8)])
    assert np.isnan(game.sample_spread[1, 0]).all()


def test_a_profile_without_samples_is_missing():
    game = MetaGame.from_samples((2, 1), [[0, 0]], [[1.0, 2.0]])
    assert game.missing_profiles() == [(1, 0)]


def test_costs_must_be_the_means_of_the_samples():
    from egta_core.games.samples import Samples

    with pytest.raises(InvalidProfileError, match="means of the samples"):
        MetaGame(np.zeros((1, 1, 2)) + 7, samples=Samples([0, 0], [[1.0, 1.0], [2.0, 2.0]]))


def test_repeated_csv_rows_are_samples_and_strict_refuses_them():
    text = HEADER + "x,x,1,1\nx,y,3,0\ny,x,0,3\ny,y,2,2\nx,x,2,0\n"
    game = loads_csv(text)
    assert game.sample_counts.tolist() == [[2, 1], [1, 1]] and game.costs[0, 0].tolist() == [1.5, 0.5]
    with pytest.raises(GameFormatError, match="row 6: duplicate profile"):
        loads_csv(text, strict=True, source="g.csv")


def test_a_missing_row_beside_samples_adds_nothing():
    game = loads_csv(HEADER + "x,x,,\nx,x,1,1\nx,x,3,3\n", allow_missing=True)
    assert game.sample_counts.tolist() == [[2]] and game.costs[0, 0].tolist() == [2.0, 2.0]


def test_two_concatenated_runs_read_as_samples():
    import pandas as pd

    one = to_dataframe(MetaGame(np.array(PD, dtype=float)))
    two = one.copy()
    two[["cost:P1", "cost:P2"]] += 0.5
    game = from_dataframe(pd.concat([one, two], ignore_index=True))
    assert (game.sample_counts == 2).all() and game.costs[1, 1].tolist() == [2.25, 2.25]


@pytest.mark.parametrize("suffix", [".csv", ".json"])
def test_samples_survive_a_round_trip(tmp_path, suffix):
    game = noisy_game(PD, 3, 0.2, seed=1)
    save_game(game, tmp_path / f"g{suffix}")
    back = load_game(tmp_path / f"g{suffix}")
    assert back.samples is not None and len(back.samples) == 12
    np.testing.assert_allclose(back.costs, game.costs, rtol=1e-15)
    assert sorted(map(tuple, back.samples.costs.tolist())) == sorted(map(tuple, game.samples.costs.tolist()))


def test_json_refuses_costs_that_are_not_the_means():
    data = json.loads(dumps_json(noisy_game(PD, 2, 0.1, seed=0)))
    data["costs"][0][0][0] += 1.0
    with pytest.raises(GameFormatError, match="means"):
        loads_json(json.dumps(data), source="g.json")


def test_nfg_gets_the_means_and_says_so(tmp_path):
    game = noisy_game(PD, 2, 0.1, seed=0)
    save_game(game, tmp_path / "g.nfg")
    text = (tmp_path / "g.nfg").read_text()
    assert "payoffs are the means of 8 samples" in text
    np.testing.assert_allclose(load_game(tmp_path / "g.nfg").costs, game.costs, atol=1e-12)


def test_restriction_keeps_the_samples_inside_it():
    game = noisy_game(PD, 3, 0.2, seed=2)
    small = game.restrict([[1], [0, 1]])
    assert small.sample_counts.tolist() == [[3, 3]]
    np.testing.assert_allclose(small.costs, game.costs[1:2], rtol=1e-15)


def test_resampling_is_seeded_and_keeps_single_samples():
    game = noisy_game(PD, 4, 0.3, seed=3)
    a = resampled_means(game.samples, 4, 50, seed=9)
    assert np.array_equal(a, resampled_means(game.samples, 4, 50, seed=9))
    single = MetaGame.from_samples((1, 1), [[0, 0]], [[2.0, 3.0]])
    assert (resampled_means(single.samples, 1, 5, seed=0) == [2.0, 3.0]).all()


def common_noise_game(true_costs, samples, noise, seed):
    """Sample ``k`` of every profile moved by the same draw ``z_k`` per player (common random numbers, nothing else)."""
    true_costs = np.asarray(true_costs, dtype=float)
    shape = true_costs.shape[:-1]
    shared = np.random.default_rng(seed).normal(0.0, noise, size=(samples, len(shape)))
    profiles = np.repeat(np.array(list(np.ndindex(*shape))), samples, axis=0)
    costs = true_costs[tuple(profiles.T)] + np.tile(shared, (int(np.prod(shape)), 1))
    return MetaGame.from_samples(shape, profiles, costs)


def test_joint_resampling_keeps_what_every_profile_shares():
    """With noise common to every profile's k-th sample, no difference between profiles varies, so the
    regret of a profile is the same in every joint resample; resampled alone, it is not."""
    game = common_noise_game(PD, 12, 1.0, seed=6)
    profile = [np.array([0.7, 0.3]), np.array([0.4, 0.6])]
    low, high = bootstrap_regret(game, profile, draws=300, seed=1)  # default: joint
    assert low == pytest.approx(high, abs=1e-9) and low == pytest.approx(game.regret(profile), abs=1e-9)
    alone = bootstrap_regret(game, profile, draws=300, seed=1, joint=False)
    assert alone[1] - alone[0] > 0.5
    joint = resampled_means(game.samples, 4, 40, seed=2, joint=True)
    gaps = joint - joint[:, :1, :]  # every profile minus profile 0, per resample
    assert np.allclose(gaps, gaps[:1], atol=1e-12)


def test_joint_resampling_goes_by_profiles_with_as_many_samples():
    # profiles 0 and 1 have 2 samples each, 2 and 3 have 3: within each pair the k-th samples are one draw
    profiles = [[0, 0], [0, 0], [0, 1], [0, 1], [1, 0], [1, 0], [1, 0], [1, 1], [1, 1], [1, 1]]
    shifts = np.array([0.0, 5.0, 0.0, 5.0, 0.0, 7.0, -3.0, 0.0, 7.0, -3.0])  # the shared draws
    costs = np.stack([shifts + 1.0, shifts + 2.0], axis=1) + np.repeat([0.0, 10.0, 20.0, 30.0], [2, 2, 3, 3])[:, None]
    game = MetaGame.from_samples((2, 2), profiles, costs)
    means = resampled_means(game.samples, 4, 60, seed=3)
    np.testing.assert_allclose(means[:, 1] - means[:, 0], 10.0)  # the shared draws cancel within a group
    np.testing.assert_allclose(means[:, 3] - means[:, 2], 10.0)
    assert np.ptp(means[:, 2] - means[:, 0], axis=0).max() > 1.0  # across groups they do not
    alone = resampled_means(game.samples, 4, 60, seed=3, joint=False)
    assert np.ptp(alone[:, 1] - alone[:, 0], axis=0).max() > 1.0
    single = noisy_game(PD, 1, 0.1, seed=0)  # one sample each: every resample keeps it
    for joint in (True, False):
        assert (resampled_means(single.samples, 4, 5, seed=0, joint=joint) == single.costs.reshape(1, 4, 2)).all()


def test_every_answer_gets_an_interval_and_a_certified_bound():
    game = noisy_game(PD, 20, 0.1, seed=4)
    result = solve(game, "pure-equilibria", seed=5)
    (equilibrium,) = result.equilibria
    low, high = equilibrium.regret_interval
    assert 0 <= low <= high and equilibrium.regret_bound == pytest.approx(equilibrium.regret + 2 * result.epsilon)
    assert result.epsilon == pytest.approx(hoeffding_epsilon(game)) and result.confidence == 0.95
    again = solve(game, "pure-equilibria", seed=5)
    assert again.equilibria[0].regret_interval == equilibrium.regret_interval  # seeded
    frame = compare(game, ["pure-equilibria"])
    assert {"regret_low", "regret_high", "regret_bound"} <= set(frame.columns)
    assert solve(MetaGame(np.array(PD, dtype=float)), "pure-equilibria").equilibria[0].regret_interval is None


def test_bootstrap_intervals_cover_the_true_regret_in_most_seeded_trials():
    """Coverage of the 95 % interval for a profile that is not an equilibrium (true regret 1 for P1 at (0, 1))."""
    truth = MetaGame(np.array(PD, dtype=float))
    profile = [np.array([0.7, 0.3]), np.array([0.4, 0.6])]
    true_regret = truth.regret(profile)
    inside = bounded = 0
    trials = 60
    for trial in range(trials):
        game = noisy_game(PD, 10, 0.5, seed=100 + trial)
        low, high = bootstrap_regret(game, profile, draws=300, seed=trial)
        inside += low <= true_regret <= high
        bounded += true_regret <= game.regret(profile) + 2 * hoeffding_epsilon(game, cost_range=4.0)
    assert inside >= 0.8 * trials  # measured: see docs/samples.md
    assert bounded == trials  # Hoeffding with the true range of the noise-free costs plus noise is conservative


def test_a_game_with_one_sample_per_profile_is_judged_as_exact_with_one_sentence_why():
    from egta_core.plugins.host import load_plugins
    from egta_core.solving import run_solver

    one_each = noisy_game(PD, 1, 0.3, seed=3)  # a noisy domain built with the default one sample
    assert one_each.samples is not None and not one_each.sampled
    assert noisy_game(PD, 2, 0.3, seed=3).sampled
    result = run_solver(load_plugins().solver("pure-equilibria"), one_each)
    assert all(e.regret_interval is None and np.isnan(e.regret_bound) for e in result.equilibria)
    assert np.isnan(result.epsilon)  # no certified bound either
    assert [n for n in result.notes if "single sample" in n] == [
        "every profile has a single sample: no regret interval or certified bound (one sample says nothing "
        "about the noise; build with --samples N, N > 1)"
    ]


def test_egta_solve_shows_no_interval_columns_for_a_single_sample_game(tmp_path):
    from egta_core.formats import save_game
    from tests.conftest import run_egta

    path = tmp_path / "one.json"  # JSON keeps the samples (a one-row-per-profile CSV reads back as exact)
    save_game(noisy_game(PD, 1, 0.3, seed=3), path)
    out = run_egta("solve", str(path), "--solver", "pure-equilibria").stdout
    assert "regret 95% CI" not in out and "certified <=" not in out  # the sampled game's columns
    assert "single sample" in out


def _zero_game(n=40):
    shape = (n, n)
    profiles = np.repeat(np.arange(n * n), 2)
    rows = np.array(np.unravel_index(profiles, shape)).T
    return MetaGame.from_samples(shape, rows, np.zeros((2 * n * n, 2)))


def test_the_bootstrap_counts_against_the_time_limit_and_says_what_it_skipped():
    # all-zero 40x40 with two samples: 1,600 pure equilibria, each bootstrapped after the limit (212 s on 1 s)
    from egta_core.plugins.host import load_plugins
    from egta_core.solving import run_solver

    solver = load_plugins().solver("pure-equilibria")
    late = run_solver(solver, _zero_game(), time_limit=1e-9)
    assert len(late.equilibria) == 1600 and all(e.regret_interval is None for e in late.equilibria)
    assert all(e.regret_bound is not None for e in late.equilibria)
    assert any("time limit passed before the bootstrap reached 1600 of 1600 answers" in n for n in late.notes)
    full = run_solver(solver, _zero_game(10))
    assert all(e.regret_interval == (0.0, 0.0) for e in full.equilibria)
    assert not any("time limit" in n for n in full.notes)


def test_one_set_of_resampled_means_scores_every_answer_as_before():
    from egta_core.games.arrays import deviation_costs
    from egta_core.games.samples import regret_interval

    rng = np.random.default_rng(5)
    shape = (3, 2, 2)
    rows = np.array(np.unravel_index(np.repeat(np.arange(12), 3), shape)).T
    game = MetaGame.from_samples(shape, rows, rng.normal(size=(36, 3)))
    profile = [rng.dirichlet(np.ones(s)) for s in shape]
    means = resampled_means(game.samples, game.num_profiles, 50, 7)
    regrets = []
    for b in range(50):  # the per-draw loop the batched contraction replaced
        deviations = deviation_costs(means[b].reshape(*shape, 3), profile)
        regrets.append(max(max(0.0, float(d @ m - d.min())) for d, m in zip(deviations, profile, strict=True)))
    expected = tuple(np.quantile(regrets, [0.025, 0.975]))
    assert regret_interval(game, profile, means) == pytest.approx(expected, abs=1e-12)
    assert bootstrap_regret(game, profile, draws=50, seed=7) == pytest.approx(expected, abs=1e-12)
