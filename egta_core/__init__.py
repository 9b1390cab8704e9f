"""egtakit's domain-agnostic core: meta-games, payoff tables, solvers' contract, plugins."""

from egta_core.errors import (
    DuplicateNameError,
    EgtaError,
    GameFormatError,
    IncompleteGameError,
    InvalidProfileError,
    PluginLoadError,
    SolverTimeoutError,
    UnknownNameError,
    UnsupportedGameError,
)
from egta_core.game import MetaGame

__all__ = [
    "DuplicateNameError",
    "EgtaError",
    "GameFormatError",
    "IncompleteGameError",
    "InvalidProfileError",
    "MetaGame",
    "PluginLoadError",
    "SolverTimeoutError",
    "UnknownNameError",
    "UnsupportedGameError",
]

__version__ = "0.1.0"
