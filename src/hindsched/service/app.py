"""The FastAPI application of ``hindsched serve``: routes, error replies, the cell page.

Built by :func:`create_app` (a served run configuration and a database path);
the store and the cells are opened in the app's lifespan and handed to routes
through a dependency. Routes are plain functions, so FastAPI runs them in its
thread pool: a long plan for one cell (under that cell's lock) does not block
requests for another. Posting an event, a state update and one insert, runs on
the event loop (no thread hop per event). Every refusal is a 4xx whose ``detail`` is one line.

A ``next`` request's ``budget_s`` counts from its arrival, stamped by the outermost
middleware, to the last byte of its reply (:mod:`hindsched.service.budget`): the
middleware also reports when the reply was handed over, which measures the allowance
kept back from later searches.
"""

from __future__ import annotations

import time
from collections.abc import AsyncIterator
from contextlib import asynccontextmanager
from importlib import resources
from pathlib import Path
from typing import Annotated, Any

from fastapi import BackgroundTasks, Depends, FastAPI, Query, Request
from fastapi import Path as PathParam
from fastapi.exceptions import RequestValidationError
from fastapi.responses import FileResponse, HTMLResponse, JSONResponse, RedirectResponse
from fastapi.staticfiles import StaticFiles
from starlette.concurrency import run_in_threadpool
from starlette.exceptions import HTTPException as StarletteHTTPException
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from hindsched.core.config import LoadedRun, load_run_config
from hindsched.core.errors import HindschedError
from hindsched.service.cells import Cells, UnknownCell
from hindsched.service.events import EventRefused
from hindsched.service.models import (
    CellCreate,
    CellCreated,
    CellState,
    CellSummary,
    ErrorOut,
    EventIn,
    EventOut,
    NextAction,
    ScheduleOut,
)
from hindsched.service.store import Store

__all__ = ["create_app"]

STATIC = resources.files("hindsched.service") / "static"

_ERRORS: dict[int | str, dict[str, Any]] = {
    404: {"model": ErrorOut, "description": "no such cell"},
    409: {"model": ErrorOut, "description": "the event contradicts the cell"},
    422: {
        "model": ErrorOut,
        "description": "a malformed request, or one naming what the cell does not have",
    },
}

CellId = Annotated[
    int, PathParam(ge=-(2**63), le=2**63 - 1, description="a cell's id (SQLite's integer range)")
]


def _one_line(err: RequestValidationError) -> str:
    parts = []
    for e in err.errors()[:3]:
        loc = ".".join(str(x) for x in e.get("loc", ()) if x != "body")
        msg = "unknown key" if e.get("type") == "extra_forbidden" else e.get("msg", "invalid")
        parts.append(f"{loc}: {msg}" if loc else str(msg))
    return "; ".join(parts).replace("\n", " ")


def create_app(
    config: str | Path | LoadedRun, db_path: str | Path, synchronous: str = "normal"
) -> FastAPI:
    """The service for a run configuration (the cells' defaults), storing in ``db_path``
    (``synchronous``: ``normal`` survives a killed server, ``full`` a power cut too)."""
    loaded = config if isinstance(config, LoadedRun) else load_run_config(config)

    @asynccontextmanager
    async def lifespan(app: FastAPI) -> AsyncIterator[None]:
        store = Store(db_path, synchronous)
        cells = Cells(loaded, store)
        app.state.cells = cells
        try:
            yield
        finally:
            cells.close()
            store.close()

    app = FastAPI(
        title="hindsched planning service",
        summary="Next joint actions for robot/human cells by hindsight optimization",
        version="1",
        lifespan=lifespan,
    )
    _handlers(app)
    _routes(app)
    app.add_middleware(_Clock)
    app.mount("/static", StaticFiles(directory=str(STATIC)), name="static")
    return app


def _handlers(app: FastAPI) -> None:
    @app.exception_handler(RequestValidationError)
    async def invalid(request: Request, err: RequestValidationError) -> JSONResponse:
        return JSONResponse({"detail": _one_line(err)}, status_code=422)

    @app.exception_handler(UnknownCell)
    async def unknown(request: Request, err: UnknownCell) -> JSONResponse:
        return JSONResponse({"detail": str(err)}, status_code=404)

    @app.exception_handler(EventRefused)
    async def refused(request: Request, err: EventRefused) -> JSONResponse:
        return JSONResponse({"detail": str(err)}, status_code=err.status)

    @app.exception_handler(HindschedError)
    async def user_error(request: Request, err: HindschedError) -> JSONResponse:
        return JSONResponse({"detail": str(err).splitlines()[0]}, status_code=422)

    @app.exception_handler(StarletteHTTPException)
    async def http(request: Request, err: StarletteHTTPException) -> JSONResponse:
        return JSONResponse({"detail": str(err.detail)}, status_code=err.status_code)


