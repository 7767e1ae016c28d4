"""The results file ``runs.jsonl``: one record per finished run, appended and flushed.

A killed process loses only the runs in flight (a half-written last line is
dropped on resume). Resuming skips the runs already stored; a file written by a
different configuration (another hash) is refused rather than mixed.
"""

from __future__ import annotations

import gzip
import json
import os
from pathlib import Path
from typing import IO, Any

from hindsched.core.errors import InputError
from hindsched.experiments.specs import key_of

__all__ = ["BoundStore", "ResultStore", "read_runs", "repaired_runs", "stored_file"]


class ResultStore:
    """Append-only JSON-lines results of one experiment."""

    def __init__(self, directory: Path, config_hash: str, resume: bool) -> None:
        self.path = directory / "runs.jsonl"
        self.hash = config_hash
        self.rows: list[dict[str, Any]] = []
        if self.path.exists():
            if not resume:
                raise InputError(
                    f"{self.path} exists: pass --resume to continue it, or choose another --output"
                )
            self.rows = self._read()
        try:
            directory.mkdir(parents=True, exist_ok=True)
            self._fh: IO[str] = self.path.open("a", encoding="utf-8")
        except OSError as err:
            raise InputError(f"{directory}: cannot write: {err.strerror or err}") from None

    def _read(self) -> list[dict[str, Any]]:
        return repaired_runs(self.path, self.hash)

    def done(self) -> set[tuple[str, str, int]]:
        """Keys of the runs already stored."""
        return {key_of(r) for r in self.rows}

    def append(self, row: dict[str, Any]) -> None:
        """Store one finished run, durably."""
        self._fh.write(json.dumps(row, separators=(",", ":")) + "\n")
        self._fh.flush()
        os.fsync(self._fh.fileno())
        self.rows.append(row)

    def sorted_rows(self) -> list[dict[str, Any]]:
        """All records in grid order, whatever order they finished in."""
        return sorted(self.rows, key=key_of)

    def close(self) -> None:
        """Close the file."""
        self._fh.close()


class BoundStore:
    """Append-only ``bounds.jsonl`` beside the runs: one clairvoyant bound per (case, run).

    A record is reused on resume only when its ``identity`` (instance, scenario, limits)
    equals a wanted bound's; the others (another experiment's, an older format's) stay
    in the file but are neither reused nor reported. A half-written last line is cut,
    as for runs."""

    def __init__(self, path: Path, resume: bool) -> None:
        self.path = path
        self.rows: list[dict[str, Any]] = []
        if self.path.exists():
            if not resume:
                raise InputError(
                    f"{self.path} exists: pass --resume to continue it, or choose another --output"
                )
            try:
                stored = repaired_runs(self.path)
            except OSError as err:
                raise InputError(f"{path}: cannot read: {err.strerror or err}") from None
            self.rows = [r for r in stored if isinstance(r, dict) and "identity" in r]
        directory = path.parent
        try:
            directory.mkdir(parents=True, exist_ok=True)
            self._fh: IO[str] = self.path.open("a", encoding="utf-8")
        except OSError as err:
            raise InputError(f"{directory}: cannot write: {err.strerror or err}") from None

    def done(self) -> set[str]:
        """Identities of the bounds already stored."""
        return {r["identity"] for r in self.rows}

    def append(self, row: dict[str, Any]) -> None:
        """Store one bound, durably."""
        self._fh.write(json.dumps(row, separators=(",", ":")) + "\n")
        self._fh.flush()
        os.fsync(self._fh.fileno())
        self.rows.append(row)

    def wanted(self, identities: set[str]) -> list[dict[str, Any]]:
        """The stored bounds of these identities, by (case, run), the last one of each."""
        out = {r["identity"]: r for r in self.rows if r["identity"] in identities}
        return sorted(out.values(), key=lambda r: (str(r["case"]), int(r["run"])))

    def close(self) -> None:
        """Close the file."""
        self._fh.close()


def read_runs(path: Path) -> list[dict[str, Any]]:
    """The records of a ``runs.jsonl`` (gzipped or not, or of the one in a results
    directory), without the half-written last line of a run still going or killed."""
    if path.is_dir():
        path = stored_file(path, "runs.jsonl") or path / "runs.jsonl"
    try:
        return _read_lines(path, None)[0]
    except OSError as err:
        raise InputError(f"{path}: cannot read: {err.strerror or err}") from None


def stored_file(directory: Path, name: str) -> Path | None:
    """``directory/name``, or else its gzipped form ``name.gz`` (how docs/data/ commits
    an output), or ``None`` if neither exists."""
    for path in (directory / name, directory / f"{name}.gz"):
        if path.exists():
            return path
    return None


def repaired_runs(path: Path, config_hash: str | None = None) -> list[dict[str, Any]]:
    """The records of a JSON-lines file about to be appended to; a half-written last
    line is cut from the file too, so appended lines start clean (with ``config_hash``,
    records of another configuration are refused)."""
    rows, text = _read_lines(path, config_hash)
    if text and not text.endswith("\n"):
        good = "".join(json.dumps(r, separators=(",", ":")) + "\n" for r in rows)
        tmp = path.with_name(path.name + ".tmp")
        tmp.write_text(good, encoding="utf-8")
        os.replace(tmp, path)
    return rows


def _read_lines(path: Path, config_hash: str | None) -> tuple[list[dict[str, Any]], str]:
    """The records and the file's text; with ``config_hash``, records of another
    configuration are refused."""
    rows = []
    if path.suffix == ".gz":  # the committed runs behind the docs (docs/data/)
        with gzip.open(path, "rt", encoding="utf-8") as f:
            text = f.read()
    else:
        text = path.read_text(encoding="utf-8")
    lines = text.split("\n")
    for n, line in enumerate(lines, 1):
        if not line.strip():
            continue
        try:
            row = json.loads(line)
        except json.JSONDecodeError:
            if n == len(lines):  # the half-written last line of a killed run
                break
            raise InputError(f"{path}:{n}: not a JSON line") from None
        if config_hash is not None and row.get("config_hash") != config_hash:
            raise InputError(
                f"{path}: written by a different configuration (hash "
                f"{row.get('config_hash')}, now {config_hash}); use another --output"
            )
        rows.append(row)
    return rows, text
