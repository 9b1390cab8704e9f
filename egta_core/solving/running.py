"""Running a solver: set-up outside the clock, the call under its time limit, the answer judged.

:func:`run_solver` is the one path every front end takes — ``egta solve``, :func:`egta_core.solve`,
:func:`egta_core.compare`, the planner and :mod:`egta_core.solving.streaming` — so every solver is
prepared, timed, stopped and judged (:func:`egta_core.solving.judging.judge`) the same way.
"""

from __future__ import annotations

import contextlib
import math
import multiprocessing
import time
import traceback
from collections.abc import Sequence

import numpy as np

from egta_core import jit
from egta_core.contracts import Preparable, PreparesForGame, SolutionConcept, SolvesRoleSymmetric, implements
from egta_core.errors import EgtaError
from egta_core.games.metagame import MetaGame
from egta_core.games.protocol import is_role_symmetric
from egta_core.games.role_symmetric import RoleSymmetricGame
from egta_core.solving.contract import EQUILIBRIUM_TOLERANCE, Solver, SolverOutput, Status
from egta_core.solving.judging import check_full_game, failed_result, judge, solution_concept
from egta_core.solving.results import SolverResult


def _call(solver: Solver, game: MetaGame | RoleSymmetricGame, seed: int, deadline: float | None) -> SolverOutput:
    if is_role_symmetric(game):
        return solver.solve_role_symmetric(game, seed=seed, deadline=deadline)  # type: ignore[attr-defined]
    return solver.solve(game, seed=seed, deadline=deadline)


def _child(solver: Solver, game: MetaGame | RoleSymmetricGame, seed: int, connection) -> None:
    try:
        output = _call(solver, game, seed, None)
        connection.send(("ok", output))
    except EgtaError as error:
        connection.send(("egta-error", str(error)))
    except BaseException as error:  # report anything, the parent decides
        connection.send(("error", f"{type(error).__name__}: {error}\n{traceback.format_exc()}"))
    finally:
        connection.close()


def _solve_in_child(
    solver: Solver, game: MetaGame | RoleSymmetricGame, seed: int, time_limit: float
) -> SolverOutput | None:
    """Run ``solver`` in a forked process; None if it did not finish in ``time_limit``."""
    context = multiprocessing.get_context("fork")
    receive, send = context.Pipe(duplex=False)
    process = context.Process(target=_child, args=(solver, game, seed, send), daemon=True)
    process.start()
    send.close()
    try:
        if not receive.poll(time_limit):
            return None
        try:
            kind, payload = receive.recv()
        except EOFError:
            raise RuntimeError(f"solver {solver.name!r} died (exit code {process.exitcode})") from None
    finally:
        if process.is_alive():
            process.kill()
        process.join()
        receive.close()
    if kind == "ok":
        return payload
    if kind == "egta-error":
        raise EgtaError(payload)
    raise RuntimeError(payload)


def run_solver(
    solver: Solver,
    game: MetaGame | RoleSymmetricGame,
    *,
    seed: int = 0,
    time_limit: float | None = None,
    tolerance: float = EQUILIBRIUM_TOLERANCE,
    full_game: RoleSymmetricGame | None = None,
    bootstrap: int | None = None,
    confidence: float = 0.95,
) -> SolverResult:
    """Run one solver on one game under a time limit and judge its answer.

    Parameters
    ----------
    solver : Solver
        Any object following the :class:`Solver` protocol.
    game : MetaGame or RoleSymmetricGame
        Must be complete. A role-symmetric game goes to the solver's ``solve_role_symmetric``
        (:class:`~egta_core.contracts.SolvesRoleSymmetric`); a solver without it is
        ``"unsupported"``.
    seed : int
        Seed for every random choice the solver makes.
    time_limit : float, optional
        Seconds. Solvers that watch the clock stop themselves and report their best
        point; the others run in a child process and are stopped (status
        ``"timeout"``).
    tolerance : float
        Gap at or below which a profile counts as a solution — for Nash, regret relative
        to the game's cost range (scaling every cost changes no verdict); a solver that
        claims convergence but returns a profile with a larger gap is reported as not
        converged.
    full_game : RoleSymmetricGame, optional
        When ``game`` is a reduction of it: every answer also gets its regret there
        (:attr:`Equilibrium.full_regret`).
    bootstrap : int, optional
        A sampled game: bootstrap resamples for each answer's regret interval, seeded by ``seed``
        (default :data:`egta_core.games.samples.DEFAULT_BOOTSTRAP`; 0 skips the intervals but keeps the
        Hoeffding bound); samples are resampled jointly as draws among profiles with as many
        (:func:`egta_core.games.samples.resampled_means`). Ignored for a game without samples.
    confidence : float
        Level of the intervals and of the certified bound (default 0.95).

    Returns
    -------
    SolverResult
    """
    check_run_options(seed=seed, time_limit=time_limit, tolerance=tolerance)
    concept = solution_concept(solver)
    refused = preflight(solver, game, concept, full_game)
    if refused is not None:
        return refused

    def failed(status: Status, seconds: float, message: str) -> SolverResult:
        return failed_result(solver, concept, status, seconds, message)

    # The limit bounds the wall time including set-up (imports, compiling): the clock starts before
    # prepare, and a limit too short to compile in keeps compiled code off (plain code, said in a note).
    start = time.perf_counter()
    deadline = None if time_limit is None else time.monotonic() + time_limit
    hold = time_limit is not None and time_limit < jit.COMPILE_SECONDS and jit.would_compile()
    try:
        with jit.held() if hold else contextlib.nullcontext():
            prepare(solver, game)  # before any fork
            if time_limit is not None and not solver.checks_deadline:
                assert deadline is not None
                output = _solve_in_child(solver, game, seed, max(deadline - time.monotonic(), 1e-3))
                if output is None:
                    return failed(
                        "timeout",
                        time.perf_counter() - start,
                        f"{solver.name} did not return within {time_limit:g} s and was stopped",
                    )
            else:
                output = _call(solver, game, seed, deadline)
    except EgtaError as error:
        return failed("error", time.perf_counter() - start, str(error))
    except Exception as error:  # a plugin's bug must not take the other solvers down
        return failed("error", time.perf_counter() - start, f"{type(error).__name__}: {error}".strip().splitlines()[0])
    seconds = time.perf_counter() - start
    return judge(
        solver,
        game,
        output,
        seconds=seconds,
        start=start,
        concept=concept,
        time_limit=time_limit,
        tolerance=tolerance,
        full_game=full_game,
        seed=seed,
        bootstrap=bootstrap,
        confidence=confidence,
    )


