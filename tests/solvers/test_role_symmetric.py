"""Solvers on role-symmetric games, through the one solver contract: answers scored by the core."""

import json
from pathlib import Path

import numpy as np
import pytest

from egta_core.api import compare, default_host, solve
from egta_core.contracts import SolvesRoleSymmetric, implements
from egta_core.formats import load_game
from egta_core.games.reductions import reduce_game
from egta_core.solving import run_solver

DATA = Path(__file__).parents[1] / "data" / "gameanalysis"
GAMES = ["sym_6p_3s", "sym_10p_4s", "rs_4p3s_3p2s", "rs_5p2s_5p3s"]


def flat(game, mapping):
    return np.concatenate([[mapping[role][s] for s in game.strategies[r]] for r, role in enumerate(game.roles)])


@pytest.mark.parametrize("name", GAMES)
def test_pure_equilibria_through_run_solver_are_gameanalysis_count_profiles(name):
    game = load_game(DATA / f"{name}.json")
    answers = json.loads((DATA / f"{name}.answers.json").read_text())
    result = solve(game, "pure-equilibria")
    assert result.status == "ok" and all(e.is_pure and e.regret == 0 for e in result.equilibria)
    got = sorted(json.dumps(game.count_dict(e.counts), sort_keys=True) for e in result.equilibria)
    assert got == sorted(json.dumps(p, sort_keys=True) for p in answers["pure_equilibria"])


@pytest.mark.parametrize("name", GAMES)
def test_replicator_dynamics_returns_symmetric_equilibria_of_the_full_normal_form(name):
    game = load_game(DATA / f"{name}.json")
    result = solve(game, "replicator-dynamics", seed=3)
    assert result.status == "ok" and result.equilibria
    normal = game.to_metagame() if game.total_players <= 7 else None
    for equilibrium in result.equilibria:
        assert equilibrium.counts is None
        assert equilibrium.regret <= 1e-6 * game.cost_scale
        assert equilibrium.regret == pytest.approx(game.regret(list(equilibrium.strategies)), abs=1e-15)
        if normal is not None:  # the same profile, every player of a role on the role's mixture
            seats = [equilibrium.strategies[r] for r, n in enumerate(game.role_players) for _ in range(n)]
            assert normal.regret(seats) == pytest.approx(equilibrium.regret, abs=1e-12)


@pytest.mark.parametrize("name", ["sym_10p_4s", "rs_4p3s_3p2s"])
def test_replicator_dynamics_finds_gameanalysis_mixed_equilibrium(name):
    game = load_game(DATA / f"{name}.json")
    answers = json.loads((DATA / f"{name}.answers.json").read_text())
    result = solve(game, "replicator-dynamics", starts=16)
    for reference in answers["mixed_equilibria"]:
        target = flat(game, reference["mixture"])
        assert min(np.abs(np.concatenate(e.strategies) - target).max() for e in result.equilibria) < 1e-3


def test_replicator_dynamics_is_seeded():
    game = load_game(DATA / "rs_5p2s_5p3s.json")
    first = solve(game, "replicator-dynamics", seed=11, starts=4)
    again = solve(game, "replicator-dynamics", seed=11, starts=4)
    assert [np.concatenate(e.strategies).tolist() for e in first.equilibria] == [
        np.concatenate(e.strategies).tolist() for e in again.equilibria
    ]


def test_solvers_without_the_contract_are_reported_unsupported():
    game = load_game(DATA / "sym_6p_3s.json")
    host = default_host()
    takers = sorted(entry.name for entry in host.solvers if implements(host.solver(entry.name), SolvesRoleSymmetric))
    assert takers == ["pure-equilibria", "replicator-dynamics"]
    result = solve(game, "vertex-enumeration")
    assert result.status == "unsupported" and "role-symmetric" in result.message


def test_a_reduced_games_answers_are_scored_in_the_full_game():
    full = load_game(DATA / "sym_10p_4s.json")
    reduced = reduce_game(full, "dpr", [4])
    result = run_solver(default_host().solver("replicator-dynamics"), reduced, full_game=full)
    for equilibrium in result.equilibria:
        assert equilibrium.full_regret == pytest.approx(full.regret(list(equilibrium.strategies)))
    pure = run_solver(default_host().solver("pure-equilibria"), reduced, full_game=full)
    by_counts = {tuple(e.counts): e.full_regret for e in pure.equilibria}
    assert np.isnan(by_counts[(3, 0, 1, 0)])  # 7.5 of 10 players: no full profile stands for it
    assert by_counts[(0, 0, 2, 2)] == pytest.approx(full.count_regrets([0, 0, 5, 5]).max())


def test_compare_gives_count_columns_and_full_regret():
    full = load_game(DATA / "sym_10p_4s.json")
    reduced = reduce_game(full, "hr", [2])
    frame = compare(reduced, ["pure-equilibria", "replicator-dynamics"], full_game=full)
    assert {"count:r0:s0", "full_regret", "probability:r0:s3"} <= set(frame.columns)
    pure = frame[frame["solver"] == "pure-equilibria"]
    assert (pure[[f"count:r0:s{k}" for k in range(4)]].sum(axis=1) == 2).all()
    assert frame["full_regret"].notna().all()  # HR: every reduced profile stands for a full one


class EveryoneOnOne:
    """A third-party solver written from docs/reference_hooks.md: all players of a role on one strategy."""

    name = "everyone-on-one"
    summary = "every player of each role on the same strategy (a test plugin)"
    requirement = "any game"
    checks_deadline = True

    def __init__(self, counts=None):
        self.counts = counts

    def supports(self, game):
        return True

    def solve(self, game, *, seed, deadline):
        raise AssertionError("a role-symmetric game must go to solve_role_symmetric")

    def solve_role_symmetric(self, game, *, seed, deadline):
        from egta_core.solving import SolverOutput

        counts = self.counts
        if counts is None:
            counts = np.concatenate([[n] + [0] * (s - 1) for n, s in zip(game.role_players, game.shape, strict=True)])
        mixture = [np.eye(s)[0] for s in game.shape]
        return SolverOutput([mixture], converged=True, count_profiles=[counts])


def test_a_plugin_solver_gets_its_counts_and_mixtures_scored_by_the_core():
    game = load_game(DATA / "rs_4p3s_3p2s.json")
    result = run_solver(EveryoneOnOne(), game)
    counts, mixture = result.equilibria
    assert counts.counts.tolist() == [4, 0, 0, 3, 0] and mixture.counts is None
    assert counts.regret == pytest.approx(float(game.count_regrets([4, 0, 0, 3, 0]).max()))
    assert mixture.regret == pytest.approx(game.regret([np.eye(3)[0], np.eye(2)[0]]))
    assert result.status == ("ok" if counts.regret <= 1e-6 * game.cost_scale else "not-converged")


def test_a_plugin_returning_a_vector_that_is_no_count_profile_is_an_error_naming_it():
    game = load_game(DATA / "rs_4p3s_3p2s.json")
    result = run_solver(EveryoneOnOne(counts=np.array([5, 0, 0, 3, 0])), game)
    assert result.status == "error" and "is not a count profile" in result.message
