"""Sweep domain settings for the room reactive replanning leaves above the clairvoyant bound.

Issue 10.3: the `paper` regime of the incapacitated domain is calibrated on one
observable only, the room ``(reactive - bound) / reactive`` (mean reactive makespan
against the mean clairvoyant bound of the same scenarios), which no proactive
policy controls: reactive replanning and the bound of each scenario
(``hindsched.experiments.room``, as experiments' room accounting computes it)
are all it runs. A sweep file lists settings (domain option overrides) and sizes:

```yaml
domain: {name: incapacitated, seed: 200}    # shared options; seeds 200.. are not Table II's
instances: 5
runs: 30
time_limit_s: 600                            # per scenario's bound (wall clock)
deterministic_time: 20                       # CP-SAT work per bound case
settings:
  - {label: mild}
  - {label: reset-30-50, recovery_range: [30, 50]}
sizes: [1, 2]                                # assemblies
```

For a domain sized by its task count (``failure_testing``: a four-assembly HTN cut
down to N tasks) say ``size_key: tasks`` and list task counts as sizes. ``scenarios``
is ``random`` (the default: ``runs`` sampled scenarios over the ``instances``),
``predefined`` (each instance's predefined evaluation set, one case per instance of
seed ``seed + i``) or ``both``; the table has a row per kind:

```yaml
domain: {name: failure_testing, assemblies: 4, seed: 10}   # Table III's instances use seed 3
size_key: tasks
sizes: [30, 50]
instances: 5
runs: 20                                     # sampled scenarios per size (random / both)
scenarios: both
settings:
  - {label: mild}
  - {label: rework-40-60, rework_range: [40, 60]}
```

Every (setting, size, run) appends one JSON line to ``--output`` as it completes
(an interrupted sweep resumes where it stopped); the table printed at the end
(and written to ``--table``) has per setting and size: runs, mean reactive,
mean bound, the room, its paired standard error, failures per run and the share
of bounds proven optimal. It is a benchmark: numbers are printed, never asserted.

    python benchmarks/regime_sweep.py sweep.yaml --output out/sweep.jsonl
"""

from __future__ import annotations

import argparse
import functools
import json
import math
import multiprocessing
import signal
import statistics
import sys
from pathlib import Path
from typing import Any

from hindsched.core.config import read_yaml
from hindsched.core.errors import HindschedError, InputError
from hindsched.experiments.config import ExperimentConfig, resolve_experiment
from hindsched.experiments.room import BoundSpec, solve_bound
from hindsched.experiments.specs import RunSpec, execute, expand
from hindsched.experiments.store import repaired_runs

SOLVER = {"name": "cpsat", "workers": 1, "time_limit_s": 60, "max_deterministic_time": 1.0}
"""The low-level solver of reactive replanning, as in every paper config."""


Item = tuple[str, int, str, RunSpec]
"""(setting label, size, scenario kind, reactive's run spec)."""

KINDS = {"random": ("random",), "predefined": ("predefined",), "both": ("random", "predefined")}


def _cases(sweep: dict[str, Any], domain: dict[str, Any], size: int, kind: str) -> list[dict]:
    instances = int(sweep.get("instances", 5))
    if kind == "random":
        return [{"label": str(size), "domain": domain, "instances": instances}]
    seed = int(domain.get("seed", 0))
    return [
        {"label": f"{size}-p{i}", "domain": {**domain, "seed": seed + i}, "scenarios": kind}
        for i in range(instances)
    ]


def specs_of(sweep: dict[str, Any], path: Path) -> list[Item]:
    """Reactive's run specs of every (setting, size, scenario kind) of the sweep."""
    out = []
    base = dict(sweep["domain"])
    size_key = sweep.get("size_key", "assemblies")
    kinds = KINDS[sweep.get("scenarios", "random")]
    for setting in sweep["settings"]:
        options = {k: v for k, v in setting.items() if k != "label"}
        for size in sweep["sizes"]:
            for kind in kinds:
                domain = {**base, **options, size_key: size}
                config = ExperimentConfig.model_validate(
                    {
                        "name": f"sweep-{setting['label']}-{size}",
                        "solver": SOLVER,
                        "cases": _cases(sweep, domain, size, kind),
                        "searches": [{"name": "reactive"}],
                        "runs": sweep.get("runs", 30),
                        "scenarios": "random",
                    }
                )
                exp = resolve_experiment(config, path)
                out += [(setting["label"], size, kind, s) for s in expand(exp)]
    return out


def measure(item: Item, time_limit_s: float, work: float) -> dict[str, Any]:
    """Reactive's makespan and the clairvoyant bound of one scenario (as room accounting
    in experiments solves it: CP-SAT, one worker, ``work`` deterministic seconds per case)."""
    label, size, kind, spec = item
    run = execute(spec)
    bound = solve_bound(
        BoundSpec(spec.case, spec.run, spec.scenario, spec.domain, spec.problem, time_limit_s, work)
    )
    if bound["status"] != "ok":
        raise HindschedError(f"{label} a{size} run {spec.run}: bound past {time_limit_s:g} s")
    record = {
        "setting": label,
        "assemblies": size,
        "run": spec.run,
        "problem": bound["problem"],
        "seed": spec.scenario.seed,
        "reactive": run["makespan"],
        "failures": run["n_failures"],
        "bound": bound["bound"],
        "optimal": bound["optimal"],
        "bound_cases": bound["cases"],
        "failure_free": bound["failure_free"],
        "bound_time_s": bound["time_s"],
    }
    if kind != "random" or spec.case != str(size):
        record.update(case=spec.case, scenarios=kind)
    tasks = json.loads(spec.domain[1]).get("tasks") if spec.domain is not None else None
    if tasks is not None:
        record["tasks"] = tasks
    return record


