"""Files and exits as users expect: permissions, output paths checked first, exit codes, plugin bugs."""

from __future__ import annotations

import json
import signal
import stat
import subprocess
import time
import types
from pathlib import Path

import numpy as np
import pytest

from egta_core.building.roles import RoleSet
from egta_core.cli import app as cli
from egta_core.formats import save_game
from egta_core.plugins import host as plugin_host
from egta_core.plugins.hookspecs import hookimpl
from egta_core.plugins.host import PluginHost, load_plugins
from tests.conftest import EGTA, GAMBIT_DIR, alive, descendants, game_command, prisoners_dilemma, run_egta

SIMULATOR = Path(__file__).resolve().parents[2] / "data" / "external_simulator.py"


# ------------------------------------------------------------------ permissions
def test_files_get_the_permissions_the_umask_gives(tmp_path):
    game = tmp_path / "pd.json"
    save_game(prisoners_dilemma(), game)
    for name in ("pd.csv", "pd.nfg"):
        subprocess.run([EGTA, "convert", str(game), str(tmp_path / name)], check=True, umask=0o022)
        assert stat.S_IMODE((tmp_path / name).stat().st_mode) == 0o644, name
    subprocess.run(
        [EGTA, "plan", "first-price-auction", "--horizon", "2", "--no-cache", "--out", str(tmp_path / "run")],
        check=True,
        umask=0o022,
        capture_output=True,
    )
    written = [p for p in (tmp_path / "run").iterdir() if p.is_file()]
    assert written and all(stat.S_IMODE(p.stat().st_mode) == 0o644 for p in written), written
    subprocess.run([EGTA, "convert", str(game), str(tmp_path / "private.csv")], check=True, umask=0o077)
    assert stat.S_IMODE((tmp_path / "private.csv").stat().st_mode) == 0o600


# ------------------------------------------------------------------ output paths, before any work
def _fails_fast(*args: str) -> subprocess.CompletedProcess:
    """The command is refused in one line (the output is checked before any work: see each command's run)."""
    completed = run_egta(*args, check=False)
    assert completed.returncode == 2, completed.stderr
    lines = [line for line in completed.stderr.strip().splitlines() if not line.startswith(("usage:", " "))]
    assert len(lines) == 1 and lines[0].startswith("egta: error:"), completed.stderr
    assert "Traceback" not in completed.stderr
    return completed


def test_game_into_a_missing_folder_is_refused_before_building(tmp_path):
    out = _fails_fast("game", "collaborative-transport", "--no-cache", "-o", str(tmp_path / "nowhere" / "g.json"))
    assert "does not exist" in out.stderr


def test_game_onto_an_existing_folder_is_refused(tmp_path):
    (tmp_path / "g.json").mkdir()
    assert "is a folder" in _fails_fast("game", "collaborative-transport", "-o", str(tmp_path / "g.json")).stderr


def test_plan_and_reproduce_refuse_an_out_that_is_a_file_or_cannot_be_created(tmp_path):
    blocker = tmp_path / "a-file"
    blocker.write_text("x")
    for command in (["plan", "collaborative-transport", "--no-cache"], ["reproduce", "--seeds", "1"]):
        assert "not a folder" in _fails_fast(*command, "--out", str(blocker)).stderr
        assert "cannot create" in _fails_fast(*command, "--out", str(blocker / "sub")).stderr


@pytest.mark.skipif(not Path("/proc/self").is_dir(), reason="needs Linux's /proc")
def test_output_paths_the_folder_checks_miss_are_one_line(tmp_path):
    # /proc is a writable-looking folder where no file can be created; 300 characters is longer
    # than a name may be: both were tracebacks from the writer after the work was done
    game = tmp_path / "g.json"
    run_egta("convert", str(GAMBIT_DIR / "asym_5x4.nfg"), str(game))
    assert "/proc/x.json: cannot be written" in _fails_fast("convert", str(game), "/proc/x.json").stderr
    long_name = tmp_path / ("a" * 300 + ".json")
    assert "the file name is 305 bytes" in _fails_fast("convert", str(game), str(long_name)).stderr
    assert (
        "cannot be used (the file name is 300 bytes"
        in _fails_fast("plan", "collaborative-transport", "--no-cache", "--out", str(tmp_path / ("b" * 300))).stderr
    )
    fits = tmp_path / ("c" * 250 + ".json")  # fits, and so must its temporary file
    run_egta("convert", str(game), str(fits))
    assert fits.is_file()


