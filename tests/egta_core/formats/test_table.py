import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from egta_core.errors import GameFormatError
from egta_core.formats import dumps_csv, from_dataframe, load_game, loads_csv, save_game, to_dataframe
from egta_core.games.metagame import MetaGame
from tests.conftest import prisoners_dilemma

HEADER = "strategy:A,strategy:B,cost:A,cost:B\n"


def test_dataframe_has_one_row_per_profile_and_named_columns(pd_game):
    frame = to_dataframe(pd_game)
    assert list(frame.columns) == ["strategy:Alice", "strategy:Bob", "cost:Alice", "cost:Bob"]
    assert len(frame) == 4
    assert frame.iloc[1].tolist() == ["C", "D", 3.0, 0.0]


def test_dataframe_round_trip_is_exact(pd_game):
    assert from_dataframe(to_dataframe(pd_game), title=pd_game.title) == pd_game


def test_csv_file_round_trip(tmp_path, pd_game):
    path = tmp_path / "pd.csv"
    save_game(pd_game, path)
    game = load_game(path)
    assert game.costs.tolist() == pd_game.costs.tolist()
    assert game.strategies == pd_game.strategies and game.players == pd_game.players


def test_rows_in_any_order_give_the_same_game():
    text = HEADER + "y,x,3,4\nx,x,1,2\nx,y,5,6\ny,y,7,8\n"
    game = loads_csv(text)
    assert game.strategies == (("y", "x"), ("x", "y"))  # order of first appearance
    assert game.costs[1, 0].tolist() == [1.0, 2.0]


@pytest.mark.parametrize(
    "body, message",
    [
        ("x,x,1,2\nx,y,1,2\ny,x,1,2\n", "1 of 4 profiles are missing, the first (A=y, B=y)"),
        ("x,x,1,abc\n", "row 2, column 'cost:B': cost 'abc' is not a number"),
        ("x,x,1,nan\n", "row 2, column 'cost:B': cost 'nan' is not finite"),
        ("x,x,inf,1\n", "row 2, column 'cost:A': cost 'inf' is not finite"),
        ("x,x,,1\n", "row 2, column 'cost:A': cost '' is not a number"),
        (",x,1,1\n", "row 2, column 'strategy:A': empty strategy label"),
        ("x,x,1\n", "row 2: has 3 fields, the header has 4"),
        ("", "has a header but no rows"),
    ],
)
def test_reader_names_the_row_and_column_at_fault(body, message):
    with pytest.raises(GameFormatError) as error:
        loads_csv(HEADER + body, source="game.csv")
    assert str(error.value) == f"game.csv, {message}" or message in str(error.value)
    assert str(error.value).startswith("game.csv")


def test_unknown_column_is_named():
    with pytest.raises(GameFormatError, match="column 'payoff:A': unknown column"):
        loads_csv("strategy:A,payoff:A\nx,1\n", source="g.csv")


def test_empty_file_is_refused(tmp_path):
    path = tmp_path / "empty.csv"
    path.write_text("")
    with pytest.raises(GameFormatError, match=r"empty\.csv: the file is empty"):
        load_game(path)


def test_cost_column_without_strategy_column():
    with pytest.raises(GameFormatError, match="player 'B' has a strategy column but no 'cost:B' column"):
        loads_csv("strategy:A,strategy:B,cost:A\nx,x,1\n")


def test_dataframe_errors_name_the_index_label():
    frame = pd.DataFrame(
        {"strategy:A": ["x", "y"], "strategy:B": ["u", "u"], "cost:A": [1.0, float("nan")], "cost:B": [1.0, 2.0]},
        index=["first", "second"],
    )
    with pytest.raises(GameFormatError, match="DataFrame, row second, column 'cost:A'"):
        from_dataframe(frame)  # one cost of a profile missing: an error, not a missing profile


def test_a_row_without_any_cost_is_a_missing_profile_and_round_trips():
    from egta_core.formats import dumps_csv

    text = HEADER + "x,x,1,2\nx,y,,\ny,x,1,2\ny,y,3,4\n"
    game = loads_csv(text)
    assert game.missing_profiles() == [(0, 1)]
    assert loads_csv(dumps_csv(game)) == game


def test_incomplete_tables_can_be_allowed():
    game = loads_csv(HEADER + "x,x,1,2\nx,y,1,2\ny,x,1,2\n", allow_missing=True)
    assert game.missing_profiles() == [(1, 1)]


labels = st.text(alphabet="abcxyz,\"' :\n", min_size=1, max_size=5).filter(lambda s: s.strip() == s and s != "")


@settings(max_examples=50, deadline=None)
@given(
    shape=st.lists(st.integers(1, 3), min_size=1, max_size=3),
    seed=st.integers(0, 2**32 - 1),
    data=st.data(),
)
def test_csv_and_dataframe_round_trips_are_exact(shape, seed, data):
    n = len(shape)
    costs = np.random.default_rng(seed).normal(size=tuple(shape) + (n,)) * 10 ** data.draw(st.integers(-5, 5))
    strategies = [data.draw(st.lists(labels, min_size=k, max_size=k, unique=True)) for k in shape]
    players = data.draw(st.lists(labels, min_size=n, max_size=n, unique=True))
    game = MetaGame(costs, strategies, players)
    again = loads_csv(dumps_csv(game))
    np.testing.assert_array_equal(again.costs, game.costs)
    assert again.strategies == game.strategies and again.players == game.players
    assert from_dataframe(to_dataframe(game)) == game


def test_prisoners_dilemma_csv_text_is_stable():
    assert dumps_csv(prisoners_dilemma()).splitlines()[:2] == [
        "strategy:Alice,strategy:Bob,cost:Alice,cost:Bob",
        "C,C,1.0,1.0",
    ]