_TIMING = "hindsched.timing"


class _Clock:
    """Stamps each HTTP request's arrival (``scope[_TIMING]["arrived"]``) and, once its
    reply's last byte is handed to the server, calls ``scope[_TIMING]["replied"]`` if a
    route set it (a pure ASGI middleware: no task or thread hop per request)."""

    def __init__(self, app: ASGIApp) -> None:
        self.app = app

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        timing: dict[str, Any] = {"arrived": time.perf_counter()}
        scope[_TIMING] = timing

        async def timed_send(message: Message) -> None:
            await send(message)
            if message["type"] == "http.response.body" and not message.get("more_body"):
                replied = timing.pop("replied", None)
                if replied is not None:
                    replied(time.perf_counter())

        await self.app(scope, receive, timed_send)


def get_cells(request: Request) -> Cells:
    """The app's cells (opened in its lifespan)."""
    cells: Cells = request.app.state.cells
    return cells


CellsDep = Annotated[Cells, Depends(get_cells)]


def _routes(app: FastAPI) -> None:
    @app.get("/", include_in_schema=False)
    def index() -> RedirectResponse:
        return RedirectResponse("/static/index.html")

    @app.post("/cells", response_model=CellCreated, status_code=201, responses=_ERRORS)
    def create_cell(body: CellCreate, cells: CellsDep) -> dict[str, Any]:
        """Create a cell from a problem file's content or a domain (defaults: the served
        configuration's search, solver, problem or domain)."""
        return {"id": cells.create(body)}

    @app.get("/cells", response_model=list[CellSummary], responses=_ERRORS)
    def list_cells(cells: CellsDep) -> list[dict[str, Any]]:
        """Every cell the service keeps."""
        return cells.summaries()

    @app.get("/cells/{cell_id}", response_model=CellState, responses=_ERRORS)
    def cell_state(cell_id: CellId, cells: CellsDep) -> dict[str, Any]:
        """The cell's state: time, done and running tasks (a ``plan --state`` file) and more."""
        return cells.state(cell_id)

    @app.post(
        "/cells/{cell_id}/events", response_model=EventOut, status_code=201, responses=_ERRORS
    )
    async def post_event(cell_id: CellId, event: EventIn, cells: CellsDep) -> dict[str, Any]:
        """Record what happened: a task started, ended, or failed. Stored before the reply."""
        if not cells.loaded(cell_id):  # loading may take a while: not on the event loop
            await run_in_threadpool(cells.get, cell_id)
        # an event takes well under a millisecond (a state update and one insert): inline
        return cells.post_event(cell_id, event)

    @app.get("/cells/{cell_id}/events", response_model=list[dict[str, Any]], responses=_ERRORS)
    def events(cell_id: CellId, cells: CellsDep) -> list[dict[str, Any]]:
        """The cell's event log, in order."""
        return cells.events(cell_id)

    @app.get("/cells/{cell_id}/next", response_model=NextAction, responses=_ERRORS)
    def next_action(
        cell_id: CellId,
        cells: CellsDep,
        background: BackgroundTasks,
        request: Request,
        budget_s: Annotated[
            float | None,
            Query(
                gt=0,
                le=3600,
                description="wall-clock seconds from the request's arrival to the reply; "
                "the search gets what is left (its max_time_s)",
            ),
        ] = None,
    ) -> dict[str, Any]:
        """The joint action the idle agents should start now, with the alternatives the
        search weighed. Decided once per state: asking again returns the same answer."""
        timing = request.scope.get(_TIMING, {})
        answer, decided = cells.next_action(cell_id, budget_s, timing.get("arrived"))
        if decided is not None:
            timing["replied"] = lambda sent: cells.replied(decided, sent)
        background.add_task(cells.flush_snapshot, cell_id)  # after the reply is sent
        return answer

    @app.get("/cells/{cell_id}/schedule", response_model=ScheduleOut, responses=_ERRORS)
    def schedule(cell_id: CellId, cells: CellsDep) -> dict[str, Any]:
        """The executed, running and planned schedule (the schedule JSON of ``solve``)."""
        return cells.schedule(cell_id)

    @app.get("/cells/{cell_id}/view", response_class=HTMLResponse, responses=_ERRORS)
    def view(cell_id: CellId, cells: CellsDep) -> FileResponse:
        """The cell's live page: Gantt chart, alternatives weighed, event log."""
        cells.get(cell_id)
        return FileResponse(str(STATIC / "view.html"), media_type="text/html")
