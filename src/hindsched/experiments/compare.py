"""Paired comparison of the runs of several experiment outputs (``hindsched compare``).

A study too long for one sitting runs in chunks: configs that differ only in ``seed``
and ``runs``, each leaving its own output directory. Run *i* of a config with
``seed: S`` has scenario seed S + i and instance i mod ``instances``, so a chunk with
``seed: 15`` continues one with ``seed: 0`` from run 15 on exactly when its seed is a
multiple of the instance count. :func:`pool` reads the ``runs.jsonl`` and
``bounds.jsonl`` (gzipped or not) of the directories and pairs runs by (case, scenario
seed), refusing what cannot be the same scenario: a run recorded twice with different
makespans, or runs and bounds of one seed on different problems. :func:`compare` then
gives, per case and method, the paired ``baseline − method`` (mean, standard error,
two-sided paired t p-value, better / same / worse), the captured share of the room
``Σ(baseline − method) / Σ(baseline − bound)`` over the runs with a proven bound (see
:mod:`hindsched.experiments.room`) with its 95 % interval (the ratio estimator's, by the
delta method over the paired runs), the method's own gap to the bound
``Σ(method − bound) / Σ method`` over the same runs (what is left for a better search,
short of clairvoyance), failures per run and the planning time per decision.
The paired p-value treats every run as an observation, but the runs of one problem share
its instance, and a search's early decisions are often the same in all of them; so the
table also gives the p-value of a t-test over the problems' mean differences (each
instance one observation): whether the difference holds across instances, not only
across the scenarios of these ones.
Runs record each run's median and longest decision, so the times are the median of the
run medians and the median, 95th percentile and maximum of the run maxima (roughly an
upper bound of the decisions' own 95th percentile, exactly so only when runs have equal
numbers of decisions); runs that record every decision's time
(``planning_times_s``, since 2026-12-18) also give the median and 95th percentile over
every decision.
"""

from __future__ import annotations

import math
import statistics
from collections.abc import Collection, Iterable, Mapping, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any, Literal

import numpy as np

from hindsched.core.errors import InputError
from hindsched.experiments.store import read_runs, stored_file
from hindsched.experiments.summary import decision_quantiles

__all__ = ["Pool", "Row", "as_json", "compare", "markdown", "pool"]

Unproven = Literal["skip", "lower", "best"]
By = Literal["none", "instance", "failures"]


@dataclass
class Pool:
    """Runs by (case, method, scenario seed); bounds and problems by (case, seed)."""

    runs: dict[tuple[str, str, int], dict[str, Any]] = field(default_factory=dict)
    bounds: dict[tuple[str, int], int] = field(default_factory=dict)
    problems: dict[tuple[str, int], str] = field(default_factory=dict)


@dataclass(frozen=True)
class Row:
    """One method against the baseline on one group of a case's paired runs."""

    case: str
    method: str
    group: str
    runs: int
    mean: float
    diff_mean: float
    diff_stderr: float
    p: float | None
    better: int
    same: int
    worse: int
    bounded: int
    room: float | None  # the baseline's room above the bound, a fraction
    captured: float | None  # the method's share of it
    gap: float | None  # the method's own excess over the bound, a fraction of its mean
    failures: float
    decision_s_median: float
    decision_s_max_median: float
    decision_s_max_p95: float
    decision_s_max: float
    decision_s_every_median: float | None = None  # over every decision of the runs, when
    decision_s_every_p95: float | None = None  # each run recorded its decisions' times
    instances: int = 0  # problems among the runs
    instance_p: float | None = None  # the t-test over the problems' mean differences
    captured_ci95: tuple[float, float] | None = None  # the ratio estimator's (delta method)


def _records(path: Path) -> list[dict[str, Any]]:
    try:
        return read_runs(path)
    except ValueError as err:  # not UTF-8 text
        raise InputError(f"{path}: not a JSON-lines file ({err.__class__.__name__})") from None


def _is_number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def _field(path: Path, record: Any, key: str, number: bool = False) -> Any:
    """``record[key]``, which must be there (and a number, with ``number``)."""
    if not isinstance(record, dict) or key not in record:
        raise InputError(f"{path}: a record without {key!r}: not an experiment's output")
    value = record[key]
    if number and not _is_number(value):
        raise InputError(f"{path}: a record's {key!r} is {value!r}, not a number")
    return value


_NUMBERS = ("seed", "makespan", "n_failures", "planning_time_median_s", "planning_time_max_s")


