import io

import numpy as np
import pytest

from egta_core.api import default_host
from egtakit_domains.collaborative_transport import CollaborativeTransport
from egtakit_domains.collaborative_transport.claims import CLAIMS
from egtakit_domains.collaborative_transport.reproduce import sensitivity_scenarios, suite_markdown
from egtakit_domains.collaborative_transport.scenarios import suite
from egtakit_domains.collaborative_transport.suite import (
    RUN_COLUMNS,
    claim_fractions,
    method_summary,
    paper_solver,
    run_suite,
)


def solver():
    return default_host().solver("pure-or-least-regret")


@pytest.fixture(scope="module")
def results():
    base = CollaborativeTransport().parameters
    return run_suite(suite(3), CollaborativeTransport, base, solver, paper_solver, workers=2, log=io.StringIO())


def test_one_row_per_scenario_method_and_seed(results):
    runs = [row for result in results for row in result.runs]
    assert all(tuple(row) == RUN_COLUMNS for row in runs)
    keys = {(r["scenario"], r["method"], r["seed"]) for r in runs}
    # 5 random seeds at 2 cadences, 4 static pairs and 4 with the roles that give way, 10 planned: 2 modes,
    # 3 aligned, the four-role planner, 4 variants
    assert len(keys) == len(runs) == 3 * (2 * 5 + 4 + 4 + 10)
    seeds = {r["seed"] for r in runs if r["scenario"] == "suite-002" and r["method"] == "random"}
    assert seeds == set(range(10, 15))  # random seeds differ from scenario to scenario
    assert [r.scenario.name for r in results] == ["suite-000", "suite-001", "suite-002"]  # order kept


def test_a_run_that_never_arrives_never_scores_below_one_that_does(results):
    runs = [row for result in results for row in result.runs]
    arrived = [r for r in runs if r["success"]]
    failed = [r for r in runs if not r["success"]]
    assert failed  # static F/F never arrives
    for key in ("player_1_cost", "player_2_cost", "team_cost"):
        assert min(r[key] for r in failed) > max(r[key] for r in arrived)


def test_the_summary_gives_each_method_its_mean_and_interval_over_scenarios(results):
    rows = {r["method"]: r for r in method_summary(results)}
    assert len(rows) == 20 and all(r["scenarios"] == 3 for r in rows.values())
    closed = rows["closed-loop"]
    per_scenario = [next(r["player_1_cost"] for r in result.runs if r["method"] == "closed-loop") for result in results]
    assert closed["player_1_cost"] == pytest.approx(np.mean(per_scenario))
    assert closed["player_1_cost_low"] < closed["player_1_cost"] < closed["player_1_cost_high"]
    assert rows["static F/F"]["success_rate"] == 0 and rows["static F/F"]["success_rate_high"] > 0
    assert closed["miscoordinated"] == 0 and closed["switches"] > 0
    assert "| closed-loop |" in suite_markdown(list(rows.values()), 3)


def test_claims_are_counted_over_the_scenarios_where_they_apply(results):
    fractions = claim_fractions(results)
    assert [f["claim"] for f in fractions] == list(CLAIMS)
    for index, f in enumerate(fractions):
        assert f["applies"] == sum(r.claims[index]["applies"] for r in results)
        assert f["holds"] == sum(r.claims[index]["holds"] for r in results)
        assert 0 <= f["holds"] <= f["applies"] <= 3


def test_sensitivity_changes_one_parameter_by_20_percent_each():
    changes = sensitivity_scenarios(["goal_gain", "control_cost"])
    assert [c.label for c in changes] == ["goal_gain -20%", "goal_gain +20%", "control_cost -20%", "control_cost +20%"]
    base = CollaborativeTransport().parameters
    lowered = changes[2].parameters(base)
    assert lowered["robot1_control_cost"] == lowered["robot2_control_cost"] == pytest.approx(0.8 * 1.41)
    assert all(c.seeds_from == 0 for c in changes)  # the paper's scenario's seeds


