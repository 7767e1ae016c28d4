"""The evaluation table of docs/sections/ho.md from committed runs and bounds.

    python docs/data/ho-2026-12-17/room.py RUNS_DIR [BASELINE_DIR ...] [--method ho]

Every runs.jsonl(.gz) and bounds.jsonl(.gz) of the directories is read; runs are paired
by (case, scenario seed) (common random numbers: run i of a config with ``seed: S`` has
scenario seed S + i and instance i mod ``instances``, so with S = 0 the seed is the run
index, and a config with ``seed: 15`` continues the runs of one with ``seed: 0`` from
run 15 on, its instance offsets (15 + k) mod 5 = k mod 5 agreeing). For each
method other than ``--baseline`` it prints the paired ``baseline − method`` (mean ± s.e.,
two-sided paired t p-value, better / same / worse), the captured share of the room
``Σ(baseline − method) / Σ(baseline − bound)`` over the runs that have a proven bound,
failures per run and the planning time per decision (the runs record each run's median
and maximum decision time: the table gives the median of the per-run medians, and the
median, 95th percentile and maximum of the per-run maxima, an upper bound of the
decisions' own 95th percentile). Where a baseline appears in several directories, their
makespans must agree run by run, and every run and bound of a seed must be of the same
problem (the checks that they are the same scenarios). With
``--unproven lower`` (or ``best``) the runs whose bound is not proven optimal count too,
at their proven lower bound (or at their best schedule). With ``--by instance`` (or
``failures``) each row is split by the run's problem (or by the baseline's failures in
the run: 0, 1, 2, 3+), the group named after the method.
"""

from __future__ import annotations

import argparse
import gzip
import json
import math
import statistics
import sys
from pathlib import Path


def _lines(path: Path) -> list[dict]:
    opener = gzip.open if path.suffix == ".gz" else open
    with opener(path, "rt", encoding="utf-8") as f:
        return [json.loads(line) for line in f if line.strip()]


def _file(directory: Path, name: str) -> Path | None:
    for p in (directory / name, directory / f"{name}.gz"):
        if p.exists():
            return p
    return None


def _pct(values: list[float], q: float) -> float:
    v = sorted(values)
    k = (len(v) - 1) * q
    lo, hi = math.floor(k), math.ceil(k)
    return v[lo] + (v[hi] - v[lo]) * (k - lo)


def _group(by: str, base: dict) -> str:
    if by == "instance":
        return str(base["problem"])
    if by == "failures":
        n = int(base["n_failures"])
        return f"{n} failure(s) of the baseline" if n < 3 else "3+ failures of the baseline"
    return ""


