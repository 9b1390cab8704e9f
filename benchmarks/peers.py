"""The four places issue 31 measured egtakit behind a peer, timed against the peers in one run.

    python benchmarks/peers.py [--repeats R] [--games G]

1. **Lemke–Howson** on seeded random and zero-sum n × n games, n = 8, 20, 50, 100: egtakit's
   ``lemke_howson`` (the compiled path, warmed up) against QuantEcon's ``lemke_howson`` (the same
   initial label, 0), each on the same games; the time is the median over games of each game's median
   of R calls, the two solvers' calls alternating; every answer's regret (relative to the cost range) is
   checked by egtakit's one regret function.
2. **One replicator step** of one population on seeded symmetric 8 × 8 and 20 × 20 games:
   egtakit's ``one_population_step`` against egttools' ``replicator_equation`` and OpenSpiel's
   ``SinglePopulationDynamics`` (each computes the step's change for one mixture; ours the new
   mixture), median of 2,000 calls after a warm-up.
3. **What ``run_solver`` adds** to a solver's own call: Lemke–Howson on random 8 × 8 games (one
   answer), and pure equilibria on the transport domain's role-sequence games with 2, 3 and 4 robots
   (k = 3: 8², 8³, 8⁴ profiles) — ``run_solver``'s median minus the raw ``solve``'s, both warmed up.
4. **Start-up with a slow plugin**: ``egta solvers`` with a third-party plugin installed whose solver
   module imports ``scipy.optimize`` at import time, registered by a light registration object
   (``LazySolvers``) — against the same plugin registered by its heavy module.

Peers are optional (``pip install quantecon egttools open_spiel``): a missing one is a line saying so.
"""

from __future__ import annotations

import argparse
import importlib.util
import statistics
import subprocess
import sys
import tempfile
import textwrap
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from benchmarks.timing import median_time
from egta_core.games.metagame import MetaGame
from egta_core.solving.running import run_solver


def games(kind: str, n: int, count: int) -> list[np.ndarray]:
    out = []
    for seed in range(count):
        rng = np.random.default_rng([n, seed, kind == "zero-sum"])
        first = rng.standard_normal((n, n))
        second = -first if kind == "zero-sum" else rng.standard_normal((n, n))
        out.append(np.stack([first, second], axis=-1))  # costs
    return out


def lemke_howson_rows(repeats: int, count: int) -> list[str]:
    from egtakit_solvers.lemke_howson import LemkeHowson, lemke_howson

    LemkeHowson().prepare()  # compile the pivoting loop once
    quantecon = importlib.util.find_spec("quantecon") is not None
    if quantecon:
        from quantecon.game_theory import NormalFormGame, Player
        from quantecon.game_theory import lemke_howson as qe_lemke_howson
    rows = []
    for kind in ("random", "zero-sum"):
        for n in (8, 20, 50, 100):
            ours, theirs, worst = [], [], 0.0
            for costs in games(kind, n, count):
                game = MetaGame(costs)
                answer = lemke_howson(game)
                assert answer is not None
                worst = max(worst, game.regret(answer[0]) / game.cost_scale)
                if not quantecon:
                    ours.append(median_time(lambda game=game: lemke_howson(game), repeats))
                    continue
                payoffs = -costs
                g = NormalFormGame((Player(payoffs[:, :, 0]), Player(payoffs[:, :, 1].T)))
                qe_lemke_howson(g, init_pivot=0)
                mine_times, their_times = [], []
                for _ in range(repeats):  # alternating, so a slow spell of the machine falls on both
                    mine_times.append(median_time(lambda game=game: lemke_howson(game), 1))
                    their_times.append(median_time(lambda g=g: qe_lemke_howson(g, init_pivot=0), 1))
                ours.append(statistics.median(mine_times))
                theirs.append(statistics.median(their_times))
            mine = statistics.median(ours)
            if quantecon:
                peer = statistics.median(theirs)
                rows.append(
                    f"| Lemke–Howson, {kind} {n}×{n} | {mine * 1e6:.1f} µs | QuantEcon {peer * 1e6:.1f} µs | "
                    f"{peer / mine:.2f}× | regret ≤ {worst:.1e} |"
                )
            else:
                rows.append(f"| Lemke–Howson, {kind} {n}×{n} | {mine * 1e6:.1f} µs | QuantEcon not installed | | |")
    return rows


def replicator_rows() -> list[str]:
    from egtakit_solvers.replicator_dynamics import one_population_step

    rows = []
    egttools = importlib.util.find_spec("egttools") is not None
    openspiel = importlib.util.find_spec("open_spiel") is not None
    for n in (8, 20):
        payoff = np.random.default_rng(n).uniform(0.05, 1.05, (n, n))
        x = np.random.default_rng(n + 1).dirichlet(np.ones(n))
        one_population_step(payoff, x)
        mine = median_time(lambda payoff=payoff, x=x: one_population_step(payoff, x), 2000)
        peers = []
        if egttools:
            from egttools.analytical import replicator_equation

            replicator_equation(x, payoff)
            peers.append(("egttools", median_time(lambda x=x, payoff=payoff: replicator_equation(x, payoff), 2000)))
        if openspiel:
            from open_spiel.python.egt import dynamics

            single = dynamics.SinglePopulationDynamics(np.stack([payoff, payoff.T]), dynamics.replicator)
            single(x)
            peers.append(("OpenSpiel", median_time(lambda single=single, x=x: single(x), 2000)))
        text = ", ".join(f"{name} {t * 1e6:.1f} µs ({t / mine:.1f}×)" for name, t in peers) or "peers not installed"
        rows.append(f"| replicator step, one population, {n}×{n} | {mine * 1e6:.1f} µs | {text} | | |")
    return rows


