"""How the transport defaults that the scenario suite is run with were chosen: a grid on the *tuning* set.

The evaluation suite (``egta reproduce --scenarios M``) must not be the set the defaults
were tuned on. This script scores a small grid of the parameters that decide whether the
planners arrive without collision — the look-ahead's ``cost_to_go`` weight and the
avoidance term's ``avoidance_gain`` and ``avoidance_radius`` — on the first ``--scenarios``
scenarios of the tuning set (:func:`~egtakit_domains.collaborative_transport.scenarios.tuning_set`,
seeded apart from the suite) and prints, per grid point, the fraction of tuning scenarios in
which open-loop and closed-loop planning each reach the goal with no collision.

Usage::

    python benchmarks/tune_suite.py [--scenarios 60] [--solver pure-then-replicator]

Not part of the test run.
"""

from __future__ import annotations

import argparse
import itertools
import sys
import time

import numpy as np

from egta_core.api import default_host
from egtakit_domains.collaborative_transport import CollaborativeTransport
from egtakit_domains.collaborative_transport.experiment import run_method
from egtakit_domains.collaborative_transport.report import summarize
from egtakit_domains.collaborative_transport.scenarios import tuning_set

#: The grid: parameter -> values tried (the other defaults stay).
GRID = {
    "cost_to_go": (1.0, 2.0, 3.0),
    "avoidance_gain": (0.5, 1.5, 3.0, 5.0),
    "avoidance_radius": (2.0, 3.0),
}


def clean_rate(overrides: dict[str, float], scenarios, solver: str) -> tuple[float, float]:
    """Fractions of ``scenarios`` in which open-loop / closed-loop arrive with no collision."""
    base = CollaborativeTransport(**overrides).parameters
    rates = []
    for mode in ("open-loop", "closed-loop"):
        clean = 0
        for scenario in scenarios:
            parameters = scenario.parameters(base)
            domain, episode = run_method(
                lambda parameters=parameters: CollaborativeTransport(**parameters),
                mode,
                lambda: default_host().solver(solver),
                seed=scenario.index,
            )
            summary = summarize(domain, episode)
            clean += summary["success"] and summary["collisions"] == 0
        rates.append(clean / len(scenarios))
    return rates[0], rates[1]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--scenarios", type=int, default=60, help="tuning scenarios (default: 60)")
    parser.add_argument("--solver", default="pure-then-replicator")
    args = parser.parse_args(argv)
    scenarios = tuning_set(args.scenarios)
    results = []
    start = time.perf_counter()
    points = list(itertools.product(*GRID.values()))
    for n, values in enumerate(points, 1):
        overrides = dict(zip(GRID, values, strict=True))
        open_rate, closed_rate = clean_rate(overrides, scenarios, args.solver)
        results.append((min(open_rate, closed_rate), open_rate + closed_rate, overrides, open_rate, closed_rate))
        print(
            f"[{n}/{len(points)}] {overrides}: open-loop {open_rate:.0%}, closed-loop {closed_rate:.0%} "
            f"({time.perf_counter() - start:.0f} s)",
            file=sys.stderr,
            flush=True,
        )
    results.sort(key=lambda r: (-r[0], -r[1]))
    print("| " + " | ".join(GRID) + " | open-loop clean | closed-loop clean |")
    print("|" + "---:|" * (len(GRID) + 2))
    for _, _, overrides, open_rate, closed_rate in results:
        cells = " | ".join(f"{v:g}" for v in overrides.values())
        print(f"| {cells} | {open_rate:.0%} | {closed_rate:.0%} |")
    best = results[0][2]
    print("\nbest (the worse planner's clean rate first): " + " ".join(f"--param {k}={v:g}" for k, v in best.items()))
    return 0 if np.isfinite(results[0][0]) else 1


if __name__ == "__main__":
    raise SystemExit(main())
