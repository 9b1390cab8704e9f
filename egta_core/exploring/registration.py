"""The entry point of egtakit's built-in best-response oracles (a light registration: nothing imported)."""

from __future__ import annotations

from egta_core.plugins.registry import LazyEntry, LazyOracles

oracles = LazyOracles(
    [
        LazyEntry(
            "exhaustive",
            "egta_core.exploring.oracles:ExhaustiveOracle",
            "every strategy of the table against the others' mixture, ties to the population (a stop is a certificate)",
        ),
        LazyEntry(
            "parametric",
            "egta_core.exploring.oracles:ParametricOracle",
            "bounded scipy.optimize search over a strategy's parameter vector, on a function table (local)",
        ),
    ]
)