def check_run_options(*, seed: object, time_limit: object, tolerance: object) -> None:
    """The options every run takes, checked in the one place the CLI and the Python API share: a whole ``seed``
    ``>= 0``, a finite ``time_limit > 0`` (or None), a finite ``tolerance >= 0``; an :class:`EgtaError` naming
    the option otherwise (a NaN time limit had meant no limit at all)."""
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
        raise EgtaError(f"seed must be a whole number >= 0, got {seed!r}")
    if time_limit is not None and (
        isinstance(time_limit, bool)
        or not isinstance(time_limit, int | float | np.floating | np.integer)
        or not math.isfinite(time_limit)
        or time_limit <= 0
    ):
        raise EgtaError(f"time_limit must be a finite number of seconds > 0 (or None), got {time_limit!r}")
    if (
        isinstance(tolerance, bool)
        or not isinstance(tolerance, int | float | np.floating | np.integer)
        or not math.isfinite(tolerance)
        or tolerance < 0
    ):
        raise EgtaError(f"tolerance must be a finite number >= 0, got {tolerance!r}")


def preflight(
    solver: Solver, game: MetaGame | RoleSymmetricGame, concept: SolutionConcept, full_game: RoleSymmetricGame | None
) -> SolverResult | None:
    """The checks before a solver runs, shared by every front end: the game is complete, the solver takes
    it (``"unsupported"`` otherwise, returned as the result) and ``full_game`` fits it (raises)."""
    game.require_complete(f"solver {solver.name!r}")
    role_symmetric = is_role_symmetric(game)
    if role_symmetric and not implements(solver, SolvesRoleSymmetric):
        return failed_result(solver, concept, "unsupported", 0.0, f"{solver.name} does not take role-symmetric games")
    if role_symmetric and concept.name != "nash":
        message = f"{solver.name}: only Nash answers are judged on role-symmetric games"
        return failed_result(solver, concept, "unsupported", 0.0, message)
    if full_game is not None:
        check_full_game(game, full_game)
    if not role_symmetric and not solver.supports(game):  # type: ignore[arg-type]
        message = f"{solver.name} does not support this game ({solver.requirement})"
        return failed_result(solver, concept, "unsupported", 0.0, message)
    return None


def prepare(solver: Solver, game: MetaGame | RoleSymmetricGame) -> None:
    """The solver's set-up before the timed call: ``prepare()``, then ``prepare_for(game)``, where declared."""
    if implements(solver, Preparable):
        solver.prepare()
    if implements(solver, PreparesForGame):
        solver.prepare_for(game)


def run_solvers(
    solvers: Sequence[Solver],
    game: MetaGame,
    *,
    seed: int = 0,
    time_limit: float | None = None,
    tolerance: float = EQUILIBRIUM_TOLERANCE,
) -> list[SolverResult]:
    """:func:`run_solver` for each solver, in order; one solver's failure never stops the rest."""
    return [run_solver(s, game, seed=seed, time_limit=time_limit, tolerance=tolerance) for s in solvers]
