"""Logit quantal response equilibrium at a fixed temperature, traced from the uniform profile.

At temperature ``T`` (relative to the game's cost range) each player plays
``x_i(s) ∝ exp(-c_i(s, x_-i) / (T · range))`` (McKelvey & Palfrey, 1995). At a high temperature the
map is a contraction and its fixed point is near uniform; the solver starts there
(``T0 = 10``) and lowers the temperature geometrically to the target in ``stages`` steps (a
stage that fails is retried with a smaller step, down to ratios within 1e-6 of 1),
solving each stage by Newton's method on ``x - logit(x) = 0`` from the previous stage's answer — the
logit homotopy's principal branch, followed in small steps. A Newton step is halved until it stays
inside the simplex and brings the profile closer to its logit response, so low temperatures, where
plain fixed-point iteration oscillates, still converge. Following the temperature downwards cannot
pass a fold of the branch (where it turns back in temperature); there the iteration lands on
another branch's QRE — still a QRE, judged by its gap. The answer
is judged by :class:`~egta_core.solving.concepts.LogitQuantalResponse` (its gap: the largest difference
between the profile and its logit response); Nash regret is reported beside it. As the
temperature falls to 0 the answer approaches a Nash equilibrium (the limiting logit equilibrium).
"""

from __future__ import annotations

import time

import numpy as np

from egta_core.errors import EgtaError
from egta_core.games.metagame import MetaGame, deviation_costs, pair_costs
from egta_core.solving.concepts import LogitQuantalResponse
from egta_core.solving.contract import SolverOutput


class LogitQRE:
    """The logit QRE at ``temperature`` on the principal branch (N players)."""

    name = "logit-qre"
    summary = "logit quantal response equilibrium at a fixed temperature, traced from uniform play (N players)"
    requirement = "any complete game"
    checks_deadline = True

    def __init__(
        self, *, temperature: float = 0.1, stages: int = 30, tolerance: float = 1e-12, max_iterations: int = 5_000
    ) -> None:
        if not temperature > 0 or not np.isfinite(temperature):
            raise EgtaError(f"temperature must be a positive number, got {temperature!r}")
        if stages < 1 or max_iterations < 1 or not tolerance > 0:
            raise EgtaError("stages and max_iterations must be at least 1 and tolerance positive")
        self.temperature = float(temperature)
        self.stages = int(stages)
        self.tolerance = float(tolerance)
        self.max_iterations = int(max_iterations)
        self.concept = LogitQuantalResponse(self.temperature)

    def supports(self, game: MetaGame) -> bool:
        """Every complete game."""
        return True

    def solve(self, game: MetaGame, *, seed: int = 0, deadline: float | None = None) -> SolverOutput:
        """The traced QRE (``seed`` unused: the path starts from the uniform profile)."""
        game.require_complete(f"solver {self.name!r}")
        costs = (game.costs - np.nanmin(game.costs)) / (float(np.nanmax(game.costs) - np.nanmin(game.costs)) or 1.0)
        profile = [np.full(n, 1.0 / n) for n in game.shape]
        cuts = np.cumsum(list(game.shape))[:-1]
        current = max(10.0, self.temperature)
        base = (self.temperature / current) ** (1.0 / self.stages)  # the planned ratio between stages
        ratio = base
        iterations = 0
        change = np.inf
        first = True
        while True:
            target = current if first else max(self.temperature, current * ratio)
            solved = _newton(costs, profile, target, self.tolerance, 60, cuts)
            iterations += solved[2]
            if solved[1] <= self.tolerance:
                profile, change, current, first = solved[0], solved[1], target, False
                if target <= self.temperature:
                    break
                ratio = max(base, ratio**2) if ratio > base else base  # back to the planned ratio
            elif first or ratio > 1 - 1e-6:
                change = solved[1]
                profile = solved[0]
                break  # cannot get closer to the target: report the last profile
            else:
                ratio = np.sqrt(ratio)  # a smaller step in temperature
            if iterations >= self.max_iterations or (deadline is not None and time.monotonic() > deadline):
                note = f"stopped at temperature {current:.3g} (target {self.temperature:g})"
                return SolverOutput([profile], converged=False, notes=[note])
        converged = change <= self.tolerance
        notes = [] if converged else [f"not converged after {iterations} iterations (last change {change:.2e})"]
        return SolverOutput([profile], converged=converged, notes=notes)


def _newton(
    costs: np.ndarray, profile: list[np.ndarray], temperature: float, tolerance: float, limit: int, cuts: np.ndarray
) -> tuple[list[np.ndarray], float, int]:
    """Newton's method on ``x - logit(x) = 0`` from ``profile``: ``(profile, |F|, iterations)``.

    A step is halved until it stays inside the simplex and reduces ``|F|`` (the max-norm).
    """
    response = _logit(costs, profile, temperature)
    change = _distance(response, profile)
    done = 0
    while change > tolerance and done < limit:
        done += 1
        residual = np.concatenate([x - r for x, r in zip(profile, response, strict=True)])
        step = np.linalg.lstsq(_jacobian(costs, profile, response, temperature), -residual, rcond=None)[0]
        flat = np.concatenate(profile)
        scale = 1.0
        while scale > 1e-12:
            trial = flat + scale * step
            if (trial > 0).all():
                moved = [x / x.sum() for x in np.split(trial, cuts)]
                after = _logit(costs, moved, temperature)
                if _distance(after, moved) < change:
                    profile, response, change = moved, after, _distance(after, moved)
                    break
            scale /= 2
        else:
            break
    return profile, change, done


def _jacobian(
    costs: np.ndarray, profile: list[np.ndarray], response: list[np.ndarray], temperature: float
) -> np.ndarray:
    """``I - d logit(x) / dx``: block ``(i, j)`` is ``-(diag(r_i) - r_i r_i^T) (-1 / T) dc_i / dx_j``."""
    players = len(profile)
    sizes = [len(x) for x in profile]
    offsets = np.concatenate([[0], np.cumsum(sizes)])
    jacobian = np.eye(offsets[-1])
    for i in range(players):
        r = response[i]
        sensitivity = np.diag(r) - np.outer(r, r)
        for j in range(players):
            if j == i:
                continue
            block = pair_costs(costs, profile, i, j)
            jacobian[offsets[i] : offsets[i + 1], offsets[j] : offsets[j + 1]] = sensitivity @ block / temperature
    return jacobian


def _distance(a: list[np.ndarray], b: list[np.ndarray]) -> float:
    return max(float(np.abs(x - y).max()) for x, y in zip(a, b, strict=True))


def _logit(costs: np.ndarray, profile: list[np.ndarray], temperature: float) -> list[np.ndarray]:
    responses = []
    for deviation in deviation_costs(costs, profile):
        logits = -deviation / temperature
        weights = np.exp(logits - logits.max())
        responses.append(weights / weights.sum())
    return responses
