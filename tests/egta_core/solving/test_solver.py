import dataclasses
import time

import numpy as np
import pytest

from egta_core.errors import EgtaError
from egta_core.games.metagame import MetaGame
from egta_core.solving import Equilibrium, SolverOutput, deduplicate, run_solver, run_solvers, score_profile
from tests.conftest import matching_pennies, prisoners_dilemma


class FixedAnswer:
    """A fake solver that returns what it is told to."""

    name = "fixed"
    summary = "returns fixed profiles"
    requirement = "any game"
    checks_deadline = True

    def __init__(self, profiles, converged=True):
        self.profiles = profiles
        self.converged = converged

    def supports(self, game):
        return True

    def solve(self, game, *, seed, deadline):
        return SolverOutput([[np.array(p, float) for p in prof] for prof in self.profiles], self.converged)


class Sleeper(FixedAnswer):
    name = "sleeper"
    checks_deadline = False

    def solve(self, game, *, seed, deadline):
        time.sleep(30)


class Crasher(FixedAnswer):
    name = "crasher"

    def solve(self, game, *, seed, deadline):
        raise ZeroDivisionError("a bug in a plugin")


def test_core_scores_every_profile_itself(pd_game):
    result = run_solver(FixedAnswer([[[0, 1], [0, 1]]]), pd_game)
    assert result.status == "ok" and result.converged
    e = result.equilibria[0]
    assert e.regret == 0.0 and e.costs.tolist() == [2.0, 2.0]


def test_a_claimed_equilibrium_that_is_not_one_is_reported(pd_game):
    result = run_solver(FixedAnswer([[[1, 0], [1, 0]]]), pd_game)
    assert not result.converged and result.status == "not-converged"
    assert result.equilibria[0].regret == 1.0
    assert "not an equilibrium" in result.notes[-1]


def test_invalid_profile_from_a_solver_is_an_error_not_a_crash(pd_game):
    result = run_solver(FixedAnswer([[[0.7, 0.7], [1, 0]]]), pd_game)
    assert result.status == "error" and "invalid profile" in result.message


def test_solver_that_never_returns_is_stopped_and_reported():
    results = run_solvers([Sleeper([]), FixedAnswer([[[0, 1], [0, 1]]])], prisoners_dilemma(), time_limit=0.5)
    assert results[0].status == "timeout" and "0.5 s" in results[0].message
    assert results[1].status == "ok"  # the others' results still come back


def test_a_crashing_solver_does_not_stop_the_others(pd_game):
    results = run_solvers([Crasher([]), FixedAnswer([[[0, 1], [0, 1]]])], pd_game)
    assert results[0].status == "error" and "ZeroDivisionError" in results[0].message
    assert results[1].status == "ok"


def test_unsupported_game_is_declined_with_the_requirement():
    class TwoPlayerOnly(FixedAnswer):
        requirement = "2 players"

        def supports(self, game):
            return game.num_players == 2

    game = MetaGame(np.zeros((2, 2, 2, 3)))
    result = run_solver(TwoPlayerOnly([]), game)
    assert result.status == "unsupported" and "2 players" in result.message


def test_deduplicate_keeps_the_lowest_regret_member():
    game = matching_pennies()
    near = score_profile(game, [[0.5 + 1e-8, 0.5 - 1e-8], [0.5, 0.5]])
    exact = score_profile(game, [[0.5, 0.5], [0.5, 0.5]])
    far = score_profile(game, [[1, 0], [1, 0]])
    kept = deduplicate([near, far, exact])
    assert len(kept) == 2
    assert kept[0].regret == 0.0 and isinstance(kept[0], Equilibrium)
    assert kept[1] is far


def test_equilibrium_arrays_are_read_only(pd_game):
    e = score_profile(pd_game, (1, 1))
    assert not e.strategies[0].flags.writeable and not e.costs.flags.writeable


def test_solvers_refuse_an_incomplete_game_clearly():
    import pytest

    from egta_core.errors import IncompleteGameError

    costs = np.zeros((2, 2, 2))
    costs[0, 1] = np.nan
    with pytest.raises(IncompleteGameError, match=r"1 of 4 profiles have no costs \(\(1, 2\)\); solver 'fixed'"):
        run_solver(FixedAnswer([]), MetaGame(costs))


