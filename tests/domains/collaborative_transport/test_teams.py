"""Teams of N robots: the simulator generalised (N = 2 unchanged), the baselines, the team experiment."""

import numpy as np
import pytest

from egta_core.errors import EgtaError
from egtakit_domains.collaborative_transport import CollaborativeTransport
from egtakit_domains.collaborative_transport.parameters import TransportParameters
from egtakit_domains.collaborative_transport.scenarios import suite
from egtakit_domains.collaborative_transport.simulator import TransportSimulator, attachment_offsets
from egtakit_domains.collaborative_transport.team_report import summarize_teams, write_team_experiment
from egtakit_domains.collaborative_transport.teams import CentralAssignment, constant_strategy, run_team_scenario
from tests.conftest import run_egta


def random_states(sim, count, seed):
    rng = np.random.default_rng(seed)
    states = np.repeat(sim.initial_state()[None], count, axis=0)
    states[:, 0:2] += rng.normal(size=(count, 2))
    states[:, 4] = rng.normal(size=count) * 0.4
    states[:, 5] = rng.normal(size=count) * 0.2
    return states


@pytest.mark.parametrize("robots", [3, 4, 7, 10])
def test_the_team_kernel_agrees_with_the_numpy_reference(robots):
    p = TransportParameters().with_overrides({"robots": robots, "humans": 3, "robot2_max_force": 4.5})
    compiled, reference = TransportSimulator(p), TransportSimulator(p, compiled=False)
    states = random_states(compiled, 12, robots)
    roles = np.random.default_rng(robots).integers(0, 2, size=(12, robots))
    a, cost_a = compiled.advance(states, roles, 40)
    b, cost_b = reference.advance(states, roles, 40)
    np.testing.assert_allclose(a, b, atol=1e-11)
    np.testing.assert_allclose(cost_a, cost_b, atol=1e-10)
    assert cost_a.shape == (12, robots)


def test_robots_are_spaced_evenly_from_end_to_end_and_copy_robot_1_or_2_by_parity():
    assert attachment_offsets(2, 0.5).tolist() == [-0.5, 0.5]
    np.testing.assert_allclose(attachment_offsets(5, 0.5), [-0.5, -0.25, 0.0, 0.25, 0.5])
    p = TransportParameters().with_overrides({"robots": 5, "robot1_time_cost": 1.0, "robot2_time_cost": 2.0})
    assert p.team("time_cost") == (1.0, 2.0, 1.0, 2.0, 1.0)
    sim = TransportSimulator(p)
    assert sim.num_players == 5 and sim.torque_shares.sum() == pytest.approx(0.0, abs=1e-12)
    # the levelling torque is 2 tau x N/2: the load (mass, drag, torque) is sized for the team
    assert float(sim.offsets @ sim.torque_shares) / sim.half == pytest.approx(2.0 * 5 / 2)
    assert sim.mass == pytest.approx(p.rod_mass * 5 / 2) and sim.repelling.tolist() == [0, 4]
    fixed = TransportSimulator(p.with_overrides({"load_scaling": 0}))
    assert float(fixed.offsets @ fixed.torque_shares) / fixed.half == pytest.approx(2.0)
    assert fixed.mass == p.rod_mass and fixed.repelling.tolist() == [0, 1, 2, 3, 4]


def test_a_load_sized_for_the_team_keeps_always_leading_the_same_from_2_to_10_robots():
    # a 1 m, 2 kg rod whatever N, pushes that add up and humans repelled N-fold made L/L's team cost
    # fall from 77.2 to 50.1 between N = 2 and 10: a modelling artefact
    from egta_core.planning.episode import run_episode
    from egtakit_domains.collaborative_transport.report import summarize

    def leaders(n, scaling=1):
        domain = CollaborativeTransport(robots=n, load_scaling=scaling)
        summary = summarize(domain, run_episode(domain, [lambda s, t: 0] * n, horizon=100, steps_per_role=5))
        return summary["time_to_goal"], sum(summary["scored_player_costs"]) / n, summary["team_cost"]

    two = leaders(2)
    assert two == leaders(2, scaling=0)  # two robots: nothing changes
    for n in (4, 10):
        for value, reference in zip(leaders(n), two, strict=True):
            assert abs(value / reference - 1) <= 0.15, (n, value, reference)
    assert leaders(10, scaling=0)[0] < 0.9 * two[0]  # the old model: ten robots arrive much sooner


