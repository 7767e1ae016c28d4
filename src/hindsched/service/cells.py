"""Cells kept by the service: each a problem, its domain, a solver and one search object.

The search object lives as long as the cell, so a search that keeps its tree
between decisions (``ho``'s ``reuse_tree``) keeps it here too. A decision is
taken once per state (the same request again gets the stored answer) and stored
before the reply; then, after the reply is sent (pickling holds the interpreter)
and in any case before the cell's next decision, domain, solver and search are
pickled together into the store. A
restarted cell restores that snapshot and re-takes any decision stored after it
(a crash in between), so its search is the one the running server had and the
next decision is the one it would have made. A snapshot is restored only by the code
that wrote it (a hash of the package's source is pickled with it): after an upgrade the
search objects' fields may have changed, so the cell starts a fresh search and re-takes
every stored decision instead. (With call budgets, searches are
deterministic; a decision under a wall-clock ``budget_s`` is not, and only its
stored answer is exact.) Cells are loaded from the store
lazily, on their first request, so a restart answers at once however many cells
there are.

While a search decides under a budget, the interpreter's automatic garbage collection
is held off, and it is let run again after the reply (with the snapshot, or at the
latest when the next request begins, whose budget then pays for it): a full collection
of a served process's heap took 0.14-0.4 s, inside warm 52-task searches of 0.25 s
(docs/sections/service.md).
"""

from __future__ import annotations

import contextlib
import functools
import gc
import hashlib
import logging
import pickle
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from hindsched.core.config import LoadedRun, PluginSpec, load_run_config
from hindsched.core.domain import Domain
from hindsched.core.errors import ConfigError, HindschedError
from hindsched.core.model import Problem
from hindsched.core.problem_file import dump_problem, parse_problem
from hindsched.core.search import Search
from hindsched.core.solver import Solver
from hindsched.core.state import State
from hindsched.instances import load_instance
from hindsched.service.budget import Lateness
from hindsched.service.events import EventRefused, apply_event
from hindsched.service.models import CellCreate, EventIn
from hindsched.service.store import Store
from hindsched.service.views import (
    decision_record,
    nothing_to_decide,
    schedule_json,
    state_json,
)

__all__ = ["Cell", "Cells", "UnknownCell"]

log = logging.getLogger("hindsched.service")


@functools.cache
def code_version() -> str:
    """A hash of the package's source files: what a snapshot must have been written by."""
    root = Path(__file__).resolve().parents[1]
    digest = hashlib.sha256()
    for path in sorted(root.rglob("*.py")):
        digest.update(path.relative_to(root).as_posix().encode() + b"\0" + path.read_bytes())
    return digest.hexdigest()[:16]


class UnknownCell(HindschedError):
    """No cell has this id."""


@dataclass
class Cell:
    """One cell at run time."""

    id: int
    created: str
    spec: dict[str, Any]
    problem: Problem
    domain: Domain
    solver: Solver
    search: Search
    schedule_solver: Solver
    state: State
    events: list[tuple[dict[str, Any], str]] = field(default_factory=list)
    decisions: dict[int, dict[str, Any]] = field(default_factory=dict)
    lock: threading.Lock = field(default_factory=threading.Lock)
    plan_lock: threading.Lock = field(default_factory=threading.Lock)
    schedule_lock: threading.Lock = field(default_factory=threading.Lock)
    schedule_cache: tuple[tuple[int, bool], dict[str, Any]] | None = None
    owed_snapshot: int | None = None

    @property
    def seq(self) -> int:
        """How many events the cell has taken."""
        return len(self.events)

    @property
    def original_tasks(self) -> frozenset[str]:
        """The task ids of the cell's problem before any contingency."""
        return frozenset(t.id for t in self.problem.tasks)


@dataclass
class _Plugins:
    problem: Problem
    domain: Domain
    solver: Solver
    search: Search
    schedule_solver: Solver


def _resolve(spec: dict[str, Any]) -> LoadedRun:
    data = {"solver": spec["solver"], "searches": [spec["search"]]}
    if spec.get("domain") is not None:
        data["domain"] = spec["domain"]
    try:
        return load_run_config(Path("cell"), data)
    except ConfigError as err:
        raise ConfigError(str(err).replace("cell: searches[0]", "search")) from None


