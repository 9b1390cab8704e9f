"""Every number of the collaborative-transport domain, in one validated object.

The paper (Yang, Mehr, Schwager, Section V) gives the model's form but none of its
numbers: no cost weights ``p``, no ``β``, no gains, time step, mass, positions. Every
default below is **egtakit's choice**, made so that the experiment means something:
naive role choices (both robots following, both leading, or roles at random) crowd or
hit the humans or run out of time, while a coordinated leader/follower split does not.
``docs/collaborative_transport.md`` explains each one. Override any of them with
``--param name=value`` on the command line or :meth:`TransportParameters.with_overrides`.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from typing import Any

from egta_core.contracts import ParameterInfo
from egta_core.errors import EgtaError, UnknownNameError


@dataclasses.dataclass(frozen=True)
class TransportParameters:
    """Parameters of the collaborative-transport domain (SI-like units: m, s, kg)."""

    # time
    dt: float = 0.1  #: integration step (s)
    # the team
    robots: float = 2  #: robots carrying the rod, 2 to 10, spaced evenly along it (the paper has 2)
    #: 1: a load sized for the team — the rod's mass, drag and levelling torque scale with N / 2 and the
    #: humans are repelled by the rod's two ends, not by every robot (at N = 2 nothing changes); 0: the
    #: two-robot rod whatever N, every robot repelling the humans (egtakit 0.3's team model)
    load_scaling: float = 1
    # the rod (paper: a massless 1-D rod; we give it mass and inertia)
    rod_length: float = 1.0  #: m
    rod_mass: float = 2.0  #: kg; the rod's inertia is rod_mass * rod_length**2 / 12
    rod_drag: float = 0.57  #: N s/m; friction on the carried object (not in the paper)
    rod_angular_drag: float = 0.5  #: N m s; rotational friction (not in the paper)
    start_x: float = 1.0  #: rod midpoint at t = 0
    start_y: float = 1.0
    start_angle: float = 0.0  #: rad, w.r.t. the horizontal
    goal_x: float = 9.0  #: rod midpoint goal; robot i's goal is its end of the rod placed there, level
    goal_y: float = 9.0
    goal_radius: float = 0.3  #: the episode ends when the midpoint is this close to its goal
    # humans: double integrators in the paper's potential field (plus damping, ours)
    human1_start_x: float = 0.0  #: moves left to right
    human1_start_y: float = 5.0
    human1_goal_x: float = 10.0
    human1_goal_y: float = 5.0
    human2_start_x: float = 9.0  #: moves from bottom-right to top-left
    human2_start_y: float = 1.0
    human2_goal_x: float = 1.0
    human2_goal_y: float = 9.0
    humans: float = 2  #: how many of the three humans take part (1, 2 or 3); the paper has 2
    human3_start_x: float = 5.0  #: walks from top to bottom (absent unless humans = 3)
    human3_start_y: float = 10.0
    human3_goal_x: float = 5.0
    human3_goal_y: float = 0.0
    human_attraction: float = 10.0  #: p^h_1 of the paper (goal attraction)
    human_repulsion: float = 0.3  #: p^h_2 of the paper (repulsion from each robot)
    human_damping: float = 1.0  #: 1/s; velocity damping, not in the paper
    human_max_speed: float = 1.0  #: m/s
    human_noise: float = 0.0  #: m/s^2; sd of the noise on each human's acceleration per step (0: deterministic)
    # controllers (roles)
    goal_gain: float = 4.8  #: N; magnitude of u^g toward the robot's own goal
    velocity_damping: float = 2.46  #: N s/m; damping of the robot end's velocity in u^g
    orientation_gain: float = 1.88  #: N m / rad; u^o levels the rod
    orientation_damping: float = 1.0  #: N m s / rad
    avoidance_gain: float = 5.0  #: u^ca, potential-field push away from humans (tuned on the tuning set)
    avoidance_radius: float = 2.0  #: m; humans farther than this are ignored by u^ca
    weight_distance: float = 4.06  #: w = clip(1 - distance to goal / weight_distance, 0, 1)
    beta: float = 0.61  #: the follower copies beta of its leader control (0 < beta < 1)
    #: the role library: role names from :data:`ROLE_LIBRARY`, comma-separated, in the order of the role
    #: indices (the paper's two by default; ``leader,follower,yield,detour`` adds the two that give way)
    roles: str = "leader,follower"
    #: ``yield``: the goal push is scaled by clip(d_h / yield_radius, yield_slowdown, 1), d_h the least
    #: rod-human distance — a leader that slows down as a human comes near and lets it pass
    yield_slowdown: float = 0.2
    yield_radius: float = 2.5  #: m; where ``yield`` starts slowing down
    detour_gain: float = 3.0  #: ``detour``: a leader whose push away from the humans (u^ca) is this many times stronger
    robot1_max_force: float = 5.6  #: N; robot 1's force is saturated to this norm
    robot2_max_force: float = 5.6  #: N; robot 2's
    # costs: robot i's g^i = p^i_1 + p^i_2 / d_h + p^i_3 * ||u^i||, each robot its own p^i
    robot1_time_cost: float = 1.0  #: p^1_1, per step
    robot2_time_cost: float = 1.0  #: p^2_1
    robot1_proximity_cost: float = 0.99  #: p^1_2, times 1 / (least rod-human distance)
    robot2_proximity_cost: float = 0.99  #: p^2_2
    robot1_control_cost: float = 1.41  #: p^1_3, times the norm of the robot's own force
    robot2_control_cost: float = 1.41  #: p^2_3
    min_distance: float = 0.1  #: m; d_h is floored here inside 1 / d_h
    collision_distance: float = 0.4  #: m; closer than this counts as a collision
    terminal_speed: float = 0.4  #: m/s; cost-to-go = p1 * distance left / (speed * dt), see docs
    cost_to_go: float = 2.0  #: weight of that cost-to-go in the planners' look-ahead (0: the paper's model, none)
    #: steps of a rollout cost-to-go: > 0 replaces the weighted distance by the simulated cost of finishing
    #: from the look-ahead's end with every robot leading, for up to this many steps (the weighted distance
    #: then prices only what is left after them); 0: the weighted distance alone (the default)
    cost_to_go_rollout: float = 0

    def __post_init__(self) -> None:
        for field in dataclasses.fields(self):
            value = getattr(self, field.name)
            if field.name == "roles":
                role_names(value)  # checked: known names, at least two, none twice
                continue
            if not isinstance(value, int | float) or isinstance(value, bool) or not math.isfinite(value):
                raise EgtaError(f"parameter {field.name!r} must be a finite number, got {value!r}")
        positive = [
            "dt",
            "rod_length",
            "rod_mass",
            "goal_radius",
            "human_max_speed",
            "robot1_max_force",
            "robot2_max_force",
            "avoidance_radius",
            "weight_distance",
            "min_distance",
            "terminal_speed",
            "yield_radius",
        ]
        for name in positive:
            if getattr(self, name) <= 0:
                raise EgtaError(f"parameter {name!r} must be positive, got {getattr(self, name)!r}")
        non_negative = [
            "rod_drag",
            "rod_angular_drag",
            "human_attraction",
            "human_repulsion",
            "human_damping",
            "goal_gain",
            "velocity_damping",
            "orientation_gain",
            "orientation_damping",
            "avoidance_gain",
            "robot1_time_cost",
            "robot2_time_cost",
            "robot1_proximity_cost",
            "robot2_proximity_cost",
            "robot1_control_cost",
            "robot2_control_cost",
            "collision_distance",
            "cost_to_go",
            "cost_to_go_rollout",
            "human_noise",
            "detour_gain",
        ]
        for name in non_negative:
            if getattr(self, name) < 0:
                raise EgtaError(f"parameter {name!r} must be >= 0, got {getattr(self, name)!r}")
        if self.robots not in range(2, MAX_ROBOTS + 1):
            raise EgtaError(f"parameter 'robots' must be a whole number from 2 to {MAX_ROBOTS}, got {self.robots!r}")
        if self.load_scaling not in (0, 1):
            raise EgtaError(f"parameter 'load_scaling' must be 0 or 1, got {self.load_scaling!r}")
        if self.humans not in (1, 2, 3):
            raise EgtaError(f"parameter 'humans' must be 1, 2 or 3, got {self.humans!r}")
        if not 0 < self.yield_slowdown <= 1:
            raise EgtaError(f"parameter 'yield_slowdown' must be in (0, 1], got {self.yield_slowdown!r}")
        if not 0 < self.beta < 1:
            raise EgtaError(
                f"parameter 'beta' must be strictly between 0 and 1 (the paper's 0 < β < 1), got {self.beta!r}"
            )

    @property
    def role_names(self) -> tuple[str, ...]:
        """The role library's names, in the order of the role indices."""
        return role_names(self.roles)

    @property
    def load_factor(self) -> float:
        """How much the load is scaled for the team: ``N / 2`` with :attr:`load_scaling`, else 1."""
        return self.robots / 2 if self.load_scaling else 1.0

    @classmethod
    def names(cls) -> list[str]:
        """Every parameter name (the fields; :data:`BOTH_ROBOTS` lists the shorthands for a pair)."""
        return [f.name for f in dataclasses.fields(cls)]

    def with_overrides(self, overrides: Mapping[str, Any]) -> TransportParameters:
        """A copy with ``overrides`` applied; values may be strings (from ``--param``).

        A name of :data:`BOTH_ROBOTS` (``time_cost``, ``proximity_cost``, ``control_cost``,
        ``max_force``) sets that parameter for both robots; ``robot2_control_cost`` sets one.
        """
        values: dict[str, Any] = {}
        for name, raw in overrides.items():
            if name not in self.names() and name not in BOTH_ROBOTS:
                raise UnknownNameError("parameter", name, [*self.names(), *BOTH_ROBOTS])
            if name == "roles":
                values[name] = ",".join(role_names(raw))
                continue
            try:
                value = float(raw)
            except (TypeError, ValueError):
                raise EgtaError(f"parameter {name!r}: {raw!r} is not a number") from None
            for field in BOTH_ROBOTS.get(name, (name,)):
                values[field] = value
        return dataclasses.replace(self, **values)

    def robot(self, name: str) -> tuple[float, float]:
        """``(robot 1's, robot 2's)`` value of a per-robot parameter: ``p.robot("control_cost")``."""
        first, second = BOTH_ROBOTS[name]
        return getattr(self, first), getattr(self, second)

    def team(self, name: str) -> tuple[float, ...]:
        """Every robot's value of a per-robot parameter: odd-numbered robots take robot 1's, even ones robot 2's."""
        first, second = self.robot(name)
        return tuple(first if i % 2 == 0 else second for i in range(int(self.robots)))

    @property
    def time_cost(self) -> float:
        """p1 averaged over the robots (the team cost's weight; equal to each robot's by default)."""
        return sum(self.robot("time_cost")) / 2

    @property
    def proximity_cost(self) -> float:
        """p2 averaged over the robots (the team cost's weight)."""
        return sum(self.robot("proximity_cost")) / 2

    @property
    def control_cost(self) -> float:
        """p3 averaged over the robots."""
        return sum(self.robot("control_cost")) / 2

    @property
    def max_force(self) -> float:
        """The larger of the two robots' force limits."""
        return max(self.robot("max_force"))

    def as_dict(self) -> dict[str, float]:
        """Every parameter, by name."""
        return dataclasses.asdict(self)

    @classmethod
    def info(cls) -> list[ParameterInfo]:
        """Every parameter with its default, unit and meaning (``egta domains --params``)."""
        defaults = cls()
        return [ParameterInfo(name, getattr(defaults, name), *DESCRIPTIONS[name]) for name in cls.names()]


