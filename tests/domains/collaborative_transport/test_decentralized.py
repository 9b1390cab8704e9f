"""Decentralized by construction: robots in separate processes, each with its own seed, form one profile.

The world runs here; each robot's planner runs in its own process, sees only the state and
the step, and answers with its role and the profile it selected. At every switch the test
asserts the property itself: every robot selected the same pure profile, and the roles the
robots took are that profile's roles for the current segment.
"""

from __future__ import annotations

import multiprocessing

import numpy as np
import pytest

from egta_core.planning.episode import run_episode
from egtakit_domains.collaborative_transport import CollaborativeTransport

SETTINGS = {"open-loop": (3, 33), "closed-loop": (3, 5)}


def _robot(
    player: int, seed: int, mode: str, solver: str, parameters: dict, search: str, utility: str, connection
) -> None:
    """One robot: its own domain model, planner and seed; talks to the world over a pipe only."""
    from egta_core.planning.planner import RecedingHorizonPlanner
    from egta_core.plugins.host import load_plugins

    k, steps = SETTINGS[mode]
    planner = RecedingHorizonPlanner(
        CollaborativeTransport(**parameters),
        player,
        solver=load_plugins().solver(solver),
        k=k,
        steps_per_role=steps,
        mode=mode,
        seed=seed,
        search=search,
        utility=utility,
    )
    while True:
        message = connection.recv()
        if message is None:
            break
        state, step = message
        role = planner(np.asarray(state), step)
        record = planner.history[-1] if planner.history and planner.history[-1].step == step else None
        selected = None if record is None else (record.selected.is_pure, record.selected.pure_profile())
        connection.send((role, selected))
    connection.close()


class RemoteRobot:
    """The world's handle on one robot process: ``robot(state, step) -> role`` (what run_episode calls)."""

    def __init__(self, connection, process) -> None:
        self.connection = connection
        self.process = process
        self.log: dict[int, tuple[int, tuple[bool, tuple[int, ...]] | None]] = {}

    def __call__(self, state: np.ndarray, step: int) -> int:
        self.connection.send((state.tolist(), step))
        while not self.connection.poll(1.0):  # a robot that died (e.g. a failed import) fails the test, not hangs it
            if not self.process.is_alive():
                raise RuntimeError(f"robot process exited with code {self.process.exitcode} at step {step}")
        role, selected = self.connection.recv()
        self.log[step] = (role, selected)
        return role


def _run(
    mode: str,
    solver: str,
    seeds: tuple[int, ...],
    parameters: dict | None = None,
    search: str = "full",
    utility: str = "own",
):
    parameters = parameters or {}
    context = multiprocessing.get_context("spawn")  # nothing shared with the world, not even memory
    pipes = [context.Pipe() for _ in seeds]
    processes = [
        context.Process(target=_robot, args=(i, seed, mode, solver, parameters, search, utility, child), daemon=True)
        for i, (seed, (_, child)) in enumerate(zip(seeds, pipes, strict=True))
    ]
    for process in processes:
        process.start()
    for _, child in pipes:
        child.close()  # the robot holds its end; the world keeps only its own
    robots = [RemoteRobot(parent, process) for (parent, _), process in zip(pipes, processes, strict=True)]
    try:
        episode = run_episode(
            CollaborativeTransport(**parameters), robots, horizon=100, steps_per_role=SETTINGS[mode][1]
        )
    finally:
        for parent, _ in pipes:
            try:
                parent.send(None)
            except OSError:  # that robot is gone already; the error that ended the run is the one to see
                pass
        for process in processes:
            process.join(timeout=30)
    return episode, robots


def _suite_parameters(index: int) -> dict:
    from egtakit_domains.collaborative_transport.scenarios import suite

    return suite(index + 1)[index].parameters(CollaborativeTransport().parameters)


CASES = [
    ("open-loop", (0, 1000), None),
    ("closed-loop", (0, 1000), None),
    ("open-loop", (7, 31337), None),
    ("closed-loop", (7, 31337), None),
    # suite scenarios in which some closed-loop game has no pure equilibrium (the fallback decides)
    ("closed-loop", (30, 1030), 30),
    ("closed-loop", (5, 99), 40),
]


