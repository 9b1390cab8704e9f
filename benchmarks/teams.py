"""Time one closed-loop replan for teams of N robots, each approach, in one process.

For N = 2, 3, 4, 6, 8, 10 (collaborative transport, two roles, k = 3, T_rs = 5) and each of
several states (the start and the states a best-response episode passes through at its switches),
times one replan of:

- ``full game`` — build every profile (prefix sharing) and solve with the planner's default
  solver (pure-or-least-regret), where the game has at most 4096 profiles (N <= 4 at k = 3), and
  ``full game, k = 2`` likewise (N <= 6);
- ``best-response`` — :mod:`egta_core.planning.exploration` (what ``search="best-response"`` runs);
- ``best-response, team utility`` — the same with every robot charged J (the aligned design);
- ``best-response, team utility, four roles`` — the aligned design with the four-role library
  (``leader,follower,yield,detour``: 64 strategies a robot, (64)^N profiles) and the rollout
  cost-to-go, as the suite runs it, where N <= 4;
- ``explore, team utility, four roles`` — the same searched by the exploration loop
  (``search="explore"``), as the team run runs it, where N <= 6;
- ``assignment (oracle)`` — the central linear-sum-assignment baseline.

Each time is the median over states of the median of ``--repeats`` calls, with no cache (a new
oracle per call). Profiles are those simulated per replan (median over states). The ratio column
is against the same approach at N = 2, measured in the same process.

Usage::

    python benchmarks/teams.py [--repeats 7] [--figure docs/figures/team_replan.png]
"""

from __future__ import annotations

import argparse
import statistics

import numpy as np
from timing import median_time

from egta_core.building.builder import build_domain_metagame
from egta_core.planning.episode import run_episode
from egta_core.planning.exploration import ProfileOracle, explore
from egta_core.planning.planner import RecedingHorizonPlanner, select_equilibrium
from egta_core.planning.utilities import UtilityOracle
from egta_core.plugins.host import load_plugins
from egta_core.solving import run_solver
from egtakit_domains.collaborative_transport import CollaborativeTransport
from egtakit_domains.collaborative_transport.experiment import FOUR_ROLES
from egtakit_domains.collaborative_transport.teams import CentralAssignment

TEAMS = (2, 3, 4, 6, 8, 10)
#: The four-role design is timed up to this team size ((64)^4 = 1.7e7 profiles in its full game).
FOUR_ROLE_LIMIT = 4
#: The four-role design searched by the exploration loop, up to the team run's limit.
EXPLORE_FOUR_ROLE_LIMIT = 6


def states_of(robots: int, count: int) -> list[np.ndarray]:
    """The start and the first states at the switches of a best-response episode."""
    domain = CollaborativeTransport(robots=robots)
    planners = [
        RecedingHorizonPlanner(CollaborativeTransport(robots=robots), i, k=3, steps_per_role=5, search="best-response")
        for i in range(robots)
    ]
    episode = run_episode(domain, planners, horizon=100, steps_per_role=5)
    steps = [record.step for record in planners[0].history][:count]
    return [episode.states[s] for s in steps]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--states", type=int, default=5, help="states per team size")
    parser.add_argument("--figure", default=None, help="write a log-log figure of replan time vs N here")
    args = parser.parse_args()
    host = load_plugins(strict=True)
    solver = host.solver("pure-or-least-regret")
    rows: list[tuple[int, str, float, float]] = []
    for n in TEAMS:
        domain = CollaborativeTransport(robots=n)
        states = states_of(n, args.states)
        approaches = {}
        for k, label in ((3, "full game"), (2, "full game, k = 2")):
            if (2**k) ** n <= 4096:

                def full(state, k=k, domain=domain):
                    game = build_domain_metagame(domain, state, k=k, steps_per_role=5)
                    return select_equilibrium(run_solver(solver, game)), game.num_profiles

                approaches[label] = full

        def best_response(state, domain=domain):
            oracle = ProfileOracle(domain, state, k=3, steps_per_role=5)
            return explore(oracle), oracle.simulated

        def aligned(state, domain=domain):
            oracle = UtilityOracle(ProfileOracle(domain, state, k=3, steps_per_role=5), domain, "team")
            return explore(oracle, objective=oracle.objective), oracle.simulated

        approaches["best-response, team utility"] = aligned
        if n <= FOUR_ROLE_LIMIT:
            four = CollaborativeTransport(robots=n, roles=FOUR_ROLES, cost_to_go_rollout=100, cost_to_go=0)

            def four_roles(state, domain=four):
                oracle = UtilityOracle(ProfileOracle(domain, state, k=3, steps_per_role=5), domain, "team")
                return explore(oracle, objective=oracle.objective), oracle.simulated

            approaches["best-response, team utility, four roles"] = four_roles
        if n <= EXPLORE_FOUR_ROLE_LIMIT:
            explored = CollaborativeTransport(robots=n, roles=FOUR_ROLES, cost_to_go_rollout=100, cost_to_go=0)

            def explore_four(state, domain=explored):
                planner = RecedingHorizonPlanner(domain, 0, k=3, steps_per_role=5, search="explore", utility="team")
                planner.role(state, 0)
                return None, planner.history[-1].profiles_simulated

            approaches["explore, team utility, four roles"] = explore_four

        def assignment(state, domain=domain):
            central = CentralAssignment(lambda: domain)
            central.assign(state, 0)
            return None, central.profiles[-1]

        approaches["best-response"] = best_response
        approaches["assignment (oracle)"] = assignment
        for label, call in approaches.items():
            call(states[0])  # warm up (imports, compiled kernels) outside the timing
            times = [median_time(lambda s=s, call=call: call(s), args.repeats) for s in states]
            profiles = [call(s)[1] for s in states]
            rows.append((n, label, 1e3 * statistics.median(times), statistics.median(profiles)))
            print(f"N={n:2d} {label:22s} {rows[-1][2]:9.2f} ms  {rows[-1][3]:8.0f} profiles", flush=True)
    base = {label: ms for n, label, ms, _ in rows if n == 2}
    print("\n| robots | approach | median replan (ms) | profiles simulated | time vs N = 2 |")
    print("|---:|---|---:|---:|---:|")
    for n, label, ms, profiles in rows:
        ratio = f"{ms / base[label]:.1f}x" if label in base else ""
        print(f"| {n} | {label} | {ms:.2f} | {profiles:.0f} | {ratio} |")
    if args.figure:
        import matplotlib
        import matplotlib.ticker

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(6.4, 4.2), dpi=120, constrained_layout=True)
        for label in dict.fromkeys(label for _, label, _, _ in rows):
            points = [(n, ms) for n, lab, ms, _ in rows if lab == label]
            ax.plot(*zip(*points, strict=True), "o-", label=label)
        ax.axhline(50, color="black", ls="--", lw=0.8, label="50 ms (goal at N = 10)")
        ax.axhline(1, color="grey", ls=":", lw=0.8, label="1 ms (goal at N = 2)")
        ax.axhline(100, color="grey", ls="-.", lw=0.8, label="100 ms (goal at N = 4, four roles)")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xticks(list(TEAMS), [str(n) for n in TEAMS])
        ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
        ax.set_xlabel("robots N (log)")
        ax.set_ylabel("median closed-loop replan, ms (log)")
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=8)
        fig.savefig(args.figure)
        print(f"\nwrote {args.figure}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
