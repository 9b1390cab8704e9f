"""The command line on role-symmetric games: egta reduce, egta solve (with --full), egta convert."""

import json
import sys
from pathlib import Path

import numpy as np
import pytest

from egta_core.formats import load_game
from egta_core.games.reductions import reduce_game
from tests.conftest import run_egta

DATA = Path(__file__).parents[2] / "data" / "gameanalysis"


def test_reduce_writes_the_dpr_game_and_says_what_it_read(tmp_path):
    out = tmp_path / "r.json"
    done = run_egta("reduce", str(DATA / "sym_10p_4s.json"), "--dpr", "4", "-o", str(out))
    assert "read 80 of the full game's 286 profiles" in done.stderr
    assert load_game(out) == reduce_game(load_game(DATA / "sym_10p_4s.json"), "dpr", [4])
    assert json.loads(out.read_text())["type"] == "game.1"


def test_reduce_takes_one_count_per_role_and_writes_csv(tmp_path):
    out = tmp_path / "r.csv"
    run_egta("reduce", str(DATA / "rs_4p3s_3p2s.json"), "--hr", "4,3", "-o", str(out))
    assert load_game(out) == load_game(DATA / "rs_4p3s_3p2s.json")


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["sym_6p_3s.json", "--dpr", "3"], "DPR of role 'r0' from 6 to 3 players is not exact (5/2"),
        (["sym_10p_4s.json", "--hr", "4"], "HR of role 'r0' from 10 to 4 players is not exact (10/4"),
        (["rs_4p3s_3p2s.json", "--dpr", "2"], "give one count per role (r0, r1)"),
        (["rs_4p3s_3p2s.json", "--dpr", "2,x"], "give whole numbers >= 1"),
    ],
)
def test_reduce_refuses_inexact_or_malformed_counts_in_one_line(tmp_path, args, message):
    args = [str(DATA / args[0]), *args[1:], "-o", str(tmp_path / "r.json")]
    done = run_egta("reduce", *args, check=False)
    assert done.returncode == 2
    assert done.stderr.strip().splitlines() == [f"egta: error: {message}"] or message in done.stderr
    assert len(done.stderr.strip().splitlines()) == 1 and not (tmp_path / "r.json").exists()


_CROWD = """
import json, sys
for line in sys.stdin:
    request = json.loads(line)
    steps, costs = request["steps_per_role"], None
    for roles in request["schedule"]:
        leaders = roles.count("leader")
        stage = [steps * (1.0 if r == "leader" else 2.0) + (3.0 * (leaders - 1) if r == "leader" else 0.0)
                 for r in roles]
        costs = stage if costs is None else [a + b for a, b in zip(costs, stage)]
    print(json.dumps({"id": request["id"], "costs": costs}), flush=True)
"""


def _crowd_game(tmp_path, *extra):
    """A symmetric 5-player json-lines domain: leading is cheap unless others lead too."""
    program = tmp_path / "crowd.py"
    program.write_text(_CROWD)
    return [
        "game", "json-lines", "--param", f"command={sys.executable} {program}",
        "--param", "roles=" + ";".join(["leader,follower"] * 5), "--k", "1", "--steps-per-role", "2", "--no-cache",
        *extra,
    ]  # fmt: skip


def test_reduce_reads_a_symmetric_normal_form_game_as_one_role_and_says_so(tmp_path):
    # it was refused as "not a role-symmetric game", and nothing connected egta game to egta reduce
    run_egta(*_crowd_game(tmp_path, "-o", str(tmp_path / "full.json")))
    done = run_egta("reduce", str(tmp_path / "full.json"), "--dpr", "3", "-o", str(tmp_path / "r.json"))
    assert "as one role 'all' of its 5 interchangeable players" in done.stderr
    assert "6 of 6 count profiles known" in done.stderr
    reduced = load_game(tmp_path / "r.json")
    assert reduced.role_players == (3,) and reduced.is_complete


def test_egta_game_profiles_simulates_exactly_what_reduce_needed_lists(tmp_path):
    run_egta(*_crowd_game(tmp_path, "-o", str(tmp_path / "full.json")))
    run_egta("reduce", str(tmp_path / "full.json"), "--dpr", "3", "--needed", "-o", str(tmp_path / "needed.csv"))
    listed = len((tmp_path / "needed.csv").read_text().splitlines()) - 1
    done = run_egta(*_crowd_game(tmp_path, "--profiles", str(tmp_path / "needed.csv"), "-o", str(tmp_path / "p.json")))
    assert f"{listed} profiles: 0 from the cache, {listed} simulated" in done.stderr
    run_egta("reduce", str(tmp_path / "p.json"), "--dpr", "3", "-o", str(tmp_path / "from_part.json"))
    run_egta("reduce", str(tmp_path / "full.json"), "--dpr", "3", "-o", str(tmp_path / "from_full.json"))
    part, full = load_game(tmp_path / "from_part.json"), load_game(tmp_path / "from_full.json")
    np.testing.assert_array_equal(part.costs, full.costs)
    nfg = run_egta(*_crowd_game(tmp_path, "--profiles", str(tmp_path / "needed.csv"), "-o", "p.nfg"), check=False)
    assert nfg.returncode == 2 and ".nfg cannot hold" in nfg.stderr


