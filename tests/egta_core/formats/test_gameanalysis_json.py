"""gameanalysis's JSON game format: reading its files, writing files it would read, clear errors."""

import json
from pathlib import Path

import numpy as np
import pytest

from egta_core.errors import GameFormatError
from egta_core.formats import load_game, loads_json, save_game
from egta_core.formats.gameanalysis_json import dumps_gameanalysis, is_sample_game
from egta_core.games.metagame import MetaGame
from egta_core.games.role_symmetric import RoleSymmetricGame

DATA = Path(__file__).parents[2] / "data" / "gameanalysis"


def as_sets(document):
    """A gameanalysis document's profiles as a set of canonical (role, strategy, count, payoff) tuples."""
    return {
        tuple(sorted((role, s, c, round(p, 9)) for role, entries in profile.items() for s, c, p in entries))
        for profile in document["profiles"]
    }


@pytest.mark.parametrize("name", ["sym_6p_3s", "rs_4p3s_3p2s", "rs_5p2s_5p3s.dpr5x5", "sym_10p_4s.hr2"])
def test_reference_files_read_and_write_back_the_same_profiles(name, tmp_path):
    original = json.loads((DATA / f"{name}.json").read_text())
    game = load_game(DATA / f"{name}.json")
    assert isinstance(game, RoleSymmetricGame)
    assert list(game.roles) == list(original["players"])
    assert dict(zip(game.roles, game.role_players, strict=True)) == original["players"]
    save_game(game, tmp_path / "out.json")
    written = json.loads((tmp_path / "out.json").read_text())
    assert written["type"] == "game.1" and written["players"] == original["players"]
    assert as_sets(written) == as_sets(original)
    assert load_game(tmp_path / "out.json") == game


def test_a_sample_game_reads_as_the_mean_of_its_samples():
    path = DATA / "samples_4p_3s.json"
    document = json.loads(path.read_text())
    game = load_game(path)
    assert is_sample_game(path) and not is_sample_game(DATA / "sym_6p_3s.json")
    first = document["profiles"][0]["r0"]
    row = game.profile_indices([game.count_profile({"r0": {s: c for s, c, _ in first}})])[0]
    for label, _, samples in first:
        column = game.strategies[0].index(label)
        assert game.costs[row, column] == pytest.approx(-np.mean(samples))


def test_the_sample_games_mean_equilibria_match_gameanalysis():
    index = json.loads((DATA / "INDEX.json").read_text())
    expected = next(e for e in index if e["name"] == "samples_4p_3s")["mean_game_pure_equilibria"]
    game = load_game(DATA / "samples_4p_3s.json")
    got = [game.count_dict(p) for p in game.pure_equilibria()]
    assert sorted(map(str, got)) == sorted(map(str, expected))


def test_missing_profiles_are_left_out_when_writing():
    game = RoleSymmetricGame(["all"], [2], [["a", "b"]], counts=[[2, 0], [1, 1]], costs=[[1.0, 0.0], [2.0, 3.0]])
    document = json.loads(dumps_gameanalysis(game))
    assert len(document["profiles"]) == 2
    assert document["profiles"][1] == {"all": [["a", 1, -2.0], ["b", 1, -3.0]]}


def base():
    return {
        "players": {"all": 2},
        "strategies": {"all": ["a", "b"]},
        "profiles": [{"all": [["a", 2, 1.0]]}],
        "type": "game.1",
    }


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (lambda d: d["profiles"][0]["all"].append(["c", 0, 1.0]), "profile 0: role 'all' has no strategy 'c'"),
        (lambda d: d["profiles"][0].update({"x": []}), "profile 0: unknown role 'x'"),
        (lambda d: d["profiles"][0]["all"][0].__setitem__(1, 2.5), "count 2.5"),
        (lambda d: d["profiles"][0]["all"][0].__setitem__(2, "high"), "payoff 'high' is not a finite number"),
        (lambda d: d["profiles"][0]["all"][0].__setitem__(1, 3), "role 'all' has 2 players, the counts give 3"),
        (lambda d: d["players"].update({"all": 0}), "player count 0"),
        (lambda d: d.update({"type": "matrix.1"}), "unsupported gameanalysis type"),
        (lambda d: d["profiles"][0]["all"].append(["a", 0, 1.0]), "listed twice"),
    ],
)
def test_bad_documents_are_refused_naming_the_profile(change, message):
    document = base()
    change(document)
    with pytest.raises(GameFormatError, match=message) as error:
        loads_json(json.dumps(document), source="g.json")
    assert str(error.value).startswith("g.json: ")


def test_egtakit_json_still_reads_as_a_normal_form_game(tmp_path):
    game = MetaGame(np.zeros((2, 2, 2)))
    save_game(game, tmp_path / "g.json")
    assert load_game(tmp_path / "g.json") == game


def _sample_game(payoff, count=2):
    return json.dumps(
        {
            "type": "samplegame.1",
            "players": {"r": 2},
            "strategies": {"r": ["a", "b"]},
            "profiles": [{"r": [["a", count, payoff]]}],
        }
    )


def test_sample_lists_are_flat_lists_of_numbers():
    # [[1, 3], [5]] was read as the mean of means (-3.5, not -3); 900 levels deep was a RecursionError
    with pytest.raises(GameFormatError, match=r"payoff sample \[1, 3\] is not a number \(samples are a flat list"):
        loads_json(_sample_game([[1, 3], [5]]))
    deep: object = 1.0
    for _ in range(900):
        deep = [deep]
    with pytest.raises(GameFormatError, match="is not a number"):
        loads_json(_sample_game(deep))
    with pytest.raises(GameFormatError, match="payoff sample None is not a number"):
        loads_json(_sample_game([1.0, None]))
    game = loads_json(_sample_game([1, 3, 5]))
    assert game.costs[0, 0] == -3.0


def test_a_count_beyond_the_role_is_refused_not_overflowed():
    with pytest.raises(GameFormatError, match=r"role 'r' has 2 players, the counts give 1180591620717411303424"):
        loads_json(_sample_game(1.0, count=2**70))
