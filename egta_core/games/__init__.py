"""The games: what a build produces, a file holds and a solver takes.

Stage *game* of the pipeline (domain -> build -> **game** -> solve -> plan). Modules:

- ``protocol``        the :class:`Game` contract both kinds of game implement;
- ``metagame``        :class:`MetaGame`, an N-player normal-form game stored as costs;
- ``role_symmetric``  :class:`RoleSymmetricGame`, players grouped in roles of interchangeable players;
- ``samples``         several cost samples per profile, and how sure an answer is;
- ``reductions``      DPR and HR player reductions of role-symmetric games;
- ``convention``      the one place where costs become payoffs and back;
- ``pure_profiles``   scoring pure profiles in one pass (``pure_profiles_kernel``: its compiled loop);
- ``limits``          size limits, checked before memory is spent.

Depends on ``egta_core.errors`` and ``egta_core.jit`` only; every later stage depends on it.
"""

from typing import TYPE_CHECKING

from egta_core._lazy import lazy_exports

_EXPORTS = {
    "Game": "egta_core.games.protocol",
    "MetaGame": "egta_core.games.metagame",
    "RoleSymmetricGame": "egta_core.games.role_symmetric",
    "Samples": "egta_core.games.samples",
    "bootstrap_regret": "egta_core.games.samples",
    "hoeffding_epsilon": "egta_core.games.samples",
    "reduce_game": "egta_core.games.reductions",
    "costs_from_payoffs": "egta_core.games.convention",
    "payoffs_from_costs": "egta_core.games.convention",
}
__all__ = [
    "Game",
    "MetaGame",
    "RoleSymmetricGame",
    "Samples",
    "bootstrap_regret",
    "costs_from_payoffs",
    "hoeffding_epsilon",
    "payoffs_from_costs",
    "reduce_game",
]
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)

if TYPE_CHECKING:
    from egta_core.games.convention import costs_from_payoffs, payoffs_from_costs
    from egta_core.games.metagame import MetaGame
    from egta_core.games.protocol import Game
    from egta_core.games.reductions import reduce_game
    from egta_core.games.role_symmetric import RoleSymmetricGame
    from egta_core.games.samples import Samples, bootstrap_regret, hoeffding_epsilon
