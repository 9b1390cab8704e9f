"""Building a game from a domain: profiles simulated in batches, cached, and assembled.

Stage *build* of the pipeline (domain -> **build** -> game -> solve -> plan). Modules:

- ``roles``              :class:`RoleSet` (each player's roles) and the cost-to-go at a look-ahead's end;
- ``builder``            the one profile-evaluation engine: every profile of role *sequences*, common
  prefixes shared, cached rows checked, failures retried and reported;
- ``cache``              the cache key and the in-memory cache; ``sqlite_cache``: the persistent one;
- ``executors``          where units run: in process, a local process pool, or Dask;
- ``blackbox``           simulators outside Python, spoken to in JSON lines;
- ``adaptive_sampling``  samples spent where they decide a noisy game's answer.

The simulator contracts themselves are in :mod:`egta_core.contracts`.
"""

from typing import TYPE_CHECKING

from egta_core._lazy import lazy_exports

_EXPORTS = {
    "RoleSet": "egta_core.building.roles",
    "BuildReport": "egta_core.building.builder",
    "build_game": "egta_core.building.builder",
    "build_metagame": "egta_core.building.builder",
    "build_domain_game": "egta_core.building.builder",
    "MemoryCache": "egta_core.building.cache",
    "SQLiteCache": "egta_core.building.sqlite_cache",
    "JsonLinesSimulator": "egta_core.building.blackbox",
    "open_executor": "egta_core.building.executors",
    "adaptive_sample": "egta_core.building.adaptive_sampling",
}
__all__ = [
    "BuildReport",
    "JsonLinesSimulator",
    "MemoryCache",
    "RoleSet",
    "SQLiteCache",
    "adaptive_sample",
    "build_domain_game",
    "build_game",
    "build_metagame",
    "open_executor",
]
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)

if TYPE_CHECKING:
    from egta_core.building.adaptive_sampling import adaptive_sample
    from egta_core.building.blackbox import JsonLinesSimulator
    from egta_core.building.builder import BuildReport, build_domain_game, build_game, build_metagame
    from egta_core.building.cache import MemoryCache
    from egta_core.building.executors import open_executor
    from egta_core.building.roles import RoleSet
    from egta_core.building.sqlite_cache import SQLiteCache