def pool(
    directories: Iterable[Path],
    unproven: Unproven = "skip",
    methods: Mapping[Path, Collection[str] | Mapping[str, str]] | None = None,
) -> Pool:
    """The runs and bounds of the directories, checked to pair (see the module docstring).

    Bounds not proven optimal are left out (``skip``), or count at their proven lower
    bound (``lower``: the largest room) or at their best schedule (``best``: the smallest).
    A directory in ``methods`` gives the runs of those methods only (another experiment
    may have used a method's label for other options); given as a mapping, each method's
    runs are pooled under its label there (e.g. ``{"ho": "ho-old"}``: the same search
    from an older commit, paired with today's on the same scenarios).
    """
    out = Pool()
    picked = {
        Path(k): dict(v) if isinstance(v, Mapping) else {m: m for m in v}
        for k, v in (methods or {}).items()
    }
    for d in directories:
        d = Path(d)
        only = picked.get(d)
        if not d.is_dir():
            raise InputError(f"{d}: not a directory")
        rp, bp = stored_file(d, "runs.jsonl"), stored_file(d, "bounds.jsonl")
        if rp is None and bp is None:
            raise InputError(f"{d}: no runs.jsonl or bounds.jsonl")
        for r in _records(rp) if rp else []:
            if isinstance(r, dict) and r.get("kind") == "bound":
                continue
            if only is not None and isinstance(r, dict):
                label = only.get(m) if isinstance(m := r.get("method"), str) else None
                if label is None:
                    continue
                r = {**r, "method": label}
            for k in _NUMBERS:
                _field(rp, r, k, number=True)
            key = (str(_field(rp, r, "case")), str(_field(rp, r, "method")), int(r["seed"]))
            _field(rp, r, "problem")
            times = r.get("planning_times_s")
            if times is not None and not (
                isinstance(times, list) and all(_is_number(t) for t in times)
            ):
                raise InputError(f"{rp}: a record's 'planning_times_s' is not a list of numbers")
            old = out.runs.get(key)
            if old is not None and old["makespan"] != r["makespan"]:
                raise InputError(
                    f"{key[0]} {key[1]} seed {key[2]}: makespans differ between directories "
                    f"({old['makespan']} and {r['makespan']}): not the same scenario or code"
                )
            out.runs[key] = r
        for b in _records(bp) if bp else []:
            if _field(bp, b, "status") != "ok" or b.get("makespan") is None:
                continue  # no bound (its time limit): the run counts without room
            for k in ("seed", "bound", "makespan"):
                _field(bp, b, k, number=True)
            key2 = (str(_field(bp, b, "case")), int(b["seed"]))
            if b.get("optimal") or unproven == "lower":
                out.bounds[key2] = int(b["bound"])
            elif unproven == "best":
                out.bounds[key2] = int(b["makespan"])
            out.problems[key2] = str(_field(bp, b, "problem"))
    for (case, _, seed), r in out.runs.items():  # a seed pairs runs of the same problem only
        other = out.problems.setdefault((case, seed), str(r["problem"]))
        if other != str(r["problem"]):
            raise InputError(
                f"{case} seed {seed}: runs or bounds of {r['problem']} and of {other}: a chunk "
                f"whose seed is not a multiple of the case's instances?"
            )
    return out


def _group(by: By, base: dict[str, Any]) -> str:
    if by == "instance":
        return str(base["problem"])
    if by == "failures":
        n = int(base["n_failures"])
        return f"{n} failure(s) of the baseline" if n < 3 else "3+ failures of the baseline"
    return ""


def _row(p: Pool, case: str, method: str, group: str, seeds: list[int], baseline: str) -> Row:
    from scipy import stats

    runs = p.runs
    base = [float(runs[case, baseline, i]["makespan"]) for i in seeds]
    mine = [float(runs[case, method, i]["makespan"]) for i in seeds]
    d = [b - m for b, m in zip(base, mine, strict=True)]
    se = statistics.stdev(d) / math.sqrt(len(d)) if len(d) > 1 else 0.0
    pvalue = float(stats.ttest_rel(base, mine).pvalue) if len(d) > 1 and se > 0 else None
    better, same = sum(x > 0 for x in d), sum(x == 0 for x in d)
    bounded = [i for i in seeds if (case, i) in p.bounds]
    room = captured = gap = None  # no run with a proven bound: no room to measure
    captured_ci95 = None
    if bounded:
        with_bound = [  # (baseline, method, bound) per run
            (
                runs[case, baseline, i]["makespan"],
                runs[case, method, i]["makespan"],
                p.bounds[case, i],
            )
            for i in bounded
        ]
        excesses = [b - lb for b, _, lb in with_bound]
        gains = [b - m for b, m, _ in with_bound]
        excess, gain = math.fsum(excesses), math.fsum(gains)
        room = excess / len(bounded) / statistics.fmean(b for b, _, _ in with_bound)
        captured = gain / excess if excess else None
        own = math.fsum(m for _, m, _ in with_bound)
        gap = (own - math.fsum(lb for _, _, lb in with_bound)) / own
        if captured is not None and len(bounded) > 1:
            captured_ci95 = _share_interval(gains, excesses, captured)
    by_problem: dict[str, list[float]] = {}
    for i, x in zip(seeds, d, strict=True):
        by_problem.setdefault(_group("instance", runs[case, baseline, i]), []).append(x)
    means = [statistics.fmean(v) for v in by_problem.values()]
    instance_p = None  # one problem, or all alike: nothing to generalise from
    if len(means) > 1 and statistics.stdev(means) > 0:
        instance_p = float(stats.ttest_1samp(means, 0.0).pvalue)
    medians = [float(runs[case, method, i]["planning_time_median_s"]) for i in seeds]
    maxima = [float(runs[case, method, i]["planning_time_max_s"]) for i in seeds]
    every = decision_quantiles([runs[case, method, i] for i in seeds])
    return Row(
        case=case,
        method=method,
        group=group,
        runs=len(seeds),
        mean=statistics.fmean(mine),
        diff_mean=statistics.fmean(d),
        diff_stderr=se,
        p=pvalue,
        better=better,
        same=same,
        worse=len(d) - better - same,
        bounded=len(bounded),
        room=room,
        captured=captured,
        gap=gap,
        failures=statistics.fmean(float(runs[case, method, i]["n_failures"]) for i in seeds),
        decision_s_median=statistics.median(medians),
        decision_s_max_median=statistics.median(maxima),
        decision_s_max_p95=float(np.percentile(maxima, 95)),
        decision_s_max=max(maxima),
        decision_s_every_median=every["decision_median_s"],
        decision_s_every_p95=every["decision_p95_s"],
        instances=len(means),
        instance_p=instance_p,
        captured_ci95=captured_ci95,
    )


