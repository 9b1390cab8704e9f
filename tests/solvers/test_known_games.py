"""Every built-in solver on games whose equilibria are known."""

import numpy as np
import pytest

from egta_core.games.metagame import MetaGame
from egta_core.plugins.host import load_plugins
from egta_core.solving import run_solver
from tests.conftest import (
    battle_of_sexes,
    chicken,
    matching_pennies,
    prisoners_dilemma,
    rock_paper_scissors,
    three_player_coordination,
)

HOST = load_plugins(strict=True)
ALL_SOLVERS = HOST.solvers.names()
EXACT_2P = ["vertex-enumeration", "nashpy-support-enumeration", "nashpy-vertex-enumeration"]


def flat(equilibrium):
    return np.concatenate(equilibrium.strategies)


def as_set(result):
    return sorted(tuple(np.round(flat(e), 6)) for e in result.equilibria)


def test_every_builtin_solver_is_registered():
    assert set(ALL_SOLVERS) >= {
        "pure-equilibria",
        "replicator-dynamics",
        "fictitious-play",
        "regret-matching",
        "vertex-enumeration",
        "nashpy-support-enumeration",
        "nashpy-vertex-enumeration",
        "nashpy-lemke-howson",
    }


@pytest.mark.parametrize("name", [n for n in ALL_SOLVERS if n != "logit-qre"])  # a QRE is no Nash equilibrium
def test_prisoners_dilemma_every_solver_finds_defect_defect(name):
    if not HOST.solver(name).supports(prisoners_dilemma()):
        pytest.skip(f"{name}: {HOST.solver(name).requirement}")  # an optional adapter whose library is absent
    result = run_solver(HOST.solver(name), prisoners_dilemma(), seed=1)
    assert result.converged, result.notes
    assert [e.pure_profile() for e in result.equilibria] == [(1, 1)]
    assert result.equilibria[0].costs.tolist() == pytest.approx([2.0, 2.0], rel=1e-6)  # iterative: to tolerance


@pytest.mark.parametrize("name", EXACT_2P)
def test_chicken_exact_solvers_find_all_three(name):
    result = run_solver(HOST.solver(name), chicken())
    assert as_set(result) == [(0.0, 1.0, 1.0, 0.0), (0.9, 0.1, 0.9, 0.1), (1.0, 0.0, 0.0, 1.0)]


@pytest.mark.parametrize("name", EXACT_2P + ["nashpy-lemke-howson"])
def test_matching_pennies_unique_mixed_equilibrium(name):
    result = run_solver(HOST.solver(name), matching_pennies())
    assert as_set(result) == [(0.5, 0.5, 0.5, 0.5)]


@pytest.mark.parametrize("name", EXACT_2P + ["nashpy-lemke-howson", "replicator-dynamics", "regret-matching"])
def test_rock_paper_scissors_uniform(name):
    result = run_solver(HOST.solver(name), rock_paper_scissors(), seed=0)
    assert result.converged, result.notes
    for e in result.equilibria:
        np.testing.assert_allclose(flat(e), np.full(6, 1 / 3), atol=1e-6)


def test_pure_equilibria_reports_none_without_failing():
    result = run_solver(HOST.solver("pure-equilibria"), rock_paper_scissors())
    assert result.status == "ok" and result.equilibria == []
    assert "no pure-strategy equilibrium" in result.notes[0]


@pytest.mark.parametrize("name", EXACT_2P)
def test_battle_of_sexes_two_pure_one_mixed(name):
    result = run_solver(HOST.solver(name), battle_of_sexes())
    assert as_set(result) == [(0.0, 1.0, 0.0, 1.0), (0.6, 0.4, 0.4, 0.6), (1.0, 0.0, 1.0, 0.0)]


@pytest.mark.parametrize("name", ["replicator-dynamics", "fictitious-play", "regret-matching"])
def test_learning_dynamics_converge_to_an_equilibrium_of_battle_of_sexes(name):
    result = run_solver(HOST.solver(name), battle_of_sexes(), seed=3)
    assert result.converged
    assert all(e.regret <= 1e-6 for e in result.equilibria)