#: The largest team the domain simulates.
MAX_ROBOTS = 10

#: Every role a robot can take (the ``roles`` parameter chooses from these; the control laws are in
#: :mod:`.simulator`): the paper's ``leader`` and ``follower``, and two leaders that give way to the
#: humans — ``yield`` slows down as a human comes near, ``detour`` steers around them more strongly.
ROLE_LIBRARY = ("leader", "follower", "yield", "detour")


def role_names(value: Any) -> tuple[str, ...]:
    """The role names of a ``roles`` value (``"leader,follower,yield"`` or a sequence of names), checked:
    every name in :data:`ROLE_LIBRARY`, at least two, none twice; refused in one line naming the problem."""
    names = [n.strip() for n in value.split(",")] if isinstance(value, str) else [str(n).strip() for n in value]
    unknown = [n for n in names if n not in ROLE_LIBRARY]
    if unknown:
        raise EgtaError(
            f"parameter 'roles': unknown role {unknown[0]!r}; choose from {', '.join(ROLE_LIBRARY)} (comma-separated)"
        )
    if len(names) < 2:
        raise EgtaError(f"parameter 'roles' needs at least two roles, got {value!r}")
    twice = [n for n in names if names.count(n) > 1]
    if twice:
        raise EgtaError(f"parameter 'roles': {twice[0]!r} is listed twice")
    return tuple(names)


