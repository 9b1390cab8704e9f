"""The collaborative-transport simulator (the paper's Section V), batch-first.

State vector (length 20)::

    0 x_r   1 y_r   2 vx    3 vy      rod midpoint and its velocity
    4 alpha 5 omega                   rod angle to the horizontal and its rate
    6 h1x   7 h1y   8 h1vx  9 h1vy    human 1 position, velocity
    10 h2x  11 h2y  12 h2vx 13 h2vy   human 2 position, velocity
    14 h3x  15 h3y  16 h3vx 17 h3vy   human 3 position, velocity (unused unless humans = 3)
    18 done                           1.0 once the rod reached its goal (absorbing)
    19 clock                          steps since the episode began (the noise's time index)

Only the first ``humans`` (parameter: 1, 2 or 3) human slots take part; an absent human
stays where it is and is seen by nobody.

Robot 1 holds the rod's left end (``x_r - L/2 (cos a, sin a)``), robot 2 its right end. With
``robots = N > 2`` (parameter; egtakit's extension to teams) the ``N`` robots hold the rod at
points spaced evenly from its left end (robot 1) to its right end (robot ``N``): offsets
``r_i = -L/2 + (i - 1) L / (N - 1)`` along it. Odd-numbered robots take robot 1's costs and
force limit, even-numbered robots robot 2's. Roles: the ``roles`` parameter's names, by index
(default: 0 = ``leader``, 1 = ``follower``), each one of the control laws below.

Dynamics per step ``dt`` (semi-implicit Euler), with each robot's force ``u^i``:

- rod: ``m x_r'' = u^1 + u^2 - c v`` and ``I alpha'' = sum_i r_i x u^i - c_a omega`` with
  ``r_i`` the robot's offset from the midpoint, ``I = m L^2 / 12`` and friction ``c``, ``c_a``
  on the carried object (ours: without it the rod coasts and roles stop mattering). The paper writes
  ``x_r'' = sum u^i`` and ``alpha'' = sum u^i x (x^i - x_b)``: no mass, no inertia, and the
  cross product in the order that gives the torque's opposite sign; we use the physical
  torque ``r x F`` and a rod with mass and inertia (egtakit's choice);
- humans: the paper's potential field, ``x_h'' = p1 (g_h - x_h)/|g_h - x_h|^2 + p2 sum_i
  (x_h - x^i)/|x_h - x^i|^2``, with the distances floored (1 m to the goal, 0.3 m to a
  robot), plus velocity damping and a speed cap (ours), so that humans settle at their goals.

Controllers (the roles), per robot, as the paper writes them:

- ``u_leader = (1 - w) u^g + w u^o + u^ca``;
- ``u_follower = w beta u_leader + (1 - w) u^o + u^ca``, where ``u_leader`` is the leader
  law evaluated for this robot (what it would do as leader; needs no communication and
  is defined when both robots follow);
- ``u^g`` pulls the robot's end toward its own goal (the rod's goal, level), with
  velocity damping; ``u^o`` pushes the end perpendicular to the rod to level it;
  ``u^ca`` pushes away from humans within ``avoidance_radius``; with ``N`` robots robot ``i``'s
  share of the levelling torque ``tau`` is ``u^o_i = tau * 2 r_i / sum_j r_j^2`` along the rod's
  normal (for two robots ``tau / (L/2)`` each, the total torque ``2 tau`` whatever ``N``);
  ``w = clip(1 - d_goal /
  weight_distance, 0, 1)`` goes to one near the goal; the force is saturated to
  ``max_force``.

Two more roles, egtakit's, that trade progress against the humans (``--param
roles=leader,follower,yield,detour``; the paper's two stay the default):

- ``u_yield = (1 - w) s u^g + w u^o + u^ca`` with ``s = clip(d_h / yield_radius, yield_slowdown, 1)``:
  a leader that slows its push to the goal as a human comes within ``yield_radius`` of the rod
  (``d_h``, the least rod-human distance), letting the human pass first;
- ``u_detour = (1 - w) u^g + w u^o + detour_gain u^ca``: a leader that steers around the humans with
  a push ``detour_gain`` times the leader's.

Stage cost of robot ``i``: ``p^i_1 + p^i_2 / d_h + p^i_3 |u^i|`` (each robot its own
preference vector ``p^i``) with ``d_h`` the least distance from the rod (a segment) to a
human; each robot's force is saturated at its own limit. A look-ahead's cost-to-go
(``terminal_cost``, ours) is ``p^i_1 * d / (terminal_speed * dt)``: the time cost of the way ``d`` left at a nominal
speed. Without it a short look-ahead sees no reason to make progress.

Noise (parameter ``human_noise``, default 0, ours): each human's acceleration gets
``human_noise * xi`` with ``xi`` a standard normal 2-vector, one per human and step. A simulator
holds one *realization* of that noise — a table indexed by the clock, drawn from its
``noise_seed`` — so every profile simulated with it sees the same noise at the same time (common
random numbers); :meth:`TransportSimulator.sample` gives another realization. With
``human_noise = 0`` nothing is drawn and the numbers are the noise-free ones, bit for bit.
"""

