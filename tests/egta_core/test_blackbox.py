"""The JSON-lines adapter against a real external process (tests/data/external_simulator.py)."""

import sys
from pathlib import Path

import numpy as np
import pytest

from egta_core.blackbox import JsonLinesSimulator, ProfileError
from egta_core.errors import EgtaError

SIMULATOR = Path(__file__).resolve().parents[1] / "data" / "external_simulator.py"
ROLES = [["leader", "follower"], ["leader", "follower"]]


def external(*options, time_limit=10.0):
    return JsonLinesSimulator([sys.executable, str(SIMULATOR), *options], ROLES, time_limit=time_limit)


def test_one_profile_in_one_line_of_costs_out():
    sim = external()
    try:
        costs = sim.evaluate_one(np.array([2.0]), np.array([[0, 1], [1, 1]]), 5)
    finally:
        sim.close()
    # player 1: roles 0 then 1 -> 1*1 + 2*2 = 5, plus state 2; player 2: 2*1 + 2*2 = 6, plus 2
    assert costs.tolist() == [7.0, 8.0]


def test_errors_nan_and_hangs_become_profile_failures():
    sim = external(
        "--fail",
        "leader>leader|leader>leader",
        "--nan",
        "follower>follower|follower>follower",
        "--hang",
        "leader>follower|leader>follower",
        time_limit=1.0,
    )
    try:
        schedules = np.array([[[0, 0], [0, 0]], [[1, 1], [1, 1]], [[0, 0], [1, 1]], [[1, 0], [0, 1]]])
        costs, errors = sim.evaluate(np.array([0.0]), schedules, 1)
    finally:
        sim.close()
    assert "asked to fail" in errors[0]
    assert "non-finite" in errors[1]
    assert "no answer within 1 s" in errors[2]
    assert errors[3] is None and np.isfinite(costs[3]).all()  # the restarted program goes on


def test_a_crashing_program_is_restarted_for_the_next_profile():
    sim = external("--crash", "leader>leader|leader>leader")
    try:
        with pytest.raises(ProfileError, match="exited"):
            sim.evaluate_one(np.array([0.0]), np.array([[0, 0], [0, 0]]), 1)
        assert sim.evaluate_one(np.array([0.0]), np.array([[1, 1], [0, 0]]), 1).tolist() == [4.0, 4.0]
    finally:
        sim.close()


def test_a_missing_program_is_a_clear_error():
    sim = JsonLinesSimulator(["/no/such/program"], ROLES)
    with pytest.raises(EgtaError, match="cannot start the external simulator '/no/such/program'"):
        sim.evaluate_one(np.array([0.0]), np.array([[0, 0]]), 1)
