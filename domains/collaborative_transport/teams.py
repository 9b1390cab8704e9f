"""Teams of N robots: the EGTA planners against the baselines a roboticist would try first.

Methods, each on the same scenarios (the evaluation suite's, with ``robots = N``), closed loop
(a switch every 5 steps, look-ahead k = 3 segments):

- ``egta best-response`` — each robot its own planner exploring pure profiles by best responses,
  every candidate confirmed against all unilateral deviations (:mod:`egta_core.planning.exploration`);
- ``egta full game`` — each robot builds and solves the whole ``8^N``-profile game (only where it
  has at most :data:`FULL_GAME_LIMIT` profiles: N <= 4); for N = 5, 6 the comparison runs at
  k = 2 instead (``egta full game, k = 2`` against ``egta best-response, k = 2``, 4^N profiles);
- ``assignment (oracle)`` — a **central oracle**: at each switch it predicts every robot's
  look-ahead cost in each role (that robot holding the role for the whole look-ahead, the others
  keeping their current roles: ``N + 1`` simulated profiles) and solves the assignment with
  :func:`scipy.optimize.linear_sum_assignment` under role capacities (at most ``ceil(N/2)``
  leaders and ``ceil(N/2)`` followers). No robot alone has this: it sees every robot's cost and
  tells every robot its role;
- ``egta best-response, team utility`` — the exploring planner with every robot charged the team
  objective ``J`` (:mod:`egta_core.planning.utilities`);
- ``egta best-response, marginal utility`` — the same with every robot charged its marginal contribution
  to ``J`` (against its all-follow null strategy), where N <= :data:`MARGINAL_TEAM_LIMIT`;
- ``egta explore, team utility, rollout, four roles`` — every robot charged ``J``, with the four-role
  library (``leader,follower,yield,detour``: 64 strategies a robot) and the rollout cost-to-go,
  searching by the exploration loop (``search="explore"``: the double oracle / PSRO of
  :mod:`egta_core.exploring`, certified against every strategy; half the profiles best-response
  search simulates here), where N <= :data:`FOUR_ROLE_TEAM_LIMIT`;
- ``central optimum (J)`` — the profile of least ``J`` over the whole look-ahead table at every
  replan (where the table has at most :data:`FULL_GAME_LIMIT` profiles: N <= 4), the team optimum
  of the look-ahead; computed by every robot alike with the ``team`` utility, it needs the whole
  table — computation no robot of a larger team can afford;
- ``central search (J)`` — where the table is too large for the central optimum (N > 4): a central
  coordinate descent on ``J`` from several starts (every robot leading, every robot following,
  alternating, the previous plan), :class:`CentralSearch`;
- ``assignment (oracle), free`` — the oracle without role capacities: it may choose every robot
  leading;
- ``random`` — each robot a uniform role at every switch (its own seed);
- ``static leaders`` / ``static alternating`` — every robot leads / robots 1, 3, ... lead and
  2, 4, ... follow, for the whole run.

One row per (scenario, N, method): team cost (the paper's team objective, time and proximity to
the humans; scored: a run that does not arrive pays the documented failure penalty), each robot's
own cost (``robot_costs``, ``;``-separated), the robots' own costs summed (what each EGTA planner
minimises for its robot: time, proximity *and* control effort, also scored), success,
collisions, time to goal, the median replan time of the slowest robot, and profiles simulated
per replan. For N <= 4 the best-response planner is also run at every state where the
full-game planner replanned (same k), and the two selections compared.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np

from egta_core.planning.episode import run_episode
from egta_core.planning.exploration import ProfileOracle, explore
from egta_core.planning.planner import RecedingHorizonPlanner, miscoordinated_switches
from egta_core.planning.utilities import Utility

from .report import summarize
from .scenarios import Scenario, suite

K = 3
STEPS_PER_ROLE = 5
HORIZON = 100
#: The full game is built only up to this many profiles (8^4).
FULL_GAME_LIMIT = 4096
#: Team sizes ``egta reproduce --robots`` uses by default.
DEFAULT_ROBOTS = (2, 4, 6, 8, 10)
#: Scenarios per team size by default (the suite's first ones).
DEFAULT_TEAM_SCENARIOS = 50
#: The four-role planner runs up to this team size: with the exploration loop a replan simulates about
#: 1,200 of the (64)^6 = 6.9e10 profiles at N = 6 (33 ms); at N = 10, 2,600 profiles and 137 ms a replan
#: would make a team run minutes longer (benchmarks/README.md).
FOUR_ROLE_TEAM_LIMIT = 6
#: The marginal-utility planner runs up to this team size: each profile it explores needs every robot's
#: null-substituted profile too (N more), which at N = 10 made the team run several minutes longer.
MARGINAL_TEAM_LIMIT = 6

METHODS = (
    "egta best-response",
    "egta full game",
    "egta best-response, k = 2",
    "egta full game, k = 2",
    "egta best-response, team utility",
    "egta best-response, marginal utility",
    "egta explore, team utility, rollout, four roles",
    "central optimum (J)",
    "central search (J)",
    "assignment (oracle)",
    "assignment (oracle), free",
    "random",
    "static leaders",
    "static alternating",
)

#: Columns of ``teams.csv``.
TEAM_COLUMNS = (
    "scenario",
    "robots",
    "method",
    "team_cost",
    "raw_team_cost",
    "team_objective",
    "robot_costs",
    "success",
    "collisions",
    "clean",
    "time_to_goal",
    "replans",
    "median_replan_ms",
    "profiles_per_replan",
    "miscoordinated",
    "agree_profile",
    "agree_first_roles",
    "compared_switches",
)


def constant_strategy(role: int, roles: int, k: int) -> int:
    """The strategy index of holding ``role`` in every one of ``k`` segments."""
    return sum(role * roles ** (k - 1 - d) for d in range(k))


class CentralAssignment:
    """The oracle baseline: one central solver tells every robot its role (see the module docstring)."""

    def __init__(
        self,
        domain_factory: Callable[[], Any],
        *,
        k: int = K,
        steps_per_role: int = STEPS_PER_ROLE,
        free: bool = False,
    ) -> None:
        self.free = free
        self.domain = domain_factory()
        self.k = k
        self.steps_per_role = steps_per_role
        self.robots = len(self.domain.roles)
        self.current = np.zeros(self.robots, dtype=np.int64)  # everyone leads at first
        self.step = -1
        self.seconds: list[float] = []
        self.profiles: list[int] = []

    def capacities(self) -> tuple[int, int]:
        """Leaders and followers the assignment may use: at most ``ceil(N/2)`` of each, or (``free``)
        any number of each, so that it can choose every robot leading."""
        if self.free:
            return self.robots, self.robots
        half = math.ceil(self.robots / 2)
        return half, half

    def assign(self, state: np.ndarray, step: int) -> np.ndarray:
        """Every robot's role for the next segment (computed once per switch)."""
        from scipy.optimize import linear_sum_assignment

        if step == self.step:
            return self.current
        start = time.perf_counter()
        oracle = ProfileOracle(self.domain, state, k=self.k, steps_per_role=self.steps_per_role)
        base = tuple(constant_strategy(int(r), 2, self.k) for r in self.current)
        profiles = []
        for i in range(self.robots):
            for role in (0, 1):
                profiles.append(base[:i] + (constant_strategy(role, 2, self.k),) + base[i + 1 :])
        costs = oracle.costs(profiles)  # (2N, N)
        predicted = np.array([[costs[2 * i + role, i] for role in (0, 1)] for i in range(self.robots)])
        leaders, followers = self.capacities()
        slots = [0] * leaders + [1] * followers
        matrix = predicted[:, slots]  # robots x slots
        rows, columns = linear_sum_assignment(matrix)
        assigned = np.empty(self.robots, dtype=np.int64)
        assigned[rows] = [slots[c] for c in columns]
        self.current = assigned
        self.step = step
        self.seconds.append(time.perf_counter() - start)
        self.profiles.append(oracle.simulated)
        return self.current

    def provider(self, robot: int) -> Callable[[np.ndarray, int], int]:
        """The role provider of one robot (the oracle answers for all)."""
        return lambda state, step: int(self.assign(state, step)[robot])


