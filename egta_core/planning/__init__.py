"""Planning with games: each robot's receding-horizon planner, exploration, and episodes.

Stage *plan* of the pipeline (domain -> build -> game -> solve -> **plan**). Modules:

- ``planner``        :class:`RecedingHorizonPlanner`, one per robot;
- ``selection``      the deterministic equilibrium selection every robot (and the exploration loop) applies;
- ``exploration``    planning without the full game: best-response exploration of pure profiles;
- ``episode``        one episode: the world advances, each robot's planner picks only its own role;
- ``episode_files``  an episode's ``trajectory.csv``, ``summary.json`` and figure, for any domain;
- ``utilities``      utility designs (own, team, marginal) from the domain's declared team objective;
- ``statistics``     confidence intervals and paired comparisons for experiment reports.
"""

from typing import TYPE_CHECKING

from egta_core._lazy import lazy_exports

_EXPORTS = {
    "RecedingHorizonPlanner": "egta_core.planning.planner",
    "PlanRecord": "egta_core.planning.planner",
    "select_equilibrium": "egta_core.planning.selection",
    "Episode": "egta_core.planning.episode",
    "run_episode": "egta_core.planning.episode",
    "explore": "egta_core.planning.exploration",
    "write_episode": "egta_core.planning.episode_files",
    "team_objective": "egta_core.planning.utilities",
    "utility_game": "egta_core.planning.utilities",
}
__all__ = [
    "Episode",
    "PlanRecord",
    "RecedingHorizonPlanner",
    "explore",
    "run_episode",
    "select_equilibrium",
    "team_objective",
    "utility_game",
    "write_episode",
]
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)

if TYPE_CHECKING:
    from egta_core.planning.episode import Episode, run_episode
    from egta_core.planning.episode_files import write_episode
    from egta_core.planning.exploration import explore
    from egta_core.planning.planner import PlanRecord, RecedingHorizonPlanner
    from egta_core.planning.selection import select_equilibrium
    from egta_core.planning.utilities import team_objective, utility_game
