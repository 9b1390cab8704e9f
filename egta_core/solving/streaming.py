"""A solver's answers as it finds them, each judged as :func:`~egta_core.solving.running.run_solver` judges it."""

from __future__ import annotations

import time
from collections.abc import Iterator

import numpy as np

from egta_core.contracts import StreamsAnswers, implements
from egta_core.errors import EgtaError
from egta_core.games.metagame import MetaGame
from egta_core.games.protocol import is_normal_form
from egta_core.games.role_symmetric import RoleSymmetricGame
from egta_core.solving.contract import DEDUPLICATION_DISTANCE, EQUILIBRIUM_TOLERANCE, Solver, Status
from egta_core.solving.judging import deduplicate, failed_result, judge, solution_concept
from egta_core.solving.results import Equilibrium, SolverResult
from egta_core.solving.running import check_run_options, preflight, prepare, run_solver


class SolverStream:
    """A solver's answers as it finds them, each scored by the core: iterate, then read :attr:`result`.

    ``stream_solver(solver, game, ...)`` (this class under the name that reads as what it does) takes
    :func:`run_solver`'s parameters. Iterating yields every new :class:`Equilibrium` as soon as the
    solver reports it (validated, scored and de-duplicated against those yielded before); when the
    iteration ends, :attr:`result` holds the :class:`SolverResult` of the whole run — every answer in
    the order found, de-duplicated by :func:`~egta_core.solving.judging.deduplicate` as :func:`run_solver`
    does (of near-equal answers, the lowest-regret one; the stream yielded the first one found), ``converged``
    False and a note when a time limit cut the solver short.

    A solver with ``solve_stream`` (:class:`~egta_core.contracts.StreamsAnswers`, e.g.
    ``vertex-enumeration``) reports batches while it runs, so a long enumeration shows its first
    equilibria at once and a time limit keeps those found so far; any other solver's answers come when
    it returns (:func:`run_solver`, which also takes role-symmetric and sampled games and ``full_game``
    / ``bootstrap``, as its parameters say). Answers are checked, scored and de-duplicated part by part.

    Examples
    --------
    >>> from egta_core import MetaGame
    >>> from egta_core.plugins import load_plugins
    >>> import numpy as np
    >>> chicken = MetaGame(np.array([[[0, 0], [1, -1]], [[-1, 1], [10, 10]]], dtype=float))
    >>> stream = stream_solver(load_plugins().solver("vertex-enumeration"), chicken, time_limit=5)
    >>> sorted(e.pure_profile() for e in stream if e.is_pure)
    [(0, 1), (1, 0)]
    >>> stream.result.status, len(stream.result.equilibria)
    ('ok', 3)
    """

    def __init__(
        self,
        solver: Solver,
        game: MetaGame | RoleSymmetricGame,
        *,
        seed: int = 0,
        time_limit: float | None = None,
        tolerance: float = EQUILIBRIUM_TOLERANCE,
        full_game: RoleSymmetricGame | None = None,
        bootstrap: int | None = None,
    ) -> None:
        check_run_options(seed=seed, time_limit=time_limit, tolerance=tolerance)
        self.solver, self.game = solver, game
        self.seed, self.time_limit, self.tolerance = seed, time_limit, tolerance
        self.full_game, self.bootstrap = full_game, bootstrap
        #: The whole run's verdict once the iteration has ended; None before.
        self.result: SolverResult | None = None

    @property
    def streams(self) -> bool:
        """Whether answers come as found (the solver has ``solve_stream`` and watches its deadline), or at the end."""
        return (
            bool(self.solver.checks_deadline)
            and implements(self.solver, StreamsAnswers)
            and is_normal_form(self.game)
            and not self.game.sampled  # a sampled game's confidence intervals come with run_solver
            and self.full_game is None
        )

    def __iter__(self) -> Iterator[Equilibrium]:
        solver, game = self.solver, self.game
        if not self.streams:
            self.result = run_solver(
                solver,
                game,
                seed=self.seed,
                time_limit=self.time_limit,
                tolerance=self.tolerance,
                full_game=self.full_game,
                bootstrap=self.bootstrap,
            )
            yield from self.result.equilibria
            return
        assert is_normal_form(game)  # streamed runs take normal-form games (see streams)
        concept = solution_concept(solver)
        refused = preflight(solver, game, concept, None)
        if refused is not None:
            self.result = refused
            return
        prepare(solver, game)
        start = time.perf_counter()
        deadline = None if self.time_limit is None else time.monotonic() + self.time_limit
        kept: list[Equilibrium] = []
        seen = np.empty((16, sum(game.shape)))  # the kept answers' joint strategies, grown by doubling
        notes: list[str] = []
        converged = True
        found: list[Equilibrium] = []  # every scored answer, duplicates across parts included
        parts = solver.solve_stream(game, seed=self.seed, deadline=deadline)  # type: ignore[attr-defined]
        while True:
            try:
                part = next(parts, None)
            except Exception as error:  # as run_solver: a plugin's bug is a verdict, not a crash
                message = str(error) if isinstance(error, EgtaError) else f"{type(error).__name__}: {error}"
                seconds = time.perf_counter() - start
                self.result = failed_result(solver, concept, "error", seconds, message.splitlines()[0])
                self.result.equilibria = deduplicate(found)
                return
            if part is None:
                break
            judged = judge(
                solver,
                game,
                part,
                seconds=time.perf_counter() - start,
                start=start,
                concept=concept,
                time_limit=self.time_limit,
                tolerance=self.tolerance,
                full_game=None,
                seed=self.seed,
                bootstrap=None,
                confidence=0.95,
            )
            converged = converged and bool(part.converged)
            notes += [n for n in (*([judged.message] if judged.message else []), *judged.notes) if n not in notes]
            found += judged.equilibria
            for equilibrium in judged.equilibria:
                flat = np.concatenate(equilibrium.strategies)
                earlier = seen[: len(kept)]
                if len(kept) and np.abs(earlier - flat).max(axis=1).min() <= DEDUPLICATION_DISTANCE:
                    continue  # another part reported it already
                if len(kept) == len(seen):
                    seen = np.concatenate([seen, np.empty_like(seen)])
                seen[len(kept)] = flat
                kept.append(equilibrium)
                yield equilibrium
        seconds = time.perf_counter() - start
        # the result keeps run_solver's member of each group of near-equal answers (the lowest regret), in the
        # order the groups were found; what was yielded was each group's first member, as it came
        final = deduplicate(found)
        notes = [n for n in notes if n != "found no equilibrium"] + ([] if final else ["found no equilibrium"])
        judged_ok = converged and all(e.concept_gap <= self.tolerance for e in final)
        status: Status = "ok" if judged_ok else "not-converged"
        self.result = SolverResult(
            solver.name, final, judged_ok, seconds, status=status, notes=notes, concept=concept.name
        )


#: Each answer of a solver as soon as it is found, judged as :func:`run_solver` judges it: a :class:`SolverStream`.
stream_solver = SolverStream
