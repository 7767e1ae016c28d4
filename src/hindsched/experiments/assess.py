"""``hindsched assess``: whether proactive planning can pay on a user's own cell.

On N sampled scenarios of the cell (common random numbers, scenario i has seed
``seed + i``), reactive replanning (the R-MILP baseline) is executed and the
clairvoyant bound solved (``hindsched.experiments.clairvoyant``); the **room**,
``(mean reactive - mean bound) / mean reactive``, is the most any policy — the
paper's hindsight optimization included — could gain over reactive replanning
there. Its 95 % interval is the ratio estimator's (delta method over the paired
differences). The failable ``(task, agent)`` attempts that the clairvoyant
solutions avoid most often (handing the task to another agent, eq. 14) are where
prevention would pay.

**The attainable room** (``exact``): on a cell small enough for the ``exact`` search
(:mod:`hindsched.searches.exact`, about 15 tasks, a finite MMDP), the optimal policy is
run on the same scenarios too. Its share of the room, ``sum(reactive - exact) /
sum(reactive - bound)``, is the most any policy that does not know the draws can capture
there; the rest of the room is the price of not knowing them. Its expected makespan is
exact (no sampling), and is reported beside the scenarios' mean.

Runs and bounds go through the experiment executors (worker processes) and are
pure functions of their specs (CP-SAT on one worker with a deterministic work
limit), so the same input, N and seed give the same report.

**Resuming.** With a ``work`` file (the CLI's default: ``OUTPUT.work.jsonl`` beside
``--output``), every finished run and bound is appended to it and flushed; rerunning
the same assessment reads it back and computes only what is missing, so an
interrupted assessment loses only the jobs in flight and its report equals an
uninterrupted one's. The file's first line names the assessment (its experiment
hash — input, problem file contents, solver, N, seed — and the time limit); a work
file of another assessment is refused, never mixed. The CLI deletes it once the
report is written.
"""

from __future__ import annotations

import json
import math
import os
import statistics
import sys
from collections import Counter
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import IO, Any

from hindsched.core.config import PluginSpec, SearchSpec, read_yaml
from hindsched.core.errors import ConfigError, HindschedError, InputError
from hindsched.core.plugins import get_plugin
from hindsched.core.state import State
from hindsched.experiments import executors
from hindsched.experiments.config import CaseConfig, ExperimentConfig, resolve_experiment
from hindsched.experiments.progress import Progress
from hindsched.experiments.room import OK, bound_specs, perform
from hindsched.experiments.specs import RunSpec, expand, instance
from hindsched.experiments.store import repaired_runs

__all__ = [
    "DEFAULT_SOLVER",
    "Assessment",
    "WorkFile",
    "assess",
    "assessment_config",
    "work_path",
]

DEFAULT_SOLVER = {"name": "cpsat", "workers": 1, "time_limit_s": 30, "max_deterministic_time": 1.0}
"""Reactive's solver when the input names none: reproducible (one worker, a work limit)."""

PROBLEM_SUFFIXES = (".fjs", ".yaml", ".yml", ".json")


def assessment_config(
    path: Path,
    scenarios: int,
    seed: int,
    time_limit_s: float,
    domain: str | None = None,
    exact: bool = False,
) -> ExperimentConfig:
    """The one-case experiment of an assessment: ``path`` is a run config (its ``domain``
    and/or ``problem`` and ``solver``; its searches are not used) or a problem file,
    run under the domain named ``domain`` (default: the generic one, a failed task is
    done again); with ``exact``, the optimal policy runs beside reactive replanning."""
    raw = None if path.suffix.lower() == ".fjs" else read_yaml(path)
    if raw is not None and not isinstance(raw, Mapping):
        raise InputError(f"{path}: neither a run configuration nor a problem file")
    is_problem = raw is None or "tasks" in raw
    if is_problem:
        if path.suffix.lower() not in PROBLEM_SUFFIXES:
            raise InputError(f"{path}: a problem file is .fjs, .yaml, .yml or .json")
        case = CaseConfig(
            label=path.stem,
            problem=str(path.resolve()),
            domain=None if domain is None else PluginSpec(name=domain),
        )
        solver = PluginSpec.model_validate(DEFAULT_SOLVER)
    else:
        if domain is not None:
            raise InputError(f"{path}: a run configuration names its own domain; drop --domain")
        if raw.get("domain") is None and raw.get("problem") is None:
            raise InputError(f"{path}: give a domain or a problem to assess")
        try:
            case = CaseConfig(label=path.stem, domain=raw.get("domain"), problem=raw.get("problem"))
            solver = PluginSpec.model_validate(raw.get("solver") or DEFAULT_SOLVER)
        except ValueError as err:
            raise ConfigError(f"{path}: {_first_line(err)}") from None
    return ExperimentConfig(
        name=f"assess-{path.stem}",
        cases=[case],
        solver=_reproducible(solver),
        searches=[SearchSpec(name="reactive"), *([SearchSpec(name="exact")] if exact else [])],
        runs=scenarios,
        seed=seed,
        bound=True,
        bound_time_limit_s=time_limit_s,
    )


