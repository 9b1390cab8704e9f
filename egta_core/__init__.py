"""egtakit's domain-agnostic core: meta-games, payoff tables, the solver contract, plugins.

The short Python API::

    from egta_core import load_game, save_game, solve, compare

    game = load_game("game.csv")
    result = solve(game, "replicator-dynamics", max_iterations=5000)
    table = compare(game)            # a pandas DataFrame, one row per solver x equilibrium

The subpackages follow the pipeline (``docs/architecture.md``)::

    building/  a domain's profiles simulated, cached and assembled into a game
    games/     the games themselves: MetaGame, RoleSymmetricGame, samples, reductions
    formats/   games in and out: CSV / pandas, Gambit .nfg, JSON, gameanalysis JSON
    solving/   the solver contract and the one path every solver's answer takes
    planning/  the receding-horizon planner, exploration, episodes
    plugins/   hook specs, registries and the plugin host
    cli/       the ``egta`` command, one module per subcommand

Every name below is resolved on first use (PEP 562): ``import egta_core.errors`` loads no
plugin host, pandas or scipy.
"""

from typing import TYPE_CHECKING

from egta_core import _moved
from egta_core._lazy import lazy_exports

__version__ = "0.3.0"

_EXPORTS = {
    "compare": "egta_core.api",
    "solve": "egta_core.api",
    "load_game": "egta_core.formats",
    "save_game": "egta_core.formats",
    "MetaGame": "egta_core.games.metagame",
    "RoleSymmetricGame": "egta_core.games.role_symmetric",
    "Game": "egta_core.games.protocol",
    "RoleSet": "egta_core.building.roles",
    "Equilibrium": "egta_core.solving.results",
    "SolverOutput": "egta_core.solving.contract",
    "SolverResult": "egta_core.solving.results",
    "hookimpl": "egta_core.plugins.hookspecs",
    "DuplicateNameError": "egta_core.errors",
    "EgtaError": "egta_core.errors",
    "GameFormatError": "egta_core.errors",
    "IncompleteGameError": "egta_core.errors",
    "InvalidProfileError": "egta_core.errors",
    "PluginBugError": "egta_core.errors",
    "PluginLoadError": "egta_core.errors",
    "UnknownNameError": "egta_core.errors",
}

__all__ = [
    "DuplicateNameError",
    "EgtaError",
    "Equilibrium",
    "Game",
    "GameFormatError",
    "IncompleteGameError",
    "InvalidProfileError",
    "MetaGame",
    "PluginBugError",
    "PluginLoadError",
    "RoleSet",
    "RoleSymmetricGame",
    "SolverOutput",
    "SolverResult",
    "UnknownNameError",
    "__version__",
    "compare",
    "hookimpl",
    "load_game",
    "save_game",
    "solve",
]

__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
_moved.install()

if TYPE_CHECKING:
    from egta_core.api import compare, solve
    from egta_core.building.roles import RoleSet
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
    from egta_core.games.metagame import MetaGame
    from egta_core.games.protocol import Game
    from egta_core.games.role_symmetric import RoleSymmetricGame
    from egta_core.plugins.hookspecs import hookimpl
    from egta_core.solving.contract import SolverOutput
    from egta_core.solving.results import Equilibrium, SolverResult
