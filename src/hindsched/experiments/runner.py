"""Running an experiment into a directory: results, summaries, figures.

``runs.jsonl`` grows run by run; an interrupted experiment continues with
``resume=True`` without repeating finished runs, and its summary then equals
an uninterrupted one's.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from hindsched.experiments import executors
from hindsched.experiments.config import Experiment
from hindsched.experiments.plots import gantt_png, makespans_png, pick_gantt_run
from hindsched.experiments.progress import Progress
from hindsched.experiments.specs import expand
from hindsched.experiments.store import ResultStore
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
    """Execute every run not yet stored, then write the summaries (and figures)."""
    specs = expand(exp)
    store = ResultStore(directory, exp.hash, resume)
    try:
        done = store.done()
        todo = [s for s in specs if s.key not in done]
        progress = Progress(len(specs), len(specs) - len(todo), quiet=quiet)
        name = executor or exp.config.executor.name
        count = workers or exp.config.executor.workers
        for row in executors.run(todo, name, count, exp.config.executor.address):
            store.append(row)
            progress.update(row)
    finally:
        store.close()
    return report(exp, directory, store.sorted_rows(), figures, flat)


def report(
    exp: Experiment,
    directory: Path,
    rows: list[dict[str, Any]],
    figures: bool = True,
    flat: bool = False,
) -> dict[str, Any]:
    """Summaries and figures from stored records."""
    summary = write_summaries(directory, rows, exp.config, flat)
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
