"""The low-level scalability study of the paper's Table I (Sec. VII-B).

Per task count, constraint level and instance seed: presolve the start state
(a long run), take the states its first joint action can lead to (success and
contingency outcomes), find each state's best known makespan (a long run), and
measure how long each solver needs to reach a schedule within ``within`` of
it — from scratch, and warm-started from the presolved schedule. The time is
read off a ladder of time limits: the first limit whose answer is good enough
(solver-agnostic; a solver that never gets there within the largest limit is
reported as not finishing).

```yaml
kind: scalability
name: table1
domain: {name: incapacitated}       # the generator; tasks, level and seed are set per cell
tasks: [40, 70, 120]
constraint_levels: [low, medium, high]
seeds: [0]
presolve_s: 120                     # the paper's presolve
best_known_s: 600                   # the paper's 10-minute reference run
ladder_s: [0.1, 0.2, 0.5, 1, 2, 5, 10, 20, 30]
within: 0.05
solvers: [{name: cpsat, workers: 2}]
```

``ladder_work`` replaces the wall-clock ladder by one of deterministic work (each
solver's ``max_deterministic_time``; the wall cap of every rung is the largest
``ladder_s``): the answer is then the work limit a study's calls need, the same on
every machine — how the paper set its low level's limit ("To determine the time
limit for lower-level computations, we referred to the results mentioned in
Table I", Sec. VII-C). ``constraint_levels: [default]`` keeps the domain's own
constraint (for domains without that option).
"""

from __future__ import annotations

import hashlib
import json
import math
import statistics
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any, Literal

from pydantic import Field, ValidationError

from hindsched.core.config import PluginSpec, StrictModel, read_yaml, resolve_plugin
from hindsched.core.dynamics import apply_action, transitions
from hindsched.core.errors import ConfigError, HindschedError
from hindsched.core.options import format_validation_error
from hindsched.core.problem_file import write_atomic
from hindsched.core.schedule import Schedule
from hindsched.core.scheduling import SchedulingProblem, determinize
from hindsched.core.solver import Solver
from hindsched.core.state import State
from hindsched.core.trajectory import extract_trajectory
from hindsched.experiments.progress import Progress
from hindsched.experiments.store import ResultStore

__all__ = ["ScalabilityConfig", "is_scalability", "run_scalability"]


class ScalabilityConfig(StrictModel):
    """A low-level scalability study."""

    kind: Literal["scalability"]
    name: str
    description: str = ""
    domain: PluginSpec = PluginSpec(name="incapacitated")
    tasks: list[int] = Field(min_length=1)
    constraint_levels: list[Literal["low", "medium", "high", "default"]] = Field(min_length=1)
    seeds: list[int] = Field(default_factory=lambda: [0])
    presolve_s: float = Field(default=120.0, gt=0)
    best_known_s: float = Field(default=600.0, gt=0)
    best_known_solver: PluginSpec = PluginSpec.model_validate({"name": "cpsat", "workers": 2})
    ladder_s: list[float] = Field(
        default_factory=lambda: [0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 30.0], min_length=1
    )
    ladder_work: list[float] | None = Field(
        default=None, min_length=1, description="rungs of deterministic work, not seconds"
    )
    within: float = Field(default=0.05, gt=0, lt=1)
    max_states: int = Field(default=3, ge=1)
    solvers: list[PluginSpec] = Field(min_length=1)
    paper: dict[str, dict[str, float]] = Field(default_factory=dict)


def is_scalability(path: str | Path) -> bool:
    """Whether an experiment file is a scalability study."""
    raw = read_yaml(path)
    return isinstance(raw, dict) and raw.get("kind") == "scalability"


def _load(path: Path) -> tuple[ScalabilityConfig, str]:
    raw = read_yaml(path)
    try:
        config = ScalabilityConfig.model_validate(raw)
    except ValidationError as err:
        raise ConfigError(f"{path}: {format_validation_error(err)}") from None
    try:
        resolve_plugin("domain", config.domain, "domain")
        resolve_plugin("solver", config.best_known_solver, "best_known_solver")
        for i, s in enumerate(config.solvers):
            plugin = resolve_plugin("solver", s, f"solvers[{i}]")
            if (
                config.ladder_work
                and "max_deterministic_time" not in type(plugin.options).model_fields
            ):
                raise ConfigError(
                    f"solvers[{i}]: {s.name} has no work limit (max_deterministic_time), "
                    "so it cannot run a ladder_work study"
                )
    except HindschedError as err:
        raise ConfigError(f"{path}: {err}") from None
    data = config.model_dump(mode="json", exclude={"description", "paper"})
    digest = hashlib.sha256(json.dumps(data, sort_keys=True).encode()).hexdigest()[:16]
    return config, digest


