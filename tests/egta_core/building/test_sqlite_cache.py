import sqlite3
import subprocess
import sys

import numpy as np
import pytest

from egta_core.building.builder import build_domain_metagame
from egta_core.building.sqlite_cache import CacheError, SQLiteCache, default_cache_path
from egtakit_domains.collaborative_transport import CollaborativeTransport

SCHEDULES = np.array([[[0, 1], [1, 0]], [[1, 1], [0, 0]]], dtype=np.int8)


def test_profiles_survive_closing_and_reopening(tmp_path):
    path = tmp_path / "c.sqlite"
    with SQLiteCache(path) as cache:
        cache.put_many("ctx", SCHEDULES, np.array([[1.5, 2.5], [0.1, 1 / 3]]))
    with SQLiteCache(path) as cache:
        found, costs = cache.get_many("ctx", SCHEDULES)
        assert found.all() and costs[1, 1] == 1 / 3  # bit for bit
        found, _ = cache.get_many("other context", SCHEDULES)
        assert not found.any()


def test_a_second_build_comes_from_the_persistent_cache(tmp_path):
    path = tmp_path / "c.sqlite"
    with SQLiteCache(path) as cache:
        first = build_domain_metagame(CollaborativeTransport(), k=2, steps_per_role=5, cache=cache)
    with SQLiteCache(path) as cache:
        second = build_domain_metagame(CollaborativeTransport(), k=2, steps_per_role=5, cache=cache)
        assert cache.hits == 16 and cache.misses == 0
        changed = build_domain_metagame(CollaborativeTransport(control_cost=2.0), k=2, steps_per_role=5, cache=cache)
        assert cache.misses == 16  # a changed parameter never reuses a stale entry
    assert first == second and changed != first


def test_a_file_that_is_not_sqlite_is_refused_and_left_alone(tmp_path):
    path = tmp_path / "notes.sqlite"
    path.write_text("my notes, not a database\n" * 100)
    with pytest.raises(CacheError, match=r"notes\.sqlite: not an egtakit profile cache"):
        SQLiteCache(path)
    assert path.read_text().startswith("my notes")


def test_an_sqlite_file_of_another_application_is_refused(tmp_path):
    path = tmp_path / "other.sqlite"
    connection = sqlite3.connect(path)
    connection.execute("CREATE TABLE accounts (id INTEGER)")
    connection.commit()
    connection.close()
    with pytest.raises(CacheError, match=r"not an egtakit profile cache .*left untouched"):
        SQLiteCache(path)


def test_another_tools_empty_sqlite_file_is_not_adopted(tmp_path):
    # only PRAGMA user_version = 7, no tables: it was taken for a blank cache and written
    path = tmp_path / "other.sqlite"
    connection = sqlite3.connect(path)
    connection.execute("PRAGMA user_version = 7")
    connection.commit()
    connection.close()
    before = path.read_bytes()
    with pytest.raises(CacheError, match=r"not an egtakit profile cache \(application id 0x0, user_version 7"):
        SQLiteCache(path)
    assert path.read_bytes() == before


def test_a_corrupted_cache_is_reported(tmp_path):
    path = tmp_path / "c.sqlite"
    with SQLiteCache(path) as cache:
        cache.put_many(
            "ctx" * 50, np.repeat(SCHEDULES, 200, axis=0) + np.arange(400)[:, None, None] % 2, np.ones((400, 2))
        )
    data = bytearray(path.read_bytes())
    for offset in range(4096, min(len(data), 4096 * 6)):  # scribble over pages after the header
        data[offset] = 0xA5
    path.write_bytes(bytes(data))
    for suffix in ("-wal", "-shm"):
        (tmp_path / f"c.sqlite{suffix}").unlink(missing_ok=True)
    with pytest.raises(CacheError, match=r"c\.sqlite"):
        with SQLiteCache(path) as cache:
            cache.get_many("ctx" * 50, SCHEDULES)


def test_info_and_clear(tmp_path):
    with SQLiteCache(tmp_path / "c.sqlite") as cache:
        cache.put_many("a", SCHEDULES, np.ones((2, 2)))
        cache.put_many("b", SCHEDULES[:1], np.ones((1, 2)))
        info = cache.info()
        assert info["profiles"] == 3 and info["contexts"] == 2
        assert cache.clear() == 3 and len(cache) == 0


