"""How the collaborative-transport defaults were chosen: a seeded random search.

The paper publishes no numbers. This script samples parameter sets around the current
defaults and scores each on the paper's claims, on the real planners:

1. open-loop (k=3, T_rs=33): reaches the goal within T=100 with no collision, and its
   equilibrium is pure with exactly one leader and one follower in each period;
2. closed-loop (k=3, T_rs=5): reaches the goal with no collision;
3. both beat random roles (mean over ``--random-seeds`` seeds) on each player's cost
   and on team cost;
4. random roles do crowd the humans (some collision).

Usage::

    python benchmarks/tune_transport.py [--samples 400] [--seed 0] [--solver pure-then-replicator]

It prints the best parameter sets as ``--param`` lists. Not part of the test run.
"""

from __future__ import annotations

import argparse
import sys

import numpy as np

from egta_core.errors import EgtaError
from egta_core.plugins.host import load_plugins
from egtakit_domains.collaborative_transport import CollaborativeTransport
from egtakit_domains.collaborative_transport.experiment import run_method
from egtakit_domains.collaborative_transport.report import summarize

#: name -> (low, high) sampled uniformly
SPACE = {
    "control_cost": (0.5, 6.0),
    "orientation_gain": (0.5, 4.0),
    "max_force": (3.0, 8.0),
    "goal_gain": (2.0, 5.0),
    "rod_drag": (0.2, 1.5),
    "terminal_speed": (0.3, 1.2),
    "beta": (0.3, 0.8),
    "velocity_damping": (0.5, 3.0),
    "weight_distance": (1.5, 20.0),
    "proximity_cost": (0.5, 3.0),
}


def evaluate(overrides: dict, solver_name: str, random_seeds: int) -> tuple[int, dict]:
    host = load_plugins()

    def factory():
        return CollaborativeTransport(**overrides)

    def solver():
        return host.solver(solver_name)

    out = {}
    for mode in ("open-loop", "closed-loop"):
        domain, episode = run_method(factory, mode, solver)
        out[mode] = summarize(domain, episode)
    randoms = [summarize(*run_method(factory, "random", solver, seed=s)) for s in range(random_seeds)]
    random_players = np.mean([r["player_costs"] for r in randoms], axis=0)
    random_team = np.mean([r["team_cost"] for r in randoms])
    open_roles = [s["roles"] for s in out["open-loop"]["roles"]]
    # every period that happens (the goal may be reached before the third) has one leader, one follower
    split = len(open_roles) >= 2 and all(sorted(r) == ["follower", "leader"] for r in open_roles)
    checks = {
        "open_ok": out["open-loop"]["success"] and out["open-loop"]["collisions"] == 0,
        "open_split": split,
        "closed_ok": out["closed-loop"]["success"] and out["closed-loop"]["collisions"] == 0,
        "beat_random": all(
            (np.array(out[m]["player_costs"]) < random_players).all() and out[m]["team_cost"] < random_team
            for m in ("open-loop", "closed-loop")
        ),
        "random_crowds": sum(r["collisions"] for r in randoms) > 0,
    }
    details = {
        "open": [round(c, 1) for c in out["open-loop"]["player_costs"]] + [round(out["open-loop"]["team_cost"], 1)],
        "closed": [round(c, 1) for c in out["closed-loop"]["player_costs"]]
        + [round(out["closed-loop"]["team_cost"], 1)],
        "random": [round(c, 1) for c in random_players] + [round(random_team, 1)],
        "open_roles": " ".join("".join(r[0].upper() for r in roles) for roles in open_roles),
        "closed_roles": " ".join("".join(r[0].upper() for r in s["roles"]) for s in out["closed-loop"]["roles"]),
    }
    return sum(checks.values()), {**checks, **details}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=400)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--random-seeds", type=int, default=10)
    parser.add_argument("--solver", default="pure-then-replicator")
    parser.add_argument("--top", type=int, default=5)
    args = parser.parse_args()
    rng = np.random.default_rng(args.seed)
    scored = []
    for sample in range(args.samples):
        overrides = {name: round(float(rng.uniform(low, high)), 2) for name, (low, high) in SPACE.items()}
        try:
            score, info = evaluate(overrides, args.solver, args.random_seeds)
        except EgtaError as error:
            print(f"sample {sample}: skipped ({error})", file=sys.stderr)
            continue
        scored.append((score, overrides, info))
        if score == 5:
            print(f"sample {sample}: all claims hold: {overrides} {info}", file=sys.stderr, flush=True)
    scored.sort(key=lambda item: -item[0])
    for score, overrides, info in scored[: args.top]:
        print(score, " ".join(f"--param {k}={v}" for k, v in overrides.items()))
        print("   ", info)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
