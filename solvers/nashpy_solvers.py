"""nashpy's 2-player algorithms as egtakit solvers: support enumeration, vertex
enumeration and Lemke–Howson.

nashpy maximises payoffs, so each adapter passes it :attr:`MetaGame.payoffs`
(``-costs``, from :mod:`egta_core.games.convention`). nashpy cannot be interrupted, so
these solvers declare ``checks_deadline = False``: under a time limit
:func:`egta_core.solving.run_solver` runs them in a child process and stops them
(nashpy's Lemke–Howson cycles without end on some games).

nashpy's known weakness on degenerate games — it may return no equilibrium, or an
even number of them, where a nondegenerate game always has an odd number — is
detected after every call and reported in the result's notes, together with any
invalid array nashpy returns (which is dropped, never passed on).
"""

from __future__ import annotations

import warnings

import numpy as np

from egta_core.games.metagame import MetaGame
from egta_core.solving.contract import SolverOutput


def _nashpy_game(game: MetaGame):
    import nashpy

    payoffs = game.payoffs
    return nashpy.Game(np.array(payoffs[..., 0]), np.array(payoffs[..., 1]))


def _valid(profile, shape) -> bool:
    try:
        arrays = [np.asarray(p, dtype=float) for p in profile]
    except (TypeError, ValueError):
        return False
    return all(
        a.shape == (n,) and np.isfinite(a).all() and (a >= -1e-9).all() and abs(a.sum() - 1) <= 1e-6
        for a, n in zip(arrays, shape, strict=True)
    )


class _NashpySolver:
    requirement = "2-player games only (nashpy)"
    checks_deadline = False
    enumerates_all = True
    degenerate_advice = ""
    summary = ""
    name = ""

    def supports(self, game: MetaGame) -> bool:
        """nashpy handles bimatrix (2-player) games only."""
        return game.num_players == 2

    def prepare(self) -> None:
        """Import nashpy in the parent, so a forked child does not pay for it."""
        import nashpy  # noqa: F401

    def _run(self, nashpy_game):
        raise NotImplementedError

    def solve(self, game: MetaGame, *, seed: int = 0, deadline: float | None = None) -> SolverOutput:
        """Run nashpy and check what it returns (``seed`` and ``deadline`` unused)."""
        game.require_complete(f"solver {self.name!r}")
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            raw = list(self._run(_nashpy_game(game)))
        notes = sorted({" ".join(str(w.message).split()) for w in caught})  # nashpy wraps its lines
        profiles = [
            [np.asarray(x, dtype=float), np.asarray(y, dtype=float)] for x, y in raw if _valid((x, y), game.shape)
        ]
        if len(profiles) < len(raw):
            notes.append(
                f"nashpy returned {len(raw) - len(profiles)} invalid array(s) (NaN or not a distribution); dropped"
            )
        if self.enumerates_all and len(profiles) % 2 == 0:
            notes.append(
                f"nashpy found {len(profiles)} equilibria; a nondegenerate game has an odd number, so "
                f"either this game is degenerate or nashpy missed some{self.degenerate_advice}"
            )
        return SolverOutput(profiles, converged=True, notes=notes)


class NashpySupportEnumeration(_NashpySolver):
    """nashpy's support enumeration (2 players; misses equilibria on degenerate games)."""

    summary = "nashpy's support enumeration (2 players; may miss equilibria of degenerate games)"
    degenerate_advice = "; its list is probably incomplete (vertex-enumeration finds every extreme equilibrium)"

    def _run(self, nashpy_game):
        return nashpy_game.support_enumeration()


class NashpyVertexEnumeration(_NashpySolver):
    """nashpy's vertex enumeration (2 players)."""

    summary = "nashpy's vertex enumeration (2 players)"
    degenerate_advice = " (in a degenerate game equilibria form connected sets, and these are extreme points)"

    def _run(self, nashpy_game):
        return nashpy_game.vertex_enumeration()


class NashpyLemkeHowson(_NashpySolver):
    """nashpy's Lemke–Howson from one initial dropped label (2 players, one equilibrium)."""

    summary = "nashpy's Lemke-Howson from one dropped label (2 players, one equilibrium; may cycle)"
    enumerates_all = False

    def __init__(self, *, initial_dropped_label: int = 0) -> None:
        self.initial_dropped_label = initial_dropped_label

    def _run(self, nashpy_game):
        return [nashpy_game.lemke_howson(initial_dropped_label=self.initial_dropped_label)]