def _key(label: str, size: int, run: int, case: str | None = None, kind: str = "random") -> str:
    # records of random scenarios keep the old key (their case label is the size)
    if case is None or (kind == "random" and case == str(size)):
        return f"{label}|{size}|{run}"
    return f"{label}|{size}|{case}|{run}"


def _record_key(r: dict[str, Any]) -> str:
    return _key(
        r["setting"], r["assemblies"], r["run"], r.get("case"), r.get("scenarios", "random")
    )


def _item_key(item: Item) -> str:
    return _key(item[0], item[1], item[3].run, item[3].case, item[2])


def table(records: list[dict[str, Any]]) -> str:
    """Per (setting, size): the room above the bound with its paired standard error."""
    lines = [
        "| setting | tasks | runs | reactive | bound | room | ± s.e. | failures/run | optimal |",
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    groups: dict[tuple[str, int, str], list[dict[str, Any]]] = {}
    for r in records:
        key = (r["setting"], r["assemblies"], r.get("scenarios", "random"))
        groups.setdefault(key, []).append(r)
    for (label, size, kind), rs in groups.items():
        react = statistics.fmean(r["reactive"] for r in rs)
        bound = statistics.fmean(r["bound"] for r in rs)
        gaps = [r["reactive"] - r["bound"] for r in rs]
        se = statistics.stdev(gaps) / math.sqrt(len(gaps)) if len(gaps) > 1 else 0.0
        fails = [r["failures"] for r in rs if r["failures"] is not None]
        per_run = f"{statistics.fmean(fails):.2f}" if fails else "-"
        tasks = rs[0].get("tasks") or 26 * size
        name = label if kind == "random" else f"{label} ({kind})"
        lines.append(
            f"| {name} | {tasks} | {len(rs)} | {react:.1f} | {bound:.1f} "
            f"| {(react - bound) / react:.1%} | {se / react:.1%} | {per_run} "
            f"| {sum(r['optimal'] for r in rs)}/{len(rs)} |"
        )
    return "\n".join(lines)


def _ignore_sigint() -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("sweep", type=Path, help="a sweep file (see the module docstring)")
    parser.add_argument("--output", type=Path, required=True, help="records (JSON lines)")
    parser.add_argument("--table", type=Path, help="also write the table here")
    parser.add_argument("--workers", type=int, default=2, help="processes")
    parser.add_argument("--only", action="append", default=[], help="only this setting label")
    args = parser.parse_args()
    try:
        sweep = read_yaml(args.sweep)
        items = specs_of(sweep, args.sweep)
        done = repaired_runs(args.output) if args.output.exists() else []
    except (InputError, OSError, KeyError, TypeError, ValueError) as err:
        print(f"regime_sweep.py: {err}", file=sys.stderr)
        sys.exit(2)
    if args.only:
        items = [i for i in items if i[0] in args.only]
    wanted = {_item_key(i) for i in items}
    have = {_record_key(r) for r in done}
    todo = [i for i in items if _item_key(i) not in have]
    args.output.parent.mkdir(parents=True, exist_ok=True)
    pool = multiprocessing.Pool(args.workers, initializer=_ignore_sigint)
    solve = functools.partial(
        measure,
        time_limit_s=float(sweep.get("time_limit_s", 600)),
        work=float(sweep.get("deterministic_time", 20)),
    )
    try:
        with args.output.open("a") as out:
            for n, rec in enumerate(pool.imap_unordered(solve, todo), 1):
                out.write(json.dumps(rec) + "\n")
                out.flush()
                done.append(rec)
                print(
                    f"[{n}/{len(todo)}] {rec['setting']} a{rec['assemblies']} run {rec['run']}: "
                    f"reactive {rec['reactive']} bound {rec['bound']}",
                    file=sys.stderr,
                )
        pool.close()
    except KeyboardInterrupt:
        pool.terminate()
        print("regime_sweep.py: interrupted; rerun to resume", file=sys.stderr)
        sys.exit(130)
    except HindschedError as err:
        pool.terminate()
        print(f"regime_sweep.py: {err}", file=sys.stderr)
        sys.exit(2)
    finally:
        pool.join()
    order = {label: i for i, label in enumerate(s["label"] for s in sweep["settings"])}
    kept = [r for r in done if _record_key(r) in wanted]
    kept.sort(
        key=lambda r: (
            order[r["setting"]],
            r["assemblies"],
            r.get("scenarios", "random"),
            r.get("case", ""),
            r["run"],
        )
    )
    text = table(kept)
    print(text)
    if args.table:
        args.table.write_text(text + "\n", encoding="utf-8")


if __name__ == "__main__":
    main()
