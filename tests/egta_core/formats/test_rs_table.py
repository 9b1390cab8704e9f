"""The long table of role-symmetric games: one row per count profile, count: and cost: columns."""

from pathlib import Path

import numpy as np
import pytest

from egta_core.errors import GameFormatError
from egta_core.formats import load_game, save_game
from egta_core.formats.rs_table import dumps_rs_csv, loads_rs_csv, rs_from_dataframe, rs_to_dataframe
from egta_core.games.role_symmetric import RoleSymmetricGame

DATA = Path(__file__).parents[2] / "data" / "gameanalysis"


def test_layout_and_round_trip(tmp_path):
    game = load_game(DATA / "rs_4p3s_3p2s.json")
    text = dumps_rs_csv(game)
    header = text.splitlines()[0].split(",")
    assert header[:3] == ["count:r0:s0", "count:r0:s1", "count:r0:s2"] and header[5] == "cost:r0:s0"
    assert len(text.splitlines()) == 1 + game.num_profiles
    save_game(game, tmp_path / "g.csv")
    back = load_game(tmp_path / "g.csv")
    assert isinstance(back, RoleSymmetricGame) and back == game


def test_pandas_round_trip_and_analysis():
    game = load_game(DATA / "sym_6p_3s.json")
    frame = rs_to_dataframe(game)
    assert str(frame["count:r0:s0"].dtype) == "int64"
    everyone_on_s0 = frame[frame["count:r0:s0"] == 6]
    assert everyone_on_s0["cost:r0:s1"].isna().all()
    assert rs_from_dataframe(frame) == game


def test_rows_without_costs_are_missing_profiles():
    text = "count:all:a,count:all:b,cost:all:a,cost:all:b\n2,0,1.5,\n1,1,,\n0,2,,3\n"
    game = loads_rs_csv(text)
    assert game.missing.tolist() == [False, True, False]


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("count:all:a,count:all:b,cost:all:a,cost:all:b\n2,0,1.5,\n1,1,2,\n", r"row 3, column 'cost:all:b': 1 players"),
        ("count:all:a,count:all:b,cost:all:a,cost:all:b\n2,0,1.5,\n1,x,2,3\n", r"row 3, column 'count:all:b'"),
        ("count:all:a,count:all:b,cost:all:a,cost:all:b\n2,0,1.5,\n1,2,2,3\n", r"row 3: role 'all' has 3 players"),
        ("count:all:a,count:all:b,cost:all:a,cost:all:b\n2,0,oops,\n", r"row 2, column 'cost:all:a'"),
        ("count:all:a,cost:all:a,cost:all:b\n2,1,\n", "needs both a count: and a cost: column"),
        ("count:all:a,cost:all:a,extra\n2,1,\n", "unknown column 'extra'"),
        ("count:a,cost:a\n2,1\n", "must be count:<role>:<strategy>"),
    ],
)
def test_errors_name_the_file_row_and_column(text, message):
    with pytest.raises(GameFormatError, match=message) as error:
        loads_rs_csv(text, source="t.csv")
    assert str(error.value).startswith("t.csv")


def test_a_normal_form_table_is_not_mistaken_for_one(tmp_path):
    (tmp_path / "g.csv").write_text("strategy:P1,cost:P1\na,1\n")
    assert not isinstance(load_game(tmp_path / "g.csv"), RoleSymmetricGame)


def test_nfg_export_is_the_full_normal_form(tmp_path):
    game = load_game(DATA / "sym_6p_3s.json")
    save_game(game, tmp_path / "g.nfg")
    full = load_game(tmp_path / "g.nfg")
    assert full.num_players == 6 and full.num_profiles == 3**6
    np.testing.assert_allclose(full.costs, game.to_metagame().costs)


def test_a_role_name_with_a_colon_is_refused_on_write_not_misread(tmp_path):
    # count:<role>:<strategy> is split at the first colon: role "x:y" would come back as
    # role "x" with strategies "y:s", "y:t" (and role "a" / strategy "b:c" would share a header).
    game = RoleSymmetricGame(["x:y"], [2], [["s", "t"]], [[2, 0], [1, 1], [0, 2]], [[1.0, 0], [2.0, 3.0], [0, 4.0]])
    with pytest.raises(GameFormatError, match=r"role 'x:y' contains ':'.*\.json"):
        save_game(game, tmp_path / "g.csv")
    assert not (tmp_path / "g.csv").exists()
    save_game(game, tmp_path / "g.json")
    assert load_game(tmp_path / "g.json") == game
    fine = RoleSymmetricGame(["x"], [2], [["y:s", "y:t"]], [[2, 0], [1, 1], [0, 2]], [[1.0, 0], [2.0, 3.0], [0, 4.0]])
    save_game(fine, tmp_path / "fine.csv")
    assert load_game(tmp_path / "fine.csv") == fine


def test_counts_are_read_exactly_and_bounded():
    header = "count:r:a,count:r:b,cost:r:a,cost:r:b\n"
    with pytest.raises(GameFormatError, match=r"row 2, column 'count:r:a': count '1180591620717411303424' is more"):
        loads_rs_csv(header + f"{2**70},0,1,\n")
    game = loads_rs_csv(header + "2.0,0,1,\n1,1,2,3\n")
    assert game.counts.tolist()[0] == [2, 0]
