"""The paper's case study: two robots carry a rod past two humans (roles: leader, follower)."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import numpy as np

from egta_core.contracts import ParameterInfo, PlanningDefaults
from egta_core.episode import Episode
from egta_core.simulator import RoleSet
from egta_core.solver import Solver

from .parameters import TransportParameters
from .simulator import DONE, ROLES, TransportSimulator


class CollaborativeTransport:
    """The collaborative-transport domain (Yang, Mehr, Schwager, Section V).

    Parameters
    ----------
    **overrides
        Any :class:`TransportParameters` field, as a number or a string.
    """

    summary = "two robots carry a rod past humans; roles leader and follower (the paper's case study)"
    name = "collaborative-transport"
    players = ("robot 1", "robot 2")
    roles = RoleSet([ROLES, ROLES])

    def __init__(self, **overrides: Any) -> None:
        self.params = TransportParameters().with_overrides(overrides)
        self.simulator = TransportSimulator(self.params)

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
    ) -> list[dict[str, Any]]:
        """The paper's scenario, the seeded suite and the claims with this domain's parameters.

        See :func:`~.reproduce.reproduce`; ``scenarios`` defaults to :attr:`default_scenarios`.
        """
        from .reproduce import reproduce

        return reproduce(
            CollaborativeTransport,
            self.parameters,
            solver_factory,
            out,
            seeds=seeds,
            scenarios=self.default_scenarios if scenarios is None else scenarios,
            workers=workers,
            gif=gif,
        )

    def is_done(self, state: np.ndarray) -> bool:
        """Whether the rod has reached its goal (the episode ends)."""
        return bool(state[DONE] > 0.5)
