"""Issue 13's measurements in one process: one exact equilibrium, the core's scoring cost, contractions.

1. **One equilibrium, 2 players**: seeded random n x n games (n = 4, 8, 12, 16; costs normal), each
   contestant's median time per game (median over ``--repeats`` calls), then the median over the
   games; the largest regret relative to the cost range. Contestants: egtakit ``lemke-howson``
   (the solver's call; and through ``run_solver``, which scores and validates) and — where
   installed — Gambit ``lcp`` stopping after one equilibrium (pygambit) and QuantEcon's
   Lemke–Howson. The ratio is against Gambit ``lcp`` (else QuantEcon). nashpy's Lemke–Howson is
   left out: it cycles forever on some of these games (it has no lexicographic rule).
2. **The common path**: ``run_solver(pure-equilibria)`` against the raw ``solve`` call on the
   collaborative-transport role-sequence games with 2, 3 and 4 robots (k = 3: 8^N profiles); and
   the core's work alone (``run_solver`` on a solver replaying a stored answer), so the sum of the
   parts timed alone can be set against the whole.
3. **N-player contractions**: one ``deviation_costs`` call (the work of a replicator step) on a random
   4-player 6^4 and 3-player 8^3 game, against the einsum that re-planned its contraction on every
   call (the code before issue 13), in the same process.
4. **N-player equilibria**: on ``--n-player-games`` seeded random 8x8x8 and 6^4 games (costs normal),
   how often each method returns a profile with regret <= 1e-8 of the cost range, and its median time:
   ``support-search``, ``replicator-newton``, ``replicator-dynamics`` (on the first ``--dynamics-games``;
   all through ``run_solver``) and, where installed, Gambit ``ipa`` (the time of its call alone).

5. **All equilibria, 2 players**: ``vertex-enumeration`` against Gambit ``enummixed`` (up to 12x12) and
   QuantEcon's ``vertex_enumeration`` on ``--all-games`` seeded random n x n games for n = 4 ... 16 and
   degenerate ones with tied integer costs (n <= 10): median time, equilibria found, and how many of
   ours each misses.

Usage::

    python benchmarks/solver_goals.py [--games 20] [--repeats 7] [--n-player-games 100]
        [--dynamics-games 20] [--all-games 3] [--limit 5] [--only SECTION]
"""

from __future__ import annotations

import argparse
import statistics
import time
import warnings

import numpy as np
from timing import median_time

from egta_core.building.builder import build_domain_metagame
from egta_core.errors import EgtaError
from egta_core.games.metagame import MetaGame, deviation_costs
from egta_core.jit import activate
from egta_core.plugins.host import load_plugins
from egta_core.solving import run_solver
from egtakit_domains.collaborative_transport import CollaborativeTransport


def relative_regret(game: MetaGame, x, y) -> float:
    """Regret over the cost range; inf for an answer that is not a pair of distributions (nashpy's NaNs)."""
    try:
        return float(game.regret([np.asarray(x, dtype=float), np.asarray(y, dtype=float)]) / game.cost_scale)
    except EgtaError:
        return float("inf")


