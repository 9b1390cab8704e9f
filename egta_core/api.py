"""The Python API, as short as the command line: load, save, solve, compare.

>>> from egta_core import load_game, solve, compare           # doctest: +SKIP
>>> game = load_game("game.csv")                              # doctest: +SKIP
>>> solve(game, "replicator-dynamics", max_iterations=5000)   # doctest: +SKIP
>>> compare(game)                                             # doctest: +SKIP

Solvers are named as on the command line (``egta solvers``) or passed as objects; every
answer is scored by :func:`egta_core.solving.run_solver`, whichever solver found it.
:func:`compare` returns the same labelled columns as ``egta solve --format csv``.
"""

from __future__ import annotations

import functools
import math
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from egta_core.contracts import SolvesRoleSymmetric, implements
from egta_core.errors import EgtaError
from egta_core.formats import AnyGame, load_game
from egta_core.games.protocol import is_role_symmetric
from egta_core.games.role_symmetric import RoleSymmetricGame
from egta_core.plugins.host import PluginHost, load_plugins
from egta_core.solving.contract import EQUILIBRIUM_TOLERANCE, Solver
from egta_core.solving.results import Equilibrium, SolverResult
from egta_core.solving.running import run_solver
from egta_core.solving.streaming import stream_solver

if TYPE_CHECKING:
    import pandas

#: The solver :func:`solve` uses when none is named: every pure equilibrium, else one exact equilibrium
#: (Lemke-Howson for 2 players, support search beyond), deterministic and in microseconds to milliseconds.
DEFAULT_SOLVER = "pure-then-exact"


@functools.cache
def default_host() -> PluginHost:
    """The installed plugins, loaded once per process."""
    return load_plugins()


def _game(game: AnyGame | str | Path) -> AnyGame:
    return load_game(game) if isinstance(game, str | Path) else game


def _solver(solver: str | Solver, options: dict[str, Any], host: PluginHost) -> Solver:
    if isinstance(solver, str):
        return host.solver(solver, **options)
    if options:
        raise EgtaError("options go with a solver name; build a solver object with its options yourself")
    return solver


def solve(
    game: AnyGame | str | Path,
    solver: str | Solver = DEFAULT_SOLVER,
    *,
    seed: int = 0,
    time_limit: float | None = None,
    tolerance: float = EQUILIBRIUM_TOLERANCE,
    host: PluginHost | None = None,
    full_game: RoleSymmetricGame | str | Path | None = None,
    bootstrap: int | None = None,
    **options: Any,
) -> SolverResult:
    """Solve ``game`` (a game or a file) with one solver, scored by the core.

    Parameters
    ----------
    game : MetaGame, RoleSymmetricGame or path
        The game, or a ``.csv`` / ``.nfg`` / ``.json`` file.
    solver : str or Solver
        A registered name (``egta solvers``) or a solver object; default :data:`DEFAULT_SOLVER`
        (``pure-then-exact``).
    full_game : RoleSymmetricGame or path, optional
        When ``game`` is a reduction of it: each answer's regret there too (``full_regret``).
    bootstrap : int, optional
        A sampled game: bootstrap resamples per answer (default 200; 0: the certified bound only).
    seed : int
        Seed for every random choice.
    time_limit : float, optional
        Seconds.
    tolerance : float
        Regret (or the solver's concept gap) at or below which a profile is a solution.
    host : PluginHost, optional
        Plugins to take the solver from (default: the installed ones).
    **options
        Keyword options for the solver's factory (``max_iterations=5000``), checked
        against its signature.

    Returns
    -------
    SolverResult
    """
    host = host or default_host()
    return run_solver(
        _solver(solver, dict(options), host),
        _game(game),
        seed=seed,
        time_limit=time_limit,
        tolerance=tolerance,
        full_game=_full_game(full_game),
        bootstrap=bootstrap,
    )


def _full_game(game: RoleSymmetricGame | str | Path | None) -> RoleSymmetricGame | None:
    if game is None:
        return None
    loaded = _game(game)
    if not is_role_symmetric(loaded):
        raise EgtaError("the full game must be a role-symmetric game (a gameanalysis .json or a count-column .csv)")
    return loaded


def result_columns(game: AnyGame) -> list[str]:
    """The labelled columns of :func:`compare` and ``egta solve --format csv``.

    For a role-symmetric game the "players" are the roles (``probability:<role>:<strategy>`` is
    the role's mixture, or its share of players on a count profile) and ``count:<role>:<strategy>``
    columns give a pure answer's count profile (empty for mixtures); ``full_regret`` is the regret
    in the full game when a reduction was solved with one.
    """
    columns = ["solver", "equilibrium"]
    for player, labels in zip(game.players, game.strategies, strict=True):
        columns += [f"probability:{player}:{label}" for label in labels]
    if is_role_symmetric(game):
        for role, labels in zip(game.roles, game.strategies, strict=True):
            columns += [f"count:{role}:{label}" for label in labels]
    columns += [f"cost:{p}" for p in game.players] + [f"regret:{p}" for p in game.players]
    columns += ["regret"] + (["full_regret"] if is_role_symmetric(game) else [])
    if _sampled(game):
        columns += ["regret_low", "regret_high", "regret_bound"]
    return columns + ["concept", "concept_gap", "pure", "converged", "seconds", "status", "message"]


