"""How much insurance a method buys: failable tasks it gives to an agent that cannot fail them.

    python docs/data/ho-2026-12-18/insured.py CONFIG DIR [DIR ...] [--method ho]

CONFIG is a committed experiment config whose one case's ``domain:`` generated the runs'
problems (``instances`` of them, from its seed on); the DIRs hold the runs (pooled and
paired by scenario seed as ``hindsched compare`` does, which also checks the pairing).
A task of the generated problem is *failable* if some capable agent may fail it, and
*insured* in a run if the executed schedule has it done by an agent that cannot fail it
(contingency tasks, not in the generated problem, are not counted). Per group of runs
(by the baseline's failures, then by instance) it prints the mean number of insured
tasks of the method and of the baseline, the paired ``baseline − method``, on the
failure-free runs of the baseline the premium per extra insured task, and the share of
the baseline's failed (non-contingency) tasks that the method's run had insured.
"""

from __future__ import annotations

import argparse
import statistics
import sys
from pathlib import Path

import yaml

from hindsched.core.plugins import get_plugin
from hindsched.experiments.compare import pool


def _failable(config: Path) -> dict[str, dict[str, set[str]]]:
    """Per problem name: each failable task's agents that cannot fail it."""
    (case,) = yaml.safe_load(config.read_text())["cases"]
    spec = dict(case["domain"])
    name, first = spec.pop("name"), int(spec.pop("seed", 0))
    out = {}
    for k in range(int(case.get("instances", 1))):
        problem = get_plugin("domain", name)({**spec, "seed": first + k}).generate()
        out[problem.name] = {
            t.id: {a for a in t.durations if t.failure_prob(a) == 0}
            for t in problem.tasks
            if any(t.failure_prob(a) > 0 for a in t.durations)
        }
    return out


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("config", type=Path)
    parser.add_argument("dirs", type=Path, nargs="+")
    parser.add_argument("--method", default="ho")
    parser.add_argument("--baseline", default="reactive")
    args = parser.parse_args()
    failable = _failable(args.config)
    runs = pool(args.dirs).runs
    rows = []
    for (case, method, seed), r in sorted(runs.items()):
        base = runs.get((case, args.baseline, seed))
        if method != args.method or base is None:
            continue
        safe = failable[r["problem"]]

        def insured(run: dict, safe: dict[str, set[str]] = safe) -> set[str]:
            return {e[0] for e in run["schedule"] if e[1] in safe.get(e[0], ())}

        n = int(base["n_failures"])
        mine = insured(r)
        failed = [f.split("@")[0] for f in base["failures"]]
        failed = [f for f in failed if f in safe]  # not a contingency task (a redo)
        rows.append(
            (
                min(n, 3),
                r["problem"],
                len(mine),
                len(insured(base)),
                base["makespan"] - r["makespan"],
                len(failed),
                sum(f in mine for f in failed),
            )
        )
    print(
        f"| group | runs | insured: {args.method} | insured: {args.baseline} | "
        f"{args.baseline} − {args.method} | premium per extra insured task (failure-free runs) | "
        f"{args.baseline}'s failed tasks that {args.method} insured |"
    )
    print("|---|---:|---:|---:|---:|---:|---:|")
    names = ["0 failures", "1 failure", "2 failures", "3+ failures"]
    groups = [(f"{names[k]} of {args.baseline}", [x for x in rows if x[0] == k]) for k in range(4)]
    groups += [(p, [x for x in rows if x[1] == p]) for p in sorted({x[1] for x in rows})]
    groups.append(("all", rows))
    for label, g in groups:
        if not g:
            continue
        free = [x for x in g if x[0] == 0]
        extra = sum(x[2] - x[3] for x in free)
        premium = f"{-sum(x[4] for x in free) / extra:.1f} ({len(free)} runs)" if extra > 0 else "–"
        failed = sum(x[5] for x in g)
        covered = f"{sum(x[6] for x in g) / failed:.0%} of {failed}" if failed else "–"
        print(
            f"| {label} | {len(g)} | {statistics.fmean(x[2] for x in g):.2f} | "
            f"{statistics.fmean(x[3] for x in g):.2f} | "
            f"{statistics.fmean(x[4] for x in g):+.1f} | {premium} | {covered} |"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
