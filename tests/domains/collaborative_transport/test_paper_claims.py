"""The paper's claims that hold on egtakit's defaults (docs/collaborative_transport.md lists the one that does not)."""

import numpy as np
import pytest

from egta_core.plugins import load_plugins
from egtakit_domains.collaborative_transport import CollaborativeTransport
from egtakit_domains.collaborative_transport.experiment import run_method
from egtakit_domains.collaborative_transport.report import summarize

HOST = load_plugins(strict=True)


def solver():
    return HOST.solver("replicator-dynamics")


@pytest.fixture(scope="module")
def runs():
    out = {}
    for mode in ("open-loop", "closed-loop"):
        domain, episode = run_method(CollaborativeTransport, mode, solver)
        out[mode] = summarize(domain, episode)
    randoms = []
    for seed in range(10):
        domain, episode = run_method(CollaborativeTransport, "random", solver, seed=seed)
        randoms.append(summarize(domain, episode))
    out["random"] = randoms
    return out


@pytest.mark.parametrize("mode", ["open-loop", "closed-loop"])
def test_planned_roles_reach_the_goal_within_100_steps_without_collision(runs, mode):
    assert runs[mode]["success"] and runs[mode]["steps"] <= 100
    assert runs[mode]["collisions"] == 0


@pytest.mark.parametrize("mode", ["open-loop", "closed-loop"])
def test_planned_roles_beat_random_on_each_player_and_the_team(runs, mode):
    random_players = np.mean([r["player_costs"] for r in runs["random"]], axis=0)
    random_team = np.mean([r["team_cost"] for r in runs["random"]])
    assert (np.array(runs[mode]["player_costs"]) < random_players).all()
    assert runs[mode]["team_cost"] < random_team


def test_naive_random_roles_do_crowd_the_humans(runs):
    # the experiment is meaningful: random role choices get within collision distance
    assert sum(r["collisions"] for r in runs["random"]) > 0


def test_open_loop_equilibrium_is_pure():
    from egta_core.planner import RecedingHorizonPlanner

    planner = RecedingHorizonPlanner(
        CollaborativeTransport(), 0, solver=solver(), k=3, steps_per_role=33, mode="open-loop"
    )
    planner(CollaborativeTransport().initial_state(), 0)
    record = planner.history[0]
    assert record.selected.is_pure and record.selected.concept_gap <= 1e-6  # regret relative to the cost range
    assert record.game.regret(record.selected.pure_profile()) == 0.0  # RD converged to a pure equilibrium


def test_reproduce_writes_claims_with_evidence_for_every_claim(case_study_without_suite):
    from egtakit_domains.collaborative_transport.claims import CLAIMS

    tmp_path, _ = case_study_without_suite  # egta reproduce --seeds 2 --scenarios 0 --no-gif
    text = (tmp_path / "claims.md").read_text()
    rows = [
        line for line in text.splitlines() if line.startswith("| ") and ("| holds |" in line or "| fails |" in line)
    ]
    assert len(rows) == len(CLAIMS)
    assert "No scenario suite was run" in text
    assert "runner-up's social cost exceeds" in text
    assert (tmp_path / "coordination.csv").exists() and (tmp_path / "static-FF" / "summary.json").exists()
    assert not (tmp_path / "suite.csv").exists()
