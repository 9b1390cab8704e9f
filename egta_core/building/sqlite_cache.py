"""The persistent profile cache: one SQLite file, embedded, no server.

Same two methods as :class:`egta_core.building.cache.MemoryCache` (``get_many``, ``put_many``) and
the same keys: ``(context, schedule)``, where the context hashes the domain, its
parameters, the simulator's version, the start state and the steps per role
(:func:`egta_core.building.cache.context_key`) and the schedule is the profile's role in every
segment. A changed parameter gives another context, so a stale entry is never reused.

Safety:

- every ``put_many`` is one transaction, committed at once: a build killed half-way
  keeps every profile stored before the kill;
- several processes may share one file: WAL journal, a 60 s busy timeout, one row per
  (context, schedule) primary key (two writers of one profile store one row);
- an existing file is used, cleared or written only if it carries egtakit's application id
  and schema (checked on a read-only connection first); anything else — not SQLite, another
  application's database even with tables named ``meta`` and ``profiles``, a file failing
  ``quick_check`` — raises :class:`CacheError` naming it and is left byte for byte unchanged;
- every row is validated on read (blob type, length, finite numbers): an invalid one is not
  used, an :class:`InvalidCacheRowWarning` says which, the profile is simulated again and
  its row replaced.
"""

from __future__ import annotations

import os
import sqlite3
import time
import warnings
from pathlib import Path

import numpy as np

from egta_core.errors import EgtaError, InvalidCacheRowWarning

APPLICATION_ID = 0x45475441  # "EGTA"
SCHEMA_VERSION = 1
ENVIRONMENT_VARIABLE = "EGTA_CACHE_DIR"


class CacheError(EgtaError):
    """The cache file is corrupt, foreign or unusable; the message names it."""


def default_cache_path() -> Path:
    """``$EGTA_CACHE_DIR/profiles.sqlite``, else ``$XDG_CACHE_HOME/egtakit/…``, else ``~/.cache/egtakit/…``."""
    folder = os.environ.get(ENVIRONMENT_VARIABLE)
    if not folder:
        base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
        folder = str(Path(base) / "egtakit")
    return Path(folder) / "profiles.sqlite"


