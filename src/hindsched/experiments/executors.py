"""Where runs execute: in this process, in worker processes, or on a Ray cluster.

Each executor yields records as runs finish. Every run is a pure function of
its spec (seeded scenario, call- or iteration-bounded searches, and a solver
with a deterministic work limit), so every executor gives the same records.
"""

from __future__ import annotations

import multiprocessing
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from typing import Any

from hindsched.core.errors import ConfigError, SolverUnavailableError
from hindsched.experiments.specs import RunSpec, execute

__all__ = ["EXECUTORS", "run"]

EXECUTORS = ("local", "process", "ray")


Job = Callable[[Any], dict[str, Any]]
"""What a worker runs on each spec (a module-level function, so it pickles)."""


def run(
    specs: Sequence[Any],
    executor: str,
    workers: int,
    address: str | None = None,
    fn: Job = execute,
) -> Iterator[dict[str, Any]]:
    """Execute ``fn`` on every spec (default: simulate a :class:`RunSpec`) and yield the
    records in the order they finish."""
    if executor == "local" or not specs:
        for spec in specs:
            yield fn(spec)
    elif executor == "process":
        yield from _processes(specs, workers, fn)
    elif executor == "ray":
        yield from _ray(specs, workers, address, fn)
    else:
        raise ConfigError(f"unknown executor '{executor}'; known: {', '.join(EXECUTORS)}")


def _processes(specs: Sequence[RunSpec], workers: int, fn: Job) -> Iterator[dict[str, Any]]:
    context = multiprocessing.get_context("spawn")
    pool = ProcessPoolExecutor(max_workers=workers, mp_context=context)
    done = False
    try:
        pending: set[Future[dict[str, Any]]] = set()
        queue = list(specs)
        while queue or pending:
            while queue and len(pending) < 2 * workers:  # a short queue: Ctrl-C stops fast
                pending.add(pool.submit(fn, queue.pop(0)))
            finished, pending = wait(pending, return_when=FIRST_COMPLETED)
            for future in finished:
                yield future.result()
        done = True
    finally:
        # Interrupted: cancel and return at once. Finished: wait for the idle workers to
        # exit, so that no manager thread is left for the interpreter's exit to wake up
        # on a closed pipe (which prints "Exception ignored ... Bad file descriptor").
        pool.shutdown(wait=done, cancel_futures=not done)


def _ray(
    specs: Sequence[RunSpec], workers: int, address: str | None, fn: Job
) -> Iterator[dict[str, Any]]:
    try:
        import ray
    except ImportError:
        raise SolverUnavailableError(
            "executor ray needs Ray: pip install 'hindsched[ray]'"
        ) from None
    started = not ray.is_initialized()
    if started:
        options: dict[str, Any] = {
            # without an address, a cluster of this machine alone, started here ("local":
            # not whatever RAY_ADDRESS or an earlier `ray start` points at)
            "address": address or "local",
            "include_dashboard": False,
            "log_to_driver": False,
            "configure_logging": False,
        }
        if address is None:
            options["num_cpus"] = workers
        ray.init(**options)
    remote = ray.remote(num_cpus=1)(fn)
    refs: list[Any] = []
    try:
        queue = list(specs)
        while queue or refs:
            while queue and len(refs) < 2 * workers:
                refs.append(remote.remote(queue.pop(0)))
            done, refs = ray.wait(refs, num_returns=1)
            for ref in done:
                yield ray.get(ref)
    finally:
        for ref in refs:
            ray.cancel(ref, force=True)
        if started:
            ray.shutdown()