def test_a_cache_below_a_regular_file_is_one_line(tmp_path):
    (tmp_path / "reg").write_text("x")
    cache = str(tmp_path / "reg" / "c.sqlite")
    out = _fails_fast("game", "collaborative-transport", "--k", "1", "--cache", cache, "-o", str(tmp_path / "g.json"))
    assert "cannot create the cache (" in out.stderr and "reg is a file, not a folder" in out.stderr


def test_convert_checks_the_output_before_reading(tmp_path):
    assert "does not exist" in _fails_fast("convert", "missing.csv", str(tmp_path / "no" / "g.json")).stderr


def test_a_json_game_that_is_not_utf8_is_one_line(tmp_path):
    path = tmp_path / "latin1.json"
    path.write_bytes('{"format": "egtakit-metagame", "title": "caf\xe9"}'.encode("latin-1"))
    assert "not a UTF-8 text file" in _fails_fast("solve", str(path)).stderr


# ------------------------------------------------------------------ exits and progress
def test_vertex_enumeration_honours_the_time_limit(tmp_path):
    path = tmp_path / "big.json"
    save_game(prisoners_dilemma().__class__(np.random.default_rng(0).normal(size=(20, 20, 2))), path)  # 10^6 bases
    completed = run_egta(  # a walk of minutes, stopped by its deadline: what it reports says so
        "solve", str(path), "--solver", "vertex-enumeration", "--time-limit", "0.05", "--format", "json", check=False
    )
    result = json.loads(completed.stdout)["results"][0]
    assert result["status"] == "not-converged" and "time limit" in " ".join(result["notes"])
    assert result["notes"][0].startswith("incomplete")
    # what it found before the limit (the smallest supports) comes back; with nothing found, exit 1
    assert all(e["regret"] <= 1e-9 for e in result["equilibria"])
    assert completed.returncode == (0 if result["equilibria"] else 1)


def test_progress_lines_end_with_a_newline_in_a_log(tmp_path):
    completed = run_egta(
        "game",
        "collaborative-transport",
        "--k",
        "2",
        "--steps-per-role",
        "2",
        "--workers",
        "1",
        "--no-cache",
        "-o",
        str(tmp_path / "g.json"),
    )
    progress = [line for line in completed.stderr.splitlines() if line.startswith("collaborative-transport: ")]
    assert "\r" not in completed.stderr
    assert progress[0].endswith("0/16 profiles") and progress[-1].endswith("16/16 profiles")


def test_reproduce_writes_every_runs_files_the_suite_and_the_claims(small_case_study):
    import csv

    tmp_path, completed = small_case_study  # egta reproduce --seeds 2 --scenarios 2 --workers 2 --no-gif
    folders = ["random-seed0", "random33-seed0", "static-LL", "static-FF"]
    for folder in [*folders, "open-loop", "closed-loop", "open-loop-no-cost-to-go", "closed-loop-replicator-dynamics"]:
        names = {p.name for p in (tmp_path / folder).iterdir()}
        assert {"summary.json", "trajectory.csv", "trajectory.png"} <= names, folder
    for folder in ("random-seed1", "random33-seed1"):  # a random baseline's other seeds: the data, no figure
        names = {p.name for p in (tmp_path / folder).iterdir()}
        assert {"summary.json", "trajectory.csv"} <= names and "trajectory.png" not in names, folder
    assert "scenario suite-001 (2 of 2)" in completed.stderr or "scenario suite-000 (2 of 2)" in completed.stderr
    for name in ("costs.md", "claims.md", "suite.md", "table1.png", "sensitivity.png", "scenarios.csv"):
        assert (tmp_path / name).stat().st_size > 100, name
    with open(tmp_path / "suite.csv", newline="") as handle:
        runs = list(csv.DictReader(handle))
    # per scenario: 5 random seeds at each of 2 cadences, 4 + 4 static pairs, 10 planned runs
    assert len(runs) == 2 * (2 * 5 + 4 + 4 + 10)
    assert {r["scenario"] for r in runs} == {"suite-000", "suite-001"}
    with open(tmp_path / "coordination.csv", newline="") as handle:
        coordination = [r for r in csv.DictReader(handle) if r["scope"].startswith("suite")]
    default = [r for r in coordination if "this run's" in r["solver"]]
    assert len(default) == 2 and all(r["miscoordinated"] == "0" and int(r["switches"]) > 0 for r in default)
    with open(tmp_path / "sensitivity.csv", newline="") as handle:
        assert len(list(csv.DictReader(handle))) == 42
    assert "of 2 (" in (tmp_path / "claims.md").read_text()