def test_the_papers_scenario_tasks_give_the_same_answers_in_workers_as_in_this_process(tmp_path):
    from egta_core.building.executors import forked_map
    from egtakit_domains.collaborative_transport import reproduce
    from egtakit_domains.collaborative_transport.experiment import coordination_count, run_static

    domain, episode = run_static(CollaborativeTransport, (0, 1))
    tasks = [("pair", "this run's", "closed-loop", s) for s in range(3)]
    tasks.insert(1, ("files", "static", tmp_path / "static", "static L/F", False, True))
    reproduce._PAPER_JOB.update(
        episodes={"static": (domain, episode)}, domain_factory=CollaborativeTransport, solvers={"this run's": solver}
    )
    try:
        forked = list(forked_map(reproduce._paper_task, tasks, 2))
        here = list(forked_map(reproduce._paper_task, tasks, 1))
    finally:
        reproduce._PAPER_JOB.clear()
    assert forked == here  # in the tasks' order, whoever ran them
    assert forked[0] == coordination_count(CollaborativeTransport, "closed-loop", solver, seed=0)
    assert forked[1]["scored_team_cost"] == pytest.approx(100.2, abs=0.05)  # static L/F's Table 1 row
    assert (tmp_path / "static" / "trajectory.png").exists()


def test_every_method_is_paired_with_static_leader_leader_on_both_objectives(results):
    from egtakit_domains.collaborative_transport.suite import paired_summary

    paired = paired_summary(results)
    methods = {r["method"] for r in paired}
    assert "static L/L" not in methods and {"closed-loop", "closed-loop, team utility"} <= methods
    row = next(r for r in paired if r["method"] == "closed-loop, team utility" and r["measure"] == "team_objective")
    runs = [
        {
            r["method"]: r["team_objective"]
            for r in result.runs
            if r["method"] in ("closed-loop, team utility", "static L/L")
        }
        for result in results
    ]
    differences = [run["closed-loop, team utility"] - run["static L/L"] for run in runs]
    assert row["difference"] == pytest.approx(np.mean(differences)) and row["scenarios"] == 3
    assert row["wins"] + row["ties"] + row["losses"] == 3 and row["interval"] == "paired t"
    for r in results[0].runs:  # J is the robots' own costs summed (effort included), beside the paper's team cost
        assert r["team_objective"] == pytest.approx(r["player_1_cost"] + r["player_2_cost"])
    text = suite_markdown(method_summary(results), 3, paired)
    assert "## Paired against static L/L" in text and "| closed-loop, team utility | " in text


def test_the_planners_utility_is_a_choice_of_the_run(results):
    # egta reproduce --utility team: the open- and closed-loop planners plan with J, like the suite's
    # aligned method; the paper's design (own) is the default
    from egtakit_domains.collaborative_transport.suite import run_scenario

    scenario = suite(1)[0]
    aligned = run_scenario(
        scenario, CollaborativeTransport, CollaborativeTransport().parameters, solver, None, random_seeds=1,
        variants=False, utility="team",
    )  # fmt: skip
    closed = next(r for r in aligned.runs if r["method"] == "closed-loop")
    reference = next(r for r in results[0].runs if r["method"] == "closed-loop, team utility")
    assert closed["team_objective"] == pytest.approx(reference["team_objective"], rel=1e-12)
    own = next(r for r in results[0].runs if r["method"] == "closed-loop")
    assert own["scenario"] == closed["scenario"] == scenario.name


def test_egta_reproduce_utility_is_refused_where_it_cannot_apply(tmp_path):
    from tests.conftest import run_egta

    done = run_egta("reproduce", "--robots", "2", "--utility", "team", "--out", str(tmp_path / "t"), check=False)
    assert done.returncode == 2 and "--utility does not apply to --robots" in done.stderr
    assert not (tmp_path / "t" / "teams.csv").exists()


@pytest.fixture(scope="module")
def world_runs():
    from egtakit_domains.collaborative_transport.suite import WORLDS, run_worlds

    base = CollaborativeTransport().parameters
    worlds = {"noisy": (WORLDS["noisy"], 2), "mismatch": (WORLDS["mismatch"], 3)}
    return [row for s in suite(2) for row in run_worlds(s, CollaborativeTransport, base, solver, worlds)]


