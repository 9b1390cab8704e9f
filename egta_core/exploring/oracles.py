"""Built-in best-response oracles (:class:`~egta_core.exploring.contract.BestResponseOracle`).

- :class:`ExhaustiveOracle` (``exhaustive``): every strategy of the table — or of a candidate set —
  evaluated against the others' mixture; the least cost wins, ties to the population, then to the
  lowest index. Over the whole table it is exact, so a stop is a certificate.
- :class:`ParametricOracle` (``parametric``): a continuous search over a strategy's parameter vector
  (``scipy.optimize.minimize``, bounded, from the population's best strategy and seeded random
  starts) on a :class:`~egta_core.exploring.tables.FunctionTable`; it adds the point it found to the
  table. A local search: a stop is certified only against what it found (``exhaustive = False``).

Both register through the same hook a third-party oracle uses (``egta_register_oracles``).
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from typing import Any

import numpy as np

from egta_core.errors import EgtaError


class ExhaustiveOracle:
    """The best of every strategy (or of ``candidates``), ties to the population.

    Parameters
    ----------
    candidates : sequence of sequence of int, optional
        Per player, the strategies searched (default: all of the table's). The oracle is exhaustive — its
        stop a certificate for the whole game — only when it searches them all.
    tie : float
        A strategy within ``tie`` times the table's cost scale of the best is a tie.
    """

    name = "exhaustive"
    summary = (
        "every strategy of the table against the others' mixture, ties to the population (a stop is a certificate)"
    )

    def __init__(self, candidates: Sequence[Sequence[int]] | None = None, *, tie: float = 1e-12) -> None:
        self.candidates = None if candidates is None else [sorted({int(s) for s in c}) for c in candidates]
        self.tie = float(tie)
        self.exhaustive = candidates is None

    def best_response(
        self, table: Any, player: int, mixed: Sequence[np.ndarray], population: Sequence[int]
    ) -> int | None:
        """The least-cost candidate against ``mixed``; a population member when it ties."""
        pool = list(range(table.shape[player])) if self.candidates is None else self.candidates[player]
        if not pool:
            return None
        values = table.values(player, mixed, pool)
        best = float(values.min())
        near = [pool[j] for j in np.flatnonzero(values <= best + self.tie * table.scale)]
        known = [s for s in near if s in population]
        return int(known[0] if known else near[0])


class ParametricOracle:
    """A bounded continuous search over a player's parameter vector, on a table with an open strategy set.

    Parameters
    ----------
    bounds : sequence of (low, high), or one such sequence per player
        The box each parameter is searched in (required before a search: a continuous game has no default).
    restarts : int
        Seeded uniform random starts besides the population's best strategy.
    seed : int
        Keys the starts with the player and its population size, so a run is reproducible.
    method : str
        ``scipy.optimize.minimize``'s method (a bounded one: ``L-BFGS-B``, ``Powell``, ``Nelder-Mead``,
        ``TNC``).
    """

    name = "parametric"
    summary = "bounded scipy.optimize search over a strategy's parameter vector, on a function table (local)"
    exhaustive = False

    def __init__(
        self,
        bounds: Sequence[Any] | None = None,
        *,
        restarts: int = 3,
        seed: int = 0,
        method: str = "L-BFGS-B",
        tolerance: float = 1e-12,
    ) -> None:
        if restarts < 0:
            raise EgtaError(f"restarts must be >= 0, got {restarts}")
        self.bounds = bounds
        self.restarts, self.seed, self.method, self.tolerance = int(restarts), int(seed), method, float(tolerance)

    def _bounds(self, player: int) -> np.ndarray:
        if self.bounds is None:
            raise EgtaError("the parametric oracle needs bounds: a (low, high) pair per parameter")
        array = np.asarray(self.bounds, dtype=float)
        if array.ndim == 3:
            array = array[player]
        if array.ndim != 2 or array.shape[1] != 2 or not (array[:, 0] <= array[:, 1]).all():
            raise EgtaError(f"bounds must be (low, high) pairs, one per parameter (or per player); got {self.bounds}")
        return array

    def best_response(
        self, table: Any, player: int, mixed: Sequence[np.ndarray], population: Sequence[int]
    ) -> int | None:
        """Minimise the expected cost against ``mixed`` over the box; the point found, added to ``table``."""
        from scipy.optimize import minimize

        if not (hasattr(table, "add") and hasattr(table, "evaluate")):
            raise EgtaError(
                "the parametric oracle needs a table with an open strategy set (a FunctionTable: add and evaluate), "
                "built in Python (docs/howto_explore.md); a game file or a domain has a fixed strategy set"
            )
        bounds = self._bounds(player)
        supports = [np.flatnonzero(np.asarray(m) > 0) for m in mixed]
        others = [(j, s, float(mixed[j][s])) for j in range(len(mixed)) if j != player for s in supports[j]]
        grouped = [[(s, p) for (jj, s, p) in others if jj == j] for j in range(len(mixed)) if j != player]
        combos = list(itertools.product(*grouped))

        def expected(x: np.ndarray) -> float:
            total = 0.0
            for combo in combos:
                params = []
                k = 0
                weight = 1.0
                for j in range(len(mixed)):
                    if j == player:
                        params.append(np.asarray(x, dtype=float))
                        continue
                    s, p = combo[k]
                    k += 1
                    weight *= p
                    params.append(table.parameters(j, s))
                total += weight * float(table.evaluate(params)[player])
            return total

        values = table.values(player, mixed, list(population))
        starts = [np.asarray(table.parameters(player, population[int(np.argmin(values))]), dtype=float)]
        rng = np.random.default_rng([self.seed, player, table.shape[player]])
        starts += [rng.uniform(bounds[:, 0], bounds[:, 1]) for _ in range(self.restarts)]
        best_x, best_value = None, np.inf
        for x0 in starts:
            found = minimize(expected, np.clip(x0, bounds[:, 0], bounds[:, 1]), method=self.method, bounds=bounds)
            if found.fun < best_value - self.tolerance:
                best_x, best_value = np.asarray(found.x, dtype=float), float(found.fun)
        if best_x is None:
            return None
        if best_value >= float(values.min()) - self.tolerance * table.scale:
            return int(population[int(np.argmin(values))])  # nothing better than the population: a tie goes to it
        return int(table.add(player, best_x))


__all__ = ["ExhaustiveOracle", "ParametricOracle"]
