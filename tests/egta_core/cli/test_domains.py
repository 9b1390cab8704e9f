"""egta game, egta plan and egta reproduce, run for real."""

import csv
import json

import pytest

from egta_core.formats import load_game
from tests.conftest import run_egta

run = run_egta


def test_domains_lists_collaborative_transport():
    assert "collaborative-transport" in run("domains").stdout


def test_game_writes_the_role_sequence_metagame(tmp_path):
    out = tmp_path / "game.csv"
    run(
        "game",
        "collaborative-transport",
        "--k",
        "2",
        "--steps-per-role",
        "10",
        "--param",
        "control_cost=2",
        "-o",
        str(out),
    )
    game = load_game(out)
    assert game.shape == (4, 4)
    assert game.strategies[0] == ("leader>leader", "leader>follower", "follower>leader", "follower>follower")


def test_game_with_a_misspelled_parameter_suggests_the_name(tmp_path):
    completed = run(
        "game", "collaborative-transport", "--param", "contrl_cost=2", "-o", str(tmp_path / "g.nfg"), check=False
    )
    assert completed.returncode == 2
    assert "did you mean 'control_cost'" in completed.stderr and "Traceback" not in completed.stderr


def test_unknown_domain_suggests_the_nearest():
    completed = run("game", "collaborative-transprt", "-o", "x.nfg", check=False)
    assert completed.returncode == 2 and "did you mean 'collaborative-transport'" in completed.stderr


@pytest.mark.expensive
def test_plan_writes_trajectory_summary_and_figures(tmp_path):
    out = tmp_path / "run"
    run("plan", "collaborative-transport", "--mode", "closed-loop", "--solver", "pure-equilibria", "--out", str(out))
    summary = json.loads((out / "summary.json").read_text())
    for key in ("player_costs", "team_cost", "success", "collisions", "min_human_distance", "plan_seconds", "roles"):
        assert key in summary
    assert len(summary["player_costs"]) == 2
    assert summary["roles"][0]["step"] == 0 and len(summary["roles"][0]["roles"]) == 2
    assert len(summary["plan_seconds"]) == len(summary["roles"])
    lines = (out / "trajectory.csv").read_text().splitlines()
    assert lines[0].startswith("step,time,rod_x,rod_y")
    assert len(lines) == summary["steps"] + 2  # header, one row per step, the final state
    assert (out / "trajectory.png").read_bytes()[:4] == b"\x89PNG"
    assert (out / "trajectory.gif").read_bytes()[:3] == b"GIF"


@pytest.mark.expensive
def test_reproduce_writes_the_cost_table(small_case_study):
    out, completed = small_case_study
    table = (out / "costs.csv").read_text().splitlines()
    assert table[0].startswith("method,player_1_cost,player_2_cost,team_cost")
    assert [row[0] for row in csv.reader(table[1:])] == [
        "random",
        "random every 33",
        "static L/L",
        "static L/F",
        "static F/L",
        "static F/F",
        "static Y/Y",
        "static D/D",
        "static L/Y",
        "static L/D",
        "open-loop",
        "closed-loop",
        "closed-loop, team utility",
        "closed-loop, marginal utility",
        "closed-loop, team utility, rollout",
        "closed-loop, team utility, rollout, four roles",
        "open-loop, no cost-to-go",
        "closed-loop, no cost-to-go",
        "open-loop, replicator-dynamics",
        "closed-loop, replicator-dynamics",
    ]
    assert "1093.80" in (out / "costs.md").read_text()  # the paper's number beside ours
    assert (out / "open-loop" / "trajectory.png").exists() and (out / "random-seed0" / "trajectory.png").exists()
    assert (out / "random-seed1" / "summary.json").exists()
    assert "player 1 cost" in completed.stdout
    import pandas as pd

    worlds = pd.read_csv(out / "suite_worlds.csv")  # the default run also meets worlds that are not its model
    assert set(worlds["world"]) == {"noisy", "mismatch"} and set(worlds["draw"]) == set(range(5))
    assert "## Humans that do not yield" in (out / "suite.md").read_text()