def one_equilibrium(host, games: int, repeats: int) -> None:
    try:
        import pygambit
    except ImportError:
        pygambit = None
    try:
        from quantecon.game_theory import NormalFormGame, Player
        from quantecon.game_theory import lemke_howson as qe_lemke_howson
    except ImportError:
        NormalFormGame = None
    solver = host.solver("lemke-howson")
    solver.prepare()
    print("| n | contestant | median time per game [ms] | max regret / cost range | ratio to the reference |")
    print("|---:|---|---:|---:|---:|")
    for n in (4, 8, 12, 16):
        rows: dict[str, list[tuple[float, float]]] = {}
        for seed in range(games):
            game = MetaGame(np.random.default_rng([13, n, seed]).normal(size=(n, n, 2)))
            A, B = -game.costs[..., 0], -game.costs[..., 1]  # payoffs for the payoff-maximising libraries
            contestants = {
                "egtakit lemke-howson (solve)": lambda game=game: solver.solve(game).profiles[0],
                "egtakit lemke-howson (run_solver)": lambda game=game: (
                    run_solver(solver, game).equilibria[0].strategies
                ),
            }
            if pygambit is not None:
                gambit_game = pygambit.Game.from_arrays(A, B)

                def gambit_lcp(g=gambit_game, n=n):
                    profile = pygambit.nash.lcp_solve(g, rational=False, stop_after=1).equilibria[0]
                    players = list(g.players)
                    return [np.array([float(profile[s]) for s in p.strategies]) for p in players]

                contestants["Gambit lcp (stop after 1)"] = gambit_lcp
            if NormalFormGame is not None:
                qe_game = NormalFormGame((Player(A), Player(B.T)))
                qe_lemke_howson(qe_game, init_pivot=0)  # compile
                contestants["QuantEcon lemke_howson"] = lambda g=qe_game: qe_lemke_howson(g, init_pivot=0)
            for name, call in contestants.items():
                try:
                    x, y = call()
                except Exception:  # nashpy may fail on a game; count it as infinite regret
                    rows.setdefault(name, []).append((float("nan"), float("inf")))
                    continue
                rows.setdefault(name, []).append((median_time(call, repeats), relative_regret(game, x, y)))
        reference = next((r for r in ("Gambit lcp (stop after 1)", "QuantEcon lemke_howson") if r in rows), None)
        reference = reference or "egtakit lemke-howson (solve)"
        base = statistics.median(t for t, _ in rows[reference])
        for name, results in rows.items():
            median = statistics.median(t for t, _ in results)
            worst = max(r for _, r in results)
            print(f"| {n} | {name} | {median * 1e3:.4f} | {worst:.1e} | {median / base:.3f} |", flush=True)


class Replay:
    """A solver that returns a stored output: ``run_solver`` on it times the core's work alone."""

    name = "replay"
    summary = requirement = "a stored answer"
    checks_deadline = True

    def __init__(self, output) -> None:
        self.output = output

    def supports(self, game) -> bool:
        return True

    def solve(self, game, *, seed: int = 0, deadline=None):
        return self.output


def common_path(host, repeats: int) -> None:
    print()
    print(
        "| robots | profiles | raw pure-equilibria solve [ms] | run_solver [ms] | run_solver / raw "
        "| the core alone [ms] | raw + core alone [ms] |"
    )
    print("|---:|---:|---:|---:|---:|---:|---:|")
    solver = host.solver("pure-equilibria")
    from egta_core.games.pure_profiles import compiled_kernel

    scorer = "compiled (numba loaded)" if compiled_kernel() is not None else "numpy (numba not loaded)"
    print(f"pure-profile scorer: {scorer}")
    for robots in (2, 3, 4):
        domain = CollaborativeTransport(robots=robots)
        game = build_domain_metagame(domain, domain.initial_state(), k=3, steps_per_role=33)
        raw = median_time(lambda game=game: solver.solve(game, seed=0, deadline=None), max(repeats, 25))
        full = median_time(lambda game=game: run_solver(solver, game), max(repeats, 25))
        replay = Replay(solver.solve(game, seed=0, deadline=None))
        core = median_time(lambda game=game, replay=replay: run_solver(replay, game), max(repeats, 25))
        print(
            f"| {robots} | {game.num_profiles} | {raw * 1e3:.4f} | {full * 1e3:.4f} | {full / raw:.2f} "
            f"| {core * 1e3:.4f} | {(raw + core) * 1e3:.4f} |",
            flush=True,
        )


def replanned_einsum(costs: np.ndarray, mixed) -> list[np.ndarray]:
    """The contraction as it was before issue 13: einsum with optimize=True, planned on every call."""
    players = costs.ndim - 1
    axes = "abcdefgh"[:players]
    out = []
    for i in range(players):
        spec = f"{axes}," + ",".join(axes[j] for j in range(players) if j != i) + f"->{axes[i]}"
        others = [mixed[j] for j in range(players) if j != i]
        out.append(np.einsum(spec, costs[..., i], *others, optimize=players > 3))
    return out


