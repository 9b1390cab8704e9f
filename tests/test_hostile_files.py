"""Every hostile case is refused in one line or read — never a traceback, a hang or a memory blow-up."""

from __future__ import annotations

import resource
import time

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
