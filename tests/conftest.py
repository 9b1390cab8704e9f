"""Shared fixtures: the games with known answers."""

from __future__ import annotations

import atexit
import contextlib
import io
import json
import os
import shutil
import subprocess
import sys
import tempfile
import warnings
from pathlib import Path

import numpy as np
import pytest

from egta_core.games.metagame import MetaGame

# Keep the tests' profile caches out of the user's ~/.cache (subprocesses inherit this), in a
# folder of our own that is removed when the test run ends.
# Output is compared as a file or a pipe shows it: a terminal width from the caller's shell would
# fit tables to it (tests that check fitting set COLUMNS themselves).
os.environ.pop("COLUMNS", None)
if "EGTA_CACHE_DIR" not in os.environ:
    _CACHE_DIR = tempfile.mkdtemp(prefix="egtakit-test-cache-")
    os.environ["EGTA_CACHE_DIR"] = _CACHE_DIR
    atexit.register(shutil.rmtree, _CACHE_DIR, ignore_errors=True)

GAMBIT_DIR = Path(__file__).parent / "data" / "gambit"
#: The installed ``egta`` console script of the interpreter running the tests.
EGTA = str(Path(sys.executable).parent / "egta")


def run_egta(*args: str, check: bool = True, process: bool = False) -> subprocess.CompletedProcess:
    """Run the ``egta`` command; with ``check``, fail the test on a non-zero exit.

    In this process by default (``egta_core.cli.main`` with stdout and stderr captured: the same parser,
    dispatch, messages and exit status, without starting an interpreter per call); ``process=True`` runs
    the installed console script, for tests of what only a real process shows (the entry point, start-up,
    signals, output of worker processes).
    """
    if process:
        completed = subprocess.run([EGTA, *args], capture_output=True, text=True, timeout=600)
    else:
        completed = _run_in_process(list(args))
    if check:
        assert completed.returncode == 0, completed.stderr
    return completed


def _run_in_process(args: list[str]) -> subprocess.CompletedProcess:
    from egta_core.cli import main

    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err), warnings.catch_warnings():
        try:
            code = main(args)
        except SystemExit as stop:  # argparse: --help, --version, a usage error
            code = stop.code if isinstance(stop.code, int) else (0 if stop.code is None else 2)
    return subprocess.CompletedProcess([EGTA, *args], code, out.getvalue(), err.getvalue())


@pytest.fixture(scope="session")
def small_case_study(tmp_path_factory) -> tuple[Path, subprocess.CompletedProcess]:
    """One ``egta reproduce --seeds 2 --scenarios 2 --workers 2 --no-gif`` run (about 10 s), shared by the tests
    that read its files: its output folder and the completed process. Run once per test run, also when the
    tests run in several processes (pytest-xdist): the first to get here runs it, the others read its record."""
    shared = tmp_path_factory.getbasetemp()
    if os.environ.get("PYTEST_XDIST_WORKER"):
        shared = shared.parent  # the folder every worker's own base folder is in
    return once(shared / "case-study", _run_small_case_study)


def _run_small_case_study(folder: Path) -> subprocess.CompletedProcess:
    out = folder / "results"
    return run_egta("reproduce", "--out", str(out), "--seeds", "2", "--scenarios", "2", "--workers", "2", "--no-gif")