def _solver(spec: PluginSpec, where: str, **override: Any) -> Solver:
    plugin = resolve_plugin("solver", spec, where)
    plugin.cls.ensure_available()
    options = {**plugin.options.model_dump(), **override}
    created: Solver = plugin.cls(options)
    return created


def _cells(config: ScalabilityConfig) -> Iterator[tuple[int, str, int]]:
    for n in config.tasks:
        for level in config.constraint_levels:
            for seed in config.seeds:
                yield n, level, seed


def _states(
    config: ScalabilityConfig, n: int, level: str, seed: int
) -> tuple[Any, Schedule, list[State]]:
    """The presolved start state's schedule and the next states it can lead to."""
    plugin = resolve_plugin("domain", config.domain, "domain")
    assemblies = max(1, math.ceil(n / 26))
    options = {
        **plugin.options.model_dump(),
        "assemblies": assemblies,
        "tasks": n,
        "seed": seed,
    }
    if level != "default":
        options["constraint_level"] = level
    domain = plugin.cls(options)
    state = State.initial(domain.generate())
    long = _solver(config.best_known_solver, "best_known_solver", time_limit_s=config.presolve_s)
    presolved = long.solve(determinize(state, domain))
    traj = extract_trajectory(state, presolved, domain)
    started = apply_action(state, traj.actions[0])
    nexts = [tr.state for tr in transitions(started, domain)][: config.max_states]
    return domain, presolved, nexts


def _time_to_within(
    spec: PluginSpec,
    where: str,
    problem: SchedulingProblem,
    target: float,
    config: ScalabilityConfig,
    hint: Schedule | None,
) -> tuple[float | None, float | None, int]:
    """The wall time and (on a work ladder) the work of the first ladder rung whose
    schedule is within target, and the best makespan reached."""
    best = 0
    if config.ladder_work:
        cap = max(config.ladder_s)
        rungs = [(cap, w) for w in config.ladder_work]
    else:
        rungs = [(limit, None) for limit in config.ladder_s]
    plain = _solver(spec, where) if not config.ladder_work else None
    for limit, work in rungs:
        solver = plain or _solver(spec, where, max_deterministic_time=work)
        began = time.perf_counter()
        result = solver.solve(problem, hint, limit)
        took = time.perf_counter() - began
        if result.has_solution and result.makespan is not None:
            best = result.makespan
            if result.makespan <= target:
                return took, work, best
    return None, None, best


def run_scalability(
    path: Path, directory: Path, resume: bool = False, quiet: bool = False
) -> dict[str, Any]:
    """Run (or resume) a scalability study; write runs.jsonl, summary.md, summary.csv."""
    config, digest = _load(path)
    store = ResultStore(directory, digest, resume)
    done = {(r["case"], r["method"]) for r in store.rows}
    cells = list(_cells(config))
    per_cell = 2 * len(config.solvers) * config.max_states
    progress = Progress(len(cells) * per_cell, len(store.rows), quiet=quiet)
    try:
        for n, level, seed in cells:
            case_prefix = f"{n}-{level}-s{seed}"
            if all(
                (f"{case_prefix}-st{k}", f"{s.title}-{w}") in done
                for k in range(config.max_states)
                for s in config.solvers
                for w in ("cold", "warm")
            ):
                continue
            domain, presolved, nexts = _states(config, n, level, seed)
            for k, state in enumerate(nexts):
                case = f"{case_prefix}-st{k}"
                problem = determinize(state, domain)
                hint = presolved.shifted(-state.time)
                reference = _solver(
                    config.best_known_solver, "best_known_solver", time_limit_s=config.best_known_s
                )
                known = reference.solve(problem, hint)
                target = (1 + config.within) * (known.makespan or 0)
                for i, spec in enumerate(config.solvers):
                    for warm in ("cold", "warm"):
                        if (case, f"{spec.title}-{warm}") in done:
                            continue
                        took, work, reached = _time_to_within(
                            spec,
                            f"solvers[{i}]",
                            problem,
                            target,
                            config,
                            hint if warm == "warm" else None,
                        )
                        row = {
                            "config_hash": digest,
                            "case": case,
                            "method": f"{spec.title}-{warm}",
                            "run": 0,
                            "tasks": n,
                            "level": level,
                            "seed": seed,
                            "state": k,
                            "problem_tasks": len(problem.tasks),
                            "solver": spec.title,
                            "warm_start": warm == "warm",
                            "best_known": known.makespan,
                            "best_known_status": str(known.status),
                            "time_to_within_s": None if took is None else round(took, 3),
                            "work_to_within": work,
                            "reached": reached,
                        }
                        store.append(row)
                        reach = "not within reach" if took is None else f"{took:.2f} s"
                        if work is not None:
                            reach += f" (work {work:g})"
                        progress.update(row, f"{case} {spec.title} {warm}: {reach} to {reached}")
    finally:
        store.close()
    return _write(directory, store.rows, config)


