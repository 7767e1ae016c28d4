"""Table of the baselines study (issue 11.3): each method's mean makespan, its paired
difference to reactive replanning and to the method it replaces, failures and planning time.

Runs of the same case and index share their scenario (common random numbers), so
paired differences remove the scenario's own spread. A benchmark: printed, never asserted.

    python benchmarks/baselines.py docs/data/baselines/seed0-runs.jsonl.gz
"""

from __future__ import annotations

import argparse
import statistics
import sys
from pathlib import Path

from hindsched.experiments.store import read_runs as read  # gzipped runs too

PAIRS = {"mcts": "mcts-old", "lookahead": "lookahead-old"}  # new version: the one it replaces


def paired(a: dict[int, float], b: dict[int, float]) -> str:
    """``mean(a - b) ± se (a better / same / worse)`` over common runs."""
    d = [a[i] - b[i] for i in sorted(a.keys() & b.keys())]
    if not d:
        return "–"
    se = statistics.stdev(d) / len(d) ** 0.5 if len(d) > 1 else 0.0
    better, same = sum(x < 0 for x in d), sum(x == 0 for x in d)
    return f"{statistics.fmean(d):+.1f} ± {se:.1f} ({better} / {same} / {len(d) - better - same})"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", type=Path, nargs="+", help="runs.jsonl files (or .gz)")
    parser.add_argument("--baseline", default="reactive")
    args = parser.parse_args()
    try:
        rows = [r for p in args.runs for r in read(p)]
    except OSError as err:
        print(f"baselines.py: {err}", file=sys.stderr)
        sys.exit(2)
    by: dict[tuple[str, str], dict[int, dict]] = {}
    for r in rows:
        by.setdefault((r["case"], r["method"]), {})[r["run"]] = r
    print(
        f"| case | method | runs | makespan ± se | − {args.baseline} (better / same / worse) "
        "| − replaced version | failures/run | s/decision mean | s/decision max |"
    )
    print("|---|---|---:|---:|---|---|---:|---:|---:|")
    for (case, method), runs in by.items():
        ms = {i: float(r["makespan"]) for i, r in runs.items()}
        base = {i: float(r["makespan"]) for i, r in by.get((case, args.baseline), {}).items()}
        old = PAIRS.get(method)
        vs_old = {i: float(r["makespan"]) for i, r in by.get((case, old), {}).items()}
        values = list(ms.values())
        se = statistics.stdev(values) / len(values) ** 0.5 if len(values) > 1 else 0.0
        decisions = sum(r["decisions"] for r in runs.values())
        per_dec = sum(r["planning_time_s"] for r in runs.values()) / max(decisions, 1)
        print(
            f"| {case} | {method} | {len(values)} | {statistics.fmean(values):.1f} ± {se:.1f} "
            f"| {paired(ms, base) if method != args.baseline else '–'} "
            f"| {paired(ms, vs_old) if old else '–'} "
            f"| {statistics.fmean(r['n_failures'] for r in runs.values()):.2f} "
            f"| {per_dec:.3f} | {max(r['planning_time_max_s'] for r in runs.values()):.2f} |"
        )


if __name__ == "__main__":
    main()