def _first_line(err: Exception) -> str:
    return " ".join(str(err).split())


def _reproducible(solver: PluginSpec) -> PluginSpec:
    """CP-SAT on one worker with a work limit unless the input fixes them."""
    if solver.name != "cpsat":
        return solver
    options = {"workers": 1, "max_deterministic_time": 1.0, **solver.options}
    return PluginSpec.model_validate({"name": "cpsat", **options})


@dataclass(frozen=True)
class Assessment:
    """What ``assess`` found: the report (the ``--output`` JSON) and how many scenarios'
    bounds exceeded the time limit (left out of the bound and the room)."""

    report: dict[str, Any]
    over_time_limit: int = 0


def assess(
    path: str | Path,
    scenarios: int = 100,
    seed: int = 0,
    time_limit_s: float = 300.0,
    domain: str | None = None,
    workers: int = 2,
    quiet: bool = False,
    work: str | Path | None = None,
    exact: bool = False,
) -> Assessment:
    """The assessment of a cell (see the module docstring); ``work``: the file that keeps
    finished runs and bounds, so that rerunning an interrupted assessment continues it;
    ``exact``: the attainable room too."""
    path = Path(path)
    config = assessment_config(path, scenarios, seed, time_limit_s, domain, exact)
    try:
        exp = resolve_experiment(config, path)
    except HindschedError as err:
        raise ConfigError(_first_line(err)) from None
    runs = expand(exp)
    if exact:
        _check_exact(runs)
    bounds = bound_specs(exp, runs)
    header = {"assess": exp.hash, "scenarios": scenarios, "seed": seed}
    header["time_limit_s"] = time_limit_s
    store = None if work is None else WorkFile(Path(work), header)
    try:
        kept = [] if store is None else list(store.rows)
        have_runs = {(r["method"], r["run"]) for r in kept if r.get("kind") != "bound"}
        have_bounds = {r["identity"] for r in kept if r.get("kind") == "bound"}
        jobs: list[Any] = [s for s in runs if (s.method, s.run) not in have_runs]
        jobs += [b for b in bounds if b.identity not in have_bounds]
        total = len(runs) + len(bounds)
        if kept and not quiet:
            print(
                f"resuming from {work}: {total - len(jobs)} of {total} runs and bounds kept",
                file=sys.stderr,
            )
        progress = Progress(total, total - len(jobs), quiet=quiet)
        kind = "local" if workers <= 1 else "process"
        for row in executors.run(jobs, kind, workers, None, perform):
            if store is not None:
                store.append(row)
            kept.append(row)
            progress.update(row, _line(row))
    finally:
        if store is not None:
            store.close()
    return _assessment(path, scenarios, time_limit_s, kept)


def _check_exact(runs: list[RunSpec]) -> None:
    """Solve the cell's MMDP once before anything runs or is written: a cell the exact
    search refuses (too large, or infinite) is a one-line error, not a half-done work file."""
    first = next(s for s in runs if s.method == "exact")
    domain, problem = instance(first)
    search = get_plugin("search", "exact")(json.loads(first.search[1]))
    search.decide(State.initial(problem), domain, None)


def _line(row: dict[str, Any]) -> str:
    if row.get("kind") == "bound":
        return f"scenario {row['run']}: bound {row['bound'] or 'over the time limit'}"
    return f"scenario {row['run']}: {row['method']} {row['makespan']}"


def _assessment(
    path: Path, scenarios: int, time_limit_s: float, rows: list[dict[str, Any]]
) -> Assessment:
    reactive: dict[int, float] = {}
    optimal: dict[int, dict[str, Any]] = {}
    solved: dict[int, dict[str, Any]] = {}
    late = 0
    for row in sorted(rows, key=lambda r: (r.get("kind") == "bound", r["run"])):
        if row.get("kind") != "bound":
            if row["method"] == "exact":
                optimal[row["run"]] = row
            else:
                reactive[row["run"]] = float(row["makespan"])
        elif row["status"] == OK:
            solved[row["run"]] = row
        else:
            late += 1
    if not solved:
        raise HindschedError(f"{path}: every bound exceeded the time limit of {time_limit_s:g} s")
    report = _report(scenarios, reactive, solved)
    if optimal:
        report["exact"] = _attainable(reactive, optimal, solved)
    return Assessment(report, late)


