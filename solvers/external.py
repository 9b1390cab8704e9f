"""Optional adapters: Gambit's solvers (pygambit) and QuantEcon's Lemke–Howson, scored by the core.

Neither library is a dependency: ``pip install 'egtakit[gambit]'`` or ``'egtakit[quantecon]'``.
Without it the solver stays listed and ``supports`` says no (status ``unsupported``, with the
install command in its requirement). Gambit is GPL-licensed: egtakit only calls the installed
package, never includes its code. Costs become payoffs through :mod:`egta_core.games.convention`, the
one place a sign can go wrong; every answer is validated and scored by ``run_solver`` like any
other solver's (Gambit's ``lcp`` has returned a -1e-4 probability; the core drops such a profile
with a note).
"""

from __future__ import annotations

import importlib.util

import numpy as np

from egta_core.games.convention import payoffs_from_costs
from egta_core.games.metagame import MetaGame
from egta_core.solving.contract import SolverOutput


def _installed(module: str) -> bool:
    return importlib.util.find_spec(module) is not None


class _Gambit:
    requirement = "2 players and pygambit installed (pip install 'egtakit[gambit]')"
    checks_deadline = False  # Gambit cannot watch the clock: run_solver runs it in a child it can stop
    players: tuple[int, ...] | None = None  # player counts it takes (None: 2 or more)

    def supports(self, game: MetaGame) -> bool:
        """pygambit is installed and the game has a player count this method takes."""
        takes = game.num_players >= 2 if self.players is None else game.num_players in self.players
        return takes and _installed("pygambit")

    def prepare(self) -> None:
        """Import pygambit before the timed call."""
        import pygambit  # noqa: F401

    def _game(self, game: MetaGame):
        import pygambit

        payoffs = payoffs_from_costs(game.costs)
        return pygambit.Game.from_arrays(*[payoffs[..., i] for i in range(game.num_players)])

    def _run(self, gambit_game):
        """The Gambit call (each method its own)."""
        raise NotImplementedError

    def _profiles(self, gambit_game, result) -> list[list[np.ndarray]]:
        return [
            [np.array([float(profile[s]) for s in player.strategies]) for player in gambit_game.players]
            for profile in result.equilibria
        ]

    def solve(self, game: MetaGame, *, seed: int = 0, deadline: float | None = None) -> SolverOutput:
        """Gambit's answer as mixed profiles (``seed`` unused)."""
        game.require_complete(f"solver {self.name!r}")  # type: ignore[attr-defined]
        gambit_game = self._game(game)
        return SolverOutput(self._profiles(gambit_game, self._run(gambit_game)), converged=True)


class GambitLcp(_Gambit):
    """Gambit's ``lcp_solve`` (Lemke's algorithm), stopping after one equilibrium (2 players)."""

    name = "gambit-lcp"
    summary = "Gambit's lcp (Lemke), one equilibrium of a 2-player game (optional: pygambit)"
    players = (2,)

    def _run(self, gambit_game):
        import pygambit

        return pygambit.nash.lcp_solve(gambit_game, rational=False, stop_after=1)


class GambitEnumMixed(_Gambit):
    """Gambit's ``enummixed_solve``: every extreme equilibrium of a 2-player game."""

    name = "gambit-enummixed"
    summary = "Gambit's enummixed, every extreme equilibrium of a 2-player game (optional: pygambit)"
    players = (2,)

    def _run(self, gambit_game):
        import pygambit

        return pygambit.nash.enummixed_solve(gambit_game, rational=False)


class GambitIpa(_Gambit):
    """Gambit's ``ipa_solve`` (iterated polymatrix approximation), one equilibrium (N players)."""

    name = "gambit-ipa"
    summary = "Gambit's ipa, one equilibrium of an N-player game (optional: pygambit)"
    requirement = "2 or more players and pygambit installed (pip install 'egtakit[gambit]')"

    def _run(self, gambit_game):
        import pygambit

        return pygambit.nash.ipa_solve(gambit_game)


class QuantEconLemkeHowson:
    """QuantEcon's numba Lemke–Howson from pivot 0 (2 players)."""

    name = "quantecon-lemke-howson"
    summary = "QuantEcon's Lemke-Howson, one equilibrium of a 2-player game (optional: quantecon)"
    requirement = "2 players and quantecon installed (pip install 'egtakit[quantecon]')"
    checks_deadline = False

    def supports(self, game: MetaGame) -> bool:
        """quantecon is installed and the game has 2 players."""
        return game.num_players == 2 and _installed("quantecon")

    def prepare(self) -> None:
        """Import quantecon (and compile its Lemke–Howson) before the timed call."""
        from quantecon.game_theory import NormalFormGame, Player, lemke_howson

        lemke_howson(NormalFormGame((Player(np.eye(2)), Player(np.eye(2)))), init_pivot=0)

    def solve(self, game: MetaGame, *, seed: int = 0, deadline: float | None = None) -> SolverOutput:
        """QuantEcon's answer (``seed`` unused)."""
        from quantecon.game_theory import NormalFormGame, Player, lemke_howson

        game.require_complete(f"solver {self.name!r}")
        payoffs = payoffs_from_costs(game.costs)
        # QuantEcon indexes each player's payoff array by its own strategy first
        answer = lemke_howson(NormalFormGame((Player(payoffs[..., 0]), Player(payoffs[..., 1].T))), init_pivot=0)
        return SolverOutput([[np.asarray(x, dtype=float) for x in answer]], converged=True)