def _build(spec: dict[str, Any]) -> _Plugins:
    """The cell's problem and plugins from its stored spec (the same spec, the same cell)."""
    loaded = _resolve(spec)
    domain: Domain = loaded.domain.create() if loaded.domain is not None else Domain()
    if spec.get("problem") is not None:
        problem = parse_problem(spec["problem"], "problem")
    elif loaded.domain is not None:
        problem = domain.generate()
    else:
        raise ConfigError("give a problem or a domain (the served configuration has neither)")
    loaded.solver.cls.ensure_available()
    search: Search = loaded.searches[0].create()
    search.reset(int(spec.get("seed", 0)))
    return _Plugins(problem, domain, loaded.solver.create(), search, loaded.solver.create())


def _budgeted(search: Search) -> bool:
    """Whether the search takes a wall-clock budget (``max_time_s``)."""
    return "max_time_s" in type(search).Options.model_fields


@contextmanager
def _budget(search: Search, budget_s: float | None) -> Iterator[None]:
    """The search's wall-clock budget (``max_time_s``) set to ``budget_s`` for one decision."""
    if budget_s is None or not _budgeted(search):
        yield
        return
    kept = search.options
    search.options = kept.model_copy(update={"max_time_s": budget_s})
    try:
        yield
    finally:
        search.options = kept


def _search_budget(record: dict[str, Any]) -> float | None:
    """The budget a stored decision's search had (older records: the request's)."""
    return record["search_budget_s"] if "search_budget_s" in record else record["budget_s"]