def contractions(repeats: int) -> None:
    print()
    print("| game | deviation_costs now [us] | re-planned einsum (before) [us] | before / now |")
    print("|---|---:|---:|---:|")
    rng = np.random.default_rng(6)
    for shape in ((8, 8, 8), (6, 6, 6, 6)):
        costs = rng.uniform(size=(*shape, len(shape)))
        mixed = [rng.dirichlet(np.ones(n)) for n in shape]
        for a, b in zip(deviation_costs(costs, mixed), replanned_einsum(costs, mixed), strict=True):
            assert np.allclose(a, b)
        now = median_time(lambda c=costs, m=mixed: [deviation_costs(c, m) for _ in range(100)], repeats) / 100
        before = median_time(lambda c=costs, m=mixed: [replanned_einsum(c, m) for _ in range(100)], repeats) / 100
        label = "x".join(map(str, shape))
        print(f"| {label} | {now * 1e6:.1f} | {before * 1e6:.1f} | {before / now:.1f} |", flush=True)


def _gambit_ipa_in_child(game: MetaGame, limit: float):
    """Gambit ``ipa`` in a forked process, timed inside it; ``(limit, None)`` if it does not return in time.

    ``ipa`` cannot be interrupted and runs for minutes on some seeded games, so it gets the limit the
    egtakit solvers get; the child's own clock times the call, so the fork costs Gambit nothing.
    """
    import multiprocessing

    def child(connection) -> None:
        import pygambit

        gambit_game = pygambit.Game.from_arrays(*[-game.costs[..., i] for i in range(game.num_players)])
        start = time.perf_counter()
        profile = pygambit.nash.ipa_solve(gambit_game).equilibria[0]
        seconds = time.perf_counter() - start
        connection.send((seconds, [[float(profile[s]) for s in p.strategies] for p in gambit_game.players]))

    context = multiprocessing.get_context("fork")
    receive, send = context.Pipe(duplex=False)
    process = context.Process(target=child, args=(send,), daemon=True)
    process.start()
    try:
        if not receive.poll(limit):
            return limit, None
        seconds, mixed = receive.recv()
        return seconds, [np.array(x) for x in mixed]
    finally:
        if process.is_alive():
            process.kill()
        process.join()


