"""Paired comparison of an experiment's methods on common random numbers.

Runs of the same case and index share their scenario, so the per-run difference
``makespan(method) - makespan(proposed)`` removes the scenario's own spread; this
prints its mean, standard error and the wins/ties/losses of the proposed method.

    python benchmarks/paired.py out/table2 [--proposed ho]
"""

from __future__ import annotations

import argparse
import statistics
import sys
from pathlib import Path

from hindsched.core.errors import InputError
from hindsched.experiments.store import read_runs


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "results", type=Path, nargs="+", help="results directories (or their runs.jsonl)"
    )
    parser.add_argument("--proposed", default="ho")
    args = parser.parse_args()
    try:
        rows = [r for d in args.results for r in read_runs(d)]
    except InputError as err:
        print(f"paired.py: {err}", file=sys.stderr)
        sys.exit(2)
    by = {(r["case"], r["method"], r["run"]): r["makespan"] for r in rows}
    print("| case | method | pairs | method − proposed | ± se | proposed better / same / worse |")
    print("|---|---|---:|---:|---:|---|")
    for case, method in dict.fromkeys((r["case"], r["method"]) for r in rows):
        if method == args.proposed:
            continue
        runs = sorted(
            k[2] for k in by if k[:2] == (case, method) and (case, args.proposed, k[2]) in by
        )
        d = [by[case, method, i] - by[case, args.proposed, i] for i in runs]
        if not d:
            continue
        se = statistics.stdev(d) / len(d) ** 0.5 if len(d) > 1 else 0.0
        won, same = sum(x > 0 for x in d), sum(x == 0 for x in d)
        print(
            f"| {case} | {method} | {len(d)} | {statistics.fmean(d):+.1f} | {se:.1f} "
            f"| {won} / {same} / {len(d) - won - same} |"
        )


if __name__ == "__main__":
    main()
