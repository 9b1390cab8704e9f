import multiprocessing

import numpy as np
import pytest

from egta_core.errors import EgtaError
from egta_core.planning.episode import run_episode
from egta_core.planning.planner import RecedingHorizonPlanner, select_equilibrium
from egta_core.plugins.host import load_plugins
from egta_core.solving import run_solver
from egtakit_domains.collaborative_transport import CollaborativeTransport
from tests.conftest import battle_of_sexes, chicken, matching_pennies

HOST = load_plugins(strict=True)


def test_selection_prefers_pure_then_lowest_social_cost_then_smallest_index():
    result = run_solver(HOST.solver("vertex-enumeration"), chicken())
    chosen = select_equilibrium(result)
    assert chosen.is_pure and chosen.pure_profile() == (0, 1)  # social cost 0 for both pure ones: smallest index
    bos = select_equilibrium(run_solver(HOST.solver("vertex-enumeration"), battle_of_sexes()))
    assert bos.pure_profile() == (0, 0)  # social cost -5 for both pure equilibria: tie broken by index


def test_selection_is_the_same_whatever_order_the_solver_lists_equilibria():
    result = run_solver(HOST.solver("vertex-enumeration"), chicken())
    first = select_equilibrium(result)
    result.equilibria.reverse()
    assert select_equilibrium(result).pure_profile() == first.pure_profile()


def planners(mode, steps, solver="pure-equilibria", seed=0, **overrides):
    return [
        RecedingHorizonPlanner(
            CollaborativeTransport(**overrides),
            i,
            solver=HOST.solver(solver),
            k=3,
            steps_per_role=steps,
            mode=mode,
            seed=seed,
        )
        for i in range(2)
    ]


def test_open_loop_plans_once_and_follows_its_sequence():
    world = CollaborativeTransport()
    robots = planners("open-loop", 33)
    episode = run_episode(world, robots, horizon=100, steps_per_role=33)
    assert len(robots[0].history) == 1 and len(episode.plan_seconds) == 1
    record = robots[0].history[0]
    labels = record.game.strategies[0][record.strategy].split(">")
    assert [s["roles"][0] for s in episode.switches[:3]] == labels[: len(episode.switches)]


def test_closed_loop_replans_at_every_switch():
    robots = planners("closed-loop", 5)
    episode = run_episode(CollaborativeTransport(), robots, horizon=30, steps_per_role=5)
    assert len(robots[0].history) == 6 == len(episode.plan_seconds)
    assert [s["step"] for s in episode.switches] == [0, 5, 10, 15, 20, 25]


def test_random_baseline_is_seeded():
    a = run_episode(CollaborativeTransport(), planners("random", 5, seed=3), horizon=40, steps_per_role=5)
    b = run_episode(CollaborativeTransport(), planners("random", 5, seed=3), horizon=40, steps_per_role=5)
    assert a.switches == b.switches and not a.plan_seconds


def test_unknown_mode_is_refused():
    with pytest.raises(EgtaError, match="unknown mode"):
        RecedingHorizonPlanner(CollaborativeTransport(), 0, solver=HOST.solver("pure-equilibria"), mode="sideways")


def test_samples_are_never_silently_one_realization():
    # a deterministic domain, or best-response search, ignored samples > 1 without a word
    solver = HOST.solver("pure-equilibria")
    with pytest.raises(EgtaError, match=r"deterministic with these parameters.*samples must be 1"):
        RecedingHorizonPlanner(CollaborativeTransport(), 0, solver=solver, samples=3)
    noisy = CollaborativeTransport(human_noise=1.0)
    with pytest.raises(EgtaError, match="samples > 1 needs search='full'"):
        RecedingHorizonPlanner(noisy, 0, solver=solver, samples=3, search="best-response")
    assert RecedingHorizonPlanner(noisy, 0, solver=solver, samples=3).samples == 3


def test_egta_plan_takes_samples_for_a_noisy_domain(tmp_path):
    from tests.conftest import run_egta

    common = ["plan", "collaborative-transport", "--no-cache", "--no-gif", "--horizon", "10", "--samples", "2"]
    refused = run_egta(*common, "--out", str(tmp_path / "a"), check=False)
    assert refused.returncode == 2 and "samples must be 1" in refused.stderr
    run_egta(*common, "--param", "human_noise=1", "--out", str(tmp_path / "b"))
    assert (tmp_path / "b" / "summary.json").is_file()


def _robot_process(player, connection):
    planner = RecedingHorizonPlanner(
        CollaborativeTransport(),
        player,
        solver=load_plugins().solver("replicator-dynamics"),
        k=3,
        steps_per_role=5,
        mode="closed-loop",
        seed=0,
    )
    while True:
        message = connection.recv()
        if message is None:
            break
        state, step = message
        connection.send(planner(state, step))