def _attainable(
    reactive: dict[int, float],
    optimal: dict[int, dict[str, Any]],
    solved: dict[int, dict[str, Any]],
) -> dict[str, Any]:
    """The optimal policy's makespans, its exact expectation, and its share of the room
    over the scenarios with a bound (± the paired standard error of reactive - exact)."""
    runs = sorted(solved)
    gains = [reactive[r] - optimal[r]["makespan"] for r in runs]
    room = math.fsum(reactive[r] - solved[r]["bound"] for r in runs)
    gain = _mean_se(gains)
    expected = round(float(next(iter(optimal.values()))["expected_makespan"]), 3)  # the root's
    return {
        **_mean_se([float(optimal[r]["makespan"]) for r in sorted(optimal)]),
        "expected": expected,
        "gain": gain,
        "captures": round(math.fsum(gains) / room, 4) if room > 0 else None,
    }


def work_path(output: str | Path) -> Path:
    """Where the CLI keeps an assessment's work: beside its ``--output``."""
    output = Path(output)
    return output.with_name(output.name + ".work.jsonl")


class WorkFile:
    """The finished runs and bounds of one assessment, one JSON line each after a header
    line naming the assessment; appended and flushed, so a kill loses only the jobs in
    flight (a half-written last line is cut on reading)."""

    def __init__(self, path: Path, header: dict[str, Any]) -> None:
        self.path = path
        self.rows: list[dict[str, Any]] = []
        if path.exists():
            try:
                stored = repaired_runs(path)
            except OSError as err:
                raise InputError(f"{path}: cannot read: {err.strerror or err}") from None
            if stored and stored[0] != header:
                raise InputError(
                    f"{path}: holds the work of another assessment (another input, seed, "
                    f"scenario count or time limit): rerun that command to finish it, or delete it"
                )
            self.rows = stored[1:]
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            self._fh: IO[str] = path.open("a", encoding="utf-8")
        except OSError as err:
            raise InputError(f"{path}: cannot write: {err.strerror or err}") from None
        if not path.stat().st_size:
            self._write(header)

    def append(self, row: dict[str, Any]) -> None:
        """Keep one finished run or bound, durably."""
        self._write(row)
        self.rows.append(row)

    def _write(self, row: dict[str, Any]) -> None:
        self._fh.write(json.dumps(row, separators=(",", ":")) + "\n")
        self._fh.flush()
        os.fsync(self._fh.fileno())

    def close(self) -> None:
        """Close the file."""
        self._fh.close()


def _mean_se(values: list[float]) -> dict[str, float]:
    mean = statistics.fmean(values)
    se = statistics.stdev(values) / math.sqrt(len(values)) if len(values) > 1 else 0.0
    return {"mean": round(mean, 3), "stderr": round(se, 3)}


def _report(
    n: int, reactive: dict[int, float], solved: dict[int, dict[str, Any]]
) -> dict[str, Any]:
    """The room as a ratio estimator over the scenarios with a bound, and what to avoid."""
    runs = sorted(solved)
    xs = [reactive[r] for r in runs]
    ds = [reactive[r] - solved[r]["bound"] for r in runs]
    x_mean = statistics.fmean(xs)
    room = statistics.fmean(ds) / x_mean
    # delta method: Var(D/X) ~ Var(d - room x) / (n X^2)
    resid = [d - room * x for d, x in zip(ds, xs, strict=True)]
    se = statistics.stdev(resid) / (x_mean * math.sqrt(len(runs))) if len(runs) > 1 else 0.0
    avoided = Counter((t, a) for r in runs for t, a in solved[r]["avoided"])
    avoid = [
        {"task": t, "agent": a, "share": round(c / len(runs), 4)}
        for (t, a), c in sorted(avoided.items(), key=lambda kv: (-kv[1], kv[0]))
    ]
    return {
        "scenarios": n,
        "reactive": _mean_se([reactive[r] for r in sorted(reactive)]),
        "bound": _mean_se([float(solved[r]["bound"]) for r in runs]),
        "failure_free": solved[runs[0]]["failure_free"],
        "room": round(room, 4),
        "room_ci95": [round(room - 1.96 * se, 4), round(room + 1.96 * se, 4)],
        "avoid": avoid,
    }
