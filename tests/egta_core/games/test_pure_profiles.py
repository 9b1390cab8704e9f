"""The pure-profile scorer: the compiled kernel and the numpy path give the same numbers."""

from __future__ import annotations

import numpy as np
import pytest

from egta_core.errors import InvalidProfileError
from egta_core.games.metagame import MetaGame
from egta_core.games.pure_profiles import compiled_kernel, flat_strides, score_rows
from egta_core.jit import COMPILED

SHAPES = [(5,), (4, 3), (2, 3, 4), (3, 2, 2, 3), (2, 2, 2, 2, 2)]


def _rows(rng: np.random.Generator, shape: tuple[int, ...], count: int) -> np.ndarray:
    return np.stack([rng.integers(0, n, size=count) for n in shape], axis=1)


def test_flat_strides_are_row_major():
    for shape in SHAPES:
        strides = flat_strides(shape)
        expected = [int(np.prod(shape[i + 1 :])) for i in range(len(shape))]
        assert strides.tolist() == expected and strides.dtype == np.int64


@pytest.mark.parametrize("shape", SHAPES)
def test_numpy_path_matches_the_definition(shape):
    rng = np.random.default_rng(3)
    costs = rng.integers(0, 4, size=(*shape, len(shape))).astype(float)  # many ties
    game = MetaGame(costs)
    rows = _rows(rng, shape, 20)
    status, own, regrets, worst = score_rows(game.costs, game.flat_strides, rows, compiled=False)
    assert status.tolist() == [0] * len(rows)
    for k, row in enumerate(rows.tolist()):
        np.testing.assert_array_equal(own[k], costs[tuple(row)])
        np.testing.assert_allclose(regrets[k], game.player_regrets(tuple(row)), rtol=0, atol=0)
        assert worst[k] == regrets[k].max()


@pytest.mark.skipif(not COMPILED, reason="numba is not installed")
@pytest.mark.parametrize("shape", SHAPES)
def test_compiled_kernel_equals_numpy_path(shape):
    rng = np.random.default_rng(5)
    for costs in (
        rng.normal(size=(*shape, len(shape))),
        rng.integers(0, 3, size=(*shape, len(shape))).astype(float),
        np.where(rng.random((*shape, len(shape))) < 0.2, np.inf, rng.normal(size=(*shape, len(shape)))),
    ):
        rows = _rows(rng, shape, 30)
        rows[::7, 0] = [-1, shape[0], 10**12, -(10**12), 0][: len(rows[::7])]  # some out of range
        rows[-3:] = rows[:3]  # some repeats
        for merge in (False, True):
            plain = score_rows(costs, flat_strides(shape), rows, merge=merge, compiled=False)
            fast = score_rows(costs, flat_strides(shape), rows, merge=merge, compiled=True)
            for a, b in zip(plain, fast, strict=True):
                assert a.dtype == b.dtype
                np.testing.assert_array_equal(a, b)  # identical, infinities and their NaN regrets included


NUMBA = pytest.mark.skipif(not COMPILED, reason="numba is not installed")


@pytest.mark.parametrize("compiled", [False, pytest.param(True, marks=NUMBA)])
def test_status_marks_out_of_range_and_repeated_rows(compiled):
    game = MetaGame(np.arange(2 * 3 * 2, dtype=float).reshape(2, 3, 2))
    rows = np.array([[0, 1], [2, 0], [0, 1], [1, -1], [1, 2], [1, 2], [0, 1]])
    status, own, regrets, worst = score_rows(game.costs, game.flat_strides, rows, merge=True, compiled=compiled)
    assert status.tolist() == [0, 2, 1, 2, 0, 1, 1]
    np.testing.assert_array_equal(own, game.costs[[0, 1], [1, 2]])
    assert worst.tolist() == regrets.max(axis=1).tolist()
    status, own, _, _ = score_rows(game.costs, game.flat_strides, rows, compiled=compiled)
    assert status.tolist() == [0, 2, 0, 2, 0, 0, 0] and len(own) == 5


@pytest.mark.skipif(not COMPILED, reason="numba is not installed")
def test_compiled_kernel_is_used_once_numba_is_loaded():
    import numba  # noqa: F401

    assert compiled_kernel() is not None


def test_no_rows():
    game = MetaGame(np.zeros((2, 3, 2)))
    for compiled in (False, None):
        for merge in (False, True):
            status, own, regrets, worst = score_rows(
                game.costs, game.flat_strides, np.empty((0, 2), dtype=int), merge=merge, compiled=compiled
            )
            assert status.shape == worst.shape == (0,) and own.shape == regrets.shape == (0, 2)


def test_pure_scores_refuses_bad_rows_by_name():
    game = MetaGame(np.zeros((2, 3, 2)))
    with pytest.raises(InvalidProfileError, match="outside the game's \\[2, 3\\]"):
        game.pure_scores(np.array([[0, 3]]))
    with pytest.raises(InvalidProfileError, match="outside"):
        game.pure_scores(np.array([[-1, 0]]))
    with pytest.raises(InvalidProfileError, match="integers of shape \\(K, 2\\)"):
        game.pure_scores(np.array([[0.0, 1.0]]))
    with pytest.raises(InvalidProfileError, match="integers of shape"):
        game.pure_scores(np.array([0, 1]))