def test_a_killed_parallel_build_leaves_no_process_behind(tmp_path):
    """SIGKILL of egta game --workers 2: every process it started is gone soon after."""
    process = subprocess.Popen(
        game_command(tmp_path / "g.json", tmp_path / "c.sqlite", "--workers", "2", sleep=0.05, units=False),
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    started: set[int] = set()
    deadline = time.monotonic() + 20
    while time.monotonic() < deadline and len(started) < 4:  # 2 workers and their 2 simulators
        started |= descendants(process.pid)
        time.sleep(0.05)
    assert len(started) >= 2, started
    process.send_signal(signal.SIGKILL)
    process.wait()
    left = started
    for _ in range(60):
        left = {pid for pid in left if alive(pid)}
        if not left:
            break
        time.sleep(0.1)
    assert not left, f"still running after the parent was killed: {sorted(left)}"


# ------------------------------------------------------------------ contracts through the real CLI code
class _Steps:
    """A 2-player counter: state = steps taken per player; cost = 1 + role per step."""

    num_players = 2
    state_size = 2
    version = "steps/1"

    def advance(self, states, roles, steps):
        return states + steps, np.asarray(roles, float) * steps + steps


class PlainDomain:
    """A domain with only the required members (no write_episode, no defaults)."""

    name = "plain"
    summary = "only the required members"
    players = ("A", "B")
    roles = RoleSet([["x", "y"], ["x", "y"]])

    def __init__(self) -> None:
        self.simulator = _Steps()
        self.parameters: dict = {}

    def initial_state(self):
        return np.zeros(2)


class MalformedWriter(PlainDomain):
    """Its write_episode returns a summary without player_costs."""

    name = "malformed"

    def write_episode(self, episode, out, *, title="", gif=True):
        return {"cost": 1}


class OneExperiment(PlainDomain):
    """An experiment without a scenario suite: it must never be handed --scenarios or --workers."""

    name = "one-experiment"

    def reproduce(self, solver_factory, out, *, seeds=20, gif=True):
        (out / "costs.md").write_text(f"ran with {seeds} seeds\n")
        return []


def _buggy_factory(**options):
    raise TypeError("this factory has a bug")


def _host() -> PluginHost:
    host = load_plugins(strict=True)
    plugin = types.ModuleType("test_plugin")

    @hookimpl
    def egta_register_domains(registry):
        registry.add("plain", PlainDomain)
        registry.add("malformed", MalformedWriter)
        registry.add("one-experiment", OneExperiment)

    @hookimpl
    def egta_register_solvers(registry):
        registry.add("buggy", _buggy_factory, summary="raises TypeError when built")

    plugin.egta_register_domains = egta_register_domains
    plugin.egta_register_solvers = egta_register_solvers
    host.register(plugin, "test-plugin", distribution="test-distribution")
    return host


@pytest.fixture
def with_test_plugins(monkeypatch):
    monkeypatch.setattr(plugin_host, "load_plugins", _host)


def test_a_domain_without_write_episode_runs_under_plan(tmp_path, with_test_plugins, capsys):
    assert cli.main(["plan", "plain", "--k", "2", "--horizon", "6", "--no-cache", "--out", str(tmp_path)]) == 0
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert len(summary["player_costs"]) == 2 and summary["steps"] == 6
    assert [s["step"] for s in summary["roles"]] == list(range(6))  # generic default: one step per role
    assert len(summary["plan_seconds"]) == 6
    header = (tmp_path / "trajectory.csv").read_text().splitlines()[0]
    assert header == "step,state_0,state_1,role:A,role:B,cost:A,cost:B"
    assert (tmp_path / "timeline.png").stat().st_size > 1000


def test_a_malformed_summary_is_one_line_naming_the_domain(tmp_path, with_test_plugins, capsys):
    assert cli.main(["plan", "malformed", "--horizon", "2", "--no-cache", "--out", str(tmp_path)]) == 2
    error = capsys.readouterr().err.strip().splitlines()
    assert error[-1].startswith("egta: error: domain 'malformed'") and "player_costs" in error[-1]
    assert not any("Traceback" in line for line in error)


def test_a_type_error_inside_a_plugin_factory_is_the_plugins_bug(tmp_path, with_test_plugins, capsys):
    game = tmp_path / "pd.json"
    save_game(prisoners_dilemma(), game)
    assert cli.main(["solve", str(game), "--solver", "buggy"]) == 3
    err = capsys.readouterr().err
    assert "Traceback" in err and "this factory has a bug" in err
    assert "plugin 'test-plugin'" in err and "test-distribution" in err and "bug in that plugin" in err


def test_reproduce_hands_suite_options_only_to_a_domain_that_declares_a_suite(tmp_path, with_test_plugins, capsys):
    assert cli.main(["reproduce", "one-experiment", "--seeds", "3", "--out", str(tmp_path / "a")]) == 0
    assert "ran with 3 seeds" in capsys.readouterr().out
    for option in (["--scenarios", "5"], ["--workers", "2"]):
        assert cli.main(["reproduce", "one-experiment", *option, "--out", str(tmp_path / "b")]) == 2
        assert "runs no scenario suite" in capsys.readouterr().err


def test_reproduce_refuses_a_domain_without_an_experiment(tmp_path, with_test_plugins, capsys):
    assert cli.main(["reproduce", "plain", "--out", str(tmp_path)]) == 2
    assert "provides no experiment" in capsys.readouterr().err


def test_domains_params_lists_defaults_units_and_meanings(capsys):
    assert cli.main(["domains", "--params", "collaborative-transport"]) == 0
    out = capsys.readouterr().out
    assert "robot2_control_cost" in out and "p^2_3" in out and "N s/m" in out
    assert "closed-loop 5" in out and "horizon 100" in out


def test_the_plan_defaults_come_from_the_domain(tmp_path, capsys):
    assert (
        cli.main(
            ["plan", "collaborative-transport", "--mode", "open-loop", "--no-cache", "--no-gif", "--out", str(tmp_path)]
        )
        == 0
    )
    summary = json.loads((tmp_path / "summary.json").read_text())
    steps = [s["step"] for s in summary["roles"]]
    assert steps[:3] == [0, 33, 66] and all(s % 33 == 0 for s in steps)  # T_rs = 33 from the domain
    assert summary["steps"] <= 100  # the domain's horizon


@pytest.mark.parametrize(
    "arguments",
    [
        ["solve", "GAME", "--time-limit", "nan"],
        ["solve", "GAME", "--time-limit", "inf"],
        ["solve", "GAME", "--time-limit", "0"],
        ["solve", "GAME", "--seed", "-1"],
        ["solve", "GAME", "--tolerance", "nan"],
        ["solve", "GAME", "--tolerance", "-1e-6"],
        ["game", "collaborative-transport", "--k", "0", "-o", "OUT"],
        ["game", "collaborative-transport", "--k", "13", "--no-cache", "-o", "OUT"],
        ["game", "collaborative-transport", "--workers", "0", "-o", "OUT"],
        ["game", "collaborative-transport", "--retries", "-1", "-o", "OUT"],
        ["game", "collaborative-transport", "--param", "control_cost=nan", "-o", "OUT"],
        ["game", "collaborative-transport", "--param", "dt=inf", "-o", "OUT"],
        ["game", "collaborative-transport", "--param", "dt=-0.1", "-o", "OUT"],
        ["game", "json-lines", "--param", "command=python x.py", "--param", "time_limit=0", "-o", "OUT"],
        ["game", "json-lines", "--param", "command=python x.py", "--param", "time_limit=nan", "-o", "OUT"],
        ["game", "json-lines", "--param", "command=python 'unterminated", "-o", "OUT"],
        ["plan", "collaborative-transport", "--horizon", "0", "--out", "DIR"],
        ["reproduce", "--seeds", "0", "--out", "DIR"],
    ],
    ids=lambda a: " ".join(a[:1] + a[2:4]),
)
def test_bad_option_values_are_refused_before_work(arguments, tmp_path):
    game = tmp_path / "pd.json"
    save_game(prisoners_dilemma(), game)
    substitutes = {"GAME": str(game), "OUT": str(tmp_path / "out.json"), "DIR": str(tmp_path / "dir")}
    completed = _fails_fast(*[substitutes.get(a, a) for a in arguments])
    assert completed.stderr.startswith("egta: error:") or "usage:" in completed.stderr
    assert not (tmp_path / "out.json").exists()


class _TeamCostSteps(_Steps):
    """A plugin bug: one summed cost per state, (B,), instead of one per player, (B, N)."""

    def advance(self, states, roles, steps):
        states, costs = super().advance(states, roles, steps)
        return states, costs.sum(axis=1)


class TeamCostDomain(PlainDomain):
    name = "team-cost"

    def __init__(self) -> None:
        super().__init__()
        self.simulator = _TeamCostSteps()


@pytest.mark.parametrize(
    "command",
    [
        ["game", "team-cost", "--k", "2", "--no-cache", "-o", "{out}/g.json"],
        ["plan", "team-cost", "--no-cache", "--out", "{out}/run"],
    ],
    ids=["game", "plan"],
)
def test_a_simulator_returning_costs_of_the_wrong_shape_is_exit_3_naming_it(command, tmp_path, monkeypatch, capsys):
    def host():
        base = _host()
        plugin = types.ModuleType("shape_plugin")

        @hookimpl
        def egta_register_domains(registry):
            registry.add("team-cost", TeamCostDomain)

        plugin.egta_register_domains = egta_register_domains
        base.register(plugin, "shape-plugin", distribution="shape-distribution")
        return base

    monkeypatch.setattr(plugin_host, "load_plugins", host)
    assert cli.main([part.format(out=tmp_path) for part in command]) == 3
    last = capsys.readouterr().err.strip().splitlines()[-1]
    assert last.startswith("egta: plugin error: ") and "_TeamCostSteps.advance returned costs of shape (" in last
    assert not (tmp_path / "g.json").exists()  # no game is written from a wrong answer


# ------------------------------------------------------------------ egta reproduce into a folder already used
def test_reproduce_into_its_own_earlier_folder_removes_that_runs_files_and_only_those(tmp_path, with_test_plugins):
    out = tmp_path / "results"
    assert cli.main(["reproduce", "one-experiment", "--seeds", "3", "--out", str(out)]) == 0
    manifest = json.loads((out / "egta-run.json").read_text())
    assert manifest["files"] == ["costs.md"]
    # what egta report shows of the run: its settings, wall time and machine
    assert manifest["settings"] == {"domain": "one-experiment", "seeds": 3}
    assert manifest["seconds"] >= 0 and manifest["machine"]["cores"] >= 1 and "finished" in manifest
    # an earlier, longer run's extra files (as if it had written them), and a file of the user's
    (out / "random-seed19").mkdir()
    (out / "random-seed19" / "summary.json").write_text("{}")
    manifest["files"].append("random-seed19/summary.json")
    (out / "egta-run.json").write_text(json.dumps(manifest))
    (out / "my-notes.txt").write_text("mine")
    assert cli.main(["reproduce", "one-experiment", "--seeds", "2", "--out", str(out)]) == 0
    assert not (out / "random-seed19").exists()  # never two runs' files side by side
    assert (out / "costs.md").read_text() == "ran with 2 seeds\n"
    assert (out / "my-notes.txt").read_text() == "mine"  # not the run's: kept, and not claimed
    assert json.loads((out / "egta-run.json").read_text())["files"] == ["costs.md"]


def test_reproduce_into_a_folder_of_other_files_is_refused_unless_forced(tmp_path, with_test_plugins, capsys):
    out = tmp_path / "mine"
    out.mkdir()
    (out / "thesis.tex").write_text("x")
    assert cli.main(["reproduce", "one-experiment", "--out", str(out)]) == 2
    assert "--force" in capsys.readouterr().err.strip().splitlines()[-1]
    assert not (out / "costs.md").exists()
    assert cli.main(["reproduce", "one-experiment", "--force", "--out", str(out)]) == 0
    assert (out / "thesis.tex").exists() and (out / "costs.md").exists()
    assert json.loads((out / "egta-run.json").read_text())["files"] == ["costs.md"]
