"""Strategy exploration: grow each player's population by best responses, simulate only what it needs.

Modules:

- ``contract``      the two contracts of the loop: the table it reads (:class:`ExplorableTable`) and the
  oracle that proposes strategies (:class:`BestResponseOracle`, also a plugin hook);
- ``tables``        a complete game file (counted cells), a domain simulated as read, a role-symmetric
  game (one population per role), a cost function of parameter vectors (an open strategy set);
- ``oracles``       built-in oracles: ``exhaustive`` (every strategy; a stop is a certificate) and
  ``parametric`` (a bounded ``scipy.optimize`` search over a strategy's parameters);
- ``loop``          the loop (:func:`double_oracle`): a restricted game over the populations solved by any solver, each
  player's proposal measured through the table, a stop certified by every gain being at most
  ``epsilon`` — or a budget, and which of the two it was (double oracle for two players, PSRO with
  any meta-solver beyond).
"""

from typing import TYPE_CHECKING

from egta_core._lazy import lazy_exports

_EXPORTS = {
    "BestResponseOracle": "egta_core.exploring.contract",
    "CountingTable": "egta_core.exploring.tables",
    "DomainTable": "egta_core.exploring.tables",
    "ExhaustiveOracle": "egta_core.exploring.oracles",
    "ExplorableTable": "egta_core.exploring.contract",
    "ExplorationRun": "egta_core.exploring.loop",
    "ExploreStep": "egta_core.exploring.loop",
    "FunctionTable": "egta_core.exploring.tables",
    "ParametricOracle": "egta_core.exploring.oracles",
    "RoleSymmetricTable": "egta_core.exploring.tables",
    "double_oracle": "egta_core.exploring.loop",
}
__all__ = [
    "BestResponseOracle",
    "CountingTable",
    "DomainTable",
    "ExhaustiveOracle",
    "ExplorableTable",
    "ExplorationRun",
    "ExploreStep",
    "FunctionTable",
    "ParametricOracle",
    "RoleSymmetricTable",
    "double_oracle",
]
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)

if TYPE_CHECKING:
    from egta_core.exploring.contract import BestResponseOracle, ExplorableTable
    from egta_core.exploring.loop import ExplorationRun, ExploreStep, double_oracle
    from egta_core.exploring.oracles import ExhaustiveOracle, ParametricOracle
    from egta_core.exploring.tables import CountingTable, DomainTable, FunctionTable, RoleSymmetricTable
