import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from egta_core.errors import GameFormatError
from egta_core.formats import dumps_nfg, load_game, loads_nfg
from egta_core.games.metagame import MetaGame
from tests.conftest import GAMBIT_DIR, GAMBIT_GAMES, gambit_answers


@pytest.mark.parametrize("name", GAMBIT_GAMES)
def test_reads_gambit_files_as_gambit_does(name):
    game = load_game(GAMBIT_DIR / f"{name}.nfg")
    answers = gambit_answers(name)
    assert list(game.players) == answers["players"]
    assert list(game.shape) == answers["shape"]
    if answers["strategies"]:
        assert [list(s) for s in game.strategies] == answers["strategies"]
    # Gambit's payoffs[p][i1]...[iN]; ours are costs[i1, ..., iN, p] = -payoff
    payoffs = np.moveaxis(np.array(answers["payoffs_float"]), 0, -1)
    np.testing.assert_array_equal(game.costs, -payoffs)


@pytest.mark.parametrize("name", GAMBIT_GAMES)
@pytest.mark.parametrize("version", ["payoff", "outcome"])
def test_writer_round_trips_gambit_files(name, version):
    game = load_game(GAMBIT_DIR / f"{name}.nfg")
    again = loads_nfg(dumps_nfg(game, version=version))
    np.testing.assert_array_equal(again.costs, game.costs)
    assert again.players == game.players and again.title == game.title
    if version == "outcome":
        assert again.strategies == game.strategies


def test_player_one_varies_fastest():
    game = loads_nfg('NFG 1 R "t" { "A" "B" } { 2 2 }\n\n1 10 2 20 3 30 4 40\n')
    # profile (1,1) -> 1 10; (2,1) -> 2 20; (1,2) -> 3 30; (2,2) -> 4 40 (payoffs)
    assert game.costs[1, 0].tolist() == [-2.0, -20.0]
    assert game.costs[0, 1].tolist() == [-3.0, -30.0]


def test_numbers_gambit_accepts():
    game = loads_nfg('NFG 1 D "t" { "A" } { 4 }\n.5 -0.25 1e-3 3/4\n')
    assert game.costs[:, 0].tolist() == [-0.5, 0.25, -0.001, -0.75]


def test_outcome_version_null_outcome_and_commas():
    text = 'NFG 1 R "t" { "A" "B" }\n{ { "x" "y" } { "u" } }\n"c"\n{ { "o1" 1, 2 } { "o2" 3 4 } }\n0 2\n'
    game = loads_nfg(text)
    assert game.costs[:, 0].tolist() == [[0.0, 0.0], [-3.0, -4.0]]
    assert game.comment == "c"


def test_escaped_quotes_in_names_round_trip():
    game = MetaGame(np.zeros((1, 1, 2)), [['say "hi"'], ["back\\slash"]], ['P "1"', "P2"], 'a "title"')
    again = loads_nfg(dumps_nfg(game))
    assert again == game


@pytest.mark.parametrize(
    "text, message",
    [
        ("", "the file is empty"),
        ("EFG 2 R", "not a Gambit .nfg file"),
        ('NFG 1 R "t" { "A" } { 2 }\n1\n', "file ends where payoff 2 of 2"),
        ('NFG 1 R "t" { "A" } { 2 }\n1 x\n', "row 2: expected payoff 2 of 2"),
        ('NFG 1 R "t" { "A" } { 1 }\n1 2\n', "unexpected '2' after the last profile"),
        ('NFG 1 R "t" { "A" } { 1 }\n1/0\n', "'1/0' is not a valid number"),
        ('NFG 1 R "t" { "A" } { { "x" } }\n{ { "o" 1 } }\n2\n', "outcome index '2' is not between 0 and 1"),
        ('NFG 1 R "t { "A" } { 1 }\n1\n', "unterminated string"),
        ('NFG 2 R "t" { "A" } { 1 }\n1\n', "unsupported .nfg version"),
    ],
)
def test_malformed_files_get_a_clear_error(text, message):
    with pytest.raises(GameFormatError, match=r"g\.nfg") as error:
        loads_nfg(text, source="g.nfg")
    assert message in str(error.value)


@settings(max_examples=50, deadline=None)
@given(shape=st.lists(st.integers(1, 3), min_size=1, max_size=3), seed=st.integers(0, 2**32 - 1))
def test_nfg_round_trip_is_exact(shape, seed):
    n = len(shape)
    rng = np.random.default_rng(seed)
    costs = rng.normal(size=tuple(shape) + (n,)) * 10.0 ** rng.integers(-8, 8)
    game = MetaGame(costs, [[f"s{k}" for k in range(s)] for s in shape])
    for version in ("payoff", "outcome"):
        again = loads_nfg(dumps_nfg(game, version=version))
        np.testing.assert_array_equal(again.costs, game.costs)


@pytest.mark.parametrize(
    ("number", "message"),
    [
        ("1e400/1", r"'1e400/1' is not a valid number \(beyond the range of a float"),
        ("1" + "0" * 400 + "/1", r"'10000.*\.\.\.' is not a valid number \(beyond the range of a float"),
        ("1/0", r"'1/0' is not a valid number \(it divides by zero\)"),
    ],
)
def test_a_number_beyond_a_float_is_refused_with_its_row(number, message):
    # Fraction -> float raised OverflowError (a traceback) for these
    text = 'NFG 1 R "" { "1" "2" } { 1 1 }\n""\n' + number + " 2\n"
    with pytest.raises(GameFormatError, match="row 3: " + message):
        loads_nfg(text)
