"""Strategy exploration: grow each player's population by best responses, simulate only what it needs.

Modules:

- ``double_oracle``  the loop on a complete table, every cell read counted as a simulation (the
  checking mode of ``egta explore GAME``): a restricted game over the populations solved by any
  solver, each player's best response among all its strategies, a stop certified by every gain being
  at most ``epsilon`` — or a budget, and which of the two it was.
"""

from typing import TYPE_CHECKING

from egta_core._lazy import lazy_exports

_EXPORTS = {
    "ExplorationRun": "egta_core.exploring.double_oracle",
    "ExploreStep": "egta_core.exploring.double_oracle",
    "double_oracle": "egta_core.exploring.double_oracle",
}
__all__ = ["ExplorationRun", "ExploreStep", "double_oracle"]
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)

if TYPE_CHECKING:
    from egta_core.exploring.double_oracle import ExplorationRun, ExploreStep, double_oracle