class RemoteRobot:
    """The world talks to a robot in another process; robots never talk to each other."""

    def __init__(self, player):
        context = multiprocessing.get_context("spawn")
        self.connection, child = context.Pipe()
        self.process = context.Process(target=_robot_process, args=(player, child), daemon=True)
        self.process.start()

    def __call__(self, state, step):
        self.connection.send((state, step))
        return self.connection.recv()

    def close(self):
        self.connection.send(None)
        self.process.join(timeout=30)


def test_robots_planning_in_separate_processes_agree_with_the_in_process_run():
    robots = [RemoteRobot(0), RemoteRobot(1)]
    try:
        remote = run_episode(CollaborativeTransport(), robots, horizon=40, steps_per_role=5)
    finally:
        for robot in robots:
            robot.close()
    local = run_episode(
        CollaborativeTransport(), planners("closed-loop", 5, solver="replicator-dynamics"), horizon=40, steps_per_role=5
    )
    assert [s["roles"] for s in remote.switches] == [s["roles"] for s in local.switches]
    np.testing.assert_array_equal(remote.states, local.states)
    # and each switch has exactly the roles both copies selected, one leader/follower pattern per switch
    assert all(len(s["roles"]) == 2 for s in remote.switches)


def test_a_mixed_equilibrium_leaves_robots_drawing_independently():
    # Matching pennies' only equilibrium is mixed: each robot draws its own strategy, so
    # over many switches they land on all four role pairs, including "miscoordination".
    game = matching_pennies()

    class FixedGameDomain:
        name = "pennies"
        players = ("a", "b")
        roles = (("H", "T"), ("H", "T"))
        parameters = None  # not used: the game is given directly

    draws = set()
    for step in range(40):
        pair = []
        for player in range(2):
            planner = RecedingHorizonPlanner(
                FixedGameDomain(), player, solver=HOST.solver("vertex-enumeration"), k=1, steps_per_role=1, seed=0
            )
            result = run_solver(planner.solver, game)
            selected = select_equilibrium(result)
            assert not selected.is_pure
            rng = np.random.default_rng([0, step, player])
            pair.append(int(rng.choice(2, p=selected.strategies[player])))
        draws.add(tuple(pair))
    assert draws == {(0, 0), (0, 1), (1, 0), (1, 1)}


def test_with_an_exact_solver_copies_given_different_seeds_still_agree():
    # The seed only feeds random choices; vertex-enumeration makes none and the selection
    # rule is deterministic, so robot 2 with another seed takes the same roles.
    same = run_episode(
        CollaborativeTransport(), planners("closed-loop", 5, solver="vertex-enumeration"), horizon=30, steps_per_role=5
    )
    mixed_seeds = [
        RecedingHorizonPlanner(
            CollaborativeTransport(),
            i,
            solver=HOST.solver("vertex-enumeration"),
            k=3,
            steps_per_role=5,
            mode="closed-loop",
            seed=seed,
        )
        for i, seed in enumerate([0, 7])
    ]
    other = run_episode(CollaborativeTransport(), mixed_seeds, horizon=30, steps_per_role=5)
    assert other.switches == same.switches


def _record(step: int, strategies, taken: int):
    from types import SimpleNamespace

    from egta_core.solving import Equilibrium

    selected = Equilibrium.__new__(Equilibrium)
    object.__setattr__(selected, "strategies", [np.asarray(s, float) for s in strategies])
    return SimpleNamespace(step=step, selected=selected, strategy=taken)


def test_a_switch_is_coordinated_when_the_roles_taken_form_the_profile_both_selected():
    from types import SimpleNamespace

    from egta_core.planning.planner import miscoordinated_switches

    pure = [[1, 0], [0, 1]]
    mixed = [[0.9, 0.1], [0.2, 0.8]]
    other = [[0, 1], [0, 1]]
    histories = [
        [_record(0, pure, 0), _record(5, mixed, 0), _record(10, mixed, 1), _record(15, pure, 0)],
        [_record(0, pure, 1), _record(5, mixed, 1), _record(10, mixed, 1), _record(15, other, 1)],
    ]
    planners = [SimpleNamespace(player=i, history=h) for i, h in enumerate(histories)]
    # 0: same pure profile, taken; 5: same mixed selection, draws inside its most likely profile;
    # 10: robot 1 drew outside it; 15: different selections
    assert miscoordinated_switches(planners) == (4, 2)
    planners[1].history = planners[1].history[:2]  # robot 2 did not plan at 10 and 15
    assert miscoordinated_switches(planners) == (4, 2)
