"""Time the receding-horizon planner on the collaborative-transport domain.

Measures, in one process (median of repeats): one closed-loop replan (build the 8x8
meta-game with k=3, T_rs=5 from the initial state, solve it, select), the build alone
with prefix sharing, the same build simulating each profile on its own (the naive
baseline), and a whole closed-loop episode (T=100, both robots planning). Each with the
paper's solver (replicator dynamics), with pure-then-replicator and with the planner's default,
pure-or-least-regret.

Usage::

    python benchmarks/planner.py [--repeats 21]
"""

from __future__ import annotations

import argparse

from timing import median_time

from egta_core.building.builder import build_domain_metagame, build_metagame_naive
from egta_core.planning.episode import run_episode
from egta_core.planning.planner import RecedingHorizonPlanner, select_equilibrium
from egta_core.plugins.host import load_plugins
from egta_core.solving import run_solver
from egtakit_domains.collaborative_transport import CollaborativeTransport
from egtakit_domains.collaborative_transport.simulator import TransportSimulator


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=21)
    args = parser.parse_args()
    host = load_plugins(strict=True)
    domain = CollaborativeTransport()
    state = domain.initial_state()
    rows = []
    build = median_time(lambda: build_domain_metagame(domain, state, k=3, steps_per_role=5), args.repeats)
    few = max(3, args.repeats // 5)
    naive = median_time(lambda: build_metagame_naive(domain.simulator, domain.roles, state, k=3, steps_per_role=5), few)
    reference = CollaborativeTransport()
    reference.simulator = TransportSimulator(reference.params, compiled=False)
    numpy_build = median_time(lambda: build_domain_metagame(reference, state, k=3, steps_per_role=5), few)
    rows.append(("build 8x8 (k=3, T_rs=5), prefix sharing", build, None))
    rows.append(("build 8x8, naive (each profile alone)", naive, naive / build))
    rows.append(("build 8x8, prefix sharing, numpy reference simulator", numpy_build, numpy_build / build))
    for name in ("replicator-dynamics", "pure-then-replicator", "pure-or-least-regret"):
        solver = host.solver(name)

        def replan(solver=solver):
            game = build_domain_metagame(domain, state, k=3, steps_per_role=5)
            select_equilibrium(run_solver(solver, game))

        rows.append((f"one closed-loop replan ({name})", median_time(replan, args.repeats), None))

        def episode(name=name):
            planners = [
                RecedingHorizonPlanner(
                    CollaborativeTransport(), i, solver=host.solver(name), k=3, steps_per_role=5, mode="closed-loop"
                )
                for i in range(2)
            ]
            run_episode(CollaborativeTransport(), planners, horizon=100, steps_per_role=5)

        label = f"closed-loop episode, T=100, both robots ({name})"
        rows.append((label, median_time(episode, max(3, args.repeats // 4)), None))
    print("| what | median | ratio to the prefix-sharing build |")
    print("|---|---:|---:|")
    for label, seconds, ratio in rows:
        print(f"| {label} | {seconds * 1e3:.2f} ms | {'' if ratio is None else f'{ratio:.1f}x slower'} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
