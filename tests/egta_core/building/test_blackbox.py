"""The JSON-lines adapter against a real external process (tests/data/external_simulator.py)."""

import sys
from pathlib import Path

import numpy as np
import pytest

from egta_core.building.blackbox import JsonLinesSimulator, ProfileError
from egta_core.errors import EgtaError
from tests.conftest import run_egta

SIMULATOR = Path(__file__).resolve().parents[2] / "data" / "external_simulator.py"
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


@pytest.mark.parametrize("workers", [[], ["--workers", "2"]])
def test_a_program_that_cannot_start_stops_the_build_once_with_exit_2(tmp_path, workers):
    # it failed every profile, each retried twice, with the same line 16 times (exit 1)
    completed = run_egta(
        "game", "json-lines", "--param", "command=/no/such/program", "--param", "roles=leader,follower;leader,follower",
        "--k", "2", "--steps-per-role", "10", "--no-cache", "-o", str(tmp_path / "g.json"), *workers, check=False,
    )  # fmt: skip
    assert completed.returncode == 2, completed.stderr
    assert completed.stderr.count("cannot start the external simulator '/no/such/program'") == 1, completed.stderr
    assert "failed profile" not in completed.stderr and not (tmp_path / "g.json").exists()


# ------------------------------------------------------------------ untrusted peers
def _all_profiles(k=2):
    from egta_core.building.builder import role_schedules

    return role_schedules([2, 2], k)


def test_a_partial_line_then_a_stall_hits_the_time_limit():
    sim = external("--partial", "leader|follower", time_limit=0.5)
    try:
        _, errors = sim.evaluate(np.array([0.0]), _all_profiles(1), 1)  # returns: the stall did not hang it
    finally:
        sim.close()
    assert [e is None for e in errors] == [True, False, True, True]
    assert "no answer within 0.5 s" in errors[1]


@pytest.mark.parametrize("fault", ["--stray", "--duplicate"])
def test_a_stray_or_duplicated_line_fails_at_most_one_profile_and_a_retry_recovers(fault, tmp_path):
    from egta_core.building.builder import build_game

    sim = external(fault, "leader>leader|follower>follower", "--once", str(tmp_path / "struck"))
    try:
        _, errors = sim.evaluate(np.array([0.0]), _all_profiles(2), 1)
        failed = [i for i, e in enumerate(errors) if e is not None]
        assert len(failed) <= 1, errors  # before: every later profile failed ("answer for id 32, expected 33")
        (tmp_path / "struck").unlink()
        game, report = build_game(sim, ROLES, np.zeros(1), k=2, steps_per_role=1, retries=1)
    finally:
        sim.close()
    reference, _ = build_game(external(), ROLES, np.zeros(1), k=2, steps_per_role=1)
    assert not report.failed and game == reference


def test_costs_must_be_json_numbers():
    sim = external("--bool", "leader|leader")
    try:
        _, errors = sim.evaluate(np.array([0.0]), _all_profiles(1), 1)
    finally:
        sim.close()
    assert "must be JSON numbers" in errors[0] and errors[1:] == [None, None, None]


def test_a_time_limit_kills_the_programs_whole_process_group(tmp_path):
    import os
    import shlex
    import time

    pid_file = tmp_path / "sleeper.pid"
    program = " ".join(
        shlex.quote(part)
        for part in (sys.executable, str(SIMULATOR), "--hang", "leader|leader", "--sleeper", str(pid_file))
    )
    sim = JsonLinesSimulator(["sh", "-c", program], ROLES, time_limit=0.5)  # a shell wrapper
    try:
        _, errors = sim.evaluate(np.array([0.0]), _all_profiles(1)[:1], 1)
        assert "no answer" in errors[0]
        sleeper = int(pid_file.read_text())
        for _ in range(50):
            if not Path(f"/proc/{sleeper}").exists() or "Z" in Path(f"/proc/{sleeper}/stat").read_text().split()[2]:
                break
            time.sleep(0.05)
        else:
            os.kill(sleeper, 9)
            raise AssertionError("the wrapper's grandchild survived the time limit")
    finally:
        sim.close()


@pytest.mark.parametrize("limit", [0, -1, float("nan"), float("inf")])
def test_time_limits_that_are_not_finite_and_positive_are_refused(limit):
    with pytest.raises(EgtaError, match="time_limit must be a finite number"):
        JsonLinesSimulator([sys.executable, str(SIMULATOR)], ROLES, time_limit=limit)


def test_a_command_that_does_not_parse_is_refused():
    with pytest.raises(EgtaError, match="does not parse"):
        JsonLinesSimulator("python 'unterminated", ROLES)


# ------------------------------------------------------------------ programs that chatter on stdout
def test_a_banner_before_each_starts_first_answer_is_skipped_and_every_profile_succeeds(caplog):
    from egta_core.building.builder import build_game

    sim = external("--banner")
    try:
        with caplog.at_level("WARNING", logger="egta_core.building.blackbox"):
            game, report = build_game(sim, ROLES, np.array([0.0]), k=2, steps_per_role=1)
    finally:
        sim.close()
    assert game.is_complete and not report.failed and report.retried == 0  # before: all 16 profiles failed
    assert sim.skipped_lines == 1  # one start, one banner
    assert "numpy.core is deprecated" in caplog.text and "skipped" in caplog.text


def test_a_program_that_writes_only_garbage_fails_its_profile_within_its_time_limit():
    sim = external("--garbage", time_limit=0.5)
    try:
        _, errors = sim.evaluate(np.array([0.0]), _all_profiles(1)[:1], 1)
    finally:
        sim.close()
    assert "no answer within 0.5 s" in errors[0]
    assert sim.skipped_lines > 3  # counted, though only the first few are logged