def _sampled(game: AnyGame) -> bool:
    return game.sampled


def result_rows(game: AnyGame, results: Sequence[SolverResult]) -> list[list[Any]]:
    """One row per (solver, equilibrium) in :func:`result_columns` order; a solver with none gets one empty row."""
    role_symmetric = is_role_symmetric(game)
    sampled = _sampled(game)
    counts_width = sum(game.shape) if role_symmetric else 0
    width = sum(game.shape) + counts_width + 2 * len(game.players)
    rows: list[list[Any]] = []
    for result in results:
        message = "; ".join(([result.message] if result.message else []) + list(result.notes))
        if not result.equilibria:
            rows.append(
                [result.solver, None]
                + [math.nan] * width
                + [math.nan] * (2 if role_symmetric else 1)
                + ([math.nan] * 3 if sampled else [])
                + [result.concept, math.nan, None, result.converged, result.seconds, result.status, message]
            )
        for index, equilibrium in enumerate(result.equilibria):
            counts: list[Any] = []
            if role_symmetric:
                counts = (
                    [int(c) for c in equilibrium.counts] if equilibrium.counts is not None else [None] * counts_width
                )
            rows.append(
                [result.solver, index]
                + [float(v) for s in equilibrium.strategies for v in s]
                + counts
                + [float(c) for c in equilibrium.costs]
                + [float(r) for r in equilibrium.player_regrets]
                + [equilibrium.regret]
                + ([equilibrium.full_regret] if role_symmetric else [])
                + (
                    [*(equilibrium.regret_interval or (math.nan, math.nan)), equilibrium.regret_bound]
                    if sampled
                    else []
                )
                + [
                    result.concept,
                    equilibrium.concept_gap,
                    equilibrium.is_pure,
                    result.converged,
                    result.seconds,
                    result.status,
                    message,
                ]
            )
    return rows


def run_many(
    game: AnyGame,
    solvers: Sequence[str | Solver] | None,
    *,
    seed: int = 0,
    time_limit: float | None = 60.0,
    tolerance: float = EQUILIBRIUM_TOLERANCE,
    host: PluginHost | None = None,
    full_game: RoleSymmetricGame | None = None,
    bootstrap: int | None = None,
    on_answer: Callable[[str, Equilibrium, float], None] | None = None,
    on_progress: Callable[[str, str, str], None] | None = None,
) -> list[SolverResult]:
    """Run each solver once (a repeated name runs once); ``None``: every installed solver that supports the game.

    With ``on_progress``, ``on_progress(event, solver name, detail)`` is called for each solver left out
    because it does not take the game (``"skipped"``, its requirement: a missing package says how to install
    it), before each solver runs (``"start"``, ``"3 of 12"``) and after (``"done"``, its status and seconds).

    With ``on_answer``, each answer is passed to ``on_answer(solver name, equilibrium, seconds since that
    solver started)`` as soon as it is found (:func:`~egta_core.solving.stream_solver`): while the solver
    runs for those that stream (``vertex-enumeration``), when it returns for the others.
    """
    host = host or default_host()
    game.require_complete("solving")
    if solvers is None:
        installed = [host.solver(e.name) for e in host.solvers]
        chosen: list[Solver] = [s for s in installed if _accepts(s, game)]
        for solver in installed:
            if on_progress is not None and solver not in chosen:
                on_progress("skipped", solver.name, solver.requirement)
        if not chosen:
            raise EgtaError("no installed solver supports this game (see 'egta solvers')")
    else:
        chosen, seen = [], set()
        for item in solvers:
            key = item if isinstance(item, str) else id(item)
            if key in seen:
                continue
            seen.add(key)
            chosen.append(_solver(item, {}, host))
    results = []
    for position, s in enumerate(chosen, start=1):
        if on_progress is not None:
            on_progress("start", s.name, f"{position} of {len(chosen)}")
        if on_answer is None:
            result = run_solver(
                s, game, seed=seed, time_limit=time_limit, tolerance=tolerance, full_game=full_game, bootstrap=bootstrap
            )
        else:
            stream = stream_solver(
                s, game, seed=seed, time_limit=time_limit, tolerance=tolerance, full_game=full_game, bootstrap=bootstrap
            )
            started = time.perf_counter()
            for equilibrium in stream:
                on_answer(s.name, equilibrium, time.perf_counter() - started)
            assert stream.result is not None  # set when the iteration ends
            result = stream.result
        if on_progress is not None:
            count = len(result.equilibria)
            on_progress(
                "done", s.name, f"{result.status}, {count} answer{'' if count == 1 else 's'}, {result.seconds:.2f} s"
            )
        results.append(result)
    return results


