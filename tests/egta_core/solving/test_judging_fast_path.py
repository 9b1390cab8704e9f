"""The one-answer, two-player fast path of judging gives the general path's verdict to the last digits."""

import numpy as np
import pytest

from egta_core.games.metagame import MetaGame
from egta_core.solving.contract import SolverOutput
from egta_core.solving.judging import NASH, _one_two_player_answer, judge, score_profiles


class Fixed:
    name, summary, requirement, checks_deadline = "fixed", "", "", True

    def __init__(self, profiles):
        self.profiles = profiles

    def supports(self, game):
        return True

    def solve(self, game, *, seed, deadline):
        return SolverOutput(self.profiles, converged=True)


def _judge(game, profiles):
    return judge(
        Fixed(profiles), game, SolverOutput(profiles, converged=True), seconds=0.0, start=0.0, concept=NASH,
        time_limit=None, tolerance=1e-6, full_game=None, seed=0, bootstrap=0, confidence=0.95,
    )  # fmt: skip


@pytest.mark.parametrize("seed", range(5))
def test_the_fast_path_scores_as_the_general_path(seed):
    rng = np.random.default_rng(seed)
    game = MetaGame(rng.standard_normal((6, 4, 2)))
    # multiples of 1/64: every partial sum is exact, so the sums are 1.0 to the last bit
    x, y = rng.multinomial(64, np.full(6, 1 / 6)) / 64, rng.multinomial(64, np.full(4, 1 / 4)) / 64
    fast = _one_two_player_answer(game, SolverOutput([[x, y]]))
    assert fast is not None
    (general,) = score_profiles(game, [[x, y]])
    np.testing.assert_allclose(fast[0].costs, general.costs, rtol=1e-13, atol=1e-15)
    np.testing.assert_allclose(fast[0].player_regrets, general.player_regrets, atol=1e-13)
    assert fast[0].concept_gap == pytest.approx(general.concept_gap, abs=1e-13)
    assert not fast[0].strategies[0].flags.writeable and not fast[0].costs.flags.writeable


def test_answers_the_fast_path_declines_are_judged_by_the_general_path():
    game = MetaGame(np.random.default_rng(0).standard_normal((2, 2, 2)))
    assert _one_two_player_answer(game, SolverOutput([[np.array([1.2, -0.2]), np.array([0.5, 0.5])]])) is None
    result = _judge(game, [[np.array([1.2, -0.2]), np.array([0.5, 0.5])]])
    assert result.status == "error" and "probability -0.2 < 0" in result.message
    slightly = _judge(game, [[np.array([0.5, 0.5 + 1e-13]), np.array([0.5, 0.5])]])
    assert slightly.equilibria and slightly.equilibria[0].strategies[0].sum() == pytest.approx(1.0, abs=1e-15)
