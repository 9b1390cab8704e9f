"""Utility designs from one team objective: own, team, marginal; the objective contract checked at the boundary."""

import itertools
import multiprocessing

import numpy as np
import pytest

from egta_core.errors import EgtaError, PluginBugError
from egta_core.games.metagame import MetaGame
from egta_core.planning.episode import run_episode
from egta_core.planning.planner import RecedingHorizonPlanner
from egta_core.planning.utilities import (
    expected_objective,
    null_strategies,
    team_objective,
    utility_game,
)
from egta_core.plugins.host import load_plugins
from egtakit_domains.collaborative_transport import CollaborativeTransport

HOST = load_plugins(strict=True)


class _Domain:
    """Just enough of a domain for the objective: a name and roles."""

    name = "stub"

    def __init__(self, players=3, objective=None):
        self.roles = [("leader", "follower")] * players
        if objective is not None:
            self.team_objective = objective


def _free_riding(n: int) -> MetaGame:
    """A stylised team carry: strategy 0 leads, 1 follows. Leading costs its robot 1.5 in effort; the
    team's time is 12 / (number of leaders + 0.5), charged to every robot. Selfish robots stop leading
    once a further leader saves them less than the effort."""
    costs = np.zeros((2,) * n + (n,))
    for profile in itertools.product((0, 1), repeat=n):
        leaders = profile.count(0)
        time = 12.0 / (leaders + 0.5)
        costs[profile] = [time + (1.5 if a == 0 else 0.0) for a in profile]
    return MetaGame(costs)


def test_the_default_objective_is_the_sum_and_a_declared_one_is_checked_at_the_boundary():
    costs = np.arange(12.0).reshape(2, 2, 3)
    np.testing.assert_array_equal(team_objective(_Domain(), costs), costs.sum(axis=-1))
    declared = _Domain(objective=lambda c: c.max(axis=-1))
    np.testing.assert_array_equal(team_objective(declared, costs), costs.max(axis=-1))
    with pytest.raises(PluginBugError, match=r"stub.*returned float64 of shape \(2, 2, 3\).*shape \(2, 2\)"):
        team_objective(_Domain(objective=lambda c: c * 1.0), costs)  # (..., N) instead of (...): never broadcast
    with pytest.raises(PluginBugError, match="non-finite value for finite costs"):
        team_objective(_Domain(objective=lambda c: np.full(c.shape[:-1], np.inf)), costs)
    with pytest.raises(PluginBugError, match="raised ZeroDivisionError"):
        team_objective(_Domain(objective=lambda c: 1 / 0), costs)
    with pytest.raises(EgtaError, match=r"needs costs of shape \(\.\.\., 3\)"):
        team_objective(_Domain(), np.zeros((2, 2)))
    missing = costs.copy()
    missing[0, 0] = np.nan
    assert np.isnan(team_objective(declared, missing)[0, 0])


@pytest.mark.parametrize("utility", ["team", "marginal"])
def test_team_and_marginal_are_exact_potential_games_with_potential_j(utility):
    rng = np.random.default_rng(3)
    game = MetaGame(rng.normal(size=(3, 2, 4, 3)))
    objective = game.costs.sum(axis=-1)
    aligned = utility_game(game, utility, objective, [2, 1, 0])
    for profile in itertools.product(*(range(s) for s in game.shape)):
        for player in range(3):
            for other in range(game.shape[player]):
                moved = profile[:player] + (other,) + profile[player + 1 :]
                change = aligned.costs[moved][player] - aligned.costs[profile][player]
                assert change == pytest.approx(objective[moved] - objective[profile], abs=1e-12)
    if utility == "marginal":  # zero at the null strategy, which the table already holds
        assert aligned.costs[2, :, :, 0] == pytest.approx(0.0)
    assert utility_game(game, "own", objective) is game


def test_selfish_robots_free_ride_and_aligned_utilities_recover_the_team_optimum():
    n = 5
    game = _free_riding(n)
    objective = game.costs.sum(axis=-1)
    best = float(np.nanmin(objective))
    selfish = HOST.solver("pure-equilibria")
    from egta_core.solving import run_solver

    own = run_solver(selfish, game)
    worst_own = max(objective[e.pure_profile()] for e in own.equilibria)
    assert worst_own > best * 1.05  # the selfish equilibria cost the team more: free-riding
    for utility in ("team", "marginal"):
        result = run_solver(selfish, utility_game(game, utility, objective, [1] * n))
        assert min(objective[e.pure_profile()] for e in result.equilibria) == pytest.approx(best)


def test_null_strategies_are_every_segment_in_the_null_role():
    domain = _Domain(players=2)
    assert null_strategies(domain, 3) == [7, 7]  # follower>follower>follower: 1*4 + 1*2 + 1
    assert null_strategies(domain, 3, "leader") == [0, 0]
    with pytest.raises(EgtaError, match="null role 'yield' is not a role of player 1"):
        null_strategies(domain, 2, "yield")


def test_expected_objective_is_linear_in_each_mixture():
    objective = np.array([[1.0, 3.0], [5.0, 7.0]])
    assert expected_objective(objective, [np.array([0.5, 0.5]), np.array([1.0, 0.0])]) == 3.0