#: ``egta solve``'s default for 2-player games: all equilibria only up to this many profiles (12 x 12),
#: where vertex enumeration finishes in tens of milliseconds.
ALL_EQUILIBRIA_UP_TO = 144


def default_solvers(game: AnyGame, host: PluginHost | None = None) -> list[str]:
    """The solvers ``egta solve`` runs when none is named, chosen by the game's size and player count.

    - role-symmetric games: ``pure-equilibria`` and ``replicator-dynamics`` (the solvers that take them);
    - 1 player: ``pure-equilibria``;
    - 2 players: ``pure-equilibria`` and ``lemke-howson`` (one exact equilibrium, microseconds), and
      ``vertex-enumeration`` (every extreme equilibrium) up to :data:`ALL_EQUILIBRIA_UP_TO` profiles;
    - 3 or more players: ``pure-equilibria`` and ``support-search`` (small supports in closed form, exact;
      ``replicator-newton`` where no small support holds an equilibrium).

    Only installed solvers are listed; ``egta solve --solver all`` runs every installed solver instead.
    """
    host = host or default_host()
    installed = set(host.solvers.names())
    if is_role_symmetric(game):
        wanted = ["pure-equilibria", "replicator-dynamics"]
    elif game.num_players == 1:
        wanted = ["pure-equilibria"]
    elif game.num_players == 2:
        wanted = ["pure-equilibria", "lemke-howson"]
        if game.num_profiles <= ALL_EQUILIBRIA_UP_TO:
            wanted.append("vertex-enumeration")
    else:
        wanted = ["pure-equilibria", "support-search"]
    chosen = [name for name in wanted if name in installed]
    if not chosen:
        raise EgtaError("none of the default solvers is installed: name one with --solver (see 'egta solvers')")
    return chosen


def _accepts(solver: Solver, game: AnyGame) -> bool:
    if is_role_symmetric(game):
        return implements(solver, SolvesRoleSymmetric)
    return solver.supports(game)


def compare(
    game: AnyGame | str | Path,
    solvers: Sequence[str | Solver] | str | None = None,
    *,
    seed: int = 0,
    time_limit: float | None = 60.0,
    tolerance: float = EQUILIBRIUM_TOLERANCE,
    host: PluginHost | None = None,
    full_game: RoleSymmetricGame | str | Path | None = None,
    bootstrap: int | None = None,
) -> pandas.DataFrame:
    """Run several solvers on one game; one row per solver × equilibrium, scored the same way.

    Parameters
    ----------
    game : MetaGame or path
        The game, or a ``.csv`` / ``.nfg`` / ``.json`` file.
    solvers : sequence of str or Solver, or "all", optional
        Default: the suite ``egta solve`` runs when none is named (:func:`default_solvers`, chosen by
        the game); ``"all"``: every installed solver that supports the game (``--solver all``).
    seed : int
        Seed for every random choice.
    time_limit : float, optional
        Seconds per solver (default 60).
    tolerance : float
        As in :func:`solve`.
    host : PluginHost, optional
        As in :func:`solve`.
    full_game : RoleSymmetricGame or path, optional
        As in :func:`solve`.
    bootstrap : int, optional
        As in :func:`solve`.

    Returns
    -------
    pandas.DataFrame
        Columns :func:`result_columns`: ``solver``, ``equilibrium`` (index within the
        solver, empty when it found none), ``probability:<player>:<strategy>`` for every
        strategy, ``cost:<player>``, ``regret:<player>``, ``regret`` (Nash regret, the
        largest), ``concept`` and ``concept_gap`` (the solver's own measure), ``pure``,
        ``converged``, ``seconds``, ``status`` and ``message``.
    """
    import pandas

    game = _game(game)
    if solvers is None:
        solvers = default_solvers(game, host)
    elif isinstance(solvers, str):
        if solvers != "all":
            raise EgtaError(f"solvers={solvers!r}: give a list of solver names, or 'all'")
        solvers = None  # run_many: every installed solver that supports the game
    results = run_many(
        game,
        solvers,
        seed=seed,
        time_limit=time_limit,
        tolerance=tolerance,
        host=host,
        full_game=_full_game(full_game),
        bootstrap=bootstrap,
    )
    frame = pandas.DataFrame(result_rows(game, results), columns=result_columns(game))
    frame["equilibrium"] = frame["equilibrium"].astype("Int64")
    for column in frame.columns:
        if column.startswith("count:"):
            frame[column] = frame[column].astype("Int64")
    return frame