def n_player(host, games: int, dynamics_games: int, limit: float) -> None:
    """Per method: how often it reaches regret <= 1e-8 of the cost range, and its median time per game.

    ``support-search``, ``replicator-newton`` and Gambit ``ipa`` run on ``games`` seeded games each;
    plain ``replicator-dynamics`` (seconds per game) on the first ``dynamics_games`` of them; each egtakit
    run under a time limit of ``limit`` seconds (the iterative methods spend it all where they fail).
    """
    try:
        import pygambit
    except ImportError:
        pygambit = None
    print()
    print("| game | method | games | regret <= 1e-8 | median time [ms] | slowest [ms] | worst regret / range |")
    print("|---|---|---:|---:|---:|---:|---:|")
    classes: dict[str, dict[str, int]] = {}
    for shape in ((8, 8, 8), (6, 6, 6, 6)):
        rows: dict[str, list[tuple[float, float]]] = {}
        label = "x".join(map(str, shape))
        for seed in range(games):
            game = MetaGame(np.random.default_rng([9, len(shape), seed]).normal(size=(*shape, len(shape))))
            names = ["support-search", "replicator-newton"] + (["replicator-dynamics"] if seed < dynamics_games else [])
            for name in names:
                start = time.perf_counter()
                result = run_solver(host.solver(name), game, seed=0, time_limit=limit)
                seconds = time.perf_counter() - start
                best = min((e.regret for e in result.equilibria), default=float("inf")) / game.cost_scale
                rows.setdefault(f"egtakit {name}", []).append((seconds, best))
                if name == "support-search":
                    found = result.notes[0] if result.notes else "?"
                    kind = next((k for k in ("pure", "two mixers", "three mixers") if k in found), "fallback")
                    counts = classes.setdefault(label, {})
                    counts[kind] = counts.get(kind, 0) + 1
            if pygambit is not None:
                seconds, mixed = _gambit_ipa_in_child(game, limit)
                try:
                    regret = game.regret([np.clip(x, 0, None) / np.clip(x, 0, None).sum() for x in mixed])
                except (EgtaError, TypeError):  # TypeError: stopped at the limit, no answer
                    regret = float("inf")
                rows.setdefault("Gambit ipa", []).append((seconds, regret / game.cost_scale))
        for name, results in rows.items():
            hits = sum(r <= 1e-8 for _, r in results)
            median = statistics.median(t for t, _ in results)
            slowest = max(t for t, _ in results)
            worst = max(r for _, r in results)
            print(
                f"| {label} | {name} | {len(results)} | {hits}/{len(results)} | {median * 1e3:.2f} | "
                f"{slowest * 1e3:.1f} | {worst:.1e} |",
                flush=True,
            )
    print()
    for label, counts in classes.items():
        shown = ", ".join(f"{kind} {count}" for kind, count in counts.items())
        print(f"support-search on {label}: the class that held the equilibrium — {shown}")


def _distinct(points: list[np.ndarray], tolerance: float = 1e-6) -> list[np.ndarray]:
    kept: list[np.ndarray] = []
    for p in points:
        if not any(np.abs(p - q).max() <= tolerance for q in kept):
            kept.append(p)
    return kept