def _share_interval(gains: list[float], excesses: list[float], share: float) -> tuple[float, float]:
    """The captured share's 95 % interval: the ratio estimator's, by the delta method over
    the paired runs, Var(G / E) ~ Var(g - share e) / (n mean(e)^2), with g the baseline's
    gain over the method and e its excess over the bound in each run."""
    resid = [g - share * e for g, e in zip(gains, excesses, strict=True)]
    se = statistics.stdev(resid) / (math.sqrt(len(gains)) * statistics.fmean(excesses))
    return (share - 1.96 * se, share + 1.96 * se)


def compare(p: Pool, baseline: str = "reactive", by: By = "none") -> list[Row]:
    """One row per (case, method other than ``baseline``) and group of its paired runs."""
    methods = {(c, m) for c, m, _ in p.runs}
    if not any(m == baseline for _, m in methods):
        found = ", ".join(sorted({m for _, m in methods})) or "none"
        raise InputError(f"no runs of the baseline {baseline!r} (methods: {found})")
    rows = []
    for case, method in sorted(methods):
        if method == baseline:
            continue
        seeds = sorted(i for c, m, i in p.runs if (c, m) == (case, method))
        paired = [i for i in seeds if (case, baseline, i) in p.runs]
        groups: dict[str, list[int]] = {}
        for i in paired:
            groups.setdefault(_group(by, p.runs[case, baseline, i]), []).append(i)
        rows += [_row(p, case, method, g, groups[g], baseline) for g in sorted(groups)]
    return rows


def _num(value: float | None, fmt: str) -> str:
    return "nan" if value is None else format(value, fmt)


def markdown(rows: Sequence[Row]) -> str:
    """The rows as the Markdown table of docs/sections/ho.md."""
    lines = [
        "| case | method | runs | method mean | baseline − method (paired) | p | "
        "better / same / worse | runs with bound | room | captured (95 % interval) | "
        "gap to bound | failures/run | "
        "s/decision: median of run medians / median, p95, max of run maxima | "
        "s/decision over every decision: median, p95 | p over instances (instances) |",
        "|---|---|---:|---:|---:|---:|---|---:|---:|---:|---:|---:|---|---|---:|",
    ]
    for r in rows:
        label = f"{r.method} [{r.group}]" if r.group else r.method
        room = _num(None if r.room is None else 100 * r.room, ".1f")
        captured = _num(None if r.captured is None else 100 * r.captured, ".0f") + " %"
        if r.captured_ci95 is not None:
            lo, hi = r.captured_ci95
            captured += f" ({100 * lo:.0f} to {100 * hi:.0f} %)"
        gap = _num(None if r.gap is None else 100 * r.gap, ".1f")
        every = (
            "–"
            if r.decision_s_every_p95 is None or r.decision_s_every_median is None
            else f"{r.decision_s_every_median:.2f}, {r.decision_s_every_p95:.2f}"
        )
        lines.append(
            f"| {r.case} | {label} | {r.runs} | {r.mean:.1f} | "
            f"{r.diff_mean:+.1f} ± {r.diff_stderr:.1f} | {_num(r.p, '.2g')} | {r.better} / "
            f"{r.same} / {r.worse} | {r.bounded} | {room} % | {captured} | {gap} % | "
            f"{r.failures:.2f} | {r.decision_s_median:.2f} / {r.decision_s_max_median:.2f}, "
            f"{r.decision_s_max_p95:.2f}, {r.decision_s_max:.2f} | {every} | "
            f"{_num(r.instance_p, '.2g')} ({r.instances}) |"
        )
    return "\n".join(lines) + "\n"


def as_json(rows: Sequence[Row]) -> list[dict[str, Any]]:
    """The rows as JSON-ready dicts (shares as fractions, ``None`` where unmeasured)."""
    return [asdict(r) for r in rows]
