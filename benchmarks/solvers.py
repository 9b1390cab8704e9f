"""Time every solver on the Gambit test games and on seeded random games.

Beside egtakit's solvers, in the same process: nashpy's algorithms, and, when they
are installed (``pip install 'egtakit[bench]'``), pygambit's enumpure / enummixed /
lcp and gameanalysis' replicator dynamics. Prints a markdown table: median time
over repeats, equilibria found, max regret (scored by egtakit's one regret
computation), and the ratio of each time to the first row of its game.

Usage::

    python benchmarks/solvers.py [--repeats 7] [--time-limit 20] [--out FILE]

Anything that can hang (nashpy, Gambit) first runs once in a child process under
the time limit; only if it finishes quickly is it repeated in-process.
"""

from __future__ import annotations

import argparse
import multiprocessing
import statistics
import sys
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

from egta_core.formats import load_game
from egta_core.games.metagame import MetaGame
from egta_core.jit import activate
from egta_core.plugins.host import load_plugins
from egta_core.solving import deduplicate, score_profile

GAMES_DIR = Path(__file__).resolve().parents[1] / "tests" / "data" / "gambit"


def games() -> dict[str, MetaGame]:
    out = {p.stem: load_game(p) for p in sorted(GAMES_DIR.glob("*.nfg"))}
    rng = np.random.default_rng(20261212)
    out["random_8x8"] = MetaGame(rng.normal(size=(8, 8, 2)), title="seeded random 8x8")
    out["random_16x16"] = MetaGame(rng.normal(size=(16, 16, 2)), title="seeded random 16x16")
    out["random_8x8x8"] = MetaGame(rng.normal(size=(8, 8, 8, 3)), title="seeded random 8x8x8")
    return out


# ---------------------------------------------------------------- contestants
def egtakit_contestants(host, game: MetaGame) -> list[tuple[str, Callable[[], list]]]:
    out = []
    for entry in host.solvers:
        solver = host.solver(entry.name)
        if not solver.supports(game):
            continue
        if hasattr(solver, "prepare"):
            solver.prepare()

        def call(solver=solver):
            return solver.solve(game, seed=0, deadline=None).all_profiles(game.shape)

        out.append((f"egtakit {entry.name}", call))
    return out


def gambit_contestants(game: MetaGame) -> list[tuple[str, Callable[[], list]]]:
    try:
        import pygambit as gbt
    except ImportError:
        return []
    payoffs = np.asarray(game.payoffs)
    arrays = [np.ascontiguousarray(payoffs[..., i]) for i in range(game.num_players)]
    gambit_game = gbt.Game.from_arrays(*arrays)

    def profiles(result):
        out = []
        for eq in result.equilibria:
            out.append([np.array([float(eq[s]) for s in p.strategies]) for p in gambit_game.players])
        return out

    out = [("gambit enumpure", lambda: profiles(gbt.nash.enumpure_solve(gambit_game)))]
    if game.num_players == 2:
        nash = gbt.nash
        out.append(("gambit enummixed (float)", lambda: profiles(nash.enummixed_solve(gambit_game, rational=False))))
        out.append(("gambit lcp (float)", lambda: profiles(gbt.nash.lcp_solve(gambit_game, rational=False))))
    return out


def gameanalysis_contestants(game: MetaGame) -> list[tuple[str, Callable[[], list]]]:
    try:
        import scipy.special as sps

        if not getattr(sps.comb, "_egtakit_shim", False):  # gameanalysis 8.1 predates scipy's keyword-only comb
            original = sps.comb

            def comb(n, k, exact=False, repetition=False):
                return original(n, k, exact=exact, repetition=repetition)

            comb._egtakit_shim = True
            sps.comb = comb
        from gameanalysis import matgame, nash
    except ImportError:
        return []
    matrix = matgame.matgame(np.asarray(game.payoffs))
    splits = np.cumsum(game.shape)[:-1]

    def call():
        mix = nash.replicator_dynamics(matrix, matrix.uniform_mixture())
        return [np.split(mix, splits)]

    return [("gameanalysis replicator_dynamics", call)]


