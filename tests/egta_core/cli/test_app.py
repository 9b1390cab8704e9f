"""The egta command, run for real (console script) and in-process."""

import json

import pytest

from egta_core.cli.app import main
from egta_core.formats import dumps_csv, load_game, save_game
from tests.conftest import GAMBIT_DIR, prisoners_dilemma, run_egta, three_player_coordination

run = run_egta


def test_version():
    assert run("--version", process=True).stdout.startswith("egtakit ")  # the installed console script


def test_plugins_json_lists_builtins_with_distribution_and_status():
    data = json.loads(run("plugins", "--format", "json").stdout)
    names = {p["name"]: p for p in data["plugins"]}
    assert names["replicator-dynamics"]["distribution"] == "egtakit"
    assert names["replicator-dynamics"]["status"] == "ok"
    assert names["nashpy"]["provides"] == [
        "solver:nashpy-support-enumeration",
        "solver:nashpy-vertex-enumeration",
        "solver:nashpy-lemke-howson",
    ]
    assert names["replicator-dynamics"]["version"]


def test_plugins_table_explains_blocking_and_strict_mode():
    out = run("plugins").stdout
    assert "EGTA_BLOCK_PLUGINS" in out and "EGTA_STRICT_PLUGINS" in out


def test_solvers_lists_names_and_summaries():
    out = run("solvers").stdout
    for name in ("replicator-dynamics", "fictitious-play", "vertex-enumeration", "nashpy-lemke-howson"):
        assert name in out


def test_domains_command_runs():
    assert run("domains").returncode == 0


def test_solve_json_has_the_documented_shape(tmp_path):
    path = tmp_path / "pd.csv"
    path.write_text(dumps_csv(prisoners_dilemma()))
    data = json.loads(run("solve", str(path), "--solver", "vertex-enumeration", "--format", "json").stdout)
    assert data["game"] == {"players": ["Alice", "Bob"], "strategies": [["C", "D"], ["C", "D"]], "shape": [2, 2]}
    (result,) = data["results"]
    assert result["solver"] == "vertex-enumeration" and result["converged"] is True
    assert result["concept"] == "nash"
    assert result["equilibria"] == [
        {
            "strategies": [[0.0, 1.0], [0.0, 1.0]],
            "costs": [2.0, 2.0],
            "regret": 0.0,
            "player_regrets": [0.0, 0.0],
            "concept_gap": 0.0,
        }
    ]
    assert isinstance(result["seconds"], float)


def test_solve_without_solver_runs_the_default_suite_and_all_runs_every_supporting_one(tmp_path):
    path = tmp_path / "three.json"
    save_game(three_player_coordination(), path)
    data = json.loads(run("solve", str(path), "--format", "json", "--seed", "3").stdout)
    assert [r["solver"] for r in data["results"]] == ["pure-equilibria", "support-search"]
    every = json.loads(run("solve", str(path), "--format", "json", "--solver", "all").stdout)
    solvers = {r["solver"] for r in every["results"]}
    assert {"pure-equilibria", "replicator-dynamics", "correlated-equilibrium", "logit-qre"} <= solvers
    assert not any(s.startswith("nashpy") or s == "lemke-howson" for s in solvers)  # 2-player only: not run
    two = tmp_path / "pd.json"
    save_game(prisoners_dilemma(), two)
    data = json.loads(run("solve", str(two), "--format", "json").stdout)
    assert [r["solver"] for r in data["results"]] == ["pure-equilibria", "lemke-howson", "vertex-enumeration"]
    refused = run("solve", str(two), "--solver", "all", "--solver", "pure-equilibria", check=False)
    assert refused.returncode == 2 and "give it alone" in refused.stderr


def test_solve_csv_one_row_per_solver_and_equilibrium():
    out = run(
        "solve",
        str(GAMBIT_DIR / "bos_2x2.nfg"),
        "--solver",
        "pure-equilibria",
        "--solver",
        "vertex-enumeration",
        "--format",
        "csv",
    ).stdout.splitlines()
    assert out[0] == (
        "solver,equilibrium,probability:Row:1,probability:Row:2,probability:Column:1,probability:Column:2,"
        "cost:Row,cost:Column,regret:Row,regret:Column,regret,concept,concept_gap,pure,converged,seconds,status,message"
    )
    assert len(out) == 1 + 2 + 3