from __future__ import annotations

import numpy as np

from egta_core.errors import EgtaError
from egta_core.jit import activate

from . import kernel
from .parameters import ROLE_LIBRARY, TransportParameters

STATE_SIZE = 20
DONE = 18  #: index of the done flag
CLOCK = 19  #: index of the clock (steps since the episode began)
#: Steps of noise a realization holds (the clock wraps around past it).
NOISE_STEPS = 4096
HUMAN_SLOTS = 3
ROLES = ("leader", "follower")  #: the paper's roles (the default role library)
LEADER, FOLLOWER, YIELD, DETOUR = 0, 1, 2, 3  #: the control laws, indices of ROLE_LIBRARY
_SIGNS = np.array([-1.0, 1.0])  # robot 1: left end, robot 2: right end


def attachment_offsets(robots: int, half: float) -> np.ndarray:
    """Where each robot holds the rod: signed distances from the midpoint, ``(robots,)``, left to right."""
    if robots == 2:
        return _SIGNS * half
    return -half + np.arange(robots) * (2 * half / (robots - 1))


class TransportSimulator:
    """Batch-first simulator of two (or up to ten) robots carrying a rod past one to three humans.

    Parameters
    ----------
    parameters : TransportParameters
    compiled : bool, optional
        Use the compiled kernel (:mod:`~domains.collaborative_transport.kernel`) in
        :meth:`advance`; default: whenever numba is available. The numpy code is the
        reference and gives the same numbers to about 1e-13.
    """

    state_size = STATE_SIZE

    def __init__(
        self, parameters: TransportParameters | None = None, *, compiled: bool | None = None, noise_seed: int = 0
    ) -> None:
        p = parameters or TransportParameters()
        self.parameters = p
        self.compiled = kernel.AVAILABLE if compiled is None else (compiled and kernel.AVAILABLE)
        # every step runs the kernel: compiled code always pays here (egta_core.jit)
        self.compiled = self.compiled and activate()
        # the two implementations differ in the last bits: keep their cache entries apart
        self.version = "collaborative-transport/4+" + ("numba" if self.compiled else "numpy")
        self.noise_seed = int(noise_seed)
        self.noise_scale = float(p.human_noise)
        if self.noise_scale > 0:
            self.noise = np.random.default_rng([self.noise_seed]).standard_normal((NOISE_STEPS, HUMAN_SLOTS, 2))
            self.version += f"+noise{self.noise_seed}"
        else:
            self.noise = np.zeros((1, HUMAN_SLOTS, 2))
        self.num_players = int(p.robots)
        self._kernel_parameters = kernel.parameter_array(p)
        self.half = p.rod_length / 2
        self.offsets = attachment_offsets(self.num_players, self.half)
        # each robot's share of the levelling force, in units of torque / half (exactly -1 and 1 for two robots)
        # a load sized for the team (load_scaling): mass, drag and the levelling torque scale with N / 2
        factor = p.load_factor
        self.mass, self.drag, self.angular_drag = p.rod_mass * factor, p.rod_drag * factor, p.rod_angular_drag * factor
        self.torque_shares = (
            factor * (self.offsets / self.half) * (2 * self.half * self.half / float(np.sum(self.offsets**2)))
        )
        self.inertia = self.mass * p.rod_length**2 / 12
        # who repels the humans: the rod's two ends (a load sized for the team), or every robot
        self.repelling = np.array([0, self.num_players - 1]) if p.load_scaling else np.arange(self.num_players)
        self.goal = np.array([p.goal_x, p.goal_y])
        self.robot_goals = np.stack([p.goal_x + self.offsets, np.full(self.num_players, p.goal_y)], axis=1)
        self.humans = int(p.humans)
        self.human_goals = np.array(
            [[getattr(p, f"human{h + 1}_goal_x"), getattr(p, f"human{h + 1}_goal_y")] for h in range(self.humans)]
        )
        #: each role index's control law (an index of ROLE_LIBRARY)
        self.role_names = p.role_names
        self.laws = np.array([ROLE_LIBRARY.index(name) for name in self.role_names], dtype=np.int64)
        self.max_force = np.array(p.team("max_force"))
        self.weights = np.array([p.team("time_cost"), p.team("proximity_cost"), p.team("control_cost")])  # (3, N)

    def sample(self, seed: int) -> TransportSimulator:
        """Another realization of the humans' noise, drawn from ``seed`` (:class:`~egta_core.contracts.Stochastic`)."""
        return TransportSimulator(self.parameters, compiled=self.compiled, noise_seed=seed)

    @property
    def is_stochastic(self) -> bool:
        """Whether samples differ (``human_noise > 0``)."""
        return self.noise_scale > 0

    # ------------------------------------------------------------------ states
    def initial_state(self) -> np.ndarray:
        """The paper's start: rod bottom-left, level, at rest; humans at their starts."""
        p = self.parameters
        state = np.zeros(STATE_SIZE)
        state[0:2] = p.start_x, p.start_y
        state[4] = p.start_angle
        for h in range(HUMAN_SLOTS):
            state[6 + 4 * h : 8 + 4 * h] = getattr(p, f"human{h + 1}_start_x"), getattr(p, f"human{h + 1}_start_y")
        return state

    def robot_positions(self, states: np.ndarray) -> np.ndarray:
        """Positions of the robots, ``(B, N, 2)``: ``[:, i]`` is robot ``i``'s (x, y)."""
        direction = np.stack([np.cos(states[:, 4]), np.sin(states[:, 4])], axis=-1)
        return states[:, None, 0:2] + self.offsets[None, :, None] * direction[:, None, :]

    def human_positions(self, states: np.ndarray) -> np.ndarray:
        """Positions of the humans taking part, ``(B, humans, 2)``."""
        return np.stack([states[:, 6 + 4 * h : 8 + 4 * h] for h in range(self.humans)], axis=1)

    def human_velocities(self, states: np.ndarray) -> np.ndarray:
        """Velocities of the humans taking part, ``(B, humans, 2)``."""
        return np.stack([states[:, 8 + 4 * h : 10 + 4 * h] for h in range(self.humans)], axis=1)

    def human_distance(self, states: np.ndarray) -> np.ndarray:
        """Least distance from the rod (a segment) to any human, ``(B,)``."""
        robots = self.robot_positions(states)
        humans = self.human_positions(states)
        return _segment_distance(robots[:, 0], robots[:, -1], humans, self.parameters.rod_length)

    # -------------------------------------------------------------- dynamics
    def controls(self, states: np.ndarray, laws: np.ndarray) -> np.ndarray:
        """Each robot's force under its control law ``laws (B, N)`` (indices of ``ROLE_LIBRARY``),
        ``(B, N, 2)``, saturated at its ``max_force``."""
        p = self.parameters
        cos, sin = np.cos(states[:, 4]), np.sin(states[:, 4])
        direction = np.stack([cos, sin], axis=-1)  # (B, 2)
        normal = np.stack([-sin, cos], axis=-1)
        offsets = self.offsets[None, :, None] * direction[:, None, :]  # (B, robot, 2)
        positions = states[:, None, 0:2] + offsets
        omega = states[:, 5]
        velocities = states[:, None, 2:4] + omega[:, None, None] * self.offsets[None, :, None] * normal[:, None, :]
        to_goal = self.robot_goals[None] - positions
        distance = np.sqrt(np.einsum("brk,brk->br", to_goal, to_goal))
        u_goal = p.goal_gain * to_goal / np.maximum(distance, 0.5)[..., None] - p.velocity_damping * velocities
        angle = np.arctan2(sin, cos)  # wrapped
        torque = -p.orientation_gain * angle - p.orientation_damping * omega
        u_orient = (torque / self.half)[:, None, None] * self.torque_shares[None, :, None] * normal[:, None, :]
        humans = self.human_positions(states)  # (B, human, 2)
        away = positions[:, :, None, :] - humans[:, None, :, :]  # (B, robot, human, 2)
        gap = np.maximum(np.sqrt(np.einsum("brhk,brhk->brh", away, away)), 1e-6)
        push = np.maximum(1.0 / gap - 1.0 / p.avoidance_radius, 0.0) / gap
        u_avoid = p.avoidance_gain * np.einsum("brh,brhk->brk", push, away)
        w = np.clip(1.0 - distance / p.weight_distance, 0.0, 1.0)[..., None]
        u_leader = (1 - w) * u_goal + w * u_orient + u_avoid
        u_follower = w * p.beta * u_leader + (1 - w) * u_orient + u_avoid
        forces = np.where((laws == LEADER)[..., None], u_leader, u_follower)
        if (laws >= YIELD).any():  # the roles that give way to the humans
            slow = np.clip(self.human_distance(states) / p.yield_radius, p.yield_slowdown, 1.0)[:, None, None]
            u_yield = (1 - w) * slow * u_goal + w * u_orient + u_avoid
            u_detour = (1 - w) * u_goal + w * u_orient + p.detour_gain * u_avoid
            forces = np.where((laws == YIELD)[..., None], u_yield, forces)
            forces = np.where((laws == DETOUR)[..., None], u_detour, forces)
        norm = np.sqrt(np.einsum("brk,brk->br", forces, forces))
        return forces * np.minimum(1.0, self.max_force[None] / np.maximum(norm, 1e-12))[..., None]

    def step(self, states: np.ndarray, laws: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """One step of every state under the control laws ``laws (B, N)``: ``(new states (B, 20), stage
        costs (B, N))``."""
        p = self.parameters
        forces = self.controls(states, laws)
        effort = np.sqrt(np.einsum("brk,brk->br", forces, forces))
        distance = np.maximum(self.human_distance(states), p.min_distance)
        p1, p2, p3 = self.weights
        costs = p1[None] + p2[None] / distance[:, None] + p3[None] * effort
        new = states.copy()
        cos, sin = np.cos(states[:, 4]), np.sin(states[:, 4])
        # rod: translation and rotation
        acceleration = (forces.sum(axis=1) - self.drag * states[:, 2:4]) / self.mass
        offsets_x, offsets_y = self.offsets * cos[:, None], self.offsets * sin[:, None]
        torque = (offsets_x * forces[:, :, 1] - offsets_y * forces[:, :, 0]).sum(axis=1)
        new[:, 2:4] += acceleration * p.dt
        new[:, 0:2] += new[:, 2:4] * p.dt
        new[:, 5] += (torque - self.angular_drag * states[:, 5]) / self.inertia * p.dt
        new[:, 4] += new[:, 5] * p.dt
        # humans: potential field (goal attraction, repulsion from robots), damping, speed cap
        robots = self.robot_positions(states)[:, self.repelling]
        humans = self.human_positions(states)
        velocities = self.human_velocities(states)
        to_goal = self.human_goals[None] - humans
        attraction = to_goal / np.maximum(np.einsum("bhk,bhk->bh", to_goal, to_goal), 1.0)[..., None]
        away = humans[:, :, None, :] - robots[:, None, :, :]  # (B, human, robot, 2)
        repulsion = (away / np.maximum(np.einsum("bhrk,bhrk->bhr", away, away), 0.09)[..., None]).sum(axis=2)
        accel_h = p.human_attraction * attraction + p.human_repulsion * repulsion - p.human_damping * velocities
        if self.noise_scale > 0:  # this step's noise (the clock before it), the same for every profile
            tau = states[:, CLOCK].astype(np.int64) % len(self.noise)
            accel_h = accel_h + self.noise_scale * self.noise[tau][:, : self.humans]
        velocities = velocities + accel_h * p.dt
        speed = np.sqrt(np.einsum("bhk,bhk->bh", velocities, velocities))
        velocities = velocities * np.minimum(1.0, p.human_max_speed / np.maximum(speed, 1e-12))[..., None]
        humans = humans + velocities * p.dt
        for h in range(self.humans):
            new[:, 6 + 4 * h : 8 + 4 * h] = humans[:, h]
            new[:, 8 + 4 * h : 10 + 4 * h] = velocities[:, h]
        reached = np.hypot(new[:, 0] - self.goal[0], new[:, 1] - self.goal[1]) < p.goal_radius
        new[:, DONE] = np.maximum(states[:, DONE], reached)
        new[:, CLOCK] = states[:, CLOCK] + 1
        finished = states[:, DONE] > 0.5  # absorbing: no motion, no cost
        if finished.any():
            new[finished] = states[finished]
            costs[finished] = 0.0
        return new, costs

    def advance(self, states: np.ndarray, roles: np.ndarray, steps: int) -> tuple[np.ndarray, np.ndarray]:
        """Advance ``states (B, 19)`` by ``steps`` with ``roles (B, N)`` held; costs summed, ``(B, N)``."""
        states = np.asarray(states, dtype=float)
        roles = np.asarray(roles)
        if states.ndim != 2 or states.shape[1] != STATE_SIZE:
            raise EgtaError(f"states must have shape (B, {STATE_SIZE}), got {states.shape}")
        n = self.num_players
        if roles.shape != (len(states), n):
            raise EgtaError(f"roles must have shape ({len(states)}, {n}), got {roles.shape}")
        if ((roles < 0) | (roles >= len(self.laws))).any():
            named = ", ".join(f"{i} ({name})" for i, name in enumerate(self.role_names))
            raise EgtaError(f"roles must be role indices: {named}")
        return self._advance(states, self.laws[np.asarray(roles, dtype=np.int64)], steps)

    def _advance(self, states: np.ndarray, laws: np.ndarray, steps: int) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`advance` with control laws (indices of ``ROLE_LIBRARY``) instead of role indices."""
        n = self.num_players
        if self.compiled:
            return kernel.advance_team_kernel(
                np.ascontiguousarray(states),
                np.ascontiguousarray(laws, dtype=np.int64),
                int(steps),
                self._kernel_parameters,
                self.offsets,
                self.torque_shares,
                self.max_force,
                np.ascontiguousarray(self.weights),
                self.noise,
                self.noise_scale,
            )
        total = np.zeros((len(states), n))
        for _ in range(int(steps)):
            states, costs = self.step(states, laws)
            total += costs
        return states, total

    def terminal_cost(self, states: np.ndarray) -> np.ndarray:
        """Cost-to-go at the end of a look-ahead, ``(B, N)``.

        With ``cost_to_go_rollout = H > 0``: the simulated cost of finishing from each state with every
        robot leading, for up to ``H`` steps (the same simulator, so the same costs a run would pay),
        plus the weighted distance below for what is left after them. Otherwise the weighted distance
        alone: the time cost of the way left at a nominal speed, times ``cost_to_go``.
        """
        p = self.parameters
        if p.cost_to_go_rollout > 0:
            leading = np.full((len(states), self.num_players), LEADER, dtype=np.int64)  # the leader's law
            end, cost = self._advance(np.asarray(states, dtype=float), leading, int(p.cost_to_go_rollout))
            return cost + self._distance_cost(end)
        return self._distance_cost(states)

    def _distance_cost(self, states: np.ndarray) -> np.ndarray:
        p = self.parameters
        left = np.hypot(states[:, 0] - self.goal[0], states[:, 1] - self.goal[1]) * (states[:, DONE] < 0.5)
        steps_left = left / (p.terminal_speed * p.dt)
        return p.cost_to_go * steps_left[:, None] * self.weights[0][None]


def _segment_distance(a: np.ndarray, b: np.ndarray, points: np.ndarray, length: float) -> np.ndarray:
    """Least distance from segments ``a-b`` (``(B, 2)`` each) to ``points (B, H, 2)``; ``(B,)``."""
    ab = b - a
    rel = points - a[:, None, :]
    t = np.clip(np.einsum("bhk,bk->bh", rel, ab) / (length * length), 0.0, 1.0)
    closest = a[:, None, :] + t[..., None] * ab[:, None, :]
    gap = points - closest
    return np.sqrt(np.einsum("bhk,bhk->bh", gap, gap)).min(axis=1)
