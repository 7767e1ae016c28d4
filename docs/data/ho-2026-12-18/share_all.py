"""A method's captured share of the room over every run with a solved bound, the bounds
not proven optimal taken both ways: as their proven lower bound (the largest room) and as
their best schedule (the smallest). ``room.py`` counts only the proven runs.

    python docs/data/ho-2026-12-18/share_all.py BOUNDS REACTIVE_RUNS METHOD_RUNS[:METHOD] ...

Runs are paired by scenario seed; runs whose bound search found no schedule are left out.
"""

from __future__ import annotations

import gzip
import json
import sys


def _lines(path: str) -> list[dict]:
    opener = gzip.open if path.endswith(".gz") else open
    with opener(path, "rt", encoding="utf-8") as f:
        return [json.loads(line) for line in f if line.strip()]


def main(argv: list[str]) -> int:
    if len(argv) < 3:
        print(__doc__.strip().splitlines()[3].strip(), file=sys.stderr)
        return 2
    bounds = {b["seed"]: b for b in _lines(argv[0]) if b.get("kind") == "bound"}
    reactive = {r["seed"]: r["makespan"] for r in _lines(argv[1]) if r["method"] == "reactive"}
    method: dict[int, int] = {}
    for arg in argv[2:]:
        path, _, name = arg.partition(":")
        method.update(
            {r["seed"]: r["makespan"] for r in _lines(path) if r["method"] == (name or "ho")}
        )
    seeds = [s for s in method if bounds.get(s, {}).get("makespan") is not None and s in reactive]
    gain = sum(reactive[s] - method[s] for s in seeds)
    room_low = sum(reactive[s] - bounds[s]["bound"] for s in seeds)
    room_best = sum(reactive[s] - bounds[s]["makespan"] for s in seeds)
    base = sum(reactive[s] for s in seeds)
    proven = sum(bool(bounds[s]["optimal"]) for s in seeds)
    print(
        f"{len(seeds)} runs ({proven} proven): reactive - method {gain / len(seeds):+.1f} per run; "
        f"room {100 * room_best / base:.1f}-{100 * room_low / base:.1f} %; "
        f"captured {100 * gain / room_low:.0f}-{100 * gain / room_best:.0f} %"
    )
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv[1:]))
    except (OSError, ValueError, KeyError, TypeError) as e:
        print(f"share_all.py: {type(e).__name__}: {e}", file=sys.stderr)
        sys.exit(2)