def test_worlds_that_are_not_the_model_run_every_method_on_the_same_draws(world_runs):
    from egtakit_domains.collaborative_transport.suite import WORLD_METHODS

    # noisy: 2 draws; the mismatch world is deterministic, so its 3 draws would be one run three times
    assert len(world_runs) == 2 * (2 + 1) * len(WORLD_METHODS)
    assert all(tuple(row)[2:] == RUN_COLUMNS for row in world_runs)
    noisy = {(r["scenario"], r["draw"], r["method"]): r for r in world_runs if r["world"] == "noisy"}
    assert {d for _, d, _ in noisy} == {0, 1}
    leaders = [noisy[("suite-000", d, "static L/L")]["team_objective"] for d in (0, 1)]
    assert leaders[0] != leaders[1]  # each draw is its own realization of the humans' noise


def test_the_world_differs_from_the_model_and_the_robots_keep_the_model(world_runs):
    from egtakit_domains.collaborative_transport.experiment import run_static

    base = CollaborativeTransport().parameters
    parameters = suite(1)[0].parameters(base)
    domain, episode = run_static(lambda: CollaborativeTransport(**parameters), (0, 0))
    from egtakit_domains.collaborative_transport.report import summarize

    modelled = summarize(domain, episode)["scored_team_cost"]
    mismatch = next(
        r
        for r in world_runs
        if r["world"] == "mismatch" and r["scenario"] == "suite-000" and r["method"] == "static L/L"
    )
    assert mismatch["team_cost"] != pytest.approx(modelled)  # the humans walk another way


def test_worlds_are_paired_scenario_by_scenario_and_reported(world_runs):
    from egtakit_domains.collaborative_transport.suite import paired_rows

    noisy = paired_rows([r for r in world_runs if r["world"] == "noisy"])
    row = next(r for r in noisy if r["method"] == "closed-loop" and r["measure"] == "team_objective")
    assert row["reference"] == "static L/L" and row["scenarios"] == 2
    assert row["interval"] == "cluster bootstrap"  # two draws a scenario: whole scenarios are resampled
    mismatch = paired_rows([r for r in world_runs if r["world"] == "mismatch"])
    assert next(r for r in mismatch if r["method"] == "closed-loop")["interval"] == "paired t"
    text = suite_markdown([], 2, [], {"noisy": noisy, "mismatch": mismatch}, world_draws=2)
    assert "## Noisy humans the robots do not model" in text and "2 world draws a scenario" in text
    assert "## Humans that do not yield" in text and "| closed-loop, team utility, rollout |" in text


def test_world_draws_is_checked(tmp_path):
    from tests.conftest import run_egta

    done = run_egta("reproduce", "--world-draws", "-1", "--out", str(tmp_path / "a"), check=False)
    assert done.returncode == 2 and "--world-draws" in done.stderr
    assert not (tmp_path / "a").exists()


def test_the_team_utility_selects_the_least_j_of_the_table_at_every_replan(results):
    from egtakit_domains.collaborative_transport.suite import price_summary

    runs = [row for result in results for row in result.runs]
    team = [r for r in runs if r["method"] == "closed-loop, team utility"]
    assert all(r["replans_priced"] > 0 and r["replans_above_optimum"] == 0 for r in team)
    assert all(r["price_of_anarchy_max"] == pytest.approx(1.0) for r in team)  # the team optimum is selected
    own = [r for r in runs if r["method"] == "closed-loop"]
    assert all(r["price_of_anarchy_mean"] >= 1 - 1e-12 for r in own)
    explored = [r for r in runs if r["method"].endswith("four roles")]
    assert explored and all(r["replans_priced"] == 0 for r in explored)  # exploration builds no table
    prices = {p["method"]: p for p in price_summary(results)}
    assert prices["closed-loop, team utility"]["above"] == 0 and "static L/L" not in prices
    assert "## Price of anarchy" in suite_markdown([], 3, prices=list(prices.values()))
