"""DPR and HR: gameanalysis's reduced games where the division is exact, refusal elsewhere, and the
property that defines each (a game whose costs depend only on strategy fractions reduces to the
same game with fewer players)."""

import json
import math
from pathlib import Path

import numpy as np
import pytest

from egta_core.formats import load_game
from egta_core.games.reductions import ReductionError, expand_counts, full_profiles_needed, reduce_game
from egta_core.games.role_symmetric import RoleSymmetricGame

DATA = Path(__file__).parents[2] / "data" / "gameanalysis"
GAMES = ["sym_6p_3s", "sym_10p_4s", "rs_4p3s_3p2s", "rs_5p2s_5p3s"]


def exact(kind, full_players, reduced):
    many_roles = len(full_players) > 1
    for big, small in zip(full_players, reduced, strict=True):
        if kind == "hr" and big % small:
            return False
        if kind == "dpr":
            if big > 1 and small == 1:
                return False
            if small > 1 and (big - 1) % (small - 1):
                return False
            if many_roles and big % small:
                return False
    return True


def reference_reductions():
    cases = []
    for name in GAMES:
        answers = json.loads((DATA / f"{name}.answers.json").read_text())
        for entry in answers["reductions"]:
            cases.append(pytest.param(name, entry, id=f"{name}-{entry['kind']}{entry['players']}"))
    return cases


@pytest.mark.parametrize(("name", "entry"), reference_reductions())
def test_exact_reductions_equal_gameanalysis_and_the_others_are_refused(name, entry):
    game = load_game(DATA / f"{name}.json")
    kind, players = entry["kind"], entry["players"]
    if not exact(kind, game.role_players, players):
        with pytest.raises(ReductionError, match=r"not exact|undefined"):
            reduce_game(game, kind, players)
        with pytest.raises(ReductionError):
            full_profiles_needed(game, kind, players)
        return
    reduced = reduce_game(game, kind, players)
    theirs = load_game(DATA / entry["file"])
    assert reduced.role_players == theirs.role_players == tuple(players)
    assert reduced.strategies == theirs.strategies
    np.testing.assert_array_equal(reduced.missing, theirs.missing)
    np.testing.assert_allclose(reduced.costs, theirs.costs, atol=1e-12, equal_nan=True)
    assert reduced.num_known_profiles == entry["reduced_profiles"]
    assert len(full_profiles_needed(game, kind, players)) == entry["full_profiles_needed"]


def test_the_reference_files_cover_both_exact_and_refused_cases():
    outcomes = set()
    for param in reference_reductions():
        name, entry = param.values
        outcomes.add(exact(entry["kind"], load_game(DATA / f"{name}.json").role_players, entry["players"]))
    assert outcomes == {True, False}


def fraction_game(players, strategies, *, include_self, seed=0):
    """A game whose cost of strategy s is a fixed function of the fractions of strategies played.

    ``include_self=False``: fractions among the *other* players of one's role (and all players of
    other roles) — what DPR preserves. ``True``: fractions among all players — what HR preserves.
    """
    roles = [f"r{k}" for k in range(len(players))]
    labels = [[f"r{k}s{j}" for j in range(s)] for k, s in enumerate(strategies)]
    shell = RoleSymmetricGame(roles, players, labels)
    rng = np.random.default_rng(seed)
    width = shell.num_strategies
    weights = rng.normal(size=(width, width))
    squares = rng.normal(size=(width, width))
    role = np.repeat(np.arange(len(players)), strategies)
    costs = np.full(shell.counts.shape, np.nan)
    for p, row in enumerate(shell.counts):
        for s in np.flatnonzero(row):
            others = row.astype(float).copy()
            sizes = np.array(players, dtype=float)[role]
            if not include_self:
                others[s] -= 1
                own = role == role[s]
                sizes = np.where(own, sizes - 1, sizes)
            fractions = np.divide(others, sizes, out=np.zeros(width), where=sizes > 0)
            costs[p, s] = weights[s] @ fractions + squares[s] @ fractions**2
    return RoleSymmetricGame(roles, players, labels, shell.counts, costs)


