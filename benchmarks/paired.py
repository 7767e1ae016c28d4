"""Paired comparison of an experiment's methods on common random numbers.

Runs of the same case and index share their scenario, so the per-run difference
``makespan(method) - makespan(proposed)`` removes the scenario's own spread; this
prints its mean, standard error, the paired t-test's two-sided p and the
wins/ties/losses of the proposed method.

Several directories (or runs files) pair across experiments run on the same
cases, runs and scenario seed — e.g. one directory per method, each with
``reactive`` rerun beside it. A (case, method, run) stored in two of them must
have the same makespan; if not, they are not the same runs and nothing is printed.

    python benchmarks/paired.py out/table2 [--proposed ho]
    python benchmarks/paired.py docs/data/table2-paper-integrated/all-30 \\
        docs/data/baselines-paper/* --proposed ho-tree
"""

from __future__ import annotations

import argparse
import statistics
import sys
from pathlib import Path

from scipy import stats

from hindsched.core.errors import InputError
from hindsched.experiments.store import read_runs


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "results", type=Path, nargs="+", help="results directories (or their runs.jsonl)"
    )
    parser.add_argument("--proposed", default="ho")
    args = parser.parse_args()
    by: dict[tuple[str, str, int], float] = {}
    order: list[tuple[str, str]] = []
    try:
        for d in args.results:
            for r in read_runs(d):
                key = (r["case"], r["method"], r["run"])
                if key in by and by[key] != r["makespan"]:
                    raise InputError(
                        f"{d}: case {key[0]} {key[1]} run {key[2]}: makespan {r['makespan']} "
                        f"here, {by[key]} in an earlier directory: not the same runs"
                    )
                by[key] = r["makespan"]
                if key[:2] not in order:
                    order.append(key[:2])
    except InputError as err:
        print(f"paired.py: {err}", file=sys.stderr)
        sys.exit(2)
    print(
        "| case | method | pairs | method − proposed | ± se | p | proposed better / same / worse |"
    )
    print("|---|---|---:|---:|---:|---:|---|")
    for case, method in order:
        if method == args.proposed:
            continue
        runs = sorted(
            k[2] for k in by if k[:2] == (case, method) and (case, args.proposed, k[2]) in by
        )
        d = [by[case, method, i] - by[case, args.proposed, i] for i in runs]
        if not d:
            continue
        se = statistics.stdev(d) / len(d) ** 0.5 if len(d) > 1 else 0.0
        p = "–"
        if len(d) > 1 and any(d):
            p = f"{stats.ttest_1samp(d, 0.0).pvalue:.3f}"
        won, same = sum(x > 0 for x in d), sum(x == 0 for x in d)
        print(
            f"| {case} | {method} | {len(d)} | {statistics.fmean(d):+.1f} | {se:.1f} | {p} "
            f"| {won} / {same} / {len(d) - won - same} |"
        )


if __name__ == "__main__":
    main()