def _row(case, label, method, pairs, runs, bounds, baseline) -> str:
    """One table row: ``method`` against ``baseline`` on the runs ``pairs`` of ``case``."""
    from scipy import stats as st

    base = [runs[case, baseline, i]["makespan"] for i in pairs]
    mine = [runs[case, method, i]["makespan"] for i in pairs]
    d = [b - m for b, m in zip(base, mine, strict=True)]
    se = statistics.stdev(d) / math.sqrt(len(d)) if len(d) > 1 else 0.0
    p = st.ttest_rel(base, mine).pvalue if len(d) > 1 and se > 0 else float("nan")
    better, same = sum(x > 0 for x in d), sum(x == 0 for x in d)
    bounded = [i for i in pairs if (case, i) in bounds]
    room = sum(runs[case, baseline, i]["makespan"] - bounds[case, i] for i in bounded)
    gain = sum(
        runs[case, baseline, i]["makespan"] - runs[case, method, i]["makespan"] for i in bounded
    )
    room_pct = float("nan")  # no run with a proven bound: no room to measure
    if bounded:
        base_mean = statistics.fmean(runs[case, baseline, i]["makespan"] for i in bounded)
        room_pct = 100 * room / len(bounded) / base_mean
    share = 100 * gain / room if room else float("nan")
    fails = statistics.fmean(runs[case, method, i]["n_failures"] for i in pairs)
    meds = [runs[case, method, i]["planning_time_median_s"] for i in pairs]
    maxs = [runs[case, method, i]["planning_time_max_s"] for i in pairs]
    return (
        f"| {case} | {label} | {len(pairs)} | {statistics.fmean(mine):.1f} | "
        f"{statistics.fmean(d):+.1f} ± {se:.1f} | {p:.2g} | {better} / {same} / "
        f"{len(d) - better - same} | {len(bounded)} | {room_pct:.1f} % | {share:.0f} % | "
        f"{fails:.2f} | {statistics.median(meds):.2f} / {statistics.median(maxs):.2f}, "
        f"{_pct(maxs, 0.95):.2f}, {max(maxs):.2f} |"
    )


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("dirs", type=Path, nargs="+")
    parser.add_argument("--baseline", default="reactive")
    parser.add_argument(
        "--unproven",
        choices=("skip", "lower", "best"),
        default="skip",
        help="bounds not proven optimal: left out (the tables' figures), or counted at their "
        "proven lower bound (the largest room) or at their best schedule (the smallest)",
    )
    parser.add_argument(
        "--by",
        choices=("none", "instance", "failures"),
        default="none",
        help="split each row by the run's problem or by the baseline's failures in the run",
    )
    args = parser.parse_args()
    runs: dict[tuple[str, str, int], dict] = {}
    bounds: dict[tuple[str, int], int] = {}
    problems: dict[tuple[str, int], str] = {}
    for d in args.dirs:
        rp, bp = _file(d, "runs.jsonl"), _file(d, "bounds.jsonl")
        if rp is None and bp is None:
            print(f"room.py: {d}: no runs.jsonl or bounds.jsonl", file=sys.stderr)
            return 2
        for r in _lines(rp) if rp else []:
            key = (str(r["case"]), str(r["method"]), int(r["seed"]))
            old = runs.get(key)
            if old is not None and old["makespan"] != r["makespan"]:
                print(f"room.py: {key}: makespans differ between directories", file=sys.stderr)
                return 2
            runs[key] = r
        for b in _lines(bp) if bp else []:
            if b.get("status") != "ok" or b.get("makespan") is None:
                continue
            if b.get("optimal") or args.unproven == "lower":
                bounds[(str(b["case"]), int(b["seed"]))] = int(b["bound"])
            elif args.unproven == "best":
                bounds[(str(b["case"]), int(b["seed"]))] = int(b["makespan"])
            problems[(str(b["case"]), int(b["seed"]))] = str(b["problem"])
    for (case, _, seed), r in runs.items():  # a seed pairs runs of the same problem only
        other = problems.setdefault((case, seed), str(r["problem"]))
        if other != str(r["problem"]):
            print(f"room.py: {case} seed {seed}: {r['problem']} and {other}", file=sys.stderr)
            return 2
    print(
        "| case | method | runs | method mean | baseline − method (paired) | p | "
        "better / same / worse | runs with bound | room | captured | failures/run | "
        "s/decision: median of run medians / median, p95, max of run maxima |"
    )
    print("|---|---|---:|---:|---:|---:|---|---:|---:|---:|---:|---|")
    for case, method in sorted({(c, m) for c, m, _ in runs}):
        if method == args.baseline:
            continue
        idx = sorted(i for c, m, i in runs if (c, m) == (case, method))
        pairs = [i for i in idx if (case, args.baseline, i) in runs]
        groups: dict[str, list[int]] = {}
        for i in pairs:
            groups.setdefault(_group(args.by, runs[case, args.baseline, i]), []).append(i)
        for group in sorted(groups):
            label = method if args.by == "none" else f"{method} [{group}]"
            print(_row(case, label, method, groups[group], runs, bounds, args.baseline))
    return 0


if __name__ == "__main__":
    sys.exit(main())
