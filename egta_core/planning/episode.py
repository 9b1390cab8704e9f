"""Run one episode: the world advances, each robot's planner picks only its own role.

``run_episode`` stands for the world: at every role switch it shows the current state
to each robot's role provider (a :class:`~egta_core.planning.planner.RecedingHorizonPlanner`, or
anything callable as ``provider(state, step) -> role index``) and advances the
simulator with the roles they chose. The providers never see each other.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from egta_core.building.roles import advance
from egta_core.contracts import Domain, EpisodeEnd, PlanningProvider, ReportsPlans, implements
from egta_core.errors import EgtaError

RoleProvider = Callable[[np.ndarray, int], int]


@dataclass
class Episode:
    """The record of one episode.

    Attributes
    ----------
    states : numpy.ndarray
        ``(T + 1, n)``: the state before each step and after the last.
    roles : numpy.ndarray
        ``(T, N)`` role index of each player at each step.
    costs : numpy.ndarray
        ``(T, N)`` stage cost of each player at each step.
    switches : list of dict
        ``{"step": t, "roles": [role name per player]}`` at each role switch.
    plan_seconds : list of float
        One number per replan: the slowest robot's planning time at that switch.
    """

    states: np.ndarray
    roles: np.ndarray
    costs: np.ndarray
    role_names: Sequence[Sequence[str]]
    switches: list[dict] = field(default_factory=list)
    plan_seconds: list[float] = field(default_factory=list)

    @property
    def steps(self) -> int:
        """Number of steps taken."""
        return len(self.roles)

    @property
    def player_costs(self) -> np.ndarray:
        """Each player's total cost, ``(N,)``."""
        return self.costs.sum(axis=0)


def _number(value: float) -> float | None:
    """A float for ``summary.json``: NaN (not defined here) becomes ``None`` (JSON has no NaN)."""
    value = float(value)
    return value if math.isfinite(value) else None


def run_episode(
    domain: Domain,
    providers: Sequence[RoleProvider],
    *,
    horizon: int,
    steps_per_role: int,
    is_done: Callable[[np.ndarray], bool] | None = None,
) -> Episode:
    """Run from the domain's initial state for ``horizon`` steps (or until ``is_done``).

    Parameters
    ----------
    domain : Domain
        The world: its simulator and initial state.
    providers : sequence of callables
        One per player, ``provider(state, step) -> role index``; each sees only the state.
    horizon : int
        Maximum number of steps ``T``.
    steps_per_role : int
        Steps between role switches.
    is_done : callable, optional
        ``is_done(state) -> bool`` ends the episode early; default: the domain's
        ``is_done`` method if it has one (:class:`~egta_core.contracts.EpisodeEnd`).
    """
    simulator = domain.simulator
    if simulator is None:
        raise EgtaError(f"domain {domain.name!r} has no batch-first simulator, so it cannot run episodes")
    if is_done is None and implements(domain, EpisodeEnd):
        is_done = domain.is_done
    state = domain.initial_state()
    states, roles, costs = [state], [], []
    switches, plan_seconds = [], []
    current = np.zeros(len(providers), dtype=np.int64)
    for step in range(horizon):
        if is_done is not None and is_done(state):
            break
        if step % steps_per_role == 0:
            seconds = []
            for i, provider in enumerate(providers):
                before = time.perf_counter()
                current[i] = int(provider(state.copy(), step))
                seconds.append(time.perf_counter() - before)
            if any(implements(p, PlanningProvider) and p.replanned_at(step) for p in providers):
                plan_seconds.append(max(seconds))
            switch: dict = {"step": step, "roles": [domain.roles[i][int(r)] for i, r in enumerate(current)]}
            reports = [p.plan_report(step) for p in providers if implements(p, ReportsPlans)]
            if any(r is not None for r in reports):
                switch["plans"] = [None if r is None else {k: _number(v) for k, v in r.items()} for r in reports]
            switches.append(switch)
        new_state, cost = advance(simulator, state[None, :], current[None, :].copy(), 1)
        state = new_state[0]
        states.append(state)
        roles.append(current.copy())
        costs.append(cost[0])
    return Episode(
        np.array(states),
        np.array(roles).reshape(-1, len(providers)),
        np.array(costs).reshape(-1, len(providers)),
        domain.roles,
        switches,
        plan_seconds,
    )
