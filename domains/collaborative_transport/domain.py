"""The paper's case study: two robots carry a rod past two humans (roles: leader, follower); teams of up to ten."""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from egta_core.building.roles import RoleSet
from egta_core.contracts import ParameterInfo, PlanningDefaults
from egta_core.errors import EgtaError
from egta_core.planning.episode import Episode
from egta_core.solving.contract import Solver

from .parameters import TransportParameters
from .simulator import DONE, TransportSimulator


class CollaborativeTransport:
    """The collaborative-transport domain (Yang, Mehr, Schwager, Section V).

    Parameters
    ----------
    **overrides
        Any :class:`TransportParameters` field, as a number or a string.
    """

    summary = (
        "two robots (or a team, robots=N) carry a rod past humans; roles leader and follower (the paper's case study)"
    )
    name = "collaborative-transport"

    def __init__(self, **overrides: Any) -> None:
        self.params = TransportParameters().with_overrides(overrides)
        self.simulator = TransportSimulator(self.params)
        count = self.simulator.num_players
        #: ``("robot 1", ..., "robot N")``
        self.players: tuple[str, ...] = tuple(f"robot {i + 1}" for i in range(count))
        #: the role library (parameter ``roles``; the paper's leader and follower by default) for every robot
        self.roles = RoleSet([self.params.role_names] * count)

    @property
    def parameters(self) -> Mapping[str, float]:
        """Every parameter (part of each cache key)."""
        return self.params.as_dict()

    def initial_state(self) -> np.ndarray:
        """The start state (rod bottom-left, humans at their starts)."""
        return self.simulator.initial_state()

    #: The paper's settings: open-loop plans k = 3 segments of 33 steps, closed-loop replans every 5, T = 100.
    planning_defaults = PlanningDefaults(
        k=3, steps_per_role={"game": 33, "open-loop": 33, "closed-loop": 5, "random": 5}, horizon=100
    )

    @classmethod
    def parameter_info(cls) -> list[ParameterInfo]:
        """Every ``--param`` with its default, unit and meaning."""
        return TransportParameters.info()

    def write_episode(self, episode: Episode, out: Path, *, title: str = "", gif: bool = True) -> dict[str, Any]:
        """Write ``trajectory.csv``, ``summary.json``, ``trajectory.png`` and ``trajectory.gif``."""
        from .report import write_episode

        return write_episode(self, episode, out, title=title, gif=gif)

    #: Scenarios of the seeded suite ``egta reproduce`` runs unless told ``--scenarios M``.
    default_scenarios = 50

    def reproduce(
        self,
        solver_factory: Callable[[], Solver],
        out: Path,
        *,
        seeds: int = 20,
        gif: bool = True,
        scenarios: int | None = None,
        workers: int = 1,
        utility: str = "own",
        world_draws: int | None = None,
    ) -> list[dict[str, Any]]:
        """The paper's scenario, the seeded suite and the claims with this domain's parameters.

        See :func:`~.reproduce.reproduce`; ``scenarios`` defaults to :attr:`default_scenarios`;
        ``utility`` is the open- and closed-loop planners' design (``egta reproduce --utility``);
        ``world_draws`` the noise draws per scenario of the worlds that are not the model (default 5).
        """
        from .reproduce import DEFAULT_WORLD_DRAWS, reproduce

        return reproduce(
            CollaborativeTransport,
            self.parameters,
            solver_factory,
            out,
            seeds=seeds,
            scenarios=self.default_scenarios if scenarios is None else scenarios,
            workers=workers,
            gif=gif,
            utility=utility,  # type: ignore[arg-type]
            world_draws=DEFAULT_WORLD_DRAWS if world_draws is None else world_draws,
        )

    def reproduce_teams(
        self,
        out: Path,
        *,
        robots: Sequence[int],
        scenarios: int | None = None,
        workers: int = 1,
        world_draws: int = 0,
    ) -> list[dict[str, Any]]:
        """Teams of each size in ``robots`` on the suite's first ``scenarios`` scenarios (default 20): :mod:`.teams`.

        Writes ``teams.csv`` (one row per scenario, N and method), ``teams.md``, ``team_cost.png`` and
        ``replan_time.png``; returns the rows. ``world_draws`` > 0 also runs the worlds that are not the
        model (``world_draws`` noise draws a scenario; ``teams_worlds.csv``, sections of ``teams.md``).
        """
        from .parameters import MAX_ROBOTS
        from .suite import WORLDS
        from .team_report import run_team_experiment, write_team_experiment
        from .teams import DEFAULT_TEAM_SCENARIOS

        bad = [n for n in robots if not 2 <= n <= MAX_ROBOTS]
        if bad:
            raise EgtaError(f"--robots: team sizes must be from 2 to {MAX_ROBOTS}, not {bad[0]}")
        base = {k: v for k, v in self.parameters.items() if k != "robots"}
        count = DEFAULT_TEAM_SCENARIOS if scenarios is None else scenarios
        if count < 1:
            raise EgtaError("the team experiment needs at least one scenario (--scenarios M, M >= 1)")
        if world_draws < 0:
            raise EgtaError(f"--world-draws must be 0 or more, got {world_draws}")
        worlds = {name: (changes, world_draws) for name, changes in WORLDS.items()} if world_draws else None
        rows = run_team_experiment(
            CollaborativeTransport, base, list(dict.fromkeys(robots)), count, workers=workers, worlds=worlds
        )
        write_team_experiment(rows, out)
        return rows

    def team_objective(self, costs: np.ndarray) -> np.ndarray:
        """The team objective ``J``: the sum of the robots' own costs — time, proximity to the humans and
        control effort, each robot with its own weights (:class:`~egta_core.contracts.TeamObjective`).

        The paper's team cost (time and proximity only, no effort) stays a separate, labelled column of
        every report: robots that minimise effort are judged on what they minimise.
        """
        return np.asarray(costs, dtype=float).sum(axis=-1)

    def is_done(self, state: np.ndarray) -> bool:
        """Whether the rod has reached its goal (the episode ends)."""
        return bool(state[DONE] > 0.5)