def _write(
    directory: Path, rows: list[dict[str, Any]], config: ScalabilityConfig
) -> dict[str, Any]:
    summary: dict[str, Any] = {"experiment": config.name, "within": config.within, "cells": []}
    for n in config.tasks:
        for level in config.constraint_levels:
            for spec in config.solvers:
                for warm in ("cold", "warm"):
                    rs = [
                        r
                        for r in rows
                        if r["tasks"] == n
                        and r["level"] == level
                        and r["method"] == f"{spec.title}-{warm}"
                    ]
                    if not rs:
                        continue
                    ok = [r for r in rs if r["time_to_within_s"] is not None]
                    times = [r["time_to_within_s"] for r in ok]
                    works = [r["work_to_within"] for r in ok if r.get("work_to_within")]
                    summary["cells"].append(
                        {
                            "tasks": n,
                            "level": level,
                            "solver": spec.title,
                            "warm_start": warm == "warm",
                            "states": len(rs),
                            "reached": len(ok),
                            "mean_time_s": round(statistics.fmean(times), 3) if ok else None,
                            "mean_work": round(statistics.fmean(works), 4) if works else None,
                            "max_work": max(works) if works else None,
                        }
                    )
    write_atomic(directory / "summary.json", json.dumps(summary, indent=2) + "\n")
    if config.ladder_work:
        ladder = (
            f"the work ladder {', '.join(f'{x:g}' for x in config.ladder_work)} "
            f"(deterministic s, each capped at {max(config.ladder_s):g} s of wall clock; "
            "`work` = mean / largest work limit that reached it)"
        )
    else:
        ladder = f"the ladder {', '.join(f'{x:g}' for x in config.ladder_s)} s"
    lines = [
        f"# {config.name}: time to a schedule within {config.within:.0%} of the best known",
        "",
        f"Best known: {config.best_known_solver.name} for {config.best_known_s:g} s; "
        f"presolve {config.presolve_s:g} s; times from {ladder} (mean over the next "
        "states that reached it; `n/m` = states reaching it).",
        "",
    ]
    header = ["tasks", "solver"] + [
        f"{lvl} {'warm' if w else 'cold'}"
        for lvl in config.constraint_levels
        for w in (False, True)
    ]
    lines += ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    csv_lines = [
        "tasks,level,solver,warm_start,states,reached,mean_time_s,paper_time_s,mean_work,max_work"
    ]
    for n in config.tasks:
        for spec in config.solvers:
            cells = []
            for lvl in config.constraint_levels:
                for w in (False, True):
                    c = next(
                        (
                            c
                            for c in summary["cells"]
                            if c["tasks"] == n
                            and c["level"] == lvl
                            and c["solver"] == spec.title
                            and c["warm_start"] == w
                        ),
                        None,
                    )
                    paper = config.paper.get(str(n), {}).get(f"{lvl}-{'warm' if w else 'cold'}")
                    if c is None:
                        cells.append("-")
                        continue
                    t = "did not reach" if c["mean_time_s"] is None else f"{c['mean_time_s']:g}s"
                    if c.get("mean_work") is not None:
                        t += f", work {c['mean_work']:g} / {c['max_work']:g}"
                    cell = f"{t} ({c['reached']}/{c['states']})"
                    if paper is not None:
                        cell += f" [paper {paper:g}s]"
                    cells.append(cell)
                    csv_lines.append(
                        f"{n},{lvl},{spec.title},{w},{c['states']},{c['reached']},"
                        f"{'' if c['mean_time_s'] is None else c['mean_time_s']},"
                        f"{'' if paper is None else paper},"
                        f"{c.get('mean_work') or ''},{c.get('max_work') or ''}"
                    )
            lines.append(f"| {n} | {spec.title} | " + " | ".join(cells) + " |")
    write_atomic(directory / "summary.md", "\n".join(lines) + "\n")
    write_atomic(directory / "summary.csv", "\n".join(csv_lines) + "\n")
    return summary
