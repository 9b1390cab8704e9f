"""Inputs every report test uses: a game file, an exploration run, a small reproduce-like folder."""

import json
import struct
import zlib
from pathlib import Path

import numpy as np
import pytest

from egta_core.formats import save_game
from egta_core.games.metagame import MetaGame
from tests.conftest import run_egta


def png(path: Path, width: int = 4, height: int = 3) -> Path:
    """A tiny valid PNG (grey), written by hand."""

    def chunk(kind: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    raw = b"".join(b"\x00" + b"\x80" * width for _ in range(height))
    header = struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0)
    path.write_bytes(
        b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b"")
    )
    return path


@pytest.fixture
def game_file(tmp_path) -> Path:
    payoff = np.array([[0, 1, -1], [-1, 0, 1], [1, -1, 0]], dtype=float)
    path = tmp_path / "rps.csv"
    save_game(MetaGame(np.stack([-payoff, payoff], -1), strategies=[["R", "P", "S"]] * 2), path)
    return path


@pytest.fixture
def exploration_folder(tmp_path, game_file) -> Path:
    run_egta("explore", str(game_file), "--eps", "1e-9", "-o", str(tmp_path / "run"))
    return tmp_path / "run"


@pytest.fixture
def study_folder(tmp_path) -> Path:
    folder = tmp_path / "results"
    (folder / "closed-loop").mkdir(parents=True)
    (folder / "egta-run.json").write_text(
        json.dumps(
            {
                "command": ["egta", "reproduce", "--out", "results"],
                "files": ["claims.md"],
                "settings": {"domain": "collaborative-transport", "seeds": 20, "scenarios": 50},
                "seconds": 92.1,
                "machine": {"egtakit": "0.3.0", "python": "3.11.7", "cores": 2},
            }
        )
    )
    (folder / "claims.md").write_text(
        "# Claims\n\nThe **paired** test says `J` is lower.\n\n| method | J | wins |\n|---|---|---|\n"
        "| closed-loop | −5.3 | 41 |\n| open-loop | 0.7 | 12 |\n\n- one claim\n- another claim\n\n"
        "![table](table1.png)\n"
    )
    png(folder / "table1.png")
    (folder / "closed-loop" / "summary.json").write_text(
        json.dumps({"player_costs": [155.0, 154.7], "team_cost": 92.9, "success": True, "collisions": 0,
                    "min_human_distance": 1.95})
    )  # fmt: skip
    png(folder / "closed-loop" / "trajectory.png")
    return folder