def test_solve_csv_has_the_columns_and_values_of_compare(tmp_path):
    import io

    import pandas as pd

    from egta_core import compare

    game = load_game(GAMBIT_DIR / "bos_2x2.nfg")
    solvers = ["pure-equilibria", "vertex-enumeration"]
    text = run(
        "solve", str(GAMBIT_DIR / "bos_2x2.nfg"), *[a for s in solvers for a in ("--solver", s)], "--format", "csv"
    )
    from_cli = pd.read_csv(io.StringIO(text.stdout))
    from_python = compare(game, solvers)
    assert list(from_cli.columns) == list(from_python.columns)
    probability = [c for c in from_cli.columns if c.startswith(("probability:", "cost:", "regret"))]
    pd.testing.assert_frame_equal(from_cli[probability], from_python[probability], check_dtype=False)
    assert from_cli["solver"].tolist() == from_python["solver"].tolist()


def test_a_repeated_solver_runs_once(tmp_path):
    out = run(
        "solve",
        str(GAMBIT_DIR / "bos_2x2.nfg"),
        "--solver",
        "pure-equilibria",
        "--solver",
        "pure-equilibria",
        "--format",
        "json",
    ).stdout
    assert [r["solver"] for r in json.loads(out)["results"]] == ["pure-equilibria"]


def test_solve_exits_1_when_no_solver_produced_a_profile():
    three_player = GAMBIT_DIR / "three_player_2x3x4.nfg"
    completed = run("solve", str(three_player), "--solver", "vertex-enumeration", check=False)
    assert completed.returncode == 1, completed.stderr
    assert "unsupported" in completed.stdout and "no solver produced a profile" in completed.stderr


def test_solver_options_on_the_command_line_are_validated(tmp_path):
    game = str(GAMBIT_DIR / "bos_2x2.nfg")
    ok = run("solve", game, "--solver", "replicator-dynamics:max_iterations=50,starts=2", "--format", "json")
    assert json.loads(ok.stdout)["results"][0]["solver"] == "replicator-dynamics"
    misspelt = run("solve", game, "--solver", "replicator-dynamics:max_iteration=50", check=False)
    assert misspelt.returncode == 2 and "did you mean 'max_iterations'" in misspelt.stderr
    assert len(misspelt.stderr.strip().splitlines()) == 1
    bad_value = run("solve", game, "--solver", "replicator-dynamics:starts=many", check=False)
    assert bad_value.returncode == 2 and "starts='many'" in bad_value.stderr


def test_solve_table_is_readable():
    out = run("solve", str(GAMBIT_DIR / "bos_2x2.nfg"), "--solver", "vertex-enumeration").stdout
    assert "0.6 1 + 0.4 2" in out and "max regret" in out


def test_convert_between_all_formats(tmp_path):
    source = GAMBIT_DIR / "outcomes_3x5.nfg"
    run("convert", str(source), str(tmp_path / "g.csv"))
    run("convert", str(tmp_path / "g.csv"), str(tmp_path / "g.json"))
    run("convert", str(tmp_path / "g.json"), str(tmp_path / "g.nfg"))
    assert load_game(tmp_path / "g.nfg").costs.tolist() == load_game(source).costs.tolist()


@pytest.mark.parametrize(
    "args, message",
    [
        (["solve", "missing.csv"], "missing.csv: no such file"),
        (["solve", "game.txt"], "unknown file type '.txt'"),
        (["solve", "BAD", "--solver", "replicator-dynamic"], "did you mean 'replicator-dynamics'"),
        (["convert", "BAD", "out.xls"], "unknown file type '.xls'"),
    ],
)
def test_user_errors_exit_2_with_one_line_and_no_traceback(tmp_path, args, message):
    bad = tmp_path / "bad.csv"
    bad.write_text("strategy:A,cost:A\nx,1\nx,2\n")
    good = tmp_path / "good.csv"
    good.write_text("strategy:A,cost:A\nx,1\n")
    args = [str(good) if a == "BAD" and "--solver" in args else str(bad) if a == "BAD" else a for a in args]
    completed = run(*args, check=False)
    assert completed.returncode == 2
    assert "Traceback" not in completed.stderr
    assert message in completed.stderr
    assert completed.stderr.count("\n") == 1


