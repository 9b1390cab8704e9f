"""Every exact solver against Gambit's answers on the games in tests/data/gambit."""

import numpy as np
import pytest

from egta_core.formats import load_game
from egta_core.plugins.host import load_plugins
from egta_core.solving import run_solver
from egtakit_solvers.vertex_enumeration import is_degenerate
from tests.conftest import GAMBIT_DIR, GAMBIT_GAMES, gambit_answers

HOST = load_plugins(strict=True)
TWO_PLAYER = [g for g in GAMBIT_GAMES if gambit_answers(g)["enummixed"] is not None]


def points(answer_list):
    return [np.concatenate([np.array(p, dtype=float) for p in answer["float"]]) for answer in answer_list]


def same_set(found, expected, tol=1e-6):
    covered = all(any(np.abs(a - b).max() <= tol for b in found) for a in expected)
    extra = [b for b in found if not any(np.abs(a - b).max() <= tol for a in expected)]
    return covered, extra


def found_points(result):
    return [np.concatenate(e.strategies) for e in result.equilibria]


@pytest.mark.parametrize("name", GAMBIT_GAMES)
def test_pure_equilibria_match_gambit_enumpure(name):
    result = run_solver(HOST.solver("pure-equilibria"), load_game(GAMBIT_DIR / f"{name}.nfg"))
    covered, extra = same_set(found_points(result), points(gambit_answers(name)["enumpure"]))
    assert covered and not extra
    assert len(result.equilibria) == len({tuple(p) for p in map(tuple, points(gambit_answers(name)["enumpure"]))})


#: nashpy's own enumerations take ~15 s each on this 8x8 role-sequence game; our adapters to them are
#: checked on every other game (egtakit's solvers on all of them)
SLOW_FOR_NASHPY = {"roleseq_8x8"}


@pytest.mark.parametrize(
    ("name", "solver"),
    [(name, "vertex-enumeration") for name in TWO_PLAYER]
    + [(name, "nashpy-vertex-enumeration") for name in TWO_PLAYER if name not in SLOW_FOR_NASHPY],
)
def test_vertex_enumeration_matches_gambit_enummixed_exactly(name, solver):
    result = run_solver(HOST.solver(solver), load_game(GAMBIT_DIR / f"{name}.nfg"), time_limit=60)
    covered, extra = same_set(found_points(result), points(gambit_answers(name)["enummixed"]))
    assert covered, "missed one of Gambit's extreme equilibria"
    assert not extra, f"found {len(extra)} points Gambit does not list"
    assert all(e.regret <= 1e-9 for e in result.equilibria)


@pytest.mark.parametrize("name", [name for name in TWO_PLAYER if name not in SLOW_FOR_NASHPY])
def test_nashpy_support_enumeration_is_right_or_says_the_game_is_degenerate(name):
    game = load_game(GAMBIT_DIR / f"{name}.nfg")
    result = run_solver(HOST.solver("nashpy-support-enumeration"), game, time_limit=60)
    expected = points(gambit_answers(name)["enummixed"])
    covered, _ = same_set(found_points(result), expected)
    assert all(e.regret <= 1e-9 for e in result.equilibria)
    # every equilibrium it reports is one of Gambit's extreme points or inside a component
    if not covered:
        assert is_degenerate(game) or any("degenerate" in n for n in result.notes)


@pytest.mark.parametrize("name", [g for g in GAMBIT_GAMES if g not in TWO_PLAYER])
@pytest.mark.parametrize("solver", ["replicator-dynamics", "fictitious-play", "regret-matching"])
def test_n_player_dynamics_land_on_gambit_equilibria(name, solver):
    game = load_game(GAMBIT_DIR / f"{name}.nfg")
    result = run_solver(HOST.solver(solver), game, seed=0)
    assert result.converged
    assert all(e.regret <= 1e-6 for e in result.equilibria)
    expected = points(gambit_answers(name)["enumpoly"])
    # enumpoly lists isolated equilibria only; this game also has a segment of them
    # (player 1 is indifferent at profile (*, 3, 4)), which the dynamics may land on.
    matches = [any(np.abs(p - e).max() <= 1e-5 for e in expected) for p in found_points(result)]
    assert any(matches)


