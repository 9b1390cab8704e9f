import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from egta_core.errors import GameFormatError
from egta_core.formats import dumps_json, load_game, loads_json, save_game
from egta_core.games.metagame import MetaGame


def test_json_layout(pd_game):
    data = json.loads(dumps_json(pd_game))
    assert data["format"] == "egtakit-metagame"
    assert data["players"] == ["Alice", "Bob"]
    assert data["costs"][0][1] == [3.0, 0.0]


def test_missing_profiles_are_null_and_round_trip():
    costs = np.zeros((2, 1, 2))
    costs[1, 0] = np.nan
    game = MetaGame(costs)
    text = dumps_json(game)
    assert json.loads(text)["costs"][1][0] == [None, None]
    assert loads_json(text) == game


def test_file_round_trip_through_suffix(tmp_path, pd_game):
    save_game(pd_game, tmp_path / "g.json")
    assert load_game(tmp_path / "g.json") == pd_game


@pytest.mark.parametrize(
    "data, message",
    [
        ("[]", "top level must be a JSON object"),
        ('{"format": "other"}', "not an egtakit game"),
        (
            '{"format": "egtakit-metagame", "version": 1, "players": ["a"], "strategies": [["x"]], "costs": [[1, 2]]}',
            "'costs' has shape (1, 2); the players and strategies need (1, 1)",
        ),
        (
            '{"format": "egtakit-metagame", "version": 1, "players": ["a"], "strategies": [["x"]], "costs": [["1"]]}',
            "cost '1' is not a number",
        ),
        ("{", "not valid JSON"),
    ],
)
def test_bad_json_is_refused_clearly(data, message):
    with pytest.raises(GameFormatError, match=r"g\.json") as error:
        loads_json(data, source="g.json")
    assert message in str(error.value)


@settings(max_examples=50, deadline=None)
@given(shape=st.lists(st.integers(1, 3), min_size=1, max_size=4), seed=st.integers(0, 2**32 - 1))
def test_json_round_trip_is_exact(shape, seed):
    n = len(shape)
    costs = np.random.default_rng(seed).standard_cauchy(size=tuple(shape) + (n,))
    game = MetaGame(costs, title="t")
    assert loads_json(dumps_json(game)) == game


def test_unknown_suffix_is_refused(tmp_path, pd_game):
    with pytest.raises(GameFormatError, match=r"unknown file type '.txt'"):
        save_game(pd_game, tmp_path / "g.txt")


_SAMPLED = {
    "format": "egtakit-metagame",
    "version": 1,
    "players": ["a", "b"],
    "strategies": [["x", "y"], ["x", "y"]],
    "costs": [[[1, 2], [None, None]], [[None, None], [None, None]]],
}


@pytest.mark.parametrize(
    ("profiles", "costs", "message"),
    [
        ([[0.9, 0]], [[1, 2]], r"samples\[0\]: strategy index 0.9 of player 1 is not a whole number"),
        ([[True, 0]], [[1, 2]], r"strategy index True of player 1 is not a whole number"),
        ([[0, 2]], [[1, 2]], r"strategy index 2 of player 2 is outside 0..1"),
        ([[0, 0]], [["1", 2]], r"cost '1' of player 1 is not a number"),
        ([[0, 0]], [[True, 2]], r"cost True of player 1 is not a number"),
        ([[0, 0]], [[None, 2]], r"cost None of player 1 is not a number"),
        ([[0, 0]], [[1, 2, 3]], r"costs \[1, 2, 3\] are not a list of 2 numbers"),
        ([[0, 0], [0, 0]], [[1, 2]], r"two lists of equal length"),
    ],
)
def test_samples_are_checked_cell_by_cell(profiles, costs, message):
    # np.array alone read 0.9 as strategy 0, true as 1 and "1" as a cost
    text = json.dumps(dict(_SAMPLED, samples={"profiles": profiles, "costs": costs}))
    with pytest.raises(GameFormatError, match=message):
        loads_json(text, source="g.json")


def test_valid_samples_still_load():
    text = json.dumps(dict(_SAMPLED, samples={"profiles": [[0, 0], [0, 0]], "costs": [[1, 1], [1, 3]]}))
    game = loads_json(text)
    assert game.samples is not None and game.costs[0, 0].tolist() == [1.0, 2.0]


@pytest.mark.parametrize(
    ("number", "message"),
    [("1" + "0" * 400, r"\(401 digits\) is beyond the range of a float"), ("1" + "0" * 5000, "not a usable number")],
)
def test_an_integer_beyond_a_float_is_refused_in_one_line(number, message):
    # json.loads keeps the int; converting it raised OverflowError (or ValueError past 4300 digits)
    head = '{"format":"egtakit-metagame","version":1,"players":["a"],"strategies":[["x"]],"costs":[['
    text = head + number + "]]}"
    with pytest.raises(GameFormatError, match=message):
        loads_json(text, source="g.json")
