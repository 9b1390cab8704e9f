import json

import numpy as np

from egta_core.formats import save_game
from egta_core.games.metagame import MetaGame
from tests.conftest import run_egta


def _rps(tmp_path):
    payoff = np.array([[0, 1, -1], [-1, 0, 1], [1, -1, 0]], dtype=float)
    game = MetaGame(np.stack([-payoff, payoff], -1), strategies=[["R", "P", "S"]] * 2)
    path = tmp_path / "rps.csv"
    save_game(game, path)
    return path


def test_explore_writes_the_history_the_result_and_the_figure(tmp_path):
    done = run_egta("explore", str(_rps(tmp_path)), "--eps", "1e-9", "-o", str(tmp_path / "run"))
    assert done.stdout.startswith("converged: every gain <= 1e-09, an eps-equilibrium of the whole game; 3 iterations")
    assert "iteration 3: population 3/3" in done.stderr  # progress, one line an iteration
    result = json.loads((tmp_path / "run" / "result.json").read_text())
    assert result["iterations"] == 3 and result["stop"] == "converged" and result["cells"] == 9
    assert result["regret"] <= 1e-9 and result["cells_fraction"] == 1.0
    for player in ("P1", "P2"):
        shares = result["equilibrium"][player]
        assert set(shares) == {"R", "P", "S"} and all(abs(v - 1 / 3) < 1e-9 for v in shares.values())
    history = (tmp_path / "run" / "history.csv").read_text().splitlines()
    assert history[0].startswith("iteration,population,added,largest_gain") and len(history) == 4
    assert (tmp_path / "run" / "gain.png").stat().st_size > 1000


def test_explore_starts_where_told_and_stops_on_a_budget(tmp_path):
    done = run_egta(
        "explore",
        str(_rps(tmp_path)),
        "--eps",
        "0",
        "--start",
        "S/P",
        "--max-iterations",
        "1",
        "-o",
        str(tmp_path / "r"),
    )
    assert done.stdout.startswith("stopped (iterations) without a certificate")
    result = json.loads((tmp_path / "r" / "result.json").read_text())
    # one iteration from (S, P): the second player is already best-responding, the first adds its best reply
    assert result["population"] == {"P1": ["R", "S"], "P2": ["P"]} and result["stop"] == "iterations"
    assert result["equilibrium"] == {"P1": {"S": 1.0}, "P2": {"P": 1.0}} and not result["certified"]


def test_explore_refuses_what_it_cannot_run_in_one_line(tmp_path):
    game = _rps(tmp_path)
    bad = run_egta("explore", str(game), "--eps", "1", "--start", "R", "-o", str(tmp_path / "a"), check=False)
    assert bad.returncode == 2 and "--start: 1 groups for 2 players" in bad.stderr
    bad = run_egta("explore", str(game), "--eps", "1", "--start", "R/X", "-o", str(tmp_path / "b"), check=False)
    assert bad.returncode == 2 and "has no strategy 'X'" in bad.stderr
    bad = run_egta("explore", str(game), "--eps", "-1", "-o", str(tmp_path / "c"), check=False)
    assert bad.returncode == 2 and "--eps" in bad.stderr
    costs = np.zeros((2, 2, 2))
    costs[1, 1] = np.nan
    holes = tmp_path / "holes.csv"
    save_game(MetaGame(costs), holes)
    bad = run_egta("explore", str(holes), "--eps", "1", "-o", str(tmp_path / "d"), check=False)
    assert bad.returncode == 2 and "1 profiles are missing" in bad.stderr