def test_degeneracy_check_agrees_with_the_games():
    assert is_degenerate(load_game(GAMBIT_DIR / "degenerate_rational_3x3.nfg"))
    assert not is_degenerate(load_game(GAMBIT_DIR / "bos_2x2.nfg"))


def test_vertex_enumeration_on_a_random_nondegenerate_game_agrees_with_nashpy():
    from egta_core.games.metagame import MetaGame

    game = MetaGame(np.random.default_rng(11).normal(size=(5, 5, 2)))
    ours = run_solver(HOST.solver("vertex-enumeration"), game)
    theirs = run_solver(HOST.solver("nashpy-support-enumeration"), game)
    covered, extra = same_set(found_points(ours), found_points(theirs))
    assert covered and not extra
    assert len(ours.equilibria) % 2 == 1


def test_vertex_enumeration_at_its_time_limit_returns_what_it_found_marked_incomplete():
    from egta_core.games.metagame import MetaGame

    game = MetaGame(np.random.default_rng([20261212, 20]).normal(size=(20, 20, 2)))  # > 10^6 bases: minutes
    result = run_solver(HOST.solver("vertex-enumeration"), game, time_limit=0.3)
    assert result.status == "not-converged" and any(n.startswith("incomplete") for n in result.notes)
    assert result.equilibria and all(e.regret <= 1e-9 * game.cost_scale for e in result.equilibria)
    assert result.seconds < 3


def _every_basis_vertex(tight):
    """Reference: the non-zero vertices of {z >= 0, tight^T z <= 1} from every square basis (no walk)."""
    import itertools

    k, rows = tight.shape
    found = []
    for size in range(1, min(k, rows) + 1):
        for support in itertools.combinations(range(k), size):
            for columns in itertools.combinations(range(rows), size):
                matrix = tight[np.ix_(support, columns)].T
                if abs(np.linalg.det(matrix)) < 1e-12:
                    continue
                z = np.zeros(k)
                z[list(support)] = np.linalg.solve(matrix, np.ones(size))
                if (z >= -1e-9).all() and (z @ tight <= 1 + 1e-9).all():
                    found.append(np.clip(z, 0, None))
    return found


@pytest.mark.parametrize("seed", range(12))
def test_the_walk_reaches_every_vertex_of_tied_cost_games(seed):
    """Degenerate games (integer costs in 0..2, many ties): the lexicographic walk finds every vertex that
    enumerating every basis finds, and the equilibria contain nashpy vertex enumeration's."""
    import nashpy

    from egta_core.games.metagame import MetaGame
    from egtakit_solvers import vertex_enumeration as ve

    rng = np.random.default_rng([77, seed])
    game = MetaGame(rng.integers(0, 3, size=(4, 5, 2)).astype(float))
    payoffs = game.payoffs
    for tight in (ve._rescale(payoffs[..., 1]), ve._rescale(payoffs[..., 0]).T):
        walk = ve._Walk(tight, ve.MAX_BASES)
        while not walk.done:
            walk.advance(ve.SLICE)
        walked = walk.vertices()
        for vertex in _every_basis_vertex(tight):
            assert np.abs(walked - vertex).max(axis=1).min() <= 1e-9
    ours = found_points(run_solver(HOST.solver("vertex-enumeration"), game))
    theirs = [np.concatenate(e) for e in nashpy.Game(payoffs[..., 0], payoffs[..., 1]).vertex_enumeration()]
    assert all(min(np.abs(a - b).max() for b in ours) <= 1e-6 for a in theirs)


def test_the_plain_python_walk_gives_the_same_vertices():
    from egtakit_solvers import vertex_enumeration as ve

    if not ve.COMPILED:
        pytest.skip("numba not installed: only the plain path exists")
    tight = ve._rescale(np.random.default_rng(5).normal(size=(5, 6)))
    compiled = ve._Walk(tight, ve.MAX_BASES)
    compiled.advance(10_000)
    plain = ve._Walk(tight, ve.MAX_BASES)
    state = ve._walk.py_func(
        plain.tight,
        plain.bases,
        plain.keys,
        plain.points,
        plain.table,
        1,
        0,
        10_000,
        10**6,
        plain.ring,
        plain.owner,
        plain.depth,
    )
    assert state[4] == compiled.count and np.array_equal(state[2][: state[5]], compiled.points[: compiled.head])