@pytest.mark.parametrize("utility", ["own", "team", "marginal"])
def test_a_planner_records_j_and_team_planners_select_the_tables_least_j(utility):
    planners = [
        RecedingHorizonPlanner(
            CollaborativeTransport(), i, solver=HOST.solver("pure-equilibria"), k=2, steps_per_role=5,
            utility=utility,
        )
        for i in range(2)
    ]  # fmt: skip
    episode = run_episode(CollaborativeTransport(), planners, horizon=20, steps_per_role=5)
    records = planners[0].history
    assert records and episode.steps == 20
    for record in records:
        assert np.isfinite(record.objective) and record.objective >= record.best_objective - 1e-9
        if utility != "own":  # identical interest / potential J: least-J selection is the table's optimum
            assert record.objective == pytest.approx(record.best_objective, rel=1e-12)
            assert record.price_of_anarchy == pytest.approx(1.0)
    assert [r.selected.pure_profile() for r in records] == [r.selected.pure_profile() for r in planners[1].history]


def test_marginal_needs_no_simulation_beyond_the_table():
    def simulated(utility):
        planner = RecedingHorizonPlanner(
            CollaborativeTransport(), 0, solver=HOST.solver("pure-equilibria"), k=2, utility=utility
        )
        planner(CollaborativeTransport().initial_state(), 0)
        return planner.history[0].profiles_simulated

    assert simulated("marginal") == simulated("own") == 16


def test_exploration_takes_the_utility_too():
    planner = RecedingHorizonPlanner(
        CollaborativeTransport(robots=3), 0, k=1, search="best-response", utility="team", steps_per_role=5
    )
    planner(CollaborativeTransport(robots=3).initial_state(), 0)
    record = planner.history[0]
    assert np.isfinite(record.objective) and record.profiles_simulated > 0


def test_an_unknown_utility_is_refused():
    with pytest.raises(EgtaError, match="unknown utility 'shared'"):
        RecedingHorizonPlanner(CollaborativeTransport(), 0, solver=HOST.solver("pure-equilibria"), utility="shared")


def _robot(player, utility, connection):
    planner = RecedingHorizonPlanner(
        CollaborativeTransport(), player, solver=load_plugins().solver("pure-or-least-regret"), k=3,
        steps_per_role=5, seed=1000 * player, utility=utility,
    )  # fmt: skip
    while (message := connection.recv()) is not None:
        connection.send(planner(*message))


@pytest.mark.parametrize("utility", ["team", "marginal"])
def test_independently_seeded_robots_in_separate_processes_agree_under_aligned_utilities(utility):
    context = multiprocessing.get_context("spawn")
    links, processes = [], []
    for player in range(2):
        mine, theirs = context.Pipe()
        process = context.Process(target=_robot, args=(player, utility, theirs), daemon=True)
        process.start()
        links.append(mine)
        processes.append(process)

    def remote(player):
        def provider(state, step):
            links[player].send((state, step))
            return links[player].recv()

        return provider

    try:
        episode = run_episode(CollaborativeTransport(), [remote(0), remote(1)], horizon=30, steps_per_role=5)
    finally:
        for link, process in zip(links, processes, strict=True):
            link.send(None)
            process.join(timeout=30)
    local = [
        RecedingHorizonPlanner(
            CollaborativeTransport(), i, solver=HOST.solver("pure-or-least-regret"), k=3, steps_per_role=5,
            seed=1000 * i, utility=utility,
        )
        for i in range(2)
    ]  # fmt: skip
    here = run_episode(CollaborativeTransport(), local, horizon=30, steps_per_role=5)
    assert [s["roles"] for s in episode.switches] == [s["roles"] for s in here.switches]
    np.testing.assert_array_equal(episode.states, here.states)
    from egta_core.planning.planner import miscoordinated_switches

    assert miscoordinated_switches(local)[1] == 0


def test_the_transport_domain_declares_its_objective_and_plans_reach_the_episode_files(tmp_path):
    from egta_core.contracts import ReportsPlans, TeamObjective, implements
    from egta_core.planning.episode_files import write_episode

    domain = CollaborativeTransport()
    assert implements(domain, TeamObjective)
    np.testing.assert_array_equal(domain.team_objective(np.ones((4, 2))), [2.0] * 4)
    planners = [
        RecedingHorizonPlanner(domain, i, solver=HOST.solver("pure-equilibria"), k=2, utility="team") for i in range(2)
    ]
    assert implements(planners[0], ReportsPlans)
    episode = run_episode(domain, planners, horizon=10, steps_per_role=5)
    plans = episode.switches[0]["plans"]
    assert len(plans) == 2 and plans[0]["price_of_anarchy"] == pytest.approx(1.0)
    summary = write_episode(domain, episode, tmp_path, gif=False)
    assert summary["roles"][0]["plans"][0]["objective"] == plans[0]["objective"]
    import json

    assert json.loads((tmp_path / "summary.json").read_text())["roles"][0]["plans"][1]["best_objective"] > 0