@pytest.mark.parametrize(
    ("players", "strategies", "reduced"),
    [([10], [3], [4]), ([9], [4], [3]), ([7], [2], [3]), ([4, 9], [2, 3], [2, 3]), ([6, 4], [3, 2], [2, 2])],
)
def test_dpr_of_a_fraction_game_is_the_same_fraction_game_with_fewer_players(players, strategies, reduced):
    full = fraction_game(players, strategies, include_self=False)
    expected = fraction_game(reduced, strategies, include_self=False)
    got = reduce_game(full, "dpr", reduced)
    np.testing.assert_allclose(got.costs, expected.costs, atol=1e-12, equal_nan=True)


@pytest.mark.parametrize(
    ("players", "strategies", "reduced"), [([10], [3], [5]), ([12], [3], [4]), ([4, 6], [2, 3], [2, 3])]
)
def test_hr_of_a_fraction_game_is_the_same_fraction_game_with_fewer_players(players, strategies, reduced):
    full = fraction_game(players, strategies, include_self=True)
    expected = fraction_game(reduced, strategies, include_self=True)
    got = reduce_game(full, "hr", reduced)
    np.testing.assert_allclose(got.costs, expected.costs, atol=1e-12, equal_nan=True)


@pytest.mark.parametrize(("players", "strategies", "reduced"), [(10, 3, 2), (10, 3, 4), (13, 4, 5), (13, 2, 4)])
def test_one_role_dpr_needs_s_times_a_binomial_full_profiles_whatever_n(players, strategies, reduced):
    full = fraction_game([players], [strategies], include_self=False)
    needed = full_profiles_needed(full, "dpr", [reduced])
    assert len(needed) == strategies * math.comb(reduced + strategies - 2, reduced - 1)
    assert len(needed) < full.num_profiles


def test_a_game_holding_only_the_needed_profiles_reduces_to_the_same_game():
    full = fraction_game([9, 4], [3, 2], include_self=False, seed=2)
    needed = full_profiles_needed(full, "dpr", [3, 2])
    rows = full.profile_indices(needed)
    partial = RoleSymmetricGame(full.roles, full.role_players, full.strategies, needed, full.costs[rows])
    assert not partial.is_complete
    assert reduce_game(partial, "dpr", [3, 2]) == reduce_game(full, "dpr", [3, 2])


def test_missing_source_profiles_make_reduced_profiles_missing():
    full = fraction_game([6], [2], include_self=False)
    keep = full.counts[1:]  # drop everyone-on-the-first-strategy
    partial = RoleSymmetricGame(full.roles, full.role_players, full.strategies, keep, full.costs[1:])
    reduced = reduce_game(partial, "hr", [3])
    assert reduced.missing.tolist() == [True, False, False, False]


@pytest.mark.parametrize(
    ("kind", "reduced", "message"),
    [
        ("dpr", [3], r"from 6 to 3 players is not exact \(5/2"),
        ("hr", [4], r"from 6 to 4 players is not exact \(6/4"),
        ("dpr", [1], "undefined"),
        ("hr", [7], "between 1 and 6"),
        ("hr", [2, 2], "one reduced player count per role"),
        ("xx", [2], "unknown reduction"),
    ],
)
def test_refusals_name_the_division(kind, reduced, message):
    game = fraction_game([6], [2], include_self=False)
    with pytest.raises(ReductionError, match=message):
        reduce_game(game, kind, reduced)


def test_expanding_a_reduced_count_profile():
    game = fraction_game([10], [3], include_self=False)
    assert expand_counts(game, np.array([1, 1, 0])).tolist() == [5, 5, 0]
    assert expand_counts(game, np.array([3, 1, 0])) is None  # 7.5 players