def test_bad_csv_row_is_named(tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("strategy:A,cost:A\nx,1\nx,2\n")
    completed = run("solve", str(bad), "--strict", check=False)
    assert completed.returncode == 2
    assert completed.stderr.strip() == (
        f"egta: error: {bad}, row 3: duplicate profile (A=x), first given at row 2 "
        "(without the strict check, repeated rows are read as samples)"
    )


def test_repeated_rows_are_samples_with_a_regret_interval(tmp_path):
    sampled = tmp_path / "sampled.csv"
    sampled.write_text("strategy:A,cost:A\nx,1\nx,2\ny,0\ny,0.5\n")
    completed = run("solve", str(sampled), "--solver", "pure-equilibria")
    assert "regret 95% CI" in completed.stdout and "certified <=" in completed.stdout


def test_main_in_process_returns_status(capsys):
    assert main(["solvers"]) == 0
    assert "pure-equilibria" in capsys.readouterr().out
    assert main(["solve", "nope.nfg"]) == 2


def test_every_command_has_help_with_an_example():
    for command in ("plugins", "solvers", "domains", "solve", "convert", "game", "plan", "reproduce", "cache"):
        out = run(command, "--help").stdout
        assert "example" in out, command


def test_solve_table_shows_each_concepts_gap_beside_nash_regret(tmp_path):
    path = tmp_path / "pd.json"
    save_game(prisoners_dilemma(), path)
    table = run("solve", str(path), "--solver", "correlated-equilibrium", "--solver", "pure-equilibria").stdout
    header = table.splitlines()[1]
    assert "max regret" in header and "concept" in header and "concept gap" in header
    assert any(line.startswith("correlated-equilibrium") and " correlated " in line for line in table.splitlines())
    plain = run("solve", str(path), "--solver", "pure-equilibria").stdout
    assert "concept" not in plain.splitlines()[1]  # Nash only: the table as before


def test_solve_stream_prints_each_answer_as_found_and_keeps_stdout_as_it_is():
    plain = run("solve", str(GAMBIT_DIR / "bos_2x2.nfg"), "--format", "json")
    streamed = run("solve", str(GAMBIT_DIR / "bos_2x2.nfg"), "--format", "json", "--stream")
    found = [line for line in streamed.stderr.splitlines() if line.startswith("found ")]
    results = json.loads(streamed.stdout)["results"]
    assert len(found) == sum(len(r["equilibria"]) for r in results) > 0
    assert [r["solver"] for r in results] == [r["solver"] for r in json.loads(plain.stdout)["results"]]
    assert any(line.startswith("found vertex-enumeration #3 after ") and "max regret" in line for line in found)
    assert "--stream" in run("solve", "--help").stdout


def test_solver_all_says_which_solver_runs_and_which_are_left_out_and_why(tmp_path):
    from egta_core.plugins.host import load_plugins

    path = tmp_path / "pd.csv"
    save_game(prisoners_dilemma(), path)
    completed = run("solve", str(path), "--solver", "all", "--time-limit", "5")
    lines = completed.stderr.splitlines()
    ran = [line.split()[1] for line in lines if line.startswith("running ")]
    skipped = [line.split()[1].rstrip(":") for line in lines if line.startswith("skipped ")]
    assert sorted(ran + skipped) == sorted(load_plugins().solvers.names())  # every installed solver accounted for
    assert all(
        f"({k} of {len(ran)})" in line for k, line in enumerate((x for x in lines if x.startswith("running ")), 1)
    )
    assert all(": it needs " in line for line in lines if line.startswith("skipped "))
    assert len([line for line in lines if line.startswith("  ") and " s" in line]) == len(ran)  # each one's verdict


# ------------------------------------------------------------------ tables that fit the terminal
def test_a_table_fits_the_width_by_cutting_long_cells_then_stacking_blocks():
    from egta_core.cli.common import table

    header = ["solver", "eq", "p1", "p2", "cost:p1", "cost:p2", "max regret", "converged", "seconds", "status"]
    row = ["vertex-enumeration", 2, "0.6147 shade-75 + 0.3853 shade-50", "0.6428 shade-75 + 0.3572 shade-50"]
    rows = [row + ["-411.108", "-414.568", "0.00e+00", True, "0.0012", "ok"]]
    fitted = table(header, rows, width=80, keys=2)
    assert max(len(line) for line in fitted.splitlines()) <= 80
    assert "0.6147 shade-75 + 0.3853 ~" in fitted  # cut, and said so
    assert fitted.count("vertex-enumeration  2") >= 2  # each block repeats the key columns
    for name in header:
        assert name in fitted
    assert table(header, rows) == table(header, rows, width=10_000)  # no width: as before


@pytest.mark.parametrize(
    "command",
    [["solvers"], ["plugins"], ["domains"], ["domains", "--params", "collaborative-transport"], ["solve", "GAME"]],
)
def test_every_listing_fits_an_80_column_terminal(command, monkeypatch, tmp_path):
    # tables were ~330 characters wide in an 80-column terminal

    command = [str(GAMBIT_DIR / "asym_5x4.nfg") if c == "GAME" else c for c in command]
    monkeypatch.setenv("COLUMNS", "80")
    out = run_egta(*command).stdout
    assert max(len(line) for line in out.splitlines()) <= 80, out
    monkeypatch.delenv("COLUMNS")
    if command[0] == "solve":
        full = run_egta(*command, "--format", "csv").stdout
        assert "~" not in full and max(len(line) for line in full.splitlines()) > 80  # csv stays whole


def test_the_command_lines_utility_choices_are_the_planners():
    from egta_core.cli.common import UTILITY_CHOICES
    from egta_core.planning.utilities import UTILITIES

    assert UTILITY_CHOICES == UTILITIES
