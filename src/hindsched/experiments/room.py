"""Room accounting: how far any policy could get ahead of reactive replanning, per run.

For every (case, run) of an experiment — the instance and scenario its methods
share — the clairvoyant bound of that scenario (``hindsched.experiments.clairvoyant``:
a makespan no policy reaches, knowing the draws) and the failure-free optimum of
its instance. A case's **room** is reactive's mean excess over the mean bound,
``(reactive - bound) / reactive``: the most any search could gain over reactive
replanning there. A method's **captured share** is
``sum(reactive - method) / sum(reactive - bound)`` over the runs: the part of that
room it actually gains (0 = no better than reactive, 1 = clairvoyant), given with
the paired standard error of ``reactive - method`` (common random numbers).

A :class:`BoundSpec` is plain data, so bounds run through the experiment's executor
like runs; each is solved by CP-SAT on one worker with a deterministic work limit
(the same spec gives the same record), and a bound past its wall-clock limit is
recorded as such (``"status": "time_limit"``) instead of hanging the experiment.
"""

from __future__ import annotations

import json
import math
import statistics
import time
from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

from hindsched.core.domain import Scenario
from hindsched.core.plugins import get_plugin
from hindsched.core.schedule import Status
from hindsched.core.scheduling import determinize
from hindsched.core.solver import Solver
from hindsched.core.state import State
from hindsched.experiments.clairvoyant import BoundTimeLimit, clairvoyant_bound
from hindsched.experiments.config import Experiment
from hindsched.experiments.specs import PluginData, RunSpec, build_instance, execute, expand

__all__ = ["BoundSpec", "bound_specs", "perform", "room_of", "solve_bound"]

OK, TIME_LIMIT = "ok", "time_limit"


@dataclass(frozen=True)
class BoundSpec:
    """The clairvoyant bound of one (case, run): its instance, scenario and limits."""

    case: str
    run: int
    scenario: Scenario
    domain: PluginData | None
    problem: str | None
    time_limit_s: float
    deterministic_time: float

    @property
    def identity(self) -> str:
        """Everything the bound depends on: a resumed file reuses a record only if equal."""
        return json.dumps(
            [
                self.case,
                self.run,
                self.scenario.seed,
                dict(self.scenario.draws),
                self.domain,
                self.problem,
                self.time_limit_s,
                self.deterministic_time,
            ],
            sort_keys=True,
        )


def bound_specs(exp: Experiment, specs: Sequence[RunSpec] | None = None) -> list[BoundSpec]:
    """One bound per (case, run) of the cases that have room accounting on."""
    specs = expand(exp) if specs is None else specs
    limits = {c.label: exp.bound_of(c) for c in exp.config.cases}
    out: dict[tuple[str, int], BoundSpec] = {}
    for s in specs:
        limit = limits.get(s.case)
        if limit is None or (s.case, s.run) in out:
            continue
        out[(s.case, s.run)] = BoundSpec(
            s.case,
            s.run,
            s.scenario,
            s.domain,
            s.problem,
            limit,
            exp.config.bound_deterministic_time,
        )
    return list(out.values())


def _solver(time_limit_s: float, work: float) -> Solver:
    """CP-SAT, one worker, a deterministic work limit per case: reproducible bounds."""
    options = {"workers": 1, "time_limit_s": time_limit_s, "max_deterministic_time": work}
    solver: Solver = get_plugin("solver", "cpsat")(options)
    return solver


@lru_cache(maxsize=16)
def _failure_free(
    domain: PluginData | None, problem: str | None, time_limit_s: float, work: float
) -> tuple[int, bool]:
    """The optimum of the instance if nothing failed (its most likely determinization with
    every failure probability below one half), and whether it is proven."""
    dom, prob = build_instance(domain, problem)
    schedule = _solver(time_limit_s, work).solve(determinize(State.initial(prob), dom))
    if schedule.makespan is None:
        raise BoundTimeLimit(f"no failure-free schedule of {prob.name} within {time_limit_s:g} s")
    return schedule.makespan, schedule.status is Status.OPTIMAL


