"""Strategy exploration against OpenSpiel's double oracle, and against the full game on the transport domain.

    python benchmarks/explore.py [--repeats R]

Games (seeded, built from their rules): Kuhn poker as its 64 x 64 normal form; Gaussian zero-sum
n x n games, n = 10, 50, 100; a 3-player general-sum 12 x 12 x 12 game; the transport domain's
role-sequence game with three robots and k = 5 (32 strategies each, 32,768 profiles).

Each method runs to the same gap: the answer's NashConv (the sum of the players' regrets, computed by
egtakit's one regret function for both) at most GAP = 1e-6. egtakit's loop stops on its largest
*per-player* gain, so it runs at epsilon = GAP / 2, which bounds a two-player NashConv by GAP;
OpenSpiel's double oracle stops when the sum of the two best-response values is below its tolerance
(GAP). Cells: the distinct payoff entries each read — counted by egtakit's table; for OpenSpiel
computed from the populations at every iteration (its oracle reads every row against the
opponent's whole population). Times: median of R repeats after a warm-up run, both in this process.
egtakit's meta-solver is its default (Lemke-Howson on two players, small-support search beyond);
OpenSpiel's its LP (cvxpy with ECOS).

OpenSpiel (``pip install open_spiel cvxpy ecos``) is optional: without it its rows say so. Its double
oracle takes two-player zero-sum matrix games only, so the 3-player game and the transport game have
egtakit rows alone (the transport game against its full build).
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from egta_core.api import default_host
from egta_core.building.builder import build_domain_metagame
from egta_core.exploring import DomainTable, double_oracle
from egta_core.games.metagame import MetaGame
from tests.egta_core.exploring.test_loop import kuhn_poker

GAP = 1e-6


def zero_sum(payoff: np.ndarray) -> MetaGame:
    return MetaGame(np.stack([-payoff, payoff], axis=-1))


def nash_conv(game: MetaGame, strategies) -> float:
    return float(game.player_regrets(list(strategies)).sum())


def ours(game: MetaGame, repeats: int) -> dict:
    times, run = [], None
    double_oracle(game, epsilon=GAP, max_iterations=3)  # warm-up: the first solve of a size compiles
    for _ in range(repeats):
        start = time.perf_counter()
        run = double_oracle(game, epsilon=GAP / 2 if game.num_players == 2 else GAP, max_iterations=500)
        times.append(time.perf_counter() - start)
    assert run is not None
    return {
        "iterations": run.iterations,
        "cells": run.cells,
        "seconds": statistics.median(times),
        "nash_conv": nash_conv(game, run.strategies),
    }


def openspiel(payoff: np.ndarray, repeats: int) -> dict | str:
    try:
        import pyspiel
        from open_spiel.python.algorithms.double_oracle import DoubleOracleSolver
    except ImportError as error:
        return f"not installed ({error.name}; pip install open_spiel cvxpy)"
    game = pyspiel.create_matrix_game(payoff.tolist(), (-payoff).tolist())
    DoubleOracleSolver(game).solve(max_steps=3, tolerance=GAP, verbose=False)  # warm-up
    times = []
    for _ in range(repeats):
        solver = DoubleOracleSolver(game)
        start = time.perf_counter()
        solution, iterations, _ = solver.solve(max_steps=500, tolerance=GAP, verbose=False)
        times.append(time.perf_counter() - start)
    # replay its populations to count the cells its oracle read: every row against the other's population
    replay = DoubleOracleSolver(game)
    seen = np.zeros(payoff.shape, dtype=bool)
    for _, _, _, _ in replay.solve_yield(None, 500, GAP, False, yield_subgame=True):
        rows, columns = replay.subgame_strategies
        seen[:, columns] = True
        seen[rows, :] = True
    return {
        "iterations": iterations,
        "cells": int(seen.sum()),
        "seconds": statistics.median(times),
        "nash_conv": nash_conv(zero_sum(payoff), [np.asarray(s, dtype=float) for s in solution]),
    }


def row(name: str, method: str, result: dict | str, total: int) -> str:
    if isinstance(result, str):
        return f"| {name} | {method} | {result} | | | |"
    return (
        f"| {name} | {method} | {result['iterations']} | {result['cells']:,} ({result['cells'] / total:.1%}) | "
        f"{result['seconds'] * 1e3:.1f} ms | {result['nash_conv']:.1e} |"
    )


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    print("| game | method | iterations | cells read | time (median) | NashConv |")
    print("|---|---|---|---|---|---|")
    games = [("Kuhn poker 64×64", kuhn_poker())]
    for n in (10, 50, 100):
        games.append((f"Gaussian zero-sum {n}×{n}", np.random.default_rng(n).standard_normal((n, n))))
    for name, payoff in games:
        total = payoff.size
        print(row(name, "egtakit", ours(zero_sum(payoff), args.repeats), total), flush=True)
        print(row(name, "OpenSpiel double oracle", openspiel(payoff, args.repeats), total), flush=True)
    three = MetaGame(np.random.default_rng(3).standard_normal((12, 12, 12, 3)))
    print(row("general-sum 3 players 12×12×12", "egtakit", ours(three, args.repeats), 12**3))
    print(row("general-sum 3 players 12×12×12", "OpenSpiel double oracle", "two-player zero-sum only", 12**3))

    domain = default_host().domain("collaborative-transport", robots="3")
    state = domain.initial_state()
    times, run, table = [], None, None
    for _ in range(args.repeats):
        table = DomainTable(domain, state, k=5, steps_per_role=5)
        start = time.perf_counter()
        run = double_oracle(table, epsilon=GAP)
        times.append(time.perf_counter() - start)
    full_times = []
    for _ in range(args.repeats):
        start = time.perf_counter()
        full = build_domain_metagame(domain, state, k=5, steps_per_role=5)
        full_times.append(time.perf_counter() - start)
    assert run is not None and table is not None
    regret = float(full.regret(run.strategies))
    print()
    print("| transport, 3 robots, k = 5 | profiles simulated | time (median) | regret in the full game |")
    print("|---|---|---|---|")
    print(
        f"| exploration (stop: {run.stop}) | {table.simulated:,} of {full.num_profiles:,} "
        f"({table.simulated / full.num_profiles:.1%}) | {statistics.median(times) * 1e3:.1f} ms | {regret:.1e} |"
    )
    print(f"| full build | {full.num_profiles:,} | {statistics.median(full_times) * 1e3:.1f} ms | — |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