def test_a_team_domain_has_one_player_and_role_set_per_robot():
    domain = CollaborativeTransport(robots=6)
    assert domain.players == tuple(f"robot {i}" for i in range(1, 7)) and len(domain.roles) == 6
    assert CollaborativeTransport().players == ("robot 1", "robot 2")


@pytest.mark.parametrize("value", [1, 11, 2.5])
def test_team_sizes_outside_2_to_10_are_refused(value):
    with pytest.raises(EgtaError, match="'robots' must be a whole number from 2 to 10"):
        CollaborativeTransport(robots=value)


def test_the_oracle_respects_role_capacities():
    central = CentralAssignment(lambda: CollaborativeTransport(robots=5))
    roles = central.assign(central.domain.initial_state(), 0)
    assert central.capacities() == (3, 3)
    assert (roles == 0).sum() <= 3 and (roles == 1).sum() <= 3
    assert central.profiles == [6]  # the current profile and one deviation per robot
    assert constant_strategy(1, 2, 3) == 7 and constant_strategy(0, 2, 3) == 0


def test_a_team_scenario_runs_every_method_and_compares_with_the_full_game(tmp_path):
    rows = run_team_scenario(suite(1)[0], 3, CollaborativeTransport().parameters, CollaborativeTransport)
    methods = [r["method"] for r in rows]
    assert methods == [
        "egta best-response",
        "egta full game",
        "egta best-response, team utility",
        "egta best-response, marginal utility",
        "egta explore, team utility, rollout, four roles",
        "central optimum (J)",
        "assignment (oracle)",
        "assignment (oracle), free",
        "random",
        "static leaders",
        "static alternating",
    ]
    full = rows[1]
    assert full["compared_switches"] > 0 and 0 <= full["agree_profile"] <= full["agree_first_roles"] <= 1
    assert rows[0]["miscoordinated"] == 0 and rows[0]["profiles_per_replan"] < full["profiles_per_replan"] == 512
    written = write_team_experiment(rows, tmp_path)
    assert {"teams.csv", "teams.md", "team_cost.png", "replan_time.png"} <= set(written)
    import pandas as pd

    frame = pd.read_csv(tmp_path / "teams.csv")
    assert len(frame) == 11 and set(frame["robots"]) == {3}
    assert summarize_teams(rows)[0]["scenarios"] == 1


def test_teams_also_run_in_worlds_that_are_not_the_model(tmp_path):
    from egtakit_domains.collaborative_transport.suite import WORLDS
    from egtakit_domains.collaborative_transport.teams import TEAM_WORLD_METHODS, run_team_worlds

    scenario, base = suite(1)[0], CollaborativeTransport().parameters
    worlds = {"noisy": (WORLDS["noisy"], 2), "mismatch": (WORLDS["mismatch"], 2)}
    rows = run_team_worlds(scenario, 2, base, CollaborativeTransport, worlds)
    assert len(rows) == (2 + 1) * len(TEAM_WORLD_METHODS)  # the mismatch world is deterministic: one run
    assert {(r["world"], r["draw"]) for r in rows} == {("noisy", 0), ("noisy", 1), ("mismatch", 0)}
    main = run_team_scenario(scenario, 2, base, CollaborativeTransport)
    written = write_team_experiment(main + rows, tmp_path)
    assert "teams_worlds.csv" in written
    import pandas as pd

    assert len(pd.read_csv(tmp_path / "teams.csv")) == len(main)  # the worlds' runs are kept apart
    assert len(pd.read_csv(tmp_path / "teams_worlds.csv")) == len(rows)
    text = (tmp_path / "teams.md").read_text()
    assert "## Noisy humans the robots do not model" in text and "2 world draws a scenario" in text
    assert "| 2 | egta best-response, team utility |" in text.split("Humans that do not yield")[1]