def overhead_rows(repeats: int) -> list[str]:
    from egta_core.api import default_host
    from egta_core.building.builder import build_domain_metagame

    host = default_host()
    rows = []
    lh = host.solver("lemke-howson")
    lh.prepare()
    added = []
    for seed in range(10):
        game = MetaGame(np.random.default_rng(seed).standard_normal((8, 8, 2)))
        run_solver(lh, game)
        raw = median_time(lambda game=game: lh.solve(game, seed=0, deadline=None), repeats)
        full = median_time(lambda game=game: run_solver(lh, game, seed=0, bootstrap=0), repeats)
        added.append(full - raw)
    rows.append(
        f"| run_solver around Lemke–Howson, random 8×8 | +{statistics.median(added) * 1e6:.1f} µs over the raw solve "
        "| goal ≤ 30 µs | | |"
    )
    pure = host.solver("pure-equilibria")
    for robots in (2, 3, 4):
        domain = host.domain("collaborative-transport", robots=str(robots))
        game = build_domain_metagame(domain, domain.initial_state(), k=3, steps_per_role=5)
        run_solver(pure, game)
        raw = median_time(lambda game=game: pure.solve(game, seed=0, deadline=None), repeats)
        full = median_time(lambda game=game: run_solver(pure, game, seed=0, bootstrap=0), repeats)
        rows.append(
            f"| run_solver around pure equilibria, transport {robots} robots ({game.num_profiles:,} profiles) | "
            f"+{(full - raw) * 1e6:.1f} µs over the raw solve ({raw * 1e6:.0f} µs) | goal ≤ 100 µs | | |"
        )
    return rows


_HEAVY = """
import scipy.optimize  # the slow import a plugin's solver module might make at import time

from egtakit_solvers.pure_equilibria import PureEquilibria


class SlowPluginSolver(PureEquilibria):
    name = "slow-plugin-solver"
    summary = "a third-party solver whose module imports scipy.optimize"
"""
_LIGHT = """
from egta_core.plugins.registry import LazyEntry, LazySolvers

solvers = LazySolvers([LazyEntry("slow-plugin-solver", "slow_plugin.heavy:SlowPluginSolver", "a slow plugin")])
"""
_HEAVY_HOOK = """
from egta_core.plugins.hookspecs import hookimpl
from slow_plugin.heavy import SlowPluginSolver


@hookimpl
def egta_register_solvers(registry):
    registry.add("slow-plugin-solver", SlowPluginSolver)
"""


def startup_rows(repeats: int) -> list[str]:
    rows = []
    with tempfile.TemporaryDirectory() as scratch:
        root = Path(scratch)
        package = root / "slow_plugin"
        package.mkdir()
        (package / "__init__.py").write_text("")
        (package / "heavy.py").write_text(textwrap.dedent(_HEAVY))
        (package / "light.py").write_text(textwrap.dedent(_LIGHT))
        (package / "hooks.py").write_text(textwrap.dedent(_HEAVY_HOOK))
        launcher = root / "egta_with_plugin.py"
        launcher.write_text(
            textwrap.dedent(
                """
                import sys
                from importlib import metadata

                from egta_core.cli import main

                value = sys.argv.pop(1)
                extra = metadata.EntryPoint(name="slow-plugin", value=value, group="egta")
                original = metadata.entry_points

                def entry_points(**selection):
                    found = original(**selection)
                    return list(found) + [extra] if selection.get("group") == "egta" else found

                metadata.entry_points = entry_points
                sys.exit(main(sys.argv[1:]))
                """
            )
        )
        for label, value in (
            ("light registration (LazySolvers)", "slow_plugin.light:solvers"),
            ("heavy module", "slow_plugin.hooks"),
        ):
            command = [sys.executable, str(launcher), value, "solvers"]
            subprocess.run(command, cwd=root, check=True, capture_output=True)
            seconds = median_time(
                lambda command=command: subprocess.run(command, cwd=root, check=True, capture_output=True), repeats
            )
            listed = "slow-plugin-solver" in subprocess.run(command, cwd=root, capture_output=True, text=True).stdout
            rows.append(
                f"| `egta solvers` with a plugin importing scipy.optimize, {label} | {seconds:.2f} s | goal ≤ 0.35 s "
                f"(light) | listed: {listed} | |"
            )
    return rows


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--repeats", type=int, default=21)
    parser.add_argument("--games", type=int, default=10, help="seeded games of each kind and size (default 10)")
    args = parser.parse_args()
    print("| work | egtakit | peer | peer ÷ egtakit | check |")
    print("|---|---|---|---|---|")
    for part in (
        lambda: lemke_howson_rows(args.repeats, args.games),
        replicator_rows,
        lambda: overhead_rows(args.repeats),
        lambda: startup_rows(max(3, args.repeats // 3)),
    ):
        for row in part():
            print(row, flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
