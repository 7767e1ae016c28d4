"""The OSCO and hedge study's table: each method against reactive replanning on common random
numbers, the room above the clairvoyant bound, and time per decision.

Reads one or more experiment results directories (or their ``runs.jsonl``, plain or
gzipped) whose runs share case and run index, and optionally a clairvoyant bounds file
(``benchmarks/clairvoyant.py``). Prints Markdown. A benchmark: nothing is asserted.

    python benchmarks/osco.py docs/data/osco/osco-26-a.runs.jsonl.gz \\
        docs/data/osco/osco-26-b.runs.jsonl.gz --bounds docs/data/osco/bounds.jsonl.gz
"""

from __future__ import annotations

import argparse
import math
import statistics
import sys
from pathlib import Path

from scipy import stats

from hindsched.experiments.store import read_runs as read  # gzipped runs too


def se(values: list[float]) -> float:
    return statistics.stdev(values) / math.sqrt(len(values)) if len(values) > 1 else 0.0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("results", type=Path, nargs="+")
    parser.add_argument("--bounds", type=Path, help="bounds.jsonl of benchmarks/clairvoyant.py")
    parser.add_argument("--baseline", default="reactive")
    parser.add_argument("--methods", nargs="*", help="only these methods (default: all)")
    args = parser.parse_args()
    try:
        rows = [r for p in args.results for r in read(p)]
        bounds = (
            {(b["case"], b["run"]): b["bound"] for b in read(args.bounds)} if args.bounds else {}
        )
    except OSError as err:
        print(f"osco.py: {err}", file=sys.stderr)
        sys.exit(2)
    by = {(r["case"], r["method"], r["run"]): r for r in rows}
    methods = [m for m in dict.fromkeys(r["method"] for r in rows) if m in (args.methods or [m])]
    for case in dict.fromkeys(r["case"] for r in rows):
        base = {k[2]: v["makespan"] for k, v in by.items() if k[:2] == (case, args.baseline)}
        room = [base[i] - bounds[(case, i)] for i in base if (case, i) in bounds]
        print(f"### case {case}\n")
        if room:
            mean_bound = statistics.fmean(bounds[(case, i)] for i in base if (case, i) in bounds)
            print(
                f"Clairvoyant bound {mean_bound:.1f} over {len(room)} runs; room above "
                f"{args.baseline}: {statistics.fmean(room):.1f} "
                f"({100 * statistics.fmean(room) / statistics.fmean(base.values()):.1f} %).\n"
            )
        print(
            f"| method | n | mean ± se | {args.baseline} − method ± se "
            "| method better / same / worse | paired p | share of room | failures/run "
            "| s/decision (mean, median, max) |"
        )
        print("|---|---:|---:|---:|---|---:|---:|---:|---|")
        for m in methods:
            mine = {k[2]: v for k, v in by.items() if k[:2] == (case, m)}
            if not mine:
                continue
            spans = [float(r["makespan"]) for r in mine.values()]
            runs = sorted(i for i in mine if i in base)
            diff = [base[i] - mine[i]["makespan"] for i in runs]
            better = sum(d > 0 for d in diff)
            same = sum(d == 0 for d in diff)
            p = "–"
            if m != args.baseline and len(diff) > 1 and any(diff):
                other = [mine[i]["makespan"] for i in runs]
                p = f"{stats.ttest_rel([base[i] for i in runs], other).pvalue:.3f}"
            share = "–"
            shared = [i for i in runs if (case, i) in bounds]
            if shared and m != args.baseline:
                gap = sum(base[i] - bounds[(case, i)] for i in shared)
                gain = sum(base[i] - mine[i]["makespan"] for i in shared)
                share = f"{100 * gain / gap:.0f} %" if gap else "–"
            per = [r["planning_time_s"] / r["decisions"] for r in mine.values() if r["decisions"]]
            med = [r["planning_time_median_s"] for r in mine.values()]
            top = max(r["planning_time_max_s"] for r in mine.values())
            fails = statistics.fmean(r["n_failures"] for r in mine.values())
            print(
                f"| {m} | {len(spans)} | {statistics.fmean(spans):.1f} ± {se(spans):.1f} "
                f"| {statistics.fmean(diff):+.1f} ± {se(diff):.1f} "
                f"| {better} / {same} / {len(diff) - better - same} | {p} | {share} "
                f"| {fails:.2f} | {statistics.fmean(per):.2f}, {statistics.median(med):.2f}, "
                f"{top:.1f} |"
            )
        print()


if __name__ == "__main__":
    main()