def test_default_path_follows_the_environment(monkeypatch, tmp_path):
    monkeypatch.setenv("EGTA_CACHE_DIR", str(tmp_path))
    assert default_cache_path() == tmp_path / "profiles.sqlite"


WRITER = """
import sys, numpy as np
from egta_core.building.sqlite_cache import SQLiteCache
cache = SQLiteCache(sys.argv[1])
schedules = np.array([[[i % 2, (i // 2) % 2], [(i // 4) % 2, (i // 8) % 2]] for i in range(16)], dtype=np.int8)
for round in range(30):
    for i in range(16):
        cache.put_many("ctx", schedules[i:i + 1], np.array([[float(i), float(i) / 3]]))
        cache.get_many("ctx", schedules)
"""


def test_two_processes_writing_one_cache_at_once_leave_one_row_per_profile(tmp_path):
    path = tmp_path / "shared.sqlite"
    SQLiteCache(path).close()
    writers = [subprocess.Popen([sys.executable, "-c", WRITER, str(path)]) for _ in range(2)]
    assert all(w.wait(timeout=120) == 0 for w in writers)
    with SQLiteCache(path) as cache:
        assert len(cache) == 16
        schedules = np.array([[[i % 2, (i // 2) % 2], [(i // 4) % 2, (i // 8) % 2]] for i in range(16)], dtype=np.int8)
        found, costs = cache.get_many("ctx", schedules)
        assert found.all() and costs[:, 0].tolist() == [float(i) for i in range(16)]


def _foreign_with_our_table_names(path):
    """Another application's database that happens to have tables named meta and profiles."""
    connection = sqlite3.connect(path)
    connection.execute("CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL)")
    connection.execute("CREATE TABLE profiles (context TEXT, schedule BLOB, costs BLOB, created REAL)")
    connection.execute("INSERT INTO meta VALUES ('schema', '1')")
    connection.execute("INSERT INTO profiles VALUES ('theirs', x'00', x'00', 0)")
    connection.commit()
    connection.close()


def _digest(path):
    import hashlib

    return {p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in sorted(path.parent.glob(path.name + "*"))}


@pytest.mark.parametrize("action", ["info", "clear"])
def test_cache_commands_leave_a_foreign_file_byte_for_byte_unchanged(tmp_path, action):
    from tests.conftest import run_egta

    path = tmp_path / "other.db"
    _foreign_with_our_table_names(path)
    before = _digest(path)
    completed = run_egta("cache", action, str(path), check=False)
    assert completed.returncode == 2 and "not an egtakit profile cache" in completed.stderr
    assert len(completed.stderr.strip().splitlines()) == 1
    assert _digest(path) == before  # no -wal/-shm files either


def test_a_build_with_a_foreign_cache_is_refused_and_the_file_unchanged(tmp_path):
    path = tmp_path / "other.db"
    _foreign_with_our_table_names(path)
    before = _digest(path)
    with pytest.raises(CacheError, match="left untouched"):
        SQLiteCache(path)
    assert _digest(path) == before


@pytest.mark.parametrize(
    "blob",
    [np.array([np.nan, 1.0]).tobytes(), b"\x00" * 5, "seven", np.array([np.inf, 0.0]).tobytes()],
    ids=["nan", "short", "text", "inf"],
)
def test_a_tampered_row_is_reported_by_label_resimulated_and_replaced(tmp_path, blob):
    from egta_core.errors import ProfileCacheWarning

    path = tmp_path / "c.sqlite"
    with SQLiteCache(path) as cache:
        reference = build_domain_metagame(CollaborativeTransport(), k=1, steps_per_role=3, cache=cache)
    connection = sqlite3.connect(path)
    connection.execute("UPDATE profiles SET costs = ? WHERE schedule = (SELECT MIN(schedule) FROM profiles)", (blob,))
    connection.commit()
    connection.close()
    with SQLiteCache(path) as cache, pytest.warns(ProfileCacheWarning, match=r"profile \(leader, leader\) is invalid"):
        again = build_domain_metagame(CollaborativeTransport(), k=1, steps_per_role=3, cache=cache)
    assert again == reference
    with SQLiteCache(path) as cache:  # replaced: a third build reads every row without a warning
        import warnings

        with warnings.catch_warnings():
            warnings.simplefilter("error")
            assert build_domain_metagame(CollaborativeTransport(), k=1, steps_per_role=3, cache=cache) == reference
