"""Every hostile case is refused in one line or read — never a traceback, a hang or a memory blow-up."""

from __future__ import annotations

import resource
import time

import numpy as np
import pytest

from egta_core.cli.app import main
from tests.data.hostile_games import cases


@pytest.fixture(scope="module")
def corpus(tmp_path_factory):
    return cases(tmp_path_factory.mktemp("hostile"))


def _names():
    import tempfile
    from pathlib import Path

    with tempfile.TemporaryDirectory() as folder:
        return [name for name, _, _ in cases(Path(folder))]


@pytest.mark.parametrize("name", _names())
def test_a_hostile_file_is_refused_in_one_line_or_read(name, corpus, capsys, tmp_path):
    _, path, expected = next(c for c in corpus if c[0] == name)
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    start = time.perf_counter()
    if expected == "read":  # read it and write it again: what egtakit writes it reads back
        status = main(["convert", str(path), str(tmp_path / "again.json")])
        status = status or main(["convert", str(tmp_path / "again.json"), str(tmp_path / "again.csv")])
    else:
        status = main(["solve", str(path), "--solver", "pure-equilibria", "--format", "json"])
    seconds = time.perf_counter() - start
    err = capsys.readouterr().err
    assert "Traceback" not in err
    # a hang, not a slow machine: no file in the corpus takes a second on an idle one
    assert seconds < 120, f"{name} took {seconds:.1f} s"
    grown = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before  # KiB on Linux
    assert grown < 1_000_000, f"{name} grew the process by {grown / 1024:.0f} MiB"
    if expected == "refused":
        assert status == 2, (name, err)
        lines = [line for line in err.strip().splitlines() if line.startswith("egta: error:")]
        assert len(lines) == 1 and path.name in lines[0], (name, err)
    else:
        assert status == 0, (name, err)


def test_the_corpus_has_many_cases(corpus):
    assert len(corpus) >= 50


# ------------------------------------------------------------------ sizes checked before work, files that never end
def test_a_role_symmetric_table_declaring_a_billion_players_is_refused_before_any_profile_is_made(tmp_path):
    path = tmp_path / "big.csv"  # 40 bytes that used to enumerate compositions for ever
    path.write_text("count:r:a,count:r:b,cost:r:a,cost:r:b\n1000000000,0,1,\n")
    assert main(["solve", str(path)]) == 2


@pytest.mark.parametrize("kind", ["fifo", "device"])
def test_a_pipe_or_a_device_as_a_game_file_is_refused_not_read_for_ever(tmp_path, kind, capsys):
    import os

    path = tmp_path / "game.csv"
    if kind == "fifo":
        os.mkfifo(path)
    else:
        path.symlink_to("/dev/zero")
    assert main(["solve", str(path)]) == 2
    assert "not a regular file" in capsys.readouterr().err


def test_a_sample_count_that_makes_the_build_too_large_is_refused_before_it_starts(capsys, tmp_path):
    out = tmp_path / "g.json"
    status = main(
        [
            "game",
            "collaborative-transport",
            "--samples",
            "100000000",
            "--param",
            "human_noise=1",
            "--no-cache",
            "-o",
            str(out),
        ]
    )
    assert status == 2 and "100,000,000 samples" in capsys.readouterr().err and not out.exists()


def test_a_bootstrap_beyond_memory_is_refused_in_one_line(tmp_path, capsys):
    from egta_core.formats import save_game
    from egta_core.games.metagame import MetaGame

    path = tmp_path / "sampled.json"
    rng = np.random.default_rng(0)
    profiles = np.repeat(np.array(list(np.ndindex(3, 3))), 3, axis=0)
    save_game(MetaGame.from_samples((3, 3), profiles, rng.normal(size=(len(profiles), 2))), path)
    assert main(["solve", str(path), "--solver", "pure-or-least-regret", "--bootstrap", "1000000000"]) in (1, 2)
    err = capsys.readouterr()
    assert "Traceback" not in err.err
    assert "GiB" in err.out + err.err