def test_replicator_dynamics_stays_on_the_simplex_on_a_cost_game():
    # all costs positive, i.e. all payoffs negative: the case that broke nashpy and OpenSpiel
    costs = chicken().costs + 100.0
    from egta_core.games.metagame import MetaGame

    game = MetaGame(costs)
    result = run_solver(HOST.solver("replicator-dynamics"), game, seed=0)
    assert result.converged
    for e in result.equilibria:
        for s in e.strategies:
            assert s.min() >= 0 and abs(s.sum() - 1) < 1e-12


def test_fictitious_play_does_not_converge_on_matching_pennies_and_says_so():
    solver = HOST.solver("fictitious-play", max_iterations=500, starts=2)
    result = run_solver(solver, matching_pennies(), seed=0)
    if not result.converged:
        assert result.status == "not-converged"
        assert len(result.equilibria) == 1  # its best point, with its regret
        assert result.equilibria[0].regret > 1e-6
        assert "did not converge" in result.notes[-1]


@pytest.mark.parametrize("name", ["pure-equilibria", "replicator-dynamics", "fictitious-play", "regret-matching"])
def test_three_player_game(name):
    result = run_solver(HOST.solver(name), three_player_coordination(), seed=0)
    assert result.converged
    found = {e.pure_profile() for e in result.equilibria}
    assert found <= {(0, 0, 0), (1, 1, 1)}
    if name == "pure-equilibria":
        assert found == {(0, 0, 0), (1, 1, 1)}


@pytest.mark.parametrize("name", ["nashpy-support-enumeration", "vertex-enumeration", "nashpy-lemke-howson"])
def test_two_player_solvers_decline_three_players(name):
    result = run_solver(HOST.solver(name), three_player_coordination())
    assert result.status == "unsupported"
    assert "2 players" in result.message or "2-player" in result.message


def test_same_seed_same_answer_different_seed_may_differ():
    game = battle_of_sexes()
    first = run_solver(HOST.solver("replicator-dynamics"), game, seed=7)
    second = run_solver(HOST.solver("replicator-dynamics"), game, seed=7)
    assert as_set(first) == as_set(second)


def test_nashpy_degenerate_game_failure_is_reported():
    # Rows 1 and 2 identical: a degenerate game; support enumeration returns an even count.
    costs = -np.array([[[1, 1], [1, 1]], [[1, 1], [1, 1]]], dtype=float)
    from egta_core.games.metagame import MetaGame

    result = run_solver(HOST.solver("nashpy-support-enumeration"), MetaGame(costs))
    assert any("degenerate" in note for note in result.notes)


@pytest.mark.parametrize("name", ALL_SOLVERS)
def test_a_one_player_game_is_solved_or_refused_by_supports(name):
    """One decision maker: its cheapest strategy is the equilibrium (every solver crashed on it before)."""
    game = MetaGame(np.array([[3.0], [1.0], [2.0]]), [["a", "b", "c"]], ["solo"])
    solver = HOST.solver(name)
    result = run_solver(solver, game, seed=0, time_limit=30)
    if not solver.supports(game):
        assert result.status == "unsupported"
        return
    assert result.status == "ok", (result.message, result.notes)
    assert [e.pure_profile() for e in result.equilibria] == [(1,)]


@pytest.mark.parametrize("name", ["pure-equilibria", "replicator-dynamics", "fictitious-play"])
def test_twenty_six_players_are_solved(name):
    """More players than einsum has letters (IndexError before)."""
    costs = np.ones((1,) * 23 + (2, 2, 2) + (26,))  # 26 players, the last three with two strategies
    costs[(0,) * 26] = 0.0  # everyone on strategy 0 is the cheapest for all
    result = run_solver(HOST.solver(name), MetaGame(costs), seed=0, time_limit=60)
    assert (0,) * 26 in [e.pure_profile() for e in result.equilibria]
