"""Seeded scenario families for the transport case study: an evaluation suite and a separate tuning set.

A scenario is a set of parameter overrides on top of the domain's defaults: where the rod
starts (midpoint and heading) and where it must go, one to three humans that each walk
across the rod's straight path (each its own start and goal), and two *heterogeneous*
robots — each its own preference vector ``p^i = (time, proximity, control)`` and its own
force limit. Scenario ``i`` of a family is drawn from ``numpy.random.default_rng([family
seed, i])`` alone, so scenario 17 is the same whatever the suite's size, and the suite
(:data:`SUITE_SEED`) and the tuning set (:data:`TUNING_SEED`) never share a scenario.

Nothing in the domain's defaults was chosen by looking at the suite: parameters may be
tuned on :func:`tuning_set` only (see ``benchmarks/tune_transport.py``).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from .parameters import TransportParameters

#: Seed of the evaluation suite ``egta reproduce --scenarios M`` runs.
SUITE_SEED = 20260
#: Seed of the tuning set: the only scenarios parameters may be tuned on.
TUNING_SEED = 31337

#: The workspace the scenarios are drawn in (m): the paper's 10 m square.
WORKSPACE = (0.0, 10.0)
#: Straight-line distance from the rod's start to its goal (m); the paper's is 11.3.
TRAVEL = (6.0, 10.0)
#: Relative spread of each robot's preference weights and force limit around the defaults.
PREFERENCE_SPREAD = {"time_cost": 0.3, "proximity_cost": 0.5, "control_cost": 0.3, "max_force": 0.15}
#: A human starts and ends at least this far (m) from the rod's start and goal.
CLEARANCE = 1.5


@dataclass(frozen=True)
class Scenario:
    """One scenario: its family, index, layout and the robots' preference factors.

    Attributes
    ----------
    overrides : dict
        Parameters set outright (the layout: rod start and goal, humans).
    scales : dict
        Per-robot parameters given as factors of the base domain's value, so that
        ``--param control_cost=2`` still scales every scenario's robots from 2.
    """

    family: str
    index: int
    overrides: dict[str, float] = field(default_factory=dict)
    scales: dict[str, float] = field(default_factory=dict)
    #: what a person reads (default: :attr:`name`)
    label: str = ""
    #: the index the runs' seeds derive from (default: :attr:`index`)
    seed_index: int | None = None

    @property
    def seeds_from(self) -> int:
        """The index the runs' seeds derive from."""
        return self.index if self.seed_index is None else self.seed_index

    def parameters(self, base: Mapping[str, float]) -> dict[str, float]:
        """The domain parameters of this scenario on top of ``base`` (every parameter, by name)."""
        return {**base, **self.overrides, **{name: base[name] * factor for name, factor in self.scales.items()}}

    @property
    def name(self) -> str:
        """``suite-017``, ``tuning-003``, or ``paper``."""
        return "paper" if self.family == "paper" else f"{self.family}-{self.index:03d}"

    def __post_init__(self) -> None:
        if not self.label:
            object.__setattr__(self, "label", self.name)

    @property
    def humans(self) -> int:
        """How many humans take part."""
        return int(self.overrides.get("humans", TransportParameters().humans))


#: The paper's layout with the domain's defaults (Table 1's scenario).
PAPER = Scenario("paper", 0, {})


def _inside(point: np.ndarray, margin: float = 0.5) -> bool:
    low, high = WORKSPACE
    return bool(np.all(point >= low + margin) and np.all(point <= high - margin))


def draw(seed: int, index: int, family: str = "suite") -> Scenario:
    """Scenario ``index`` of the family seeded ``seed``.

    The rod's midpoint starts anywhere in the workspace (0.5 m inside its edges), heading
    within ±30° of level, its goal 6–10 m away; each human crosses the straight start–goal
    line at 25–75 % of the way, at up to 45° from square, starting and ending 3.5–5 m from
    the crossing point and at least 1.5 m from the rod's start and goal; each robot's ``p^i``
    and force limit are the base value times a factor drawn uniformly within
    :data:`PREFERENCE_SPREAD`.
    """
    rng = np.random.default_rng([seed, index])
    low, high = WORKSPACE
    while True:
        start = rng.uniform(low + 0.5, high - 0.5, 2)
        heading = rng.uniform(0.0, 2 * math.pi)
        goal = start + rng.uniform(*TRAVEL) * np.array([math.cos(heading), math.sin(heading)])
        if _inside(goal):
            break
    overrides: dict[str, float] = {
        "start_x": float(start[0]),
        "start_y": float(start[1]),
        "start_angle": float(rng.uniform(-math.pi / 6, math.pi / 6)),
        "goal_x": float(goal[0]),
        "goal_y": float(goal[1]),
    }
    path = goal - start
    normal = np.array([-path[1], path[0]]) / np.linalg.norm(path)
    humans = int(rng.integers(1, 4))
    overrides["humans"] = float(humans)
    for h in range(1, 4):
        if h > humans:  # an absent human: parked at its default start, seen by nobody
            continue
        while True:
            crossing = start + rng.uniform(0.25, 0.75) * path
            tilt = rng.uniform(-math.pi / 4, math.pi / 4)
            side = rng.choice([-1.0, 1.0])
            direction = side * (normal * math.cos(tilt) + path / np.linalg.norm(path) * math.sin(tilt))
            human_start = crossing - rng.uniform(3.5, 5.0) * direction
            human_goal = crossing + rng.uniform(3.5, 5.0) * direction
            far = all(
                np.linalg.norm(point - anchor) >= CLEARANCE
                for point in (human_start, human_goal)
                for anchor in (start, goal)
            )
            if far:
                break
        overrides |= {
            f"human{h}_start_x": float(human_start[0]),
            f"human{h}_start_y": float(human_start[1]),
            f"human{h}_goal_x": float(human_goal[0]),
            f"human{h}_goal_y": float(human_goal[1]),
        }
    scales = {
        f"robot{robot}_{name}": float(rng.uniform(1 - spread, 1 + spread))
        for name, spread in PREFERENCE_SPREAD.items()
        for robot in (1, 2)
    }
    return Scenario(family, index, overrides, scales)


def suite(count: int, *, seed: int = SUITE_SEED) -> list[Scenario]:
    """The first ``count`` scenarios of the evaluation suite."""
    return [draw(seed, i, "suite") for i in range(count)]


def tuning_set(count: int, *, seed: int = TUNING_SEED) -> list[Scenario]:
    """The first ``count`` scenarios of the tuning set (disjoint from the suite: another seed)."""
    return [draw(seed, i, "tuning") for i in range(count)]
