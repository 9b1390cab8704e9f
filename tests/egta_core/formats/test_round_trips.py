"""Everything egtakit writes it reads back to an equal game, in every format, with hostile labels."""

from __future__ import annotations

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from egta_core.formats import load_game, save_game
from egta_core.games.metagame import MetaGame

#: Characters that broke files before: CR, LF, quotes, commas, '>' (the role separator), backslashes.
HOSTILE = "ab\r\n\"',>\\ :;{}"
labels = st.text(alphabet=HOSTILE, min_size=1, max_size=6)
numbers = st.sampled_from([0.0, -0.0, 1.5, -2.25, 1e-300, -1e300, 123456789.125, 0.1])


@st.composite
def games(draw, allow_missing: bool):
    players = draw(st.integers(1, 3))
    shape = draw(st.lists(st.integers(1, 3), min_size=players, max_size=players))
    strategies = [draw(st.lists(labels, min_size=n, max_size=n, unique=True)) for n in shape]
    names = draw(st.lists(labels, min_size=players, max_size=players, unique=True))
    costs = np.array(
        draw(st.lists(numbers, min_size=int(np.prod(shape)) * players, max_size=int(np.prod(shape)) * players))
    )
    costs = costs.reshape(tuple(shape) + (players,))
    if allow_missing and np.prod(shape) > 1 and draw(st.booleans()):
        costs[(0,) * players] = np.nan
    title = draw(st.text(alphabet=HOSTILE, max_size=8))
    return MetaGame(costs, strategies, names, title)


def _same(a: MetaGame, b: MetaGame, *, title: bool = True) -> bool:
    return (
        a.players == b.players
        and a.strategies == b.strategies
        and (not title or a.title == b.title)
        and np.array_equal(a.costs, b.costs, equal_nan=True)
        and bool((np.signbit(a.costs) == np.signbit(b.costs)).all())  # -0.0 stays -0.0
    )


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(game=games(allow_missing=True))
def test_csv_and_json_round_trip_hostile_labels_and_missing_profiles(game, tmp_path_factory):
    folder = tmp_path_factory.mktemp("rt")
    save_game(game, folder / "g.json")
    assert _same(load_game(folder / "g.json"), game)
    save_game(game, folder / "g.csv")
    assert _same(load_game(folder / "g.csv"), game, title=False)  # a CSV table has no title (the file name is used)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(game=games(allow_missing=False))
def test_nfg_round_trips_hostile_labels_and_signed_zeros(game, tmp_path_factory):
    folder = tmp_path_factory.mktemp("rt")
    save_game(game, folder / "g.nfg")
    assert _same(load_game(folder / "g.nfg"), game)
