"""The worked example of docs/external_simulators.md runs as written."""

import re
import sys
from pathlib import Path

from egta_core.formats import load_game
from tests.conftest import run_egta

PAGE = Path(__file__).resolve().parents[2] / "docs" / "external_simulators.md"


def test_the_toy_simulator_of_the_docs_builds_and_solves(tmp_path):
    (program,) = re.findall(r"```python\n(.*?)```", PAGE.read_text(), flags=re.S)
    script = tmp_path / "toy_simulator.py"
    script.write_text(program)
    out = tmp_path / "toy.json"
    run_egta(
        "game",
        "json-lines",
        "--param",
        f"command={sys.executable} {script}",
        "--param",
        "roles=leader,follower;leader,follower",
        "--k",
        "2",
        "--steps-per-role",
        "10",
        "--no-cache",
        "-o",
        str(out),
    )
    game = load_game(out)
    assert game.costs[0, 0].tolist() == [30.0, 30.0]  # both lead twice: 2 * (10 + 5)
    assert game.costs[3, 3].tolist() == [40.0, 40.0]  # both follow twice: 2 * 20
    solved = run_egta("solve", str(out), "--solver", "pure-equilibria").stdout
    assert "leader>leader" in solved
