"""egtakit's domain-agnostic core: meta-games, payoff tables, the solver contract, plugins.

The short Python API::

    from egta_core import load_game, save_game, solve, compare

    game = load_game("game.csv")
    result = solve(game, "replicator-dynamics", max_iterations=5000)
    table = compare(game)            # a pandas DataFrame, one row per solver x equilibrium
"""

from egta_core.api import compare, solve
from egta_core.errors import (
    DuplicateNameError,
    EgtaError,
    GameFormatError,
    IncompleteGameError,
    InvalidProfileError,
    PluginBugError,
    PluginLoadError,
    UnknownNameError,
)
from egta_core.formats import load_game, save_game
from egta_core.game import MetaGame
from egta_core.solver import Equilibrium, SolverResult

__version__ = "0.2.0"

__all__ = [
    "DuplicateNameError",
    "EgtaError",
    "Equilibrium",
    "GameFormatError",
    "IncompleteGameError",
    "InvalidProfileError",
    "MetaGame",
    "PluginBugError",
    "PluginLoadError",
    "SolverResult",
    "UnknownNameError",
    "__version__",
    "compare",
    "load_game",
    "save_game",
    "solve",
]