@pytest.mark.parametrize(("mode", "seeds", "scenario"), CASES)
def test_robots_in_separate_processes_with_their_own_seeds_form_the_selected_profile(mode, seeds, scenario):
    parameters = None if scenario is None else _suite_parameters(scenario)
    episode, robots = _run(mode, "pure-or-least-regret", seeds, parameters)
    k, steps = SETTINGS[mode]
    size = 2  # roles per robot
    planned = [step for step in robots[0].log if robots[0].log[step][1] is not None]
    assert planned, "no robot planned"
    for switch in episode.switches:
        step = switch["step"]
        roles = [robot.log[step][0] for robot in robots]
        plan_step = step if mode == "closed-loop" else 0
        selections = [robot.log[plan_step][1] for robot in robots]
        assert all(s is not None and s[0] for s in selections), f"step {step}: a robot selected a mixed profile"
        profiles = {s[1] for s in selections}
        assert len(profiles) == 1, f"step {step}: the robots selected different profiles {profiles}"
        (profile,) = profiles
        segment = 0 if mode == "closed-loop" else min(step // steps, k - 1)
        expected = [(strategy // size ** (k - 1 - segment)) % size for strategy in profile]
        assert roles == expected, f"step {step}: roles {roles} are not the selected profile's {expected}"


def _assert_one_profile_at_every_switch(mode, episode, robots, role_count: int = 2):
    k = SETTINGS[mode][0]
    for switch in episode.switches:
        step = switch["step"]
        roles = [robot.log[step][0] for robot in robots]
        selections = [robot.log[step][1] for robot in robots]
        assert all(s is not None and s[0] for s in selections), f"step {step}: a robot selected no pure profile"
        profiles = {s[1] for s in selections}
        assert len(profiles) == 1, f"step {step}: the robots selected different profiles {profiles}"
        (profile,) = profiles
        expected = [strategy // role_count ** (k - 1) for strategy in profile]  # the first segment's role
        assert roles == expected, f"step {step}: roles {roles} are not the selected profile's {expected}"


@pytest.mark.parametrize(("scenario", "seeds"), [(None, (0, 1000, 2000, 3000)), (3, (11, 5, 77, 123456))])
def test_a_team_of_four_exploring_in_separate_processes_forms_the_selected_profile(scenario, seeds):
    parameters = {"robots": 4.0} if scenario is None else {**_suite_parameters(scenario), "robots": 4.0}
    episode, robots = _run("closed-loop", "pure-or-least-regret", seeds, parameters, search="best-response")
    assert len(episode.switches) >= 10 and all(len(s["roles"]) == 4 for s in episode.switches)
    _assert_one_profile_at_every_switch("closed-loop", episode, robots)
    taken = {tuple(s["roles"]) for s in episode.switches}
    assert len(taken) > 1 or len(set(next(iter(taken)))) > 1, "the team never differentiated its roles"


@pytest.mark.parametrize(
    ("utility", "parameters", "search"),
    [
        (
            "team",
            {"roles": "leader,follower,yield,detour", "cost_to_go_rollout": 100.0, "cost_to_go": 0.0},
            "best-response",
        ),
        ("marginal", {}, "full"),
    ],
    ids=["team-four-roles-rollout", "marginal"],
)
def test_aligned_utilities_and_new_roles_in_separate_processes_form_the_selected_profile(utility, parameters, search):
    """The suite's aligned designs: least-J selection and seed-free exploration keep independent robots together."""
    scenario = {**_suite_parameters(3), **parameters}
    episode, robots = _run("closed-loop", "pure-or-least-regret", (17, 4711), scenario, search=search, utility=utility)
    assert len(episode.switches) >= 5
    library = CollaborativeTransport(**scenario).roles[0]
    _assert_one_profile_at_every_switch("closed-loop", episode, robots, role_count=len(library))
    if len(library) == 4:  # the new roles are taken, not only offered
        assert any(r not in ("leader", "follower") for s in episode.switches for r in s["roles"]), "no new role taken"


def test_with_noisy_humans_robots_in_separate_processes_still_form_the_selected_profile():
    """Each robot samples the noise itself, seeded from what it observes (the planner's default)."""
    episode, robots = _run("closed-loop", "pure-or-least-regret", (3, 4242), {"human_noise": 0.5})
    _assert_one_profile_at_every_switch("closed-loop", episode, robots)


def test_the_same_check_catches_the_papers_replicator_dynamics_with_independent_seeds():
    """The property has teeth: with replicator dynamics from each robot's own seed, the robots
    select different equilibria (seeds 0 and 1000, open-loop)."""
    _, robots = _run("open-loop", "replicator-dynamics", (0, 1000))
    selections = {robot.log[0][1] for robot in robots}
    assert len(selections) > 1 or not all(s[0] for s in selections)