def once(folder: Path, make) -> tuple[Path, subprocess.CompletedProcess]:
    """``make(folder)`` run by one test process of this run, under a lock; the others wait and read its record."""
    import fcntl

    folder.mkdir(parents=True, exist_ok=True)
    record = folder / "completed.json"
    with open(folder / ".lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if not record.exists():
            completed = make(folder)
            fields = {"args": completed.args, "returncode": completed.returncode}
            record.write_text(json.dumps({**fields, "stdout": completed.stdout, "stderr": completed.stderr}))
    data = json.loads(record.read_text())
    return folder / "results", subprocess.CompletedProcess(**data)


GAMBIT_GAMES = sorted(p.stem for p in GAMBIT_DIR.glob("*.nfg"))


def gambit_answers(name: str) -> dict:
    """The JSON record of Gambit's answers for one game."""
    return json.loads((GAMBIT_DIR / f"{name}.json").read_text())


def prisoners_dilemma() -> MetaGame:
    """Costs (years in prison): unique equilibrium (D, D); a sign error gives (C, C)."""
    costs = np.array([[[1, 1], [3, 0]], [[0, 3], [2, 2]]], dtype=float)
    return MetaGame(costs, [["C", "D"], ["C", "D"]], ["Alice", "Bob"], "Prisoner's dilemma")


def chicken() -> MetaGame:
    """Costs: equilibria (swerve, straight), (straight, swerve) and a mixed one.

    A sign error gives (straight, straight).
    """
    costs = np.array([[[0, 0], [1, -1]], [[-1, 1], [10, 10]]], dtype=float)
    return MetaGame(costs, [["swerve", "straight"], ["swerve", "straight"]], title="Chicken")


def matching_pennies() -> MetaGame:
    """Unique equilibrium: both mix 1/2, 1/2."""
    payoff = np.array([[1, -1], [-1, 1]], dtype=float)
    costs = np.stack([-payoff, payoff], axis=-1)
    return MetaGame(costs, [["H", "T"], ["H", "T"]], title="Matching pennies")


def rock_paper_scissors() -> MetaGame:
    """Unique equilibrium: both uniform."""
    payoff = np.array([[0, -1, 1], [1, 0, -1], [-1, 1, 0]], dtype=float)
    costs = np.stack([-payoff, payoff], axis=-1)
    return MetaGame(costs, [["R", "P", "S"], ["R", "P", "S"]], title="Rock-paper-scissors")


def battle_of_sexes() -> MetaGame:
    """Costs = -payoffs of (3, 2), (0, 0), (0, 0), (2, 3): two pure and one mixed equilibrium."""
    payoffs = np.array([[[3, 2], [0, 0]], [[0, 0], [2, 3]]], dtype=float)
    return MetaGame(-payoffs, [["opera", "football"], ["opera", "football"]], title="Battle of the sexes")


def three_player_coordination() -> MetaGame:
    """Three players, two strategies: cost 0 if all match, 1 otherwise; pure equilibria (0,0,0) and (1,1,1)."""
    costs = np.ones((2, 2, 2, 3))
    costs[0, 0, 0] = 0
    costs[1, 1, 1] = 0
    return MetaGame(costs, title="Three-player coordination")


@pytest.fixture
def pd_game() -> MetaGame:
    return prisoners_dilemma()


@pytest.fixture
def chicken_game() -> MetaGame:
    return chicken()


#: The JSON-lines test program (tests/data/external_simulator.py).
EXTERNAL_SIMULATOR = Path(__file__).parent / "data" / "external_simulator.py"


def game_command(out, cache, *options, sleep=0.0, log=None, k=3, units=True):
    """``egta game json-lines`` on the test program; ``units=False`` keeps the default unit size."""
    command = f"{sys.executable} {EXTERNAL_SIMULATOR} --sleep {sleep}" + (f" --log {log}" if log else "")
    unit_options = ["--batch-size", "2"] if units else []
    return [
        EGTA,
        "game",
        "json-lines",
        "--param",
        f"command={command}",
        "--k",
        str(k),
        "--steps-per-role",
        "1",
        "--cache",
        str(cache),
        *unit_options,
        "-o",
        str(out),
        *options,
    ]


def descendants(root: int) -> set[int]:
    children: dict[int, list[int]] = {}
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                fields = Path(f"/proc/{entry}/stat").read_text().rsplit(")", 1)[1].split()
            except OSError:
                continue
            children.setdefault(int(fields[1]), []).append(int(entry))
    found, todo = set(), [root]
    while todo:
        for child in children.get(todo.pop(), []):
            if child not in found:
                found.add(child)
                todo.append(child)
    return found


def alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state != "Z"


def pytest_sessionstart(session):
    """Compile (or load) the numba kernels once, so no test's timing includes a first compilation."""
    from egta_core.jit import activate
    from egtakit_solvers.lemke_howson import LemkeHowson
    from egtakit_solvers.vertex_enumeration import VertexEnumeration

    activate()  # plain Python until a process asks for compiled code (egta_core.jit); the tests ask at once
    LemkeHowson().prepare()
    VertexEnumeration().prepare()
    MetaGame(np.zeros((2, 2, 2))).pure_scores(np.zeros((1, 2), dtype=np.int64))  # numba is loaded now


# ------------------------------------------------------------------ running the suite on every core
def _workers() -> int:
    try:
        return max(1, min(4, len(os.sched_getaffinity(0))))
    except AttributeError:  # pragma: no cover - not Linux
        return max(1, min(4, os.cpu_count() or 1))


@pytest.hookimpl(tryfirst=True)
def pytest_cmdline_main(config):
    """The whole suite (no test named on the command line) runs on every core when pytest-xdist is installed.

    pytest-xdist is optional: without it, or with ``-n 0``, ``-p no:xdist``, ``EGTA_TEST_WORKERS=1`` or a
    test path given, the tests run in this one process and pass the same. Workers take one test at a time
    (``--maxschedchunk 1``), so the expensive tests, collected first, start at once on separate workers.
    """
    if not config.pluginmanager.hasplugin("xdist") or os.environ.get("PYTEST_XDIST_WORKER"):
        return
    if config.option.numprocesses is not None or config.args_source != pytest.Config.ArgsSource.TESTPATHS:
        return
    if config.getoption("collectonly") or config.getoption("usepdb"):
        return
    workers = int(os.environ.get("EGTA_TEST_WORKERS") or _workers())
    if workers > 1:
        config.option.numprocesses = workers
        config.option.maxschedchunk = 1


def pytest_collection_modifyitems(config, items):
    """Tests marked ``expensive`` first (a stable sort): in parallel runs they start at once, side by side."""
    items.sort(key=lambda item: item.get_closest_marker("expensive") is None)
