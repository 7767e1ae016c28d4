"""SQLite persistence of cells, their events, decisions and search snapshots (WAL mode).

Each acknowledged write is one transaction committed before the reply. In WAL
mode with ``synchronous=NORMAL`` (the default) a committed transaction survives
the server's ``kill -9`` (it is in the WAL, which the OS writes out) but perhaps
not a power cut; ``synchronous=FULL`` survives that too, at an fsync per write
(6 ms on this project's machine against 0.1 ms). Events are the truth: a cell's
state is rebuilt by replaying them. Decisions are kept with the state (event
count) they answered, and the latest snapshot of each cell's search (a pickle of
domain, solver and search taken together, so the search's kept tree survives a
restart).
"""

from __future__ import annotations

import json
import sqlite3
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from hindsched.core.errors import InputError

__all__ = ["Store"]

SCHEMA_VERSION = 1

_SCHEMA = """
CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS cells (
    id INTEGER PRIMARY KEY AUTOINCREMENT, created TEXT NOT NULL, spec TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS events (
    cell INTEGER NOT NULL REFERENCES cells(id), seq INTEGER NOT NULL,
    body TEXT NOT NULL, received TEXT NOT NULL, PRIMARY KEY (cell, seq));
CREATE TABLE IF NOT EXISTS decisions (
    cell INTEGER NOT NULL REFERENCES cells(id), seq INTEGER NOT NULL,
    body TEXT NOT NULL, PRIMARY KEY (cell, seq));
CREATE TABLE IF NOT EXISTS snapshots (
    cell INTEGER PRIMARY KEY REFERENCES cells(id), seq INTEGER NOT NULL, blob BLOB NOT NULL);
"""


def _now() -> str:
    return datetime.now(UTC).isoformat(timespec="milliseconds")


class Store:
    """One SQLite database; every method is one transaction, safe from any thread."""

    def __init__(self, path: str | Path, synchronous: str = "normal") -> None:
        self.path = Path(path)
        if synchronous not in ("normal", "full"):
            raise InputError(f"synchronous must be normal or full, got {synchronous!r}")
        try:
            self._db = sqlite3.connect(self.path, check_same_thread=False, isolation_level=None)
            self._db.execute("PRAGMA journal_mode=WAL")
            self._db.execute(f"PRAGMA synchronous={synchronous.upper()}")
            self._db.execute("PRAGMA foreign_keys=ON")
            self._db.executescript(_SCHEMA)
            row = self._db.execute("SELECT value FROM meta WHERE key='schema'").fetchone()
        except sqlite3.DatabaseError as err:
            raise InputError(f"{self.path}: cannot open the database: {err}") from None
        if row is None:
            self._db.execute("INSERT INTO meta VALUES ('schema', ?)", (str(SCHEMA_VERSION),))
        elif row[0] != str(SCHEMA_VERSION):
            raise InputError(f"{self.path}: database schema {row[0]}, expected {SCHEMA_VERSION}")
        self._lock = threading.Lock()

    def close(self) -> None:
        """Close the connection (the WAL is checkpointed)."""
        with self._lock:
            self._db.close()

    @contextmanager
    def _tx(self) -> Iterator[sqlite3.Connection]:
        with self._lock:
            self._db.execute("BEGIN IMMEDIATE")
            try:
                yield self._db
            except BaseException:
                self._db.execute("ROLLBACK")
                raise
            self._db.execute("COMMIT")

    # -- writes -------------------------------------------------------------------------------
    def add_cell(self, spec: dict[str, Any]) -> int:
        """Store a new cell's spec; its id."""
        with self._tx() as db:
            cur = db.execute(
                "INSERT INTO cells (created, spec) VALUES (?, ?)", (_now(), json.dumps(spec))
            )
            assert cur.lastrowid is not None
            return cur.lastrowid

    def add_event(self, cell: int, seq: int, event: dict[str, Any]) -> str:
        """Store the cell's event number ``seq`` (1-based; taken twice is an error); when it
        was received."""
        received = _now()
        with self._tx() as db:
            db.execute(
                "INSERT INTO events (cell, seq, body, received) VALUES (?, ?, ?, ?)",
                (cell, seq, json.dumps(event), received),
            )
        return received

    def add_decision(self, cell: int, seq: int, decision: dict[str, Any]) -> None:
        """Store the decision taken after ``seq`` events."""
        with self._tx() as db:
            db.execute(
                "INSERT OR REPLACE INTO decisions (cell, seq, body) VALUES (?, ?, ?)",
                (cell, seq, json.dumps(decision)),
            )

    def set_snapshot(self, cell: int, seq: int, snapshot: bytes | None) -> None:
        """Keep the search's snapshot after the decision at ``seq`` (None: forget it)."""
        with self._tx() as db:
            if snapshot is None:
                db.execute("DELETE FROM snapshots WHERE cell = ?", (cell,))
            else:
                db.execute(
                    "INSERT OR REPLACE INTO snapshots (cell, seq, blob) VALUES (?, ?, ?)",
                    (cell, seq, snapshot),
                )

    # -- reads --------------------------------------------------------------------------------
    def _read(self, sql: str, args: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
        with self._lock:
            return self._db.execute(sql, args).fetchall()

    def cells(self) -> list[tuple[int, str, dict[str, Any], int]]:
        """Every cell: id, creation time, spec, event count."""
        rows = self._read(
            "SELECT c.id, c.created, c.spec, (SELECT COUNT(*) FROM events e WHERE e.cell = c.id)"
            " FROM cells c ORDER BY c.id"
        )
        return [(i, created, json.loads(spec), n) for i, created, spec, n in rows]

    def cell(self, cell: int) -> tuple[str, dict[str, Any]] | None:
        """A cell's creation time and spec, or None."""
        rows = self._read("SELECT created, spec FROM cells WHERE id = ?", (cell,))
        return (rows[0][0], json.loads(rows[0][1])) if rows else None

    def events(self, cell: int) -> list[tuple[dict[str, Any], str]]:
        """A cell's events in order, each with when it was received."""
        rows = self._read("SELECT body, received FROM events WHERE cell = ? ORDER BY seq", (cell,))
        return [(json.loads(body), received) for body, received in rows]

    def decisions(self, cell: int) -> dict[int, dict[str, Any]]:
        """A cell's decisions by the event count they saw."""
        rows = self._read("SELECT seq, body FROM decisions WHERE cell = ? ORDER BY seq", (cell,))
        return {seq: json.loads(body) for seq, body in rows}

    def snapshot(self, cell: int) -> tuple[int, bytes] | None:
        """The latest search snapshot of a cell and the event count it was taken at."""
        rows = self._read("SELECT seq, blob FROM snapshots WHERE cell = ?", (cell,))
        return (rows[0][0], rows[0][1]) if rows else None
