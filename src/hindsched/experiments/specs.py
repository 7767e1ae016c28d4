"""Run specifications: one (case, search, scenario) simulation, executable in any process.

A :class:`RunSpec` holds only plain data (plugin names and options, a scenario),
so it pickles to worker processes and Ray tasks; :func:`execute` rebuilds the
plugins there and returns the run's record (one line of ``runs.jsonl``).
"""

from __future__ import annotations

import json
import math
import statistics
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

from hindsched.core.domain import Domain, Scenario
from hindsched.core.errors import ConfigError
from hindsched.core.model import Problem
from hindsched.core.plugins import get_plugin
from hindsched.core.simulator import RunResult, simulate
from hindsched.experiments.config import Experiment
from hindsched.instances import load_instance

__all__ = [
    "PluginData",
    "RunSpec",
    "build_instance",
    "execute",
    "expand",
    "instance",
    "key_of",
    "record",
]

PluginData = tuple[str, str]
"""A plugin as ``(name, options as canonical JSON)``: hashable and picklable."""


@dataclass(frozen=True)
class RunSpec:
    """One simulated run of the grid."""

    experiment: str
    config_hash: str
    case: str
    method: str
    run: int
    scenario: Scenario
    domain: PluginData | None
    problem: str | None
    solver: PluginData
    search: PluginData

    @property
    def key(self) -> tuple[str, str, int]:
        """What identifies the run in a results file."""
        return (self.case, self.method, self.run)


def key_of(row: dict[str, Any]) -> tuple[str, str, int]:
    """The key of a stored record."""
    return (str(row["case"]), str(row["method"]), int(row["run"]))


def _data(name: str, options: Any) -> PluginData:
    return (name, json.dumps(options.model_dump(mode="json"), sort_keys=True))


def expand(exp: Experiment) -> list[RunSpec]:
    """Every run of the experiment, in a fixed order (case, search, run)."""
    specs = []
    solver = _data(exp.solver.name, exp.solver.options)
    for case in exp.config.cases:
        domain_plugin = exp.domains[case.label]
        domain = None if domain_plugin is None else _data(domain_plugin.name, domain_plugin.options)
        problem_path = exp.problems[case.label]
        problem = None if problem_path is None else str(problem_path)
        scenarios = _scenarios(exp, case.label, domain, problem)
        for s in exp.searches:
            search = _data(s.name, s.options)
            own = solver if s.solver is None else _data(s.solver.name, s.solver.options)
            for i, scenario in enumerate(scenarios):
                instance = _reseeded(domain, i % case.instances)
                specs.append(
                    RunSpec(
                        exp.config.name,
                        exp.hash,
                        case.label,
                        s.label or s.name,
                        i,
                        scenario,
                        instance,
                        problem,
                        own,
                        search,
                    )
                )
    return specs


def _reseeded(domain: PluginData | None, offset: int) -> PluginData | None:
    """The domain with its generator seed moved by ``offset`` (a new instance per run)."""
    if domain is None or offset == 0:
        return domain
    options = json.loads(domain[1])
    options["seed"] = int(options.get("seed", 0)) + offset
    return (domain[0], json.dumps(options, sort_keys=True))


def _scenarios(
    exp: Experiment,
    label: str,
    domain: PluginData | None,
    problem: str | None,
) -> list[Scenario]:
    case = next(c for c in exp.config.cases if c.label == label)
    runs = exp.runs_of(case)
    if exp.scenarios_of(case) == "predefined":
        dom, prob = _setup(domain, problem)
        make = getattr(dom, "predefined_scenarios", None)
        if make is None:
            raise ConfigError(f"case {label}: domain {dom.name} has no predefined scenarios")
        return list(make(prob))[:runs]
    seed = exp.config.seed
    return [Scenario(seed + i, name=f"seed-{seed + i}") for i in range(runs)]


@lru_cache(maxsize=16)
def _setup(domain: PluginData | None, problem: str | None) -> tuple[Domain, Problem]:
    """The case's domain and problem, built once per process."""
    dom: Domain = (
        Domain() if domain is None else get_plugin("domain", domain[0])(json.loads(domain[1]))
    )
    prob = load_instance(Path(problem)) if problem is not None else dom.generate()
    return dom, prob


def build_instance(domain: PluginData | None, problem: str | None) -> tuple[Domain, Problem]:
    """The domain and problem of plugin data (built once per process)."""
    return _setup(domain, problem)


def instance(spec: RunSpec) -> tuple[Domain, Problem]:
    """The domain and problem of a run (built once per process and case)."""
    return _setup(spec.domain, spec.problem)


def execute(spec: RunSpec) -> dict[str, Any]:
    """Simulate one run and return its record."""
    domain, problem = _setup(spec.domain, spec.problem)
    solver = get_plugin("solver", spec.solver[0])(json.loads(spec.solver[1]))
    search = get_plugin("search", spec.search[0])(json.loads(spec.search[1]))
    try:
        result = simulate(problem, domain, search, solver, spec.scenario)
    finally:
        close = getattr(search, "close", None)
        if close is not None:
            close()
    return record(spec, domain, problem, result)


def record(spec: RunSpec, domain: Domain, problem: Problem, result: RunResult) -> dict[str, Any]:
    """One line of ``runs.jsonl``."""
    times = result.planning_time_s
    return {
        "experiment": spec.experiment,
        "config_hash": spec.config_hash,
        "case": spec.case,
        "method": spec.method,
        "search": spec.search[0],
        "solver": spec.solver[0],
        "run": spec.run,
        "seed": spec.scenario.seed,
        "scenario": spec.scenario.name,
        "domain": domain.name,
        "problem": problem.name,
        "tasks": len(problem.tasks),
        "makespan": result.makespan,
        "failures": [f"{f.task}@{f.agent}" for f in result.failures],
        "n_failures": len(result.failures),
        "contingency_tasks": result.contingency_tasks,
        "decisions": result.decisions,
        "planning_time_s": round(math.fsum(times), 4),
        "planning_time_mean_s": round(statistics.fmean(times), 4) if times else 0.0,
        "planning_time_median_s": round(statistics.median(times), 4) if times else 0.0,
        "planning_time_max_s": round(max(times), 4) if times else 0.0,
        "planning_times_s": [round(t, 4) for t in times],  # every decision's, in order
        "solver_calls": sum(int(s.get("solver_calls", 0)) for s in result.stats),
        "cache_hits": sum(int(s.get("cache_hits", 0)) for s in result.stats),
        "merged": sum(int(s.get("merged", 0)) for s in result.stats),
        "trajectories": sum(int(s.get("trajectories", 0)) for s in result.stats),
        "schedule": [[e.task, e.agent, e.start, e.end, e.outcome, e.kind] for e in result.schedule],
        **_expected(result),
    }


def _expected(result: RunResult) -> dict[str, float]:
    """The expected makespan a search computed exactly at the start (the ``exact`` search's
    first decision), where it did: other searches' records do not have the key."""
    first = result.stats[0] if result.stats else {}
    value = first.get("expected_makespan")
    return {} if value is None else {"expected_makespan": round(float(value), 4)}
