"""Running an experiment into a directory: results, bounds, summaries, figures.

``runs.jsonl`` grows run by run and ``bounds.jsonl`` bound by bound (room
accounting, ``hindsched.experiments.room``), both through the same executor; an
interrupted experiment continues with ``resume=True`` without repeating finished
runs or bounds, and its summary then equals an uninterrupted one's.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from hindsched.core.errors import InputError
from hindsched.experiments import executors
from hindsched.experiments.config import Experiment
from hindsched.experiments.plots import gantt_png, makespans_png, pick_gantt_run
from hindsched.experiments.progress import Progress
from hindsched.experiments.room import bound_specs, perform
from hindsched.experiments.specs import expand
from hindsched.experiments.store import BoundStore, ResultStore
from hindsched.experiments.summary import write_summaries

__all__ = ["report", "run_experiment"]


def run_experiment(
    exp: Experiment,
    directory: Path,
    resume: bool = False,
    executor: str | None = None,
    workers: int | None = None,
    quiet: bool = False,
    figures: bool = True,
    flat: bool = False,
) -> dict[str, Any]:
    """Execute every run and bound not yet stored, then write the summaries (and figures)."""
    specs = expand(exp)
    wanted = bound_specs(exp, specs)
    if not resume:  # refuse before either file is created
        for existing in ("runs.jsonl", "bounds.jsonl"):
            if (directory / existing).exists():
                raise InputError(
                    f"{directory / existing} exists: pass --resume to continue it, "
                    f"or choose another --output"
                )
    store = ResultStore(directory, exp.hash, resume)
    bounds = None
    try:
        bounds = BoundStore(directory / "bounds.jsonl", resume) if wanted else None
        done = store.done()
        todo: list[Any] = [s for s in specs if s.key not in done]
        have = set() if bounds is None else bounds.done()
        todo += [b for b in wanted if b.identity not in have]
        total = len(specs) + len(wanted)
        progress = Progress(total, total - len(todo), quiet=quiet)
        name = executor or exp.config.executor.name
        count = workers or exp.config.executor.workers
        for row in executors.run(todo, name, count, exp.config.executor.address, perform):
            if row.get("kind") == "bound":
                assert bounds is not None
                bounds.append(row)
                progress.update(row, _bound_line(row))
            else:
                store.append(row)
                progress.update(row)
    finally:
        store.close()
        if bounds is not None:
            bounds.close()
    stored = [] if bounds is None else bounds.wanted({b.identity for b in wanted})
    return report(exp, directory, store.sorted_rows(), figures, flat, stored)


def _bound_line(row: dict[str, Any]) -> str:
    if row["bound"] is None:
        return f"{row['case']} bound run {row['run']}: over its time limit"
    return f"{row['case']} bound run {row['run']}: {row['bound']} ({row['cases']} cases)"


def report(
    exp: Experiment,
    directory: Path,
    rows: list[dict[str, Any]],
    figures: bool = True,
    flat: bool = False,
    bounds: list[dict[str, Any]] | None = None,
) -> dict[str, Any]:
    """Summaries and figures from stored records (``bounds``: the runs' clairvoyant bounds)."""
    summary = write_summaries(directory, rows, exp.config, flat, bounds or [])
    if figures and rows:
        methods = [s.title for s in exp.config.searches]
        makespans_png(directory / "makespans.png", summary, methods)
        pair = [m for m in exp.config.gantt if m in methods]
        if len(pair) == 2:
            for case in exp.config.cases:
                run = pick_gantt_run(rows, case.label, pair[0], pair[1])
                if run is None:
                    continue
                chosen = [
                    next(
                        r
                        for r in rows
                        if r["case"] == case.label and r["method"] == m and r["run"] == run
                    )
                    for m in pair
                ]
                safe = "".join(ch if ch.isalnum() or ch in "-_" else "_" for ch in case.label)
                gantt_png(
                    directory / f"gantt-{safe}-run{run}.png",
                    chosen,
                    f"{exp.config.name} / {case.label} / run {run} "
                    f"(scenario {chosen[0]['scenario']})",
                )
    return summary