def test_the_domain_declares_the_team_experiment_and_others_are_refused(tmp_path):
    from egta_core.contracts import Experiment, TeamExperiment, implements

    assert implements(CollaborativeTransport(), TeamExperiment) and implements(CollaborativeTransport(), Experiment)
    assert not implements(object(), TeamExperiment)
    done = run_egta("reproduce", "first-price-auction", "--robots", "2", "--out", str(tmp_path / "a"), check=False)
    assert done.returncode == 2 and "runs no team experiment: --robots does not apply" in done.stderr


def test_reproduce_robots_on_the_command_line(tmp_path):
    done = run_egta(
        "reproduce", "--robots", "2,3", "--scenarios", "1", "--workers", "1", "--world-draws", "1",
        "--out", str(tmp_path / "t"),
    )  # fmt: skip
    assert "| 3 | egta full game |" in done.stdout and "assignment (oracle)" in done.stdout
    assert "## Humans that do not yield" in done.stdout and (tmp_path / "t" / "teams_worlds.csv").exists()
    assert (tmp_path / "t" / "team_cost.png").exists()
    bad = run_egta("reproduce", "--robots", "2,12", "--out", str(tmp_path / "u"), check=False)
    assert bad.returncode == 2 and "team sizes must be from 2 to 10" in bad.stderr


def test_plan_a_team_on_the_command_line(tmp_path):
    done = run_egta(
        "plan", "collaborative-transport", "--param", "robots=4", "--no-gif", "--no-cache", "--out", str(tmp_path)
    )
    assert "closed-loop: player costs [" in done.stdout and done.stdout.count(",") >= 4
    header = (tmp_path / "trajectory.csv").read_text().splitlines()[0]
    assert "robot4_x" in header and "role:robot 4" in header


def test_the_central_search_ends_where_no_robot_alone_lowers_j():
    from egta_core.planning.exploration import ProfileOracle
    from egta_core.planning.utilities import team_objective
    from egtakit_domains.collaborative_transport.teams import CentralSearch, constant_strategy

    domain = CollaborativeTransport(robots=6)
    search = CentralSearch(lambda: CollaborativeTransport(robots=6))
    lead, follow = constant_strategy(0, 2, 3), constant_strategy(1, 2, 3)
    assert search.starts()[:3] == [(lead,) * 6, (follow,) * 6, (lead, follow) * 3]
    state = domain.initial_state()
    plan = search.assign(state, 0)
    assert search.assign(state, 0) is plan and len(search.seconds) == 1  # once per switch
    oracle = ProfileOracle(domain, state, k=3, steps_per_role=5)
    j = float(team_objective(domain, oracle.costs([plan]))[0])
    for robot in range(6):
        for strategy in range(8):
            moved = plan[:robot] + (strategy,) + plan[robot + 1 :]
            assert float(team_objective(domain, oracle.costs([moved]))[0]) >= j - 1e-9 * abs(j)
    shifted = tuple((s % 4) * 2 + s % 2 for s in plan)  # the rest of the plan, its last segment held
    assert shifted in search.starts()  # the previous plan is a start too


def test_teams_csv_carries_each_robots_own_cost_beside_their_sum(tmp_path):
    import pandas as pd

    rows = run_team_scenario(suite(1)[0], 3, CollaborativeTransport().parameters, CollaborativeTransport)
    write_team_experiment(rows, tmp_path)
    frame = pd.read_csv(tmp_path / "teams.csv")
    for _, row in frame.iterrows():
        costs = [float(c) for c in row["robot_costs"].split(";")]
        assert len(costs) == 3 and abs(sum(costs) - row["team_objective"]) <= 1e-4 * row["team_objective"]
