"""The entry points of egtakit's built-in solvers: one light registration object per family.

Each names its classes as lazy ``"module:attr"`` factories, so ``egta solvers`` and
``egta plugins`` import no solver code (nor nashpy or scipy); a solver's module is
imported when that solver is first built. ``tests/solvers/test_registration.py`` checks
that every summary here equals the class's own ``summary``.
"""

from __future__ import annotations

from egta_core.plugins.registry import LazyEntry, LazySolvers

_PACKAGE = __name__.rpartition(".")[0]


def _entry(name: str, module: str, attribute: str, summary: str) -> LazyEntry:
    return LazyEntry(name, f"{_PACKAGE}.{module}:{attribute}", summary)


pure_equilibria = LazySolvers(
    [
        _entry(
            "pure-equilibria",
            "pure_equilibria",
            "PureEquilibria",
            "every pure-strategy Nash equilibrium, by checking all profiles at once (N players, exact)",
        )
    ]
)
replicator_dynamics = LazySolvers(
    [
        _entry(
            "replicator-dynamics",
            "replicator_dynamics",
            "ReplicatorDynamics",
            "discrete-time replicator dynamics from seeded random starts (N players, the paper's solver)",
        )
    ]
)
replicator_newton = LazySolvers(
    [
        _entry(
            "replicator-newton",
            "replicator_newton",
            "ReplicatorNewton",
            "replicator dynamics, then Newton's method on the support: Nash equilibria to 1e-12 (N players)",
        )
    ]
)
support_search = LazySolvers(
    [
        _entry(
            "support-search",
            "support_search",
            "SupportSearch",
            "small supports first (pure, then 2 or 3 players mixing 2 strategies), solved in closed form (N players)",
        )
    ]
)
fictitious_play = LazySolvers(
    [
        _entry(
            "fictitious-play",
            "fictitious_play",
            "FictitiousPlay",
            "simultaneous fictitious play from seeded random starts (N players)",
        ),
        _entry(
            "regret-matching",
            "fictitious_play",
            "RegretMatching",
            "regret matching, average play from seeded random starts (N players)",
        ),
    ]
)
vertex_enumeration = LazySolvers(
    [
        _entry(
            "vertex-enumeration",
            "vertex_enumeration",
            "VertexEnumeration",
            "all extreme equilibria of a 2-player game by batched vertex enumeration (exact, degenerate games too)",
        )
    ]
)
nashpy = LazySolvers(
    [
        _entry(
            "nashpy-support-enumeration",
            "nashpy_solvers",
            "NashpySupportEnumeration",
            "nashpy's support enumeration (2 players; may miss equilibria of degenerate games)",
        ),
        _entry(
            "nashpy-vertex-enumeration",
            "nashpy_solvers",
            "NashpyVertexEnumeration",
            "nashpy's vertex enumeration (2 players)",
        ),
        _entry(
            "nashpy-lemke-howson",
            "nashpy_solvers",
            "NashpyLemkeHowson",
            "nashpy's Lemke-Howson from one dropped label (2 players, one equilibrium; may cycle)",
        ),
    ]
)
lemke_howson = LazySolvers(
    [
        _entry(
            "lemke-howson",
            "lemke_howson",
            "LemkeHowson",
            "one exact equilibrium of a 2-player game by Lemke-Howson, lexicographic pivoting (never cycles)",
        )
    ]
)
correlated = LazySolvers(
    [
        _entry(
            "correlated-equilibrium",
            "correlated",
            "CorrelatedEquilibriumSolver",
            "a correlated equilibrium of least expected social cost, by linear program (N players)",
        ),
        _entry(
            "coarse-correlated-equilibrium",
            "correlated",
            "CoarseCorrelatedEquilibriumSolver",
            "a coarse correlated equilibrium of least expected social cost, by linear program (N players)",
        ),
    ]
)
logit_qre = LazySolvers(
    [
        _entry(
            "logit-qre",
            "logit_qre",
            "LogitQRE",
            "logit quantal response equilibrium at a fixed temperature, traced from uniform play (N players)",
        )
    ]
)
external = LazySolvers(
    [
        _entry(
            "gambit-lcp",
            "external",
            "GambitLcp",
            "Gambit's lcp (Lemke), one equilibrium of a 2-player game (optional: pygambit)",
        ),
        _entry(
            "gambit-enummixed",
            "external",
            "GambitEnumMixed",
            "Gambit's enummixed, every extreme equilibrium of a 2-player game (optional: pygambit)",
        ),
        _entry(
            "gambit-ipa",
            "external",
            "GambitIpa",
            "Gambit's ipa, one equilibrium of an N-player game (optional: pygambit)",
        ),
        _entry(
            "quantecon-lemke-howson",
            "external",
            "QuantEconLemkeHowson",
            "QuantEcon's Lemke-Howson, one equilibrium of a 2-player game (optional: quantecon)",
        ),
    ]
)
pure_then_replicator = LazySolvers(
    [
        _entry(
            "pure-then-replicator",
            "fallback",
            "PureThenReplicator",
            "every pure equilibrium if the game has one, else replicator dynamics (N players; fast planning)",
        ),
        _entry(
            "pure-then-exact",
            "fallback",
            "PureThenExact",
            "every pure equilibrium if the game has one, else Lemke-Howson (2 players) or support search (3+)",
        ),
        _entry(
            "pure-or-least-regret",
            "fallback",
            "PureOrLeastRegret",
            "every pure equilibrium, else the pure profiles of least regret (N players; seed-free planning)",
        ),
    ]
)