class SQLiteCache:
    """A profile cache in an SQLite file (created if missing).

    Parameters
    ----------
    path : str or Path
        The cache file.
    check : bool
        Run SQLite's ``quick_check`` when opening an existing file (default True).
    """

    def __init__(self, path: str | Path, *, check: bool = True) -> None:
        self.path = Path(path)
        self.hits = 0
        self.misses = 0
        self.written = 0
        try:
            existed = self.path.exists() and self.path.stat().st_size > 0
            if existed and not self.path.is_file():
                raise CacheError(f"{self.path}: is not a regular file; choose another --cache path")
            if not existed:
                self.path.parent.mkdir(parents=True, exist_ok=True)
        except OSError as error:
            blocking = next((p for p in self.path.parents if p.exists() and not p.is_dir()), None)
            reason = f"{blocking} is a file, not a folder" if blocking else (error.strerror or str(error))
            raise CacheError(f"{self.path}: cannot create the cache ({reason}); choose another --cache path") from None
        if existed:
            self._refuse_unless_ours()  # read-only: a foreign file is never written, not even its header
        try:
            self._connection = sqlite3.connect(str(self.path), timeout=60.0, isolation_level=None)
            self._connection.execute("PRAGMA busy_timeout = 60000")
        except sqlite3.DatabaseError as error:
            raise CacheError(f"{self.path}: not an egtakit profile cache ({error})") from None
        deadline = time.monotonic() + 60.0
        while True:
            try:
                schema = self._initialise(existed and check)
                break
            except sqlite3.OperationalError as error:
                # two processes creating one file at once: the journal-mode switch may report
                # "locked" without waiting; wait here instead
                if "locked" not in str(error) or time.monotonic() > deadline:
                    raise CacheError(f"{self.path}: cannot open the cache ({error})") from None
                time.sleep(0.05)
            except sqlite3.DatabaseError as error:
                raise CacheError(f"{self.path}: the cache file is corrupt or unreadable ({error})") from None
        if schema != str(SCHEMA_VERSION):
            raise CacheError(f"{self.path}: cache schema {schema}, this egtakit reads {SCHEMA_VERSION}")

    def _refuse_unless_ours(self) -> None:
        """Open the existing file read-only and refuse it unless it carries our application id and schema.

        A blank SQLite file (no tables, id 0, user_version 0: one another egtakit process is
        creating) is accepted; another tool's file that set only its ``user_version`` is not;
        our id and tables are committed in one transaction, so a file is blank or complete.
        """
        uri = f"{self.path.resolve().as_uri()}?mode=ro"
        try:
            probe = sqlite3.connect(uri, uri=True, timeout=60.0)
        except sqlite3.DatabaseError as error:
            raise CacheError(f"{self.path}: not an egtakit profile cache ({error}); left untouched") from None
        try:
            # one read transaction: every read below sees one snapshot (as separate statements they
            # could straddle another process's commit and see its tables without its id)
            probe.execute("BEGIN")
            application = probe.execute("PRAGMA application_id").fetchone()[0]
            user_version = probe.execute("PRAGMA user_version").fetchone()[0]
            tables = {row[0] for row in probe.execute("SELECT name FROM sqlite_master WHERE type='table'")}
            schema = None
            if application == APPLICATION_ID and {"meta", "profiles"} <= tables:
                row = probe.execute("SELECT value FROM meta WHERE key = 'schema'").fetchone()
                schema = row[0] if row else None
            probe.execute("ROLLBACK")
        except sqlite3.DatabaseError as error:
            raise CacheError(f"{self.path}: not an egtakit profile cache ({error}); left untouched") from None
        finally:
            probe.close()
        if application == 0 and user_version == 0 and not tables:
            return
        if application != APPLICATION_ID or schema is None or tables - {"meta", "profiles"} or user_version:
            version = f", user_version {user_version}" if user_version else ""
            raise CacheError(
                f"{self.path}: not an egtakit profile cache (application id {application:#x}{version}, tables "
                f"{sorted(tables)}); left untouched — choose another --cache path"
            )

    def _initialise(self, check: bool) -> str:
        connection = self._connection
        if check:
            result = connection.execute("PRAGMA quick_check").fetchone()[0]
            if result != "ok":
                raise CacheError(f"{self.path}: the cache file is corrupt ({result}); delete it or use another")
        if connection.execute("PRAGMA journal_mode").fetchone()[0].lower() != "wal":
            connection.execute("PRAGMA journal_mode = WAL")
        connection.execute("PRAGMA synchronous = NORMAL")
        connection.execute("BEGIN IMMEDIATE")
        try:
            connection.execute(f"PRAGMA application_id = {APPLICATION_ID}")
            connection.execute("CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL)")
            connection.execute(
                "CREATE TABLE IF NOT EXISTS profiles (context TEXT NOT NULL, schedule BLOB NOT NULL, "
                "costs BLOB NOT NULL, created REAL NOT NULL, PRIMARY KEY (context, schedule)) WITHOUT ROWID"
            )
            connection.execute("INSERT OR IGNORE INTO meta VALUES ('schema', ?)", (str(SCHEMA_VERSION),))
            connection.execute("COMMIT")
        except BaseException:
            connection.execute("ROLLBACK")
            raise
        return connection.execute("SELECT value FROM meta WHERE key = 'schema'").fetchone()[0]

    # ------------------------------------------------------------------ the cache
    def get_many(self, context: str, schedules: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Look up ``schedules (P, k, N)``; returns ``(found (P,) bool, costs (P, N))``."""
        schedules = np.ascontiguousarray(schedules)
        found = np.zeros(len(schedules), dtype=bool)
        costs = np.full((len(schedules), schedules.shape[-1]), np.nan)
        keys = [s.tobytes() for s in schedules]
        index = {key: p for p, key in enumerate(keys)}
        try:
            for begin in range(0, len(keys), 500):
                part = keys[begin : begin + 500]
                marks = ",".join("?" * len(part))
                rows = self._connection.execute(
                    f"SELECT schedule, costs FROM profiles WHERE context = ? AND schedule IN ({marks})",
                    [context, *part],
                )
                for schedule, blob in rows:
                    p = index[bytes(schedule)]
                    value = self._valid_costs(blob, schedules.shape[-1])
                    if isinstance(value, str):
                        warnings.warn(InvalidCacheRowWarning(p, value), stacklevel=2)
                        continue
                    found[p] = True
                    costs[p] = value
        except sqlite3.DatabaseError as error:
            raise CacheError(f"{self.path}: reading failed ({error})") from None
        self.hits += int(found.sum())
        self.misses += int((~found).sum())
        return found, costs

    @staticmethod
    def _valid_costs(blob: object, players: int) -> np.ndarray | str:
        """The row's costs, or why the row is invalid (tampered, truncated, another type, NaN)."""
        if not isinstance(blob, bytes):
            return f"its costs are {type(blob).__name__}, not a blob"
        if len(blob) != 8 * players:
            return f"its costs blob has {len(blob)} bytes, {8 * players} expected"
        value = np.frombuffer(blob, dtype=np.float64)
        if not np.isfinite(value).all():
            return f"its costs are not finite ({value.tolist()})"
        return value

    def put_many(self, context: str, schedules: np.ndarray, costs: np.ndarray) -> None:
        """Store the costs of each schedule, in one committed transaction (replacing an invalid row)."""
        rows = [
            (context, np.ascontiguousarray(s).tobytes(), np.asarray(c, dtype=np.float64).tobytes(), time.time())
            for s, c in zip(schedules, costs, strict=True)
        ]
        try:
            with self._connection:
                self._connection.execute("BEGIN IMMEDIATE")
                self._connection.executemany("INSERT OR REPLACE INTO profiles VALUES (?, ?, ?, ?)", rows)
        except sqlite3.DatabaseError as error:
            raise CacheError(f"{self.path}: writing failed ({error})") from None
        self.written += len(rows)

    # ------------------------------------------------------------------ upkeep
    def info(self) -> dict:
        """Path, size, number of profiles and of build contexts."""
        profiles, contexts = self._connection.execute(
            "SELECT COUNT(*), COUNT(DISTINCT context) FROM profiles"
        ).fetchone()
        size = sum(p.stat().st_size for p in self.path.parent.glob(self.path.name + "*") if p.is_file())
        return {
            "path": str(self.path),
            "profiles": int(profiles),
            "contexts": int(contexts),
            "bytes": int(size),
            "schema": SCHEMA_VERSION,
        }

    def clear(self) -> int:
        """Delete every stored profile; returns how many there were."""
        count = self._connection.execute("SELECT COUNT(*) FROM profiles").fetchone()[0]
        with self._connection:
            self._connection.execute("BEGIN IMMEDIATE")
            self._connection.execute("DELETE FROM profiles")
        self._connection.execute("VACUUM")
        return int(count)

    def close(self) -> None:
        """Close the connection."""
        self._connection.close()

    def __len__(self) -> int:
        return int(self._connection.execute("SELECT COUNT(*) FROM profiles").fetchone()[0])

    def __enter__(self) -> SQLiteCache:
        return self

    def __exit__(self, *exc) -> None:
        self.close()