class CentralSearch:
    """A central planner of J where the whole table is too large (see the module docstring): at each
    switch, coordinate descent on J — one robot at a time moves to its role sequence of least J, the
    others held — from several starts (every robot leading, every robot following, alternating roles,
    and the previous plan shifted by one segment), the profile of least J found taken by every robot.
    Identical interests make each descent end at a pure equilibrium of the team game; the starts are
    the central planner's extra information and computation."""

    def __init__(self, domain_factory: Callable[[], Any], *, k: int = K, steps_per_role: int = STEPS_PER_ROLE):
        self.domain = domain_factory()
        self.k = k
        self.steps_per_role = steps_per_role
        self.robots = len(self.domain.roles)
        self.roles = len(self.domain.roles[0])
        self.plan: tuple[int, ...] | None = None
        self.step = -1
        self.seconds: list[float] = []
        self.profiles: list[int] = []

    def starts(self) -> list[tuple[int, ...]]:
        """All lead, all follow, alternating, and the previous plan with its first segment dropped."""
        last = self.roles**self.k - 1
        lead, follow = constant_strategy(0, self.roles, self.k), constant_strategy(1, self.roles, self.k)
        out = [(lead,) * self.robots, (follow,) * self.robots, tuple((lead, follow)[i % 2] for i in range(self.robots))]
        if self.plan is not None:  # the rest of the last plan, holding its last segment
            out.append(tuple(min(last, (s * self.roles) % self.roles**self.k + s % self.roles) for s in self.plan))
        return list(dict.fromkeys(out))

    def assign(self, state: np.ndarray, step: int) -> tuple[int, ...]:
        """Every robot's strategy for this switch (computed once per switch)."""
        from egta_core.planning.utilities import UtilityOracle

        if step == self.step and self.plan is not None:
            return self.plan
        start = time.perf_counter()
        base = ProfileOracle(self.domain, state, k=self.k, steps_per_role=self.steps_per_role)
        oracle = UtilityOracle(base, self.domain, "team")
        found = explore(oracle, self.starts(), objective=oracle.objective)
        self.plan, self.step = found.profile, step
        self.seconds.append(time.perf_counter() - start)
        self.profiles.append(base.simulated)
        return self.plan

    def provider(self, robot: int) -> Callable[[np.ndarray, int], int]:
        """The role provider of one robot (the central search answers for all): its first segment's role."""
        return lambda state, step: int(self.assign(state, step)[robot] // self.roles ** (self.k - 1))


def _planners(
    domain_factory: Callable[[], Any], search: str, seed: int, k: int = K, utility: Utility = "own"
) -> list[RecedingHorizonPlanner]:
    from egta_core.api import default_host
    from egta_core.building.cache import MemoryCache

    robots = len(domain_factory().roles)
    solver = default_host().solver("pure-or-least-regret") if search == "full" else None
    # The robots' models are the same, so each would simulate the same profiles: in this experiment they
    # share one cache (what a robot selects is unchanged; robot 1 plans first and pays the simulation, so
    # the slowest robot's replan time is still what one robot alone would take)
    shared = MemoryCache()
    return [
        RecedingHorizonPlanner(
            domain_factory(),
            i,
            solver=solver,
            k=k,
            steps_per_role=STEPS_PER_ROLE,
            mode="closed-loop",
            seed=seed + 1000 * i,  # each robot its own seed (neither search draws from it)
            search=search,  # type: ignore[arg-type]
            utility=utility,
            cache=shared,
        )
        for i in range(robots)
    ]


def _row(scenario: Scenario, robots: int, method: str, summary: Mapping[str, Any], **extra: Any) -> dict[str, Any]:
    row = {
        "scenario": scenario.name,
        "robots": robots,
        "method": method,
        "team_cost": summary["scored_team_cost"],
        "raw_team_cost": summary["team_cost"],
        # J, the declared team objective: the robots' own costs summed (effort included)
        "team_objective": float(sum(summary["scored_player_costs"])),
        # each robot's own cost (scored), robot 1 first, separated by ';' (N varies from row to row)
        "robot_costs": ";".join(f"{float(c):.6g}" for c in summary["scored_player_costs"]),
        "success": int(summary["success"]),
        "collisions": summary["collisions"],
        "clean": int(summary["success"] and summary["collisions"] == 0),
        "time_to_goal": summary["time_to_goal"],
        "replans": 0,
        "median_replan_ms": math.nan,
        "profiles_per_replan": math.nan,
        "miscoordinated": math.nan,
        "agree_profile": math.nan,
        "agree_first_roles": math.nan,
        "compared_switches": 0,
    }
    row.update(extra)
    return row


def _median(values: Sequence[float]) -> float:
    return float(np.median(values)) if len(values) else math.nan


def _planned_row(scenario, robots, method, domain, episode, planners) -> dict[str, Any]:
    _, missed = miscoordinated_switches(planners)
    replan = [max(p.history[j].seconds for p in planners) for j in range(len(planners[0].history))]
    return _row(
        scenario,
        robots,
        method,
        summarize(domain, episode),
        replans=len(replan),
        median_replan_ms=1e3 * _median(replan),
        profiles_per_replan=_median([r.profiles_simulated for r in planners[0].history]),
        miscoordinated=missed,
    )


def compare_with_full(domain_factory, episode, planners, k: int = K) -> tuple[int, int, int]:
    """At each state where the full-game planners replanned: ``(switches, same profile, same first roles)``."""
    domain = domain_factory()
    same = first = 0
    records = planners[0].history
    for record in records:
        state = episode.states[record.step]
        found = explore(ProfileOracle(domain, state, k=k, steps_per_role=STEPS_PER_ROLE))
        full = record.selected.pure_profile()
        same += found.profile == full
        first += all((a // 2 ** (k - 1)) == (b // 2 ** (k - 1)) for a, b in zip(found.profile, full, strict=True))
    return len(records), same, first


def run_team_scenario(
    scenario: Scenario, robots: int, base: Mapping[str, float], domain_class: Callable[..., Any], *, seed: int = 0
) -> list[dict[str, Any]]:
    """Every method of the module docstring on one scenario with ``robots`` robots."""
    parameters = {**scenario.parameters(base), "robots": float(robots)}

    def factory():
        return domain_class(**parameters)

    rows = []
    domain = factory()
    planners = _planners(factory, "best-response", seed)
    episode = run_episode(domain, planners, horizon=HORIZON, steps_per_role=STEPS_PER_ROLE)
    rows.append(_planned_row(scenario, robots, "egta best-response", domain, episode, planners))
    k = K if (2**K) ** robots <= FULL_GAME_LIMIT else 2 if 4**robots <= FULL_GAME_LIMIT else None
    if k is not None:
        suffix = "" if k == K else f", k = {k}"
        if k != K:
            domain = factory()
            planners = _planners(factory, "best-response", seed, k)
            episode = run_episode(domain, planners, horizon=HORIZON, steps_per_role=STEPS_PER_ROLE)
            rows.append(_planned_row(scenario, robots, f"egta best-response{suffix}", domain, episode, planners))
        domain = factory()
        planners = _planners(factory, "full", seed, k)
        episode = run_episode(domain, planners, horizon=HORIZON, steps_per_role=STEPS_PER_ROLE)
        row = _planned_row(scenario, robots, f"egta full game{suffix}", domain, episode, planners)
        compared, same, first = compare_with_full(factory, episode, planners, k)
        row.update(agree_profile=same / compared, agree_first_roles=first / compared, compared_switches=compared)
        rows.append(row)
    domain = factory()
    planners = _planners(factory, "best-response", seed, utility="team")
    episode = run_episode(domain, planners, horizon=HORIZON, steps_per_role=STEPS_PER_ROLE)
    rows.append(_planned_row(scenario, robots, "egta best-response, team utility", domain, episode, planners))
    if robots <= MARGINAL_TEAM_LIMIT:
        domain = factory()
        planners = _planners(factory, "best-response", seed, utility="marginal")
        episode = run_episode(domain, planners, horizon=HORIZON, steps_per_role=STEPS_PER_ROLE)
        rows.append(_planned_row(scenario, robots, "egta best-response, marginal utility", domain, episode, planners))
    if robots <= FOUR_ROLE_TEAM_LIMIT:
        from .experiment import FOUR_ROLES

        four = {**parameters, "roles": FOUR_ROLES, "cost_to_go_rollout": 100.0, "cost_to_go": 0.0}

        def four_factory():
            return domain_class(**four)

        domain = four_factory()
        planners = _planners(four_factory, "explore", seed, utility="team")
        episode = run_episode(domain, planners, horizon=HORIZON, steps_per_role=STEPS_PER_ROLE)
        rows.append(
            _planned_row(scenario, robots, "egta explore, team utility, rollout, four roles", domain, episode, planners)
        )
    if (2**K) ** robots <= FULL_GAME_LIMIT:  # the team optimum of J over the whole look-ahead table
        domain = factory()
        planners = _planners(factory, "full", seed, utility="team")
        episode = run_episode(domain, planners, horizon=HORIZON, steps_per_role=STEPS_PER_ROLE)
        rows.append(_planned_row(scenario, robots, "central optimum (J)", domain, episode, planners))
    else:  # beyond the table: a central search over J
        rows.append(_central_row(scenario, robots, "central search (J)", factory, CentralSearch(factory)))
    for method, free in (("assignment (oracle)", False), ("assignment (oracle), free", True)):
        rows.append(_central_row(scenario, robots, method, factory, CentralAssignment(factory, free=free)))
    generator = np.random.default_rng([seed, robots, scenario.index])
    draws = generator.integers(0, 2, size=(HORIZON // STEPS_PER_ROLE + 1, robots))
    domain = factory()
    episode = run_episode(
        domain,
        [_random_provider(draws, i) for i in range(robots)],
        horizon=HORIZON,
        steps_per_role=STEPS_PER_ROLE,
    )
    rows.append(_row(scenario, robots, "random", summarize(domain, episode)))
    for method, roles in (("static leaders", [0] * robots), ("static alternating", [i % 2 for i in range(robots)])):
        domain = factory()
        episode = run_episode(
            domain,
            [_static_provider(r) for r in roles],
            horizon=HORIZON,
            steps_per_role=STEPS_PER_ROLE,
        )
        rows.append(_row(scenario, robots, method, summarize(domain, episode)))
    return rows


#: The methods the team run also runs in worlds that are not the model (``egta reproduce --robots ...
#: --world-draws D``): the reference and the exploring planners, selfish and aligned.
TEAM_WORLD_METHODS = ("static leaders", "egta best-response", "egta best-response, team utility")


def run_team_worlds(
    scenario: Scenario,
    robots: int,
    base: Mapping[str, float],
    domain_class: Callable[..., Any],
    worlds: Mapping[str, tuple[Mapping[str, float], int]],
    *,
    seed: int = 0,
) -> list[dict[str, Any]]:
    """:data:`TEAM_WORLD_METHODS` on one scenario in worlds that are not the robots' model
    (see :func:`~.suite.run_worlds`: the same worlds, draws and seeds); rows as :func:`run_team_scenario`'s
    with ``world`` and ``draw``."""
    from .suite import drawn_world, world_draws

    parameters = {**scenario.parameters(base), "robots": float(robots)}

    def model():
        return domain_class(**parameters)

    rows = []
    for name, changes, draw, noise_seed in world_draws(scenario, parameters, worlds):
        for method in TEAM_WORLD_METHODS:
            world = drawn_world(domain_class(**{**parameters, **changes}), noise_seed)
            if method == "static leaders":
                episode = run_episode(
                    world, [_static_provider(0)] * robots, horizon=HORIZON, steps_per_role=STEPS_PER_ROLE
                )
                row = _row(scenario, robots, method, summarize(world, episode))
            else:
                utility: Utility = "team" if method.endswith("team utility") else "own"
                planners = _planners(model, "best-response", seed, utility=utility)
                episode = run_episode(world, planners, horizon=HORIZON, steps_per_role=STEPS_PER_ROLE)
                row = _planned_row(scenario, robots, method, world, episode, planners)
            rows.append({"world": name, "draw": draw, **row})
    return rows


def _central_row(scenario: Scenario, robots: int, method: str, factory, central) -> dict[str, Any]:
    """One episode of a central planner (:class:`CentralSearch`, :class:`CentralAssignment`: it answers for
    every robot, once a switch) and its row, with the central planner's replan times and profiles."""
    domain = factory()
    episode = run_episode(
        domain, [central.provider(i) for i in range(robots)], horizon=HORIZON, steps_per_role=STEPS_PER_ROLE
    )
    return _row(
        scenario,
        robots,
        method,
        summarize(domain, episode),
        replans=len(central.seconds),
        median_replan_ms=1e3 * _median(central.seconds),
        profiles_per_replan=_median(central.profiles),
    )


def _random_provider(draws: np.ndarray, robot: int) -> Callable[[np.ndarray, int], int]:
    return lambda state, step: int(draws[step // STEPS_PER_ROLE, robot])


def _static_provider(role: int) -> Callable[[np.ndarray, int], int]:
    return lambda state, step: role


def team_jobs(robots: Sequence[int], scenarios: int) -> list[tuple[Scenario, int]]:
    """Every (scenario, team size) pair of the experiment, largest teams first (they take longest)."""
    chosen = suite(scenarios)
    return [(scenario, n) for n in sorted(robots, reverse=True) for scenario in chosen]
