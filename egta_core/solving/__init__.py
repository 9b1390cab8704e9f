"""Solving a game: the solver contract and the one path every solver's answer takes.

Stage *solve* of the pipeline (domain -> build -> game -> **solve** -> plan). Modules:

- ``contract``   what a solver is (:class:`Solver`) and returns (:class:`SolverOutput`);
- ``results``    what the core returns: :class:`Equilibrium` (one scored profile), :class:`SolverResult`;
- ``judging``    validation, scoring and de-duplication of a solver's answer (the core's verdict);
- ``running``    :func:`run_solver`: set-up, the timed call under its limit, the judged answer;
- ``streaming``  :func:`stream_solver`: the same, answer by answer as a solver finds them;
- ``concepts``   solution concepts a solver may declare (Nash, logit QRE, correlated);
- ``iterative``  the one wrapper every iterative solver runs in (iterations, tolerance, time limit).

``run_solver`` is the only place a solver is called: ``egta solve``, :func:`egta_core.solve`,
:func:`egta_core.compare`, the planner and the stream are its front ends.
"""

from typing import TYPE_CHECKING

from egta_core._lazy import lazy_exports

_EXPORTS = {
    "DEDUPLICATION_DISTANCE": "egta_core.solving.contract",
    "EQUILIBRIUM_TOLERANCE": "egta_core.solving.contract",
    "STATUSES": "egta_core.solving.contract",
    "Status": "egta_core.solving.contract",
    "Solver": "egta_core.solving.contract",
    "SolverOutput": "egta_core.solving.contract",
    "Equilibrium": "egta_core.solving.results",
    "SolverResult": "egta_core.solving.results",
    "deduplicate": "egta_core.solving.judging",
    "score_counts": "egta_core.solving.judging",
    "score_in_full_game": "egta_core.solving.judging",
    "score_joint": "egta_core.solving.judging",
    "score_profile": "egta_core.solving.judging",
    "score_profiles": "egta_core.solving.judging",
    "solution_concept": "egta_core.solving.judging",
    "validate_profiles": "egta_core.solving.judging",
    "run_solver": "egta_core.solving.running",
    "run_solvers": "egta_core.solving.running",
    "SolverStream": "egta_core.solving.streaming",
    "stream_solver": "egta_core.solving.streaming",
}
__all__ = [
    "DEDUPLICATION_DISTANCE",
    "EQUILIBRIUM_TOLERANCE",
    "STATUSES",
    "Equilibrium",
    "Solver",
    "SolverOutput",
    "SolverResult",
    "SolverStream",
    "Status",
    "deduplicate",
    "run_solver",
    "run_solvers",
    "score_counts",
    "score_in_full_game",
    "score_joint",
    "score_profile",
    "score_profiles",
    "solution_concept",
    "stream_solver",
    "validate_profiles",
]
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)

if TYPE_CHECKING:
    from egta_core.solving.contract import (
        DEDUPLICATION_DISTANCE,
        EQUILIBRIUM_TOLERANCE,
        STATUSES,
        Solver,
        SolverOutput,
        Status,
    )
    from egta_core.solving.judging import (
        deduplicate,
        score_counts,
        score_in_full_game,
        score_joint,
        score_profile,
        score_profiles,
        solution_concept,
        validate_profiles,
    )
    from egta_core.solving.results import Equilibrium, SolverResult
    from egta_core.solving.running import run_solver, run_solvers
    from egta_core.solving.streaming import SolverStream, stream_solver
