"""Conformance checks that domain authors run in their own test suites.

``check_simulator(simulator, state)`` raises :class:`SimulatorCheckError` naming the
first broken rule of the :class:`~egta_core.simulator.Simulator` contract: shapes and
dtypes, no NaN, determinism (same input, same output), zero steps change nothing, a
batch equals the loop of its singles, and ``advance(s, r, a + b)`` equals two calls.
"""

from __future__ import annotations

import itertools

import numpy as np

from egta_core.errors import EgtaError
from egta_core.simulator import Simulator


class SimulatorCheckError(EgtaError, AssertionError):
    """A simulator breaks the contract; the message says which rule."""


def _fail(rule: str, detail: str) -> None:
    raise SimulatorCheckError(f"simulator check {rule!r} failed: {detail}")


def check_simulator(
    simulator: Simulator, state: np.ndarray, role_counts: list[int] | None = None, *, steps: int = 3
) -> None:
    """Check ``simulator`` against the batch-first contract from ``state``.

    Parameters
    ----------
    simulator : Simulator
        The simulator to check.
    state : numpy.ndarray
        A valid start state, shape ``(n,)``.
    role_counts : list of int, optional
        Number of roles of each player (default: 2 each).
    steps : int
        Steps per call in the checks.
    """
    n_players = simulator.num_players
    role_counts = role_counts or [2] * n_players
    if not isinstance(simulator.version, str) or not simulator.version:
        _fail("version", "simulator.version must be a non-empty string (it is part of every cache key)")
    state = np.asarray(state, dtype=float)
    if state.shape != (simulator.state_size,):
        _fail("state shape", f"state has shape {state.shape}, state_size is {simulator.state_size}")
    joints = np.array(list(itertools.product(*(range(c) for c in role_counts))), dtype=np.int64)
    batch = np.repeat(state[None, :], len(joints), axis=0)
    out_states, out_costs = simulator.advance(batch.copy(), joints.copy(), steps)
    out_states, out_costs = np.asarray(out_states), np.asarray(out_costs)
    if out_states.shape != batch.shape:
        _fail("shapes", f"advance returned states of shape {out_states.shape}, expected {batch.shape}")
    if out_costs.shape != (len(joints), n_players):
        _fail("shapes", f"advance returned costs of shape {out_costs.shape}, expected {(len(joints), n_players)}")
    if out_states.dtype.kind != "f" or out_costs.dtype.kind != "f":
        _fail("dtypes", f"states and costs must be float arrays, got {out_states.dtype} and {out_costs.dtype}")
    if not (np.isfinite(out_states).all() and np.isfinite(out_costs).all()):
        _fail("finite", "advance returned NaN or inf")
    again_states, again_costs = simulator.advance(batch.copy(), joints.copy(), steps)
    if not (np.array_equal(again_states, out_states) and np.array_equal(again_costs, out_costs)):
        _fail("determinism", "two identical calls gave different results")
    for row, joint in enumerate(joints):
        single_states, single_costs = simulator.advance(state[None, :].copy(), joint[None, :].copy(), steps)
        if not (
            np.allclose(single_states[0], out_states[row], rtol=1e-12, atol=1e-12)
            and np.allclose(single_costs[0], out_costs[row], rtol=1e-12, atol=1e-12)
        ):
            _fail("batch = loop of singles", f"joint roles {joint.tolist()} differ when simulated alone")
    zero_states, zero_costs = simulator.advance(batch.copy(), joints.copy(), 0)
    if not (np.array_equal(zero_states, batch) and not np.any(zero_costs)):
        _fail("zero steps", "advancing 0 steps must return the states unchanged and zero costs")
    first_states, first_costs = simulator.advance(batch.copy(), joints.copy(), 1)
    rest_states, rest_costs = simulator.advance(first_states, joints.copy(), steps - 1)
    if not (
        np.allclose(rest_states, out_states, rtol=1e-12, atol=1e-12)
        and np.allclose(first_costs + rest_costs, out_costs, rtol=1e-12, atol=1e-12)
    ):
        _fail("composition", f"advance(s, r, 1) then advance(., r, {steps - 1}) differs from advance(s, r, {steps})")