def solve_bound(spec: BoundSpec) -> dict[str, Any]:
    """The bound's record (one line of ``bounds.jsonl``)."""
    domain, problem = build_instance(spec.domain, spec.problem)
    began = time.perf_counter()
    row: dict[str, Any] = {
        "kind": "bound",
        "case": spec.case,
        "run": spec.run,
        "seed": spec.scenario.seed,
        "scenario": spec.scenario.name,
        "problem": problem.name,
        "identity": spec.identity,
    }
    try:
        free, free_optimal = _failure_free(
            spec.domain, spec.problem, spec.time_limit_s, spec.deterministic_time
        )
        left = spec.time_limit_s - (time.perf_counter() - began)
        if left <= 0:
            raise BoundTimeLimit("the failure-free optimum took the whole time limit")
        solver = _solver(spec.time_limit_s, spec.deterministic_time)
        b = clairvoyant_bound(problem, domain, solver, spec.scenario, budget_s=left)
    except BoundTimeLimit:
        row.update(status=TIME_LIMIT, bound=None, makespan=None, optimal=False)
    else:
        row.update(
            failure_free=free,
            failure_free_optimal=free_optimal,
            status=OK,
            bound=b.lower_bound,
            makespan=b.makespan,
            optimal=b.optimal,
            failing=[[t, a] for t, a in b.failing],
            avoided=[[t, a] for t, a in b.avoided],
            cases=b.cases,
        )
    row["time_s"] = round(time.perf_counter() - began, 3)
    return row


def perform(job: RunSpec | BoundSpec) -> dict[str, Any]:
    """Execute a run or solve a bound (what the executors call)."""
    if isinstance(job, BoundSpec):
        return solve_bound(job)
    return execute(job)


# -- summaries -----------------------------------------------------------------------------------
def _mean_se(values: Sequence[float]) -> tuple[float, float]:
    mean = statistics.fmean(values)
    sd = statistics.stdev(values) if len(values) > 1 else 0.0
    return mean, sd / math.sqrt(len(values))


def room_of(
    rows: Sequence[dict[str, Any]],
    bounds: Sequence[dict[str, Any]],
    methods: Sequence[str],
    baseline: str = "reactive",
) -> dict[str, Any] | None:
    """One case's room: the mean bound, the failure-free optimum, the baseline's room and
    each method's captured share, over the runs that have a bound and a baseline run."""
    if not bounds:
        return None
    solved = {b["run"]: b for b in bounds if b.get("status") == OK}
    timed_out = sorted(b["run"] for b in bounds if b.get("status") == TIME_LIMIT)
    by = {(r["method"], r["run"]): float(r["makespan"]) for r in rows}
    runs = sorted(run for run in solved if (baseline, run) in by)
    out: dict[str, Any] = {
        "baseline": baseline,
        "bounds": len(bounds),
        "time_limit_runs": timed_out,
        "runs": len(runs),
    }
    if not runs:
        return out
    lows = [float(solved[run]["bound"]) for run in runs]
    base = [by[(baseline, run)] for run in runs]
    bound_mean, bound_se = _mean_se(lows)
    base_mean = statistics.fmean(base)
    room_sum = math.fsum(b - lo for b, lo in zip(base, lows, strict=True))
    captured: dict[str, Any] = {}
    for m in methods:
        if m == baseline or not all((m, run) in by for run in runs):
            continue
        diffs = [by[(baseline, run)] - by[(m, run)] for run in runs]
        diff_mean, diff_se = _mean_se(diffs)
        captured[m] = {
            "share": None if room_sum <= 0 else round(math.fsum(diffs) / room_sum, 4),
            "diff_mean": round(diff_mean, 3),
            "diff_stderr": round(diff_se, 3),
        }
    out.update(
        bound={"mean": round(bound_mean, 3), "stderr": round(bound_se, 3)},
        bound_optimal=sum(bool(solved[run]["optimal"]) for run in runs),
        failure_free=round(statistics.fmean(solved[run]["failure_free"] for run in runs), 3),
        baseline_mean=round(base_mean, 3),
        room=round((base_mean - bound_mean) / base_mean, 4) if base_mean else None,
        captured=captured,
    )
    return out
