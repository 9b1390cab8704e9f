"""Nothing lost, through the real egta command: SIGKILL and resume, shared cache, cache commands."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from egta_core.cli.app import main
from egta_core.formats import load_game
from tests.conftest import alive, descendants, game_command, run_egta

SIMULATOR = Path(__file__).resolve().parents[2] / "data" / "external_simulator.py"


def test_a_build_killed_half_way_resumes_from_the_cache(tmp_path):
    log = tmp_path / "log"
    cache = tmp_path / "c.sqlite"
    process = subprocess.Popen(
        game_command(tmp_path / "killed.json", cache, sleep=0.05, log=log),
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        if log.exists() and len(log.read_text().splitlines()) >= 20:
            break
        time.sleep(0.02)
    process.send_signal(signal.SIGKILL)
    process.wait()
    time.sleep(0.3)  # the orphaned simulator finishes its line, reads end-of-file and exits
    assert not (tmp_path / "killed.json").exists()
    first_run = log.read_text().splitlines()
    assert 20 <= len(first_run) < 64
    log.unlink()
    # the same command again (same program, same options: same cache keys)
    completed = subprocess.run(
        game_command(tmp_path / "resumed.json", cache, sleep=0.05, log=log), capture_output=True, text=True
    )
    assert completed.returncode == 0, completed.stderr
    second_run = log.read_text().splitlines()
    stored = 64 - len(second_run)
    assert stored >= len(first_run) - 2  # at most the unfinished batch (2 profiles) was lost
    assert len(set(second_run) & set(first_run)) <= 2  # nothing that had been stored was simulated again
    reference = tmp_path / "reference.json"
    run_egta(*game_command(reference, tmp_path / "fresh.sqlite")[1:])
    assert load_game(tmp_path / "resumed.json") == load_game(reference)
    assert f"{stored} from the cache" in completed.stderr


def test_two_processes_building_into_one_cache_agree(tmp_path):
    cache = tmp_path / "shared.sqlite"
    processes = [
        subprocess.Popen(game_command(tmp_path / f"g{i}.json", cache, sleep=0.01), stderr=subprocess.PIPE)
        for i in range(2)
    ]
    assert all(p.wait(timeout=120) == 0 for p in processes)
    assert load_game(tmp_path / "g0.json") == load_game(tmp_path / "g1.json")
    info = run_egta("cache", "info", str(cache)).stdout
    assert "64 profiles in 1 builds" in info


def test_failed_profiles_are_reported_by_label_and_exit_1(tmp_path):
    command = f"{sys.executable} {SIMULATOR} --fail leader|follower"
    completed = run_egta(
        "game",
        "json-lines",
        "--param",
        f"command={command}",
        "--k",
        "1",
        "--retries",
        "1",
        "--no-cache",
        "-o",
        str(tmp_path / "g.json"),
        check=False,
    )
    assert completed.returncode == 1
    assert "failed profile (leader, follower): the program reported: asked to fail" in completed.stderr
    data = json.loads((tmp_path / "g.json").read_text())
    assert data["costs"][0][1] == [None, None]  # marked missing, never a wrong number


def test_cache_info_and_clear_commands(tmp_path):
    cache = tmp_path / "c.sqlite"
    run_egta(
        "game",
        "collaborative-transport",
        "--k",
        "2",
        "--steps-per-role",
        "3",
        "--cache",
        str(cache),
        "-o",
        str(tmp_path / "g.json"),
    )
    assert "16 profiles in 1 builds" in run_egta("cache", "info", str(cache)).stdout
    assert "cleared 16 profiles" in run_egta("cache", "clear", str(cache)).stdout
    assert "0 profiles" in run_egta("cache", "info", str(cache)).stdout


def test_a_foreign_cache_file_is_a_clear_error(tmp_path):
    bad = tmp_path / "x.sqlite"
    bad.write_text("not a database" * 100)
    completed = run_egta(
        "game", "collaborative-transport", "--cache", str(bad), "-o", str(tmp_path / "g.json"), check=False
    )
    assert completed.returncode == 2 and "x.sqlite: not an egtakit profile cache" in completed.stderr


def small_game(out, *options):
    """The transport game with k=2, T_rs=5 and no cache, through the real command."""
    return run_egta(
        "game", "collaborative-transport", "--k", "2", "--steps-per-role", "5", "--no-cache", *options, "-o", str(out)
    )


def test_workers_and_dask_give_the_same_game(tmp_path):
    small_game(tmp_path / "serial.json")
    small_game(tmp_path / "pool.json", "--workers", "2")
    small_game(tmp_path / "dask.json", "--dask-local", "2")
    serial = load_game(tmp_path / "serial.json")
    assert load_game(tmp_path / "pool.json").costs.tolist() == serial.costs.tolist()
    np.testing.assert_array_equal(load_game(tmp_path / "dask.json").costs, serial.costs)


def test_without_dask_the_dask_options_say_how_to_install_it(tmp_path, monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "distributed", None)  # makes 'import distributed' fail
    status = main(
        ["game", "collaborative-transport", "--dask-local", "2", "--no-cache", "-o", str(tmp_path / "g.json")]
    )
    assert status == 2
    assert "pip install 'egtakit[dask]'" in capsys.readouterr().err


def test_plan_uses_the_persistent_cache(tmp_path):
    cache = tmp_path / "c.sqlite"
    run_egta(
        "plan",
        "collaborative-transport",
        "--mode",
        "open-loop",
        "--no-gif",
        "--cache",
        str(cache),
        "--out",
        str(tmp_path / "run"),
    )
    assert "64 profiles" in run_egta("cache", "info", str(cache)).stdout
    assert os.path.exists(tmp_path / "run" / "summary.json")


def test_scheduler_address_of_a_running_dask_cluster(tmp_path):
    distributed = __import__("distributed")
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        small_game(tmp_path / "remote.json", "--scheduler", cluster.scheduler_address)
    small_game(tmp_path / "local.json")
    np.testing.assert_array_equal(load_game(tmp_path / "remote.json").costs, load_game(tmp_path / "local.json").costs)


def test_unreachable_scheduler_is_a_clear_error(tmp_path):
    completed = run_egta(
        "game",
        "collaborative-transport",
        "--no-cache",
        "--scheduler",
        "tcp://127.0.0.1:9",
        "-o",
        str(tmp_path / "g.json"),
        check=False,
    )
    assert completed.returncode == 2 and "cannot connect" in completed.stderr
    assert "connection refused: nothing listens at 127.0.0.1:9" in completed.stderr  # at once, not after 10 s


def test_the_scheduler_probe_speaks_only_for_a_refused_tcp_address():
    import socket

    from egta_core.building.executors import _refused

    with socket.socket() as listening:
        listening.bind(("127.0.0.1", 0))
        listening.listen()
        port = listening.getsockname()[1]
        assert _refused(f"tcp://127.0.0.1:{port}") is None  # something listens: the client takes over
    assert _refused(f"tcp://127.0.0.1:{port}").startswith("connection refused")  # closed now
    assert _refused(f"127.0.0.1:{port}").startswith("connection refused")  # no scheme: dask's default, tcp
    assert _refused("tls://127.0.0.1:9") is None and _refused("inproc://x") is None and _refused("tcp://host") is None


def test_with_default_options_a_build_killed_half_way_loses_at_most_the_profile_in_flight(tmp_path):
    log = tmp_path / "log"
    cache = tmp_path / "c.sqlite"
    process = subprocess.Popen(
        game_command(tmp_path / "killed.json", cache, sleep=0.05, log=log, units=False),
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and not (log.exists() and len(log.read_text().splitlines()) >= 32):
        time.sleep(0.02)
    started = descendants(process.pid)  # the external program
    assert started
    process.send_signal(signal.SIGKILL)
    process.wait()
    for _ in range(50):  # the program dies with egta (its own session, PDEATHSIG): nothing outlives it
        if not any(alive(pid) for pid in started):
            break
        time.sleep(0.05)
    assert not any(alive(pid) for pid in started), "the external program outlived egta"
    first_run = log.read_text().splitlines()
    log.unlink()
    completed = subprocess.run(
        game_command(tmp_path / "resumed.json", cache, sleep=0.05, log=log, units=False), capture_output=True, text=True
    )
    assert completed.returncode == 0, completed.stderr
    second_run = log.read_text().splitlines()
    assert 64 - len(second_run) >= len(first_run) - 1  # at most the profile in flight was lost
    reference = tmp_path / "reference.json"
    run_egta(*game_command(reference, tmp_path / "fresh.sqlite", units=False)[1:])
    assert (tmp_path / "resumed.json").read_bytes() == reference.read_bytes()