def test_scoring_thousands_of_equilibria_stays_under_the_time_limit():
    """An all-zero 40x40 game: every one of its 1600 profiles is an equilibrium (6.5 s before)."""

    import numpy as np

    from egta_core.games.metagame import MetaGame
    from egtakit_solvers.pure_equilibria import PureEquilibria

    result = run_solver(PureEquilibria(), MetaGame(np.zeros((40, 40, 2))), time_limit=1.0)
    assert result.status == "ok" and len(result.equilibria) == 1600  # scored in full, not cut off by the limit


def test_deduplication_merges_near_pure_and_near_mixed_profiles(pd_game):
    import numpy as np

    from egta_core.solving import deduplicate, score_profile

    profiles = [
        [np.array([0.0, 1.0]), np.array([0.0, 1.0])],
        [np.array([1e-8, 1 - 1e-8]), np.array([0.0, 1.0])],  # within 1e-6 of the first
        [np.array([0.5, 0.5]), np.array([0.5, 0.5])],
        [np.array([0.5 + 1e-8, 0.5 - 1e-8]), np.array([0.5, 0.5])],
        [np.array([0.5 + 1e-3, 0.5 - 1e-3]), np.array([0.5, 0.5])],  # a different one
    ]
    kept = deduplicate([score_profile(pd_game, p) for p in profiles])
    assert len(kept) == 3


def test_an_invalid_profile_is_dropped_with_a_note_naming_the_solver(pd_game):
    answer = FixedAnswer([[[1.0001, -1e-4], [0, 1]], [[0, 1], [0, 1]], [[0.5, 0.5 + 2e-9], [0, 1]]])
    result = run_solver(answer, pd_game)
    assert [e.pure_profile() for e in result.equilibria] == [(1, 1)]
    note = result.notes[-1]
    assert note.startswith(f"{answer.name} returned 2 invalid profile(s), dropped")
    assert "probability -0.0001 < 0" in note and "sum to 1.000000002" in note
    tiny = run_solver(FixedAnswer([[[1 + 1e-13, -1e-13], [0, 1]]]), pd_game)  # within 1e-12: kept
    assert len(tiny.equilibria) == 1 and not any("invalid" in n for n in tiny.notes)


