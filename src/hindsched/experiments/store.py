"""The results file ``runs.jsonl``: one record per finished run, appended and flushed.

A killed process loses only the runs in flight (a half-written last line is
dropped on resume). Resuming skips the runs already stored; a file written by a
different configuration (another hash) is refused rather than mixed.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import IO, Any

from hindsched.core.errors import InputError
from hindsched.experiments.specs import key_of

__all__ = ["ResultStore"]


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
        rows = []
        text = self.path.read_text(encoding="utf-8")
        lines = text.split("\n")
        for n, line in enumerate(lines, 1):
            if not line.strip():
                continue
            try:
                row = json.loads(line)
            except json.JSONDecodeError:
                if n == len(lines):  # the half-written last line of a killed run
                    break
                raise InputError(f"{self.path}:{n}: not a JSON line") from None
            if row.get("config_hash") != self.hash:
                raise InputError(
                    f"{self.path}: written by a different configuration (hash "
                    f"{row.get('config_hash')}, now {self.hash}); use another --output"
                )
            rows.append(row)
        if text and not text.endswith("\n"):
            # drop the broken tail so appended lines start clean
            good = "".join(json.dumps(r, separators=(",", ":")) + "\n" for r in rows)
            tmp = self.path.with_suffix(".jsonl.tmp")
            tmp.write_text(good, encoding="utf-8")
            os.replace(tmp, self.path)
        return rows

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