def all_equilibria(host, games: int) -> None:
    """Every extreme equilibrium of 2-player games: egtakit vertex-enumeration, Gambit enummixed, QuantEcon.

    Per size, ``games`` seeded random n x n games (costs normal) and, up to 10 x 10, as many degenerate
    ones (integer costs 0..2, many ties); median time per game (each the median of 7 calls up to
    10 x 10, of 3 beyond, one call when it takes over 1 s); per contestant the distinct equilibria
    found in all (within 1e-6; Gambit lists some twice on degenerate games), how many of ours it missed
    and how many of its own we missed. egtakit's time is shown for the solver's call and through
    ``run_solver`` (which validates, scores and de-duplicates).
    """
    try:
        import pygambit
    except ImportError:
        pygambit = None
    try:
        from quantecon.game_theory import NormalFormGame, Player, vertex_enumeration
    except ImportError:
        NormalFormGame = None
    solver = host.solver("vertex-enumeration")
    solver.prepare()
    if NormalFormGame is not None:  # compile QuantEcon's numba code outside the timings
        vertex_enumeration(NormalFormGame(np.random.default_rng(0).normal(size=(3, 3, 2))))
    print()
    print(
        "| games | contestant | median time per game [ms] | distinct equilibria | of ours missed | "
        "of theirs we missed | time / egtakit (solve) |"
    )
    print("|---|---|---:|---:|---:|---:|---:|")
    ours_name = "egtakit vertex-enumeration (solve)"
    for n in (4, 6, 8, 10, 12, 14, 16):
        for kind in ("random", "tied") if n <= 10 else ("random",):
            times: dict[str, list[float]] = {}
            found: dict[str, int] = {}
            missed: dict[str, int] = {}
            extra: dict[str, int] = {}
            for seed in range(games):
                rng = np.random.default_rng([14, n, seed, kind == "tied"])
                tied = rng.integers(0, 3, size=(n, n, 2)).astype(float)
                game = MetaGame(tied if kind == "tied" else rng.normal(size=(n, n, 2)))
                A, B = game.payoffs[..., 0], game.payoffs[..., 1]
                # small games: the median of several calls (a single one is mostly noise at ~0.5 ms)
                repeats = 7 if n <= 10 else 3
                ours = run_solver(solver, game, time_limit=60)
                seconds = median_time(lambda game=game: run_solver(solver, game, time_limit=60), repeats)
                times.setdefault("egtakit vertex-enumeration (run_solver)", []).append(seconds)
                points = [np.concatenate(e.strategies) for e in ours.equilibria]
                judged = "egtakit vertex-enumeration (run_solver)"
                found[judged] = found.get(judged, 0) + len(points)

                def egtakit(game=game):
                    return [np.concatenate(p) for p in solver.solve(game, seed=0, deadline=None).profiles]

                contestants = {ours_name: egtakit}
                if pygambit is not None and n <= 12:
                    gambit_game = pygambit.Game.from_arrays(A, B)

                    def gambit(g=gambit_game):
                        result = pygambit.nash.enummixed_solve(g, rational=False).equilibria
                        return [
                            np.concatenate([[float(p[s]) for s in player.strategies] for player in g.players])
                            for p in result
                        ]

                    contestants["Gambit enummixed"] = gambit
                if NormalFormGame is not None:
                    qe_game = NormalFormGame((Player(A), Player(B.T)))
                    contestants["QuantEcon vertex_enumeration"] = lambda g=qe_game: [
                        np.concatenate(pair) for pair in vertex_enumeration(g)
                    ]
                for name, call in contestants.items():
                    start = time.perf_counter()
                    try:
                        theirs = call()
                        seconds = time.perf_counter() - start
                        if repeats > 1 and seconds < 1.0:  # Gambit's seconds-long runs: once is enough
                            seconds = median_time(call, repeats)
                    except Exception:  # e.g. qhull refusing a degenerate polytope: nothing found
                        theirs = []
                        seconds = time.perf_counter() - start
                    times.setdefault(name, []).append(seconds)
                    theirs = _distinct(theirs)
                    found[name] = found.get(name, 0) + len(theirs)
                    lost = sum(not any(np.abs(p - q).max() <= 1e-6 for q in theirs) for p in points)
                    missed[name] = missed.get(name, 0) + lost
                    more = sum(not any(np.abs(p - q).max() <= 1e-6 for q in points) for p in theirs)
                    extra[name] = extra.get(name, 0) + more
            base = statistics.median(times[ours_name])
            for name, values in times.items():
                median = statistics.median(values)
                counts = (
                    f"{found[name]} | {missed[name]} | {extra[name]}" if name in missed else f"{found[name]} | - | -"
                )
                print(
                    f"| {n}x{n} {kind} ({games}) | {name} | {median * 1e3:.2f} | {counts} | {median / base:.2f} |",
                    flush=True,
                )


def main() -> int:
    activate()  # the compiled kernels are what these tables time (egta_core.jit: plain Python until asked)
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--games", type=int, default=20)
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--n-player-games", type=int, default=100, help="seeded games per N-player shape")
    parser.add_argument("--dynamics-games", type=int, default=20, help="of those, how many plain dynamics runs on")
    parser.add_argument("--all-games", type=int, default=3, help="seeded games per size for all equilibria")
    parser.add_argument("--limit", type=float, default=5.0, help="time limit per N-player solve [s]")
    parser.add_argument("--only", choices=["one", "common", "contractions", "n-player", "all"], help="one section")
    args = parser.parse_args()
    warnings.simplefilter("ignore", RuntimeWarning)  # nashpy's overflowing tableaux
    host = load_plugins(strict=True)
    sections = {
        "one": lambda: one_equilibrium(host, args.games, args.repeats),
        "common": lambda: common_path(host, args.repeats),
        "contractions": lambda: contractions(args.repeats),
        "n-player": lambda: n_player(host, args.n_player_games, args.dynamics_games, args.limit),
        "all": lambda: all_equilibria(host, args.all_games),
    }
    for name, section in sections.items():
        if args.only in (None, name):
            section()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