def nashpy_contestants(game: MetaGame) -> list[tuple[str, Callable[[], list]]]:
    if game.num_players != 2:
        return []
    import nashpy

    payoffs = np.asarray(game.payoffs)
    nash_game = nashpy.Game(payoffs[..., 0], payoffs[..., 1])
    return [
        ("nashpy support_enumeration", lambda: [list(e) for e in nash_game.support_enumeration()]),
        ("nashpy vertex_enumeration", lambda: [list(e) for e in nash_game.vertex_enumeration()]),
        ("nashpy lemke_howson", lambda: [list(nash_game.lemke_howson(initial_dropped_label=0))]),
    ]


# -------------------------------------------------------------------- timing
def _child(call, connection):
    try:
        start = time.perf_counter()
        result = call()
        connection.send(("ok", time.perf_counter() - start, [[np.asarray(p, float) for p in r] for r in result]))
    except Exception as error:
        connection.send(("error", 0.0, f"{type(error).__name__}: {error}"))


def first_run(call, time_limit: float):
    context = multiprocessing.get_context("fork")
    receive, send = context.Pipe(duplex=False)
    process = context.Process(target=_child, args=(call, send), daemon=True)
    process.start()
    send.close()
    ready = receive.poll(time_limit)
    outcome = receive.recv() if ready else ("timeout", time_limit, None)
    if process.is_alive():
        process.kill()
    process.join()
    return outcome


def measure(call, repeats: int, time_limit: float, isolate: bool):
    if isolate:
        status, seconds, result = first_run(call, time_limit)
        if status != "ok":
            return status, [seconds], result
        if seconds > 1.0:
            return "ok", [seconds], result
    times = []
    result = None
    for _ in range(repeats):
        start = time.perf_counter()
        result = call()
        times.append(time.perf_counter() - start)
    return "ok", times, result


def fmt_seconds(seconds: float) -> str:
    if seconds < 1e-3:
        return f"{seconds * 1e6:.1f} µs"
    if seconds < 1:
        return f"{seconds * 1e3:.2f} ms"
    return f"{seconds:.2f} s"


def main() -> int:
    activate()  # the compiled kernels are what these tables time (egta_core.jit: plain Python until asked)
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--time-limit", type=float, default=20.0)
    parser.add_argument("--games", nargs="*", help="only these games (names as in the table)")
    parser.add_argument("--out", type=Path, help="also write the markdown table here")
    args = parser.parse_args()
    host = load_plugins(strict=True)
    lines = [
        "| game | solver | median time | equilibria | max regret | time / first row |",
        "|---|---|---:|---:|---:|---:|",
    ]
    for name, game in games().items():
        if args.games and name not in args.games:
            continue
        contestants = (
            [(label, call, False) for label, call in egtakit_contestants(host, game) if "nashpy" not in label]
            + [(label, call, True) for label, call in gambit_contestants(game)]
            + [(label, call, False) for label, call in gameanalysis_contestants(game)]
            + [(label, call, True) for label, call in egtakit_contestants(host, game) if "nashpy" in label]
            + [(label, call, True) for label, call in nashpy_contestants(game)]
        )
        baseline = None
        for label, call, isolate in contestants:
            print(f"{name}: {label} ...", file=sys.stderr, flush=True)
            status, times, result = measure(call, args.repeats, args.time_limit, isolate)
            if status != "ok":
                text = "timeout" if status == "timeout" else f"error: {str(result)[:60]}"
                lines.append(f"| {name} | {label} | > {args.time_limit:g} s ({text}) | - | - | - |")
                continue
            median = statistics.median(times)
            baseline = baseline or median
            scored = []
            for profile in result:
                try:
                    scored.append(score_profile(game, profile))
                except Exception:
                    pass
            distinct = deduplicate(scored)
            regret = max((e.regret for e in distinct), default=float("nan"))
            ratio = median / baseline
            lines.append(f"| {name} | {label} | {fmt_seconds(median)} | {len(distinct)} | {regret:.1e} | {ratio:.3g} |")
    table = "\n".join(lines) + "\n"
    print(table)
    if args.out:
        args.out.write_text(table)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