#: Shorthands that set a per-robot parameter for both robots at once.
BOTH_ROBOTS: dict[str, tuple[str, str]] = {
    name: (f"robot1_{name}", f"robot2_{name}") for name in ("time_cost", "proximity_cost", "control_cost", "max_force")
}


#: Unit and meaning of every parameter (a test checks that each field has an entry).
DESCRIPTIONS: dict[str, tuple[str, str]] = {
    "dt": ("s", "integration time step"),
    "robots": ("", "robots on the rod (2 to 10), spaced evenly end to end; robot i > 2 copies robot 1 or 2 by parity"),
    "load_scaling": (
        "",
        "1: the load is sized for N robots (mass, drag and levelling torque x N/2; humans repelled by the rod's "
        "ends); 0: the two-robot rod whatever N",
    ),
    "rod_length": ("m", "length of the carried rod"),
    "rod_mass": ("kg", "rod mass; its inertia is rod_mass * rod_length**2 / 12 (the paper's rod is massless)"),
    "rod_drag": ("N s/m", "friction on the carried rod (not in the paper)"),
    "rod_angular_drag": ("N m s", "rotational friction of the rod (not in the paper)"),
    "start_x": ("m", "rod midpoint at t = 0, x"),
    "start_y": ("m", "rod midpoint at t = 0, y"),
    "start_angle": ("rad", "rod angle at t = 0, from the horizontal"),
    "goal_x": ("m", "rod midpoint goal, x (each robot's goal is its end of the rod placed there, level)"),
    "goal_y": ("m", "rod midpoint goal, y"),
    "goal_radius": ("m", "the episode ends when the midpoint is this close to its goal"),
    "human1_start_x": ("m", "human 1 start, x (walks left to right)"),
    "human1_start_y": ("m", "human 1 start, y"),
    "human1_goal_x": ("m", "human 1 goal, x"),
    "human1_goal_y": ("m", "human 1 goal, y"),
    "human2_start_x": ("m", "human 2 start, x (walks from bottom-right to top-left)"),
    "human2_start_y": ("m", "human 2 start, y"),
    "human2_goal_x": ("m", "human 2 goal, x"),
    "human2_goal_y": ("m", "human 2 goal, y"),
    "humans": ("", "how many humans take part: 1, 2 (the paper's) or 3; human 3 is absent unless 3"),
    "human3_start_x": ("m", "human 3 start, x (walks from top to bottom)"),
    "human3_start_y": ("m", "human 3 start, y"),
    "human3_goal_x": ("m", "human 3 goal, x"),
    "human3_goal_y": ("m", "human 3 goal, y"),
    "human_attraction": ("N/m", "p^h_1 of the paper: attraction of each human to its goal"),
    "human_repulsion": ("N m", "p^h_2 of the paper: repulsion of each human from each robot"),
    "human_damping": ("1/s", "velocity damping of the humans (not in the paper)"),
    "human_max_speed": ("m/s", "speed cap of the humans"),
    "human_noise": ("m/s^2", "sd of a normal noise on each human's acceleration, per step (ours; 0: deterministic)"),
    "goal_gain": ("N", "magnitude of u^g, the push toward the robot's own goal"),
    "velocity_damping": ("N s/m", "damping of the robot end's velocity in u^g"),
    "orientation_gain": ("N m/rad", "gain of u^o, which levels the rod"),
    "orientation_damping": ("N m s/rad", "angular damping in u^o"),
    "avoidance_gain": ("N m", "gain of u^ca, the potential-field push away from humans"),
    "avoidance_radius": ("m", "humans farther than this are ignored by u^ca"),
    "weight_distance": ("m", "w = clip(1 - distance to goal / weight_distance, 0, 1) blends the leader's terms"),
    "beta": ("", "the follower copies beta of its leader's control (0 < beta < 1)"),
    "roles": ("", "the role library, comma-separated from leader, follower, yield, detour (default: the paper's two)"),
    "yield_slowdown": ("", "yield: the goal push times clip(d_h / yield_radius, yield_slowdown, 1)"),
    "yield_radius": ("m", "yield: slows down when the least rod-human distance d_h is below this"),
    "detour_gain": ("", "detour: a leader whose push away from the humans is this many times the leader's"),
    "robot1_max_force": ("N", "robot 1's force is saturated to this norm (max_force=V sets both robots)"),
    "robot2_max_force": ("N", "robot 2's force limit"),
    "robot1_time_cost": ("1/step", "p^1_1: robot 1's cost per step (time_cost=V sets both robots)"),
    "robot2_time_cost": ("1/step", "p^2_1: robot 2's cost per step"),
    "robot1_proximity_cost": (
        "m/step",
        "p^1_2: robot 1's cost per step times 1 / (least rod-human distance) (proximity_cost=V sets both)",
    ),
    "robot2_proximity_cost": ("m/step", "p^2_2: robot 2's proximity cost"),
    "robot1_control_cost": (
        "1/(N step)",
        "p^1_3: robot 1's cost per step times the norm of its own force (control_cost=V sets both)",
    ),
    "robot2_control_cost": ("1/(N step)", "p^2_3: robot 2's control cost"),
    "min_distance": ("m", "d_h is floored at this inside 1 / d_h"),
    "collision_distance": ("m", "a rod-human distance below this counts as a collision"),
    "terminal_speed": ("m/s", "cost-to-go at the look-ahead end = p1 * distance left / (terminal_speed * dt)"),
    "cost_to_go": ("", "weight of that cost-to-go (an egtakit extension); 0 plans on the paper's stage costs alone"),
    "cost_to_go_rollout": (
        "steps",
        "> 0: the cost-to-go is the simulated cost of finishing with every robot leading for up to this many "
        "steps (the weighted distance prices only what is left); 0: the weighted distance alone",
    ),
}