class _Collection:
    """Automatic garbage collection held off while budgeted searches run (thread-safe);
    :meth:`resume` lets it run again once none does. It only ever re-enables what it
    disabled itself."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._searching = 0
        self._paused = False

    @contextmanager
    def held(self) -> Iterator[None]:
        """No automatic collection inside this block (a budgeted search)."""
        with self._lock:
            self._searching += 1
            if not self._paused and gc.isenabled():
                gc.disable()
                self._paused = True
        try:
            yield
        finally:
            with self._lock:
                self._searching -= 1

    def resume(self) -> None:
        """Automatic collection back on, unless a budgeted search is running."""
        with self._lock:
            if self._paused and self._searching == 0:
                gc.enable()
                self._paused = False


class Cells:
    """Every cell of the service, created or loaded from the store on demand."""

    def __init__(self, config: LoadedRun, store: Store) -> None:
        self.config = config
        self.store = store
        self.lateness = Lateness()
        self.collection = _Collection()
        self._cells: dict[int, Cell] = {}
        self._lock = threading.Lock()

    def close(self) -> None:
        """Write the snapshots still owed (a graceful stop)."""
        with self._lock:
            cells = list(self._cells.values())
        for cell in cells:
            with cell.plan_lock:
                self._flush(cell)

    # -- creating and loading -----------------------------------------------------------------
    def _spec(self, body: CellCreate) -> dict[str, Any]:
        cfg = self.config
        search = body.search or (cfg.config.searches[0] if cfg.config.searches else None)
        spec: dict[str, Any] = {
            "search": (search or PluginSpec(name="ho")).model_dump(exclude_none=True),
            "solver": (body.solver or cfg.config.solver).model_dump(exclude_none=True),
            "seed": body.seed,
            "domain": None,
            "problem": None,
        }
        if body.problem is not None or body.domain is not None:
            if body.domain is not None:
                spec["domain"] = body.domain.model_dump(exclude_none=True)
            if body.problem is not None:
                spec["problem"] = body.problem.model_dump(exclude_none=True)
            return spec
        if cfg.config.domain is not None:
            spec["domain"] = cfg.config.domain.model_dump(exclude_none=True)
        if cfg.problem_path is not None:
            spec["problem"] = dump_problem(load_instance(cfg.problem_path))
        return spec

    def create(self, body: CellCreate) -> int:
        """A new cell; its id. Nothing is stored when the request is invalid."""
        spec = self._spec(body)
        plugins = _build(spec)
        cell_id = self.store.add_cell(spec)
        created = self.store.cell(cell_id)
        assert created is not None
        cell = self._cell(cell_id, created[0], spec, plugins)
        with self._lock:
            self._cells[cell_id] = cell
        return cell_id

    def _cell(self, cell_id: int, created: str, spec: dict[str, Any], p: _Plugins) -> Cell:
        return Cell(
            cell_id,
            created,
            spec,
            p.problem,
            p.domain,
            p.solver,
            p.search,
            p.schedule_solver,
            State.initial(p.problem),
        )

    def get(self, cell_id: int) -> Cell:
        """A cell by id (loaded from the store on first use); :class:`UnknownCell` if none."""
        with self._lock:
            cell = self._cells.get(cell_id)
            if cell is None:
                cell = self._load(cell_id)
                self._cells[cell_id] = cell
            return cell

    def loaded(self, cell_id: int) -> bool:
        """Whether the cell is in memory already."""
        return cell_id in self._cells

    def _load(self, cell_id: int) -> Cell:
        row = self.store.cell(cell_id)
        if row is None:
            raise UnknownCell(f"no cell {cell_id}")
        created, spec = row
        cell = self._cell(cell_id, created, spec, _build(spec))
        snap = self.store.snapshot(cell_id)
        since = -1
        if snap is not None:
            try:
                version, *objects = pickle.loads(snap[1])
                if version != code_version():
                    raise ValueError("written by another version of hindsched")
                cell.domain, cell.solver, cell.search = objects
                since = snap[0]
            except Exception as err:  # a database written by another version: start afresh
                log.warning(
                    "cell %d: search snapshot not restored (%s); a fresh search re-takes its "
                    "decisions",
                    cell_id,
                    err,
                )
        cell.decisions = self.store.decisions(cell_id)
        redo = {n for n in cell.decisions if n > since}
        state = cell.state
        stored: list[Any] = [*self.store.events(cell_id), (None, "")]
        for n, (body, received) in enumerate(stored):
            if n in redo:  # taken after the last snapshot: take it again, as then
                with _budget(cell.search, _search_budget(cell.decisions[n])):
                    cell.search.decide(state, cell.domain, cell.solver)
            if body is None:
                break
            try:
                state = apply_event(state, EventIn.model_validate(body), cell.domain)
            except HindschedError as err:  # a database another version of the rules wrote
                raise HindschedError(f"cell {cell_id}: stored event {n + 1}: {err}") from None
            cell.events.append((body, received))
        cell.state = state
        if redo:
            self.store.set_snapshot(cell_id, max(redo), self._pickle(cell))
        return cell

    def summaries(self) -> list[dict[str, Any]]:
        """Every stored cell, in id order."""
        out = []
        for cell_id, created, spec, n in self.store.cells():
            problem = spec.get("problem") or {}
            name = problem.get("name") or (spec.get("domain") or {}).get("name", "")
            out.append({"id": cell_id, "problem": name, "seq": n, "created": created})
        return out

    # -- events -------------------------------------------------------------------------------
    def post_event(self, cell_id: int, event: EventIn) -> dict[str, Any]:
        """Apply, store, then acknowledge an event; a refused one changes nothing."""
        cell = self.get(cell_id)
        with cell.lock:
            before = cell.state
            try:
                state = apply_event(before, event, cell.domain)
            except EventRefused:
                raise
            except HindschedError as err:
                raise EventRefused(str(err), 422) from None
            body = event.model_dump(exclude_none=True)
            seq = cell.seq + 1
            received = self.store.add_event(cell_id, seq, body)
            cell.events.append((body, received))
            cell.state = state
        known = set(before.problem.task_index)
        added = [t.id for t in state.problem.tasks if t.id not in known]
        return {"cell": cell_id, "seq": seq, "time": state.time, "added_tasks": added}

    def events(self, cell_id: int) -> list[dict[str, Any]]:
        """The cell's event log."""
        cell = self.get(cell_id)
        with cell.lock:
            items = list(cell.events)
        return [{"seq": n + 1, **body, "received": r} for n, (body, r) in enumerate(items)]

    # -- decisions ----------------------------------------------------------------------------
    def next_action(
        self, cell_id: int, budget_s: float | None, arrived: float | None = None
    ) -> tuple[dict[str, Any], float | None]:
        """The joint action to start now (decided once per state, then stored), and when
        a search decided under ``budget_s``, the time it returned (``perf_counter``), for
        :meth:`replied` once the reply is sent. ``budget_s`` counts from ``arrived``, the
        request's arrival (default: now): the search gets what is left, less the measured
        allowance for the work after it (:mod:`hindsched.service.budget`). The search's
        snapshot is owed until :meth:`flush_snapshot` (after the reply) or the next decision."""
        arrived = time.perf_counter() if arrived is None else arrived
        self.collection.resume()  # if the last reply's background work did not run
        cell = self.get(cell_id)
        with cell.plan_lock:
            with cell.lock:
                state, seq = cell.state, cell.seq
            stored = cell.decisions.get(seq)
            if stored is not None:
                return {"cell": cell_id, **stored}, None
            idle = nothing_to_decide(state, seq, budget_s)
            if idle is not None:
                return {"cell": cell_id, **idle}, None
            self._flush(cell)  # the previous decision's, if its reply never got to it
            given = None
            spent = time.perf_counter() - arrived
            if budget_s is not None and _budgeted(cell.search):
                given = self.lateness.search_budget(budget_s, spent)
            held = self.collection.held() if given is not None else contextlib.nullcontext()
            with held, _budget(cell.search, given):
                decision = cell.search.decide(state, cell.domain, cell.solver)
            ended = time.perf_counter()
            record = decision_record(decision, state, seq, budget_s, given, spent)
            self.store.add_decision(cell_id, seq, record)
            with cell.lock:  # views read the decisions under it
                cell.decisions[seq] = record
            cell.owed_snapshot = seq
        return {"cell": cell_id, **record}, (None if given is None else ended)

    def replied(self, search_end: float, sent: float) -> None:
        """A decision's reply was handed to the server at ``sent``: its tail measured."""
        self.lateness.observe(search_end, sent)

    def flush_snapshot(self, cell_id: int) -> None:
        """Store the snapshot a decision of the cell still owes, and let garbage collection
        run again (a background task, after the reply)."""
        cell = self.get(cell_id)
        with cell.plan_lock:
            self._flush(cell)
        self.collection.resume()

    def _flush(self, cell: Cell) -> None:
        seq = cell.owed_snapshot
        if seq is None:
            return
        try:
            self.store.set_snapshot(cell.id, seq, self._pickle(cell))
        except Exception as err:  # the decisions are stored: a restart re-takes them
            log.warning("cell %d: snapshot after decision %d not stored (%s)", cell.id, seq, err)
        cell.owed_snapshot = None

    @staticmethod
    def _pickle(cell: Cell) -> bytes | None:
        try:
            return pickle.dumps((code_version(), cell.domain, cell.solver, cell.search), protocol=5)
        except Exception as err:  # e.g. a search holding worker processes
            log.warning("cell %d: search not snapshotted (%s)", cell.id, err)
            return None

    # -- views --------------------------------------------------------------------------------
    def state(self, cell_id: int) -> dict[str, Any]:
        """The cell's state, in the keys of a ``plan --state`` file and more."""
        cell = self.get(cell_id)
        with cell.lock:
            state, seq = cell.state, cell.seq
            last = max(cell.decisions) if cell.decisions else None
            last_decision = None if last is None else {"cell": cell_id, **cell.decisions[last]}
        return state_json(cell, state, seq, last_decision)

    def schedule(self, cell_id: int) -> dict[str, Any]:
        """Executed, running and planned tasks (see :class:`ScheduleOut`)."""
        cell = self.get(cell_id)
        with cell.schedule_lock:
            with cell.lock:
                state, seq = cell.state, cell.seq
            decision = cell.decisions.get(seq)
            key = (seq, decision is not None)
            if cell.schedule_cache is not None and cell.schedule_cache[0] == key:
                return cell.schedule_cache[1]
            out = schedule_json(cell, state, seq, decision)
            cell.schedule_cache = (key, out)
            return out