def test_explore_a_domain_simulates_a_sliver_of_the_game_and_a_rerun_nothing_new(tmp_path):
    cache = tmp_path / "profiles.sqlite"
    args = ["collaborative-transport", "--param", "robots=3", "--k", "5", "--steps-per-role", "5", "--eps", "1e-6"]
    done = run_egta("explore", *args, "--check", "--cache", str(cache), "-o", str(tmp_path / "t3"))
    assert done.stdout.startswith("converged: every gain <= 1e-06, an eps-equilibrium of the whole game")
    result = json.loads((tmp_path / "t3" / "result.json").read_text())
    assert result["total_cells"] == 32**3 and result["cells"] <= 0.1 * 32**3  # <= 10 % of the profiles simulated
    assert result["regret"] <= 1e-6 and result["simulated"] == result["cells"]  # --check: in the whole game
    again = run_egta("explore", *args, "--cache", str(cache), "-o", str(tmp_path / "again"))
    rerun = json.loads((tmp_path / "again" / "result.json").read_text())
    assert rerun["simulated"] == 0 and rerun["cells"] == result["cells"] and rerun["regret"] is None
    assert "regret in the whole game not computed (--check builds the whole game)" in again.stdout


def test_explore_says_what_applies_to_a_domain_and_what_to_a_file(tmp_path):
    game = _rps(tmp_path)
    bad = run_egta("explore", str(game), "--eps", "1", "--k", "2", "-o", str(tmp_path / "a"), check=False)
    assert bad.returncode == 2 and "--k applies to a DOMAIN, not to a game file" in bad.stderr
    bad = run_egta("explore", "no-such-thing", "--eps", "1", "-o", str(tmp_path / "b"), check=False)
    assert bad.returncode == 2 and "is neither a game file nor an installed domain" in bad.stderr


def test_an_evaluation_solver_reports_its_own_answer_beside_the_loops(tmp_path):
    run_egta(
        "explore",
        str(_rps(tmp_path)),
        "--eps",
        "1e-9",
        "--eval-solver",
        "vertex-enumeration",
        "-o",
        str(tmp_path / "e"),
    )
    result = json.loads((tmp_path / "e" / "result.json").read_text())
    evaluation = result["evaluation"]
    assert evaluation["solver"] == "vertex-enumeration" and evaluation["regret"] <= 1e-9
    assert set(evaluation["equilibrium"]["P1"]) == {"R", "P", "S"}
    plain = run_egta("explore", str(_rps(tmp_path)), "--eps", "1e-9", "-o", str(tmp_path / "p"))
    assert plain.returncode == 0 and json.loads((tmp_path / "p" / "result.json").read_text())["evaluation"] is None


def test_explore_a_role_symmetric_game_file_has_one_population_per_role(tmp_path):
    from egta_core.games.role_symmetric import RoleSymmetricGame

    payoff = np.array([[0, -1, 1], [1, 0, -1], [-1, 1, 0]], dtype=float)
    game = RoleSymmetricGame.from_metagame(MetaGame(np.stack([-payoff, -payoff.T], -1)))
    save_game(game, tmp_path / "rps.json")
    done = run_egta("explore", str(tmp_path / "rps.json"), "--eps", "1e-6", "-o", str(tmp_path / "run"))
    assert done.stdout.startswith("converged: every gain <= 1e-06, an eps-equilibrium of the whole game")
    result = json.loads((tmp_path / "run" / "result.json").read_text())
    assert list(result["population"]) == ["all"] and result["oracle"] == "exhaustive" and result["certified"]


def test_explore_names_its_oracle_and_refuses_one_that_cannot_search_a_file(tmp_path):
    assert "parametric" in run_egta("oracles").stdout
    done = run_egta(
        "explore",
        str(_rps(tmp_path)),
        "--eps",
        "1e-9",
        "--oracle",
        "parametric",
        "-o",
        str(tmp_path / "r"),
        check=False,
    )
    assert done.returncode == 2 and "needs a table with an open strategy set" in done.stderr
    done = run_egta(
        "explore", str(_rps(tmp_path)), "--eps", "1e-9", "--oracle", "nope", "-o", str(tmp_path / "r2"), check=False
    )
    assert done.returncode == 2 and "unknown oracle 'nope'; known: exhaustive, parametric" in done.stderr