@pytest.mark.parametrize("shape", [(5, 7), (3, 4, 5), (4, 4, 4, 4)])
def test_batched_scoring_equals_one_at_a_time(shape):
    from egta_core.games.metagame import MetaGame
    from egta_core.solving import score_profile, score_profiles

    rng = np.random.default_rng(len(shape))
    game = MetaGame(rng.uniform(-5, 5, size=(*shape, len(shape))))
    profiles = [[rng.dirichlet(np.ones(n)) for n in shape] for _ in range(20)]
    profiles += [[np.eye(n)[rng.integers(n)] for n in shape] for _ in range(20)]
    for batched, single in zip(score_profiles(game, profiles), [score_profile(game, p) for p in profiles], strict=True):
        np.testing.assert_allclose(batched.costs, single.costs, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(batched.player_regrets, single.player_regrets, rtol=1e-12, atol=1e-12)
        assert batched.concept_gap == pytest.approx(single.concept_gap, abs=1e-12)


def test_many_mixed_duplicates_merge_through_the_tree():
    from egta_core.games.metagame import MetaGame
    from egta_core.solving import deduplicate, score_profiles

    rng = np.random.default_rng(0)
    game = MetaGame(rng.uniform(size=(6, 6, 2)))
    centres = [[rng.dirichlet(np.ones(6)), rng.dirichlet(np.ones(6))] for _ in range(50)]
    jittered = [[x + d, y - d] for x, y in centres for d in (0.0, 2e-7, -3e-7)]  # 150 profiles, 50 groups
    merged = deduplicate(score_profiles(game, [[x, y] for x, y in jittered]))
    assert len(merged) == 50


class PureRows(FixedAnswer):
    """A fake solver answering through :attr:`SolverOutput.pure` (rows of strategy indices)."""

    name = "pure-rows"

    def __init__(self, rows, profiles=(), converged=True):
        super().__init__(list(profiles), converged)
        self.rows = rows

    def solve(self, game, *, seed, deadline):
        output = super().solve(game, seed=seed, deadline=deadline)
        output.pure = np.asarray(self.rows)
        return output


def test_pure_rows_are_scored_like_one_hot_profiles():
    rng = np.random.default_rng(4)
    game = MetaGame(rng.normal(size=(3, 4, 2, 3)))
    rows = np.stack([rng.integers(0, n, size=12) for n in game.shape], axis=1)
    by_rows = run_solver(PureRows(rows), game, tolerance=10.0)
    one_hot = [[np.eye(n)[k].tolist() for n, k in zip(game.shape, row, strict=True)] for row in rows]
    by_profiles = run_solver(FixedAnswer(one_hot), game, tolerance=10.0)
    assert len(by_rows.equilibria) == len(by_profiles.equilibria) == len({tuple(r) for r in rows.tolist()})
    for a, b in zip(by_rows.equilibria, by_profiles.equilibria, strict=True):
        assert a.pure_profile() == b.pure_profile()
        assert all(np.array_equal(x, y) for x, y in zip(a.strategies, b.strategies, strict=True))
        np.testing.assert_allclose(a.player_regrets, b.player_regrets, rtol=0, atol=1e-15)
        np.testing.assert_allclose(a.costs, b.costs, rtol=0, atol=0)
        assert a.regret == pytest.approx(b.regret, abs=1e-15) and a.concept_gap == pytest.approx(b.concept_gap)
        assert not a.strategies[0].flags.writeable and not a.costs.flags.writeable


def test_pure_rows_repeated_or_beside_mixtures_are_merged(pd_game):
    result = run_solver(PureRows([[1, 1], [1, 1], [0, 0]]), pd_game)
    assert [e.pure_profile() for e in result.equilibria] == [(1, 1), (0, 0)]
    assert result.status == "not-converged"  # (C, C) has regret 1: the core judges, not the solver
    both = run_solver(PureRows([[1, 1]], profiles=[[[0, 1], [0, 1]], [[0.5, 0.5], [1, 0]]]), pd_game)
    assert sorted(e.pure_profile() for e in both.equilibria if e.is_pure) == [(1, 1)]  # one (D, D), not two
    assert len(both.equilibria) == 2


@pytest.mark.parametrize(
    ("rows", "reason"),
    [
        ([[0, 2], [1, 1]], "pure answer 0: [0, 2] names a strategy outside the game's [2, 2]"),
        ([[-1, 0], [1, 1]], "pure answer 0: [-1, 0] names a strategy outside"),
        ([[0, 5], [9, 0]], "pure answer 0: [0, 5] names a strategy outside"),
        ([[0.5, 1.0]], "not whole strategy indices"),
        ([[1, 1, 1]], "shape (1, 3), not (K, 2)"),
    ],
)
def test_bad_pure_rows_are_dropped_with_a_note(pd_game, rows, reason):
    result = run_solver(PureRows(rows), pd_game)
    if [1, 1] in rows:
        assert [e.pure_profile() for e in result.equilibria] == [(1, 1)]
        assert reason in result.notes[-1] and result.notes[-1].startswith("pure-rows returned 1 invalid")
    else:
        assert result.status == "error" and reason in result.message


def test_pure_scores_match_player_regrets():
    rng = np.random.default_rng(8)
    for shape in [(5,), (4, 3), (2, 3, 4), (3, 2, 2, 3)]:
        game = MetaGame(rng.normal(size=(*shape, len(shape))))
        rows = np.stack([rng.integers(0, n, size=15) for n in shape], axis=1)
        costs, regrets = game.pure_scores(rows)
        for k, row in enumerate(rows.tolist()):
            np.testing.assert_allclose(regrets[k], game.player_regrets(tuple(row)), rtol=0, atol=1e-15)
            np.testing.assert_array_equal(costs[k], game.costs[tuple(row)])


@pytest.mark.parametrize("dtype", [np.int8, np.int32, np.int64, np.uint8, np.uint64])
def test_pure_rows_of_any_integer_type_are_range_checked(pd_game, dtype):
    rows = np.array([[1, 1], [0, 3], [0, 0]], dtype=dtype)
    if np.dtype(dtype).kind == "i":
        rows[1, 0] = -1
    result = run_solver(PureRows(rows), pd_game)
    assert [e.pure_profile() for e in result.equilibria] == [(1, 1), (0, 0)]
    dropped = [note for note in result.notes if "invalid profile(s), dropped" in note]
    assert len(dropped) == 1 and "pure answer 1" in dropped[0] and "outside the game's [2, 2]" in dropped[0]


def test_scored_answers_are_ordinary_equilibria(pd_game):
    answer = run_solver(PureRows([[1, 1]]), pd_game).equilibria[0]
    built = Equilibrium(answer.strategies, answer.costs, answer.player_regrets, answer.regret, answer.concept_gap)
    for field in dataclasses.fields(Equilibrium):
        a, b = getattr(answer, field.name), getattr(built, field.name)
        assert a is b or (isinstance(a, float) and np.isnan(a) and np.isnan(b)), field.name
    assert dataclasses.replace(answer, full_regret=1.0).full_regret == 1.0
    with pytest.raises(dataclasses.FrozenInstanceError):
        answer.regret = 1.0  # type: ignore[misc]


# ------------------------------------------------------------ options checked in the one place both front ends share
@pytest.mark.parametrize(
    ("options", "message"),
    [
        ({"tolerance": float("nan")}, "tolerance must be a finite number >= 0"),
        ({"tolerance": -1.0}, "tolerance must be a finite number >= 0"),
        ({"time_limit": float("nan")}, "time_limit must be a finite number of seconds > 0"),
        ({"time_limit": 0}, "time_limit must be a finite number of seconds > 0"),
        ({"seed": 1.5}, "seed must be a whole number >= 0"),
        ({"seed": True}, "seed must be a whole number >= 0"),
    ],
)
def test_the_python_api_refuses_what_the_command_line_refuses(options, message):
    from egta_core import compare, solve

    with pytest.raises(EgtaError, match=message):
        solve(prisoners_dilemma(), "pure-equilibria", **options)
    with pytest.raises(EgtaError, match=message):
        compare(prisoners_dilemma(), ["pure-equilibria"], **options)


@pytest.mark.parametrize(
    ("option", "value"),
    [
        ("tolerance", -1.0),
        ("tolerance", float("inf")),
        ("patience", -1.0),
        ("stall_iterations", float("nan")),
        ("check_every", -5),
        ("starts", 1_000_000_000),
        ("max_iterations", 2.5),
    ],
)
def test_an_iterative_solvers_bad_option_is_the_users_error_naming_it(option, value):
    from egta_core.plugins.host import load_plugins

    with pytest.raises(EgtaError, match=option):
        load_plugins().solver("replicator-dynamics", **{option: value})


@pytest.mark.parametrize(
    ("name", "options", "message"),
    [
        ("support-search", {"fallback": "maybe"}, "fallback must be true or false, got 'maybe'"),
        ("support-search", {"starts": 0}, "starts must be between 1 and 100,000, got 0"),  # its fallback's option
        ("replicator-dynamics", {"uniform_start": "no"}, "uniform_start must be true or false"),
        ("replicator-newton", {"support": 2.0}, r"solver 'replicator-newton': support must be in \(0, 1\)"),
        ("replicator-newton", {"every": 1.5}, "every must be a whole number"),
    ],
)
def test_options_accepted_silently_before_are_refused_when_the_solver_is_made(name, options, message):
    # bool("maybe") was True, and support-search kept its fallback's options unchecked until used
    from egta_core.plugins.host import load_plugins

    with pytest.raises(EgtaError, match=message):
        load_plugins().solver(name, **options)


def test_no_plugin_may_register_a_solver_named_all():
    from egta_core.plugins.registry import SolverRegistry

    with pytest.raises(EgtaError, match="reserved"):
        SolverRegistry().add("all", FixedAnswer)


@pytest.mark.parametrize("name", ["replicator-newton", "pure-then-replicator"])
def test_an_unknown_option_a_solver_passes_on_is_the_users_error_not_a_plugin_bug(name):
    from egta_core.errors import UnknownNameError
    from egta_core.plugins.host import load_plugins

    with pytest.raises(UnknownNameError, match="'toleranc'; did you mean 'tolerance'"):
        load_plugins().solver(name, toleranc=1e-6)
    assert load_plugins().solver(name, tolerance=1e-6) is not None  # a real option still passes through
