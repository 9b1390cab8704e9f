"""The paper's claims that hold on egtakit's defaults (docs/collaborative_transport.md lists the one that does not)."""

import numpy as np
import pytest

from egta_core.plugins.host import load_plugins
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
    from egta_core.planning.planner import RecedingHorizonPlanner

    planner = RecedingHorizonPlanner(
        CollaborativeTransport(), 0, solver=solver(), k=3, steps_per_role=33, mode="open-loop"
    )
    planner(CollaborativeTransport().initial_state(), 0)
    record = planner.history[0]
    assert record.selected.is_pure and record.selected.concept_gap <= 1e-6  # regret relative to the cost range
    assert record.game.regret(record.selected.pure_profile()) == 0.0  # RD converged to a pure equilibrium


def test_reproduce_writes_claims_with_evidence_for_every_claim(small_case_study):
    from egtakit_domains.collaborative_transport.claims import CLAIMS

    tmp_path, _ = small_case_study  # egta reproduce --seeds 2 --scenarios 2 --no-gif
    text = (tmp_path / "claims.md").read_text()
    rows = [
        line
        for line in text.splitlines()
        if line.startswith("| ") and any(f"| {verdict} |" in line for verdict in ("holds", "fails", "n/a"))
    ]
    assert len(rows) == len(CLAIMS)
    assert "in how many of the 2 seeded scenarios it holds" in text
    assert "runner-up's social cost exceeds" in text
    assert (tmp_path / "coordination.csv").exists() and (tmp_path / "static-FF" / "summary.json").exists()
    # the planners paired with static L/L and with the look-ahead's team optimum, in words written from the run
    against = text.split("## Against static L/L, paired over the suite")[1]
    assert "- closed-loop − static L/L, J: " in against and "of 2 scenarios" in against
    assert "## Against closed-loop, team utility, paired over the suite" in text
    assert "- static L/L − closed-loop, team utility, J: " in text
    suite_text = (tmp_path / "suite.md").read_text()
    assert "In words (written from the table):" in suite_text and "- Least J of all methods: " in suite_text


def test_claims_without_a_suite_say_so_and_leave_its_column_empty():
    from egtakit_domains.collaborative_transport.claims import claims_markdown

    claims = [{"claim": "a claim", "holds": True, "applies": True, "evidence": "why"}]
    text = claims_markdown(claims, (0.5, 3))  # egta reproduce --scenarios 0: no fractions, no survival
    assert "No scenario suite was run" in text
    assert "| a claim | holds | – | – | why |" in text


def test_a_claim_that_does_not_apply_is_na_and_not_counted_against_it():
    # "planners avoid the humans where random roles collide" was marked fails with no collision,
    # and the ±20 % column counted the changes where it did not apply against it (39 of 42)
    from types import SimpleNamespace

    from egtakit_domains.collaborative_transport.claims import CLAIMS, claims_markdown
    from egtakit_domains.collaborative_transport.reproduce import _survival

    def claims(applies_last: bool, holds_last: bool) -> list[dict]:
        out = [{"claim": c, "holds": True, "applies": True, "evidence": "e"} for c in CLAIMS]
        out[5] = {"claim": CLAIMS[5], "holds": holds_last, "applies": applies_last, "evidence": "no collisions"}
        return out

    changes = [SimpleNamespace(claims=claims(False, False))] * 39 + [SimpleNamespace(claims=claims(True, True))] * 3
    survival = _survival(changes)
    assert survival[5] == (3, 3) and survival[0] == (42, 42)
    text = claims_markdown(claims(False, False), (None, 1), survival=survival)
    row = next(line for line in text.splitlines() if line.startswith(f"| {CLAIMS[5]} |"))
    assert row.split(" | ")[1:4] == ["n/a", "–", "3 of 3"], row
    none_apply = _survival([SimpleNamespace(claims=claims(False, False))] * 2)
    text = claims_markdown(claims(False, False), (None, 1), survival=none_apply)
    row = next(line for line in text.splitlines() if line.startswith(f"| {CLAIMS[5]} |"))
    assert row.split(" | ")[3] == "n/a", row