def test_reduce_refuses_normal_form_games_whose_players_differ(tmp_path):
    (tmp_path / "g.csv").write_text("strategy:P1,strategy:P2,cost:P1,cost:P2\na,x,1,2\n")
    done = run_egta("reduce", str(tmp_path / "g.csv"), "--hr", "1", "-o", str(tmp_path / "r.json"), check=False)
    assert done.returncode == 2 and "players have different strategies is not symmetric" in done.stderr
    (tmp_path / "h.csv").write_text("strategy:P1,strategy:P2,cost:P1,cost:P2\na,a,1,2\n")
    done = run_egta("reduce", str(tmp_path / "h.csv"), "--hr", "1", "-o", str(tmp_path / "r.json"), check=False)
    assert done.returncode == 2 and "not role-symmetric" in done.stderr and "--average-seats" in done.stderr
    done = run_egta("reduce", str(tmp_path / "h.csv"), "--hr", "1", "--average-seats", "-o", str(tmp_path / "r.json"))
    assert "differed by up to 1" in done.stderr and load_game(tmp_path / "r.json").costs[0, 0] == 1.5


def test_needed_lists_the_profiles_to_simulate_and_a_partial_game_reduces(tmp_path):
    needed = tmp_path / "needed.csv"
    run_egta("reduce", str(DATA / "sym_10p_4s.json"), "--dpr", "4", "--needed", "-o", str(needed))
    partial = load_game(needed)
    assert partial.num_known_profiles == 80 and not partial.is_complete
    out = tmp_path / "r.json"
    run_egta("reduce", str(needed), "--dpr", "4", "-o", str(out))
    assert load_game(out) == reduce_game(load_game(DATA / "sym_10p_4s.json"), "dpr", [4])


def test_reducing_a_game_that_lacks_needed_profiles_exits_1_and_says_so(tmp_path):
    game = load_game(DATA / "sym_6p_3s.json")
    text = (DATA / "sym_6p_3s.json").read_text()
    document = json.loads(text)
    document["profiles"] = document["profiles"][1:]
    source = tmp_path / "partial.json"
    source.write_text(json.dumps(document))
    done = run_egta("reduce", str(source), "--hr", "3", "-o", str(tmp_path / "r.json"), check=False)
    assert done.returncode == 1 and "reduced profiles are missing" in done.stderr
    assert game.num_profiles == 28


def test_solve_a_role_symmetric_game_prints_count_profiles_and_mixtures():
    done = run_egta("solve", str(DATA / "rs_4p3s_3p2s.json"))
    assert "RoleSymmetricGame(r0: 4p x 3s, r1: 3p x 2s" in done.stdout
    assert "s0 x3, s1 x1" in done.stdout and "replicator-dynamics" in done.stdout
    assert "vertex-enumeration" not in done.stdout  # only solvers that take the game run by default


def test_solve_with_full_reports_the_regret_in_the_full_game(tmp_path):
    out = tmp_path / "r.json"
    run_egta("reduce", str(DATA / "sym_10p_4s.json"), "--dpr", "4", "-o", str(out))
    table = run_egta("solve", str(out), "--full", str(DATA / "sym_10p_4s.json"), "--solver", "pure-equilibria")
    assert "full regret" in table.stdout and "1.25e-02" in table.stdout
    document = json.loads(
        run_egta("solve", str(out), "--full", str(DATA / "sym_10p_4s.json"), "--format", "json").stdout
    )
    pure = next(r for r in document["results"] if r["solver"] == "pure-equilibria")
    assert pure["equilibria"][1]["counts"] == [0, 0, 2, 2]
    assert pure["equilibria"][1]["full_regret"] == pytest.approx(0.012476)
    assert document["game"]["role_players"] == [4]


def test_solve_with_full_refuses_a_normal_form_game(tmp_path, pd_game):
    from egta_core.formats import save_game

    save_game(pd_game, tmp_path / "pd.json")
    done = run_egta("solve", str(tmp_path / "pd.json"), "--full", str(DATA / "sym_6p_3s.json"), check=False)
    assert done.returncode == 2 and "needs a role-symmetric GAME" in done.stderr


def test_convert_between_gameanalysis_json_and_count_csv(tmp_path):
    run_egta("convert", str(DATA / "rs_5p2s_5p3s.json"), str(tmp_path / "g.csv"))
    run_egta("convert", str(tmp_path / "g.csv"), str(tmp_path / "g.json"))
    assert load_game(tmp_path / "g.json") == load_game(DATA / "rs_5p2s_5p3s.json")


def test_reduce_help_explains_exactness():
    text = run_egta("reduce", "--help").stdout
    assert "(N_r-1)/(n_r-1)" in text and "--needed" in text and "example" in text
