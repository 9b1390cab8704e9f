"""stream_solver: answers as the solver finds them, judged part by part as run_solver judges them."""

from __future__ import annotations

import time

import numpy as np
import pytest

from egta_core.contracts import StreamsAnswers, implements
from egta_core.games.metagame import MetaGame
from egta_core.plugins.host import load_plugins
from egta_core.solving import SolverOutput, run_solver, stream_solver
from tests.conftest import chicken

HOST = load_plugins(strict=True)


def _points(equilibria):
    return sorted(tuple(np.round(np.concatenate(e.strategies), 9)) for e in equilibria)


def test_vertex_enumeration_streams_and_declares_it():
    solver = HOST.solver("vertex-enumeration")
    assert implements(solver, StreamsAnswers) and solver.checks_deadline
    assert not implements(HOST.solver("lemke-howson"), StreamsAnswers)


@pytest.mark.parametrize("seed", range(4))
def test_streamed_answers_are_run_solvers_answers(seed):
    rng = np.random.default_rng([31, seed])
    games = [MetaGame(rng.normal(size=(9, 9, 2))), MetaGame(rng.integers(0, 3, size=(6, 7, 2)).astype(float))]
    for game in games:
        solver = HOST.solver("vertex-enumeration")
        stream = stream_solver(solver, game, time_limit=30)
        streamed = list(stream)
        whole = run_solver(solver, game, time_limit=30)
        assert _points(streamed) == _points(whole.equilibria) == _points(stream.result.equilibria)
        assert stream.result.status == whole.status == "ok" and stream.result.converged
        assert [n for n in stream.result.notes] == [n for n in whole.notes]


def test_a_long_enumeration_shows_answers_before_its_time_limit_ends_it():
    game = MetaGame(np.random.default_rng([20261212, 20]).normal(size=(20, 20, 2)))  # minutes to finish
    start = time.perf_counter()
    stream = stream_solver(HOST.solver("vertex-enumeration"), game, time_limit=1.5)
    arrivals = [time.perf_counter() - start for _ in stream]
    ended = time.perf_counter() - start
    assert arrivals and arrivals[0] < ended  # the first answers came while the walk went on
    assert len(set(np.round(arrivals, 3))) > 1  # in several parts, not all at the end
    result = stream.result
    assert result.status == "not-converged" and any(n.startswith("incomplete") for n in result.notes)
    assert len(result.equilibria) == len(arrivals)
    assert all(e.regret <= 1e-9 * game.cost_scale for e in result.equilibria)


def test_a_solver_without_solve_stream_gives_its_answers_at_the_end():
    game = chicken()
    stream = stream_solver(HOST.solver("lemke-howson"), game)
    assert not stream.streams
    streamed = list(stream)
    assert _points(streamed) == _points(run_solver(HOST.solver("lemke-howson"), game).equilibria)
    assert stream.result is not None and stream.result.status == "ok"


class Parts:
    """A third-party streaming solver: fixed parts, then optionally an error."""

    name = "parts"
    summary = "fixed parts"
    requirement = "2x2"
    checks_deadline = True

    def __init__(self, parts, fail=False):
        self.parts, self.fail = parts, fail

    def supports(self, game):
        return game.shape == (2, 2)

    def solve(self, game, *, seed, deadline):
        return SolverOutput([p for part in self.parts for p in part])

    def solve_stream(self, game, *, seed, deadline):
        for part in self.parts:
            yield SolverOutput([[np.array(x, float), np.array(y, float)] for x, y in part])
        if self.fail:
            raise RuntimeError("lost the connection")


def test_parts_are_validated_and_deduplicated_across_parts():
    game = chicken()  # equilibria (swerve, straight), (straight, swerve), and a mixed one
    parts = [[([0, 1], [1, 0])], [([0, 1], [1, 0]), ([1.2, -0.2], [0, 1])], [([1, 0], [0, 1])]]
    stream = stream_solver(Parts(parts), game)
    assert [e.pure_profile() for e in stream] == [(1, 0), (0, 1)]  # the repeat and the invalid one dropped
    assert any("invalid profile" in n and "-0.2" in n for n in stream.result.notes)


def test_a_solver_failing_mid_stream_keeps_what_it_found():
    stream = stream_solver(Parts([[([0, 1], [1, 0])]], fail=True), chicken())
    assert [e.pure_profile() for e in stream] == [(1, 0)]
    assert stream.result.status == "error" and "lost the connection" in stream.result.message
    assert [e.pure_profile() for e in stream.result.equilibria] == [(1, 0)]
