"""Each method's share of the room: (reactive - method) / (reactive - bound), summed over the
runs every method shares with a clairvoyant bound (common random numbers pair them).

    python results/captured.py results/study-runs.jsonl.gz results/study-bounds.jsonl.gz

The room is what reactive replanning leaves above the clairvoyant bound of each scenario
(hindsched.experiments.clairvoyant); a share of 100 % would be a method that met the
bound on every run, 0 % one no better than reactive, a negative share one worse. It is a
benchmark: it prints, it asserts nothing.
"""

from __future__ import annotations

import gzip
import json
import statistics
import sys
from pathlib import Path


def read(path: Path) -> list[dict]:
    opener = gzip.open if path.suffix == ".gz" else open
    with opener(path, "rt") as f:
        return [json.loads(line) for line in f if line.strip()]


def key(r: dict) -> tuple:
    return (r["case"], r["run"], r["seed"], r["problem"])


def main() -> None:
    if len(sys.argv) != 3:
        print("usage: captured.py RUNS.jsonl[.gz] BOUNDS.jsonl[.gz]", file=sys.stderr)
        sys.exit(2)
    runs, bounds = read(Path(sys.argv[1])), read(Path(sys.argv[2]))
    bound = {key(b): b["bound"] for b in bounds}
    base = {key(r): r["makespan"] for r in runs if r["method"] == "reactive"}
    shared = [k for k in base if k in bound]
    room = sum(base[k] - bound[k] for k in shared)
    print(
        f"runs: {len(shared)}; mean reactive {statistics.fmean(base[k] for k in shared):.1f}, "
        f"mean bound {statistics.fmean(bound[k] for k in shared):.1f}, "
        f"room {room / sum(base[k] for k in shared):.1%} of reactive"
    )
    print(
        "| method | mean makespan | above bound | captured share of the room | "
        "better / same / worse than reactive |"
    )
    print("|---|---:|---:|---:|---|")
    for method in dict.fromkeys(r["method"] for r in runs):
        mine = {key(r): r["makespan"] for r in runs if r["method"] == method}
        ks = [k for k in shared if k in mine]
        mean = statistics.fmean(mine[k] for k in ks)
        lower = statistics.fmean(bound[k] for k in ks)
        gained = sum(base[k] - mine[k] for k in ks)
        wins = sum(mine[k] < base[k] for k in ks)
        ties = sum(mine[k] == base[k] for k in ks)
        share = f"{gained / room:.0%}" if room else "-"
        print(
            f"| {method} | {mean:.1f} | {(mean - lower) / lower:+.1%} | {share} | "
            f"{wins} / {ties} / {len(ks) - wins - ties} |"
        )


if __name__ == "__main__":
    main()
