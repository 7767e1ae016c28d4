"""A cell controller's side of the planning service: JSON over HTTP, standard library only.

:class:`Client` talks to a running ``hindsched serve`` over one keep-alive connection
(``get`` and ``post`` with the calling convention of httpx, so FastAPI's test client
can stand in for it). :class:`CellDriver` drives one cell like a cell controller
through a scenario (common random numbers): at every decision epoch it asks for the
next action, posts a ``start`` per assignment, then an ``end`` or ``fail`` per task
ending at the next epoch, as the scenario realizes it — the loop of
:func:`hindsched.core.simulator.simulate`, through the API::

    with Client("http://127.0.0.1:8000") as c:
        cell = create_cell(c, {"domain": {"name": "incapacitated", "seed": 100}})
        run = CellDriver(c, cell, problem, domain, seed=0).run(first_budget_s=2.0, budget_s=0.25)
"""

from __future__ import annotations

import http.client
import json
import time
import urllib.parse
from collections.abc import Mapping
from typing import Any, Protocol

from hindsched.core.domain import Domain, Outcome, Scenario
from hindsched.core.dynamics import Event, apply_action, complete, make_action
from hindsched.core.errors import HindschedError
from hindsched.core.model import Problem
from hindsched.core.simulator import ExecutedTask, RunResult
from hindsched.core.state import State

__all__ = [
    "CellDriver",
    "Client",
    "Response",
    "ServiceError",
    "TransportError",
    "create_cell",
]


class ServiceError(HindschedError):
    """The service refused a request (its status and one-line ``detail``)."""

    def __init__(self, method: str, path: str, status: int, detail: str) -> None:
        super().__init__(f"{method} {path}: {status} {detail}")
        self.status = status
        self.detail = detail


class TransportError(OSError):
    """No answer from the service (not listening, connection lost)."""


class Response:
    """A reply: ``status_code``, ``text`` and :meth:`json`."""

    def __init__(self, status_code: int, text: str) -> None:
        self.status_code = status_code
        self.text = text

    def json(self) -> Any:
        return json.loads(self.text)


class HttpClient(Protocol):
    """What :class:`CellDriver` needs of a client (:class:`Client`, httpx, a test client)."""

    def get(self, url: str, params: Mapping[str, Any] | None = None) -> Any: ...

    def post(self, url: str, json: Any = None) -> Any: ...


class Client:
    """JSON over HTTP to ``base_url`` (``http://host:port``) on one keep-alive connection,
    reconnecting once when the server closed it. Not thread-safe: one per thread."""

    def __init__(self, base_url: str, timeout: float = 120.0) -> None:
        parts = urllib.parse.urlsplit(base_url)
        if parts.scheme != "http" or not parts.hostname:
            raise ValueError(f"Client: an http://host:port address, got {base_url!r}")
        self.host, self.port = parts.hostname, parts.port or 80
        self.timeout = timeout
        self._conn: http.client.HTTPConnection | None = None

    def get(self, url: str, params: Mapping[str, Any] | None = None) -> Response:
        if params:
            url += "?" + urllib.parse.urlencode({k: v for k, v in params.items() if v is not None})
        return self._request("GET", url, None)

    def post(self, url: str, json: Any = None) -> Response:
        return self._request("POST", url, json)

    def _request(self, method: str, url: str, body: Any) -> Response:
        data = None if body is None else json.dumps(body).encode()
        headers = {"Content-Type": "application/json"} if data is not None else {}
        for attempt in (0, 1):
            fresh = self._conn is None
            if self._conn is None:
                self._conn = http.client.HTTPConnection(self.host, self.port, timeout=self.timeout)
            try:
                self._conn.request(method, url, data, headers)
                reply = self._conn.getresponse()
                text = reply.read().decode()
            except (OSError, http.client.HTTPException) as err:
                self.close()
                # a kept connection the server has closed: once more on a new one
                if attempt == 0 and not fresh and not isinstance(err, TimeoutError):
                    continue
                raise TransportError(f"{method} {url}: {err}") from None
            if reply.getheader("connection", "").lower() == "close":
                self.close()
            return Response(reply.status, text)
        raise AssertionError("unreachable")

    def close(self) -> None:
        if self._conn is not None:
            self._conn.close()
            self._conn = None

    def __enter__(self) -> Client:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def _ok(r: Any, method: str, path: str, status: int) -> Any:
    if r.status_code != status:
        try:
            detail = str(r.json().get("detail", r.text))
        except (ValueError, AttributeError):
            detail = r.text
        raise ServiceError(method, path, r.status_code, detail)
    return r.json()


def create_cell(client: HttpClient, body: Mapping[str, Any] | None = None) -> int:
    """A new cell (``POST /cells``); its id."""
    return int(_ok(client.post("/cells", json=dict(body or {})), "POST", "/cells", 201)["id"])


class CellDriver:
    """Runs one scenario through a cell of a service (any :class:`HttpClient`).

    It keeps what the controller saw: ``decisions`` (the answers with assignments),
    ``next_s`` (their latencies, request to reply), ``post_s`` and ``events`` (every
    event posted), and ``result``, the executed run (makespan, schedule)."""

    def __init__(
        self, client: HttpClient, cell: int, problem: Problem, domain: Domain, seed: int
    ) -> None:
        self.client, self.cell, self.domain = client, cell, domain
        self.scenario = Scenario(seed)
        self.state = State.initial(problem)
        self.truth: dict[str, Outcome] = {}
        self.result = RunResult(makespan=0)
        self.decisions: list[dict[str, Any]] = []
        self.events: list[dict[str, Any]] = []
        self.next_s: list[float] = []
        self.post_s: list[float] = []

    def next(self, budget_s: float | None = None) -> dict[str, Any]:
        """``GET /cells/{id}/next`` (with ``budget_s`` when given)."""
        path = f"/cells/{self.cell}/next"
        params = None if budget_s is None else {"budget_s": budget_s}
        began = time.perf_counter()
        r = self.client.get(path, params=params)
        elapsed = time.perf_counter() - began
        decision: dict[str, Any] = _ok(r, "GET", path, 200)
        if decision["assignments"]:
            self.decisions.append(decision)
            self.next_s.append(elapsed)
        return decision

    def post(self, event: dict[str, Any]) -> dict[str, Any]:
        """``POST /cells/{id}/events``; the acknowledgement."""
        path = f"/cells/{self.cell}/events"
        began = time.perf_counter()
        r = self.client.post(path, json=event)
        self.post_s.append(time.perf_counter() - began)
        answer: dict[str, Any] = _ok(r, "POST", path, 201)
        self.events.append(event)
        return answer

    def step(self, budget_s: float | None = None) -> None:
        """One decision (when an agent can start) and the next epoch."""
        decision = self.next(budget_s)
        if decision["assignments"]:
            pairs = [(a["task"], a["agent"]) for a in decision["assignments"]]
            self.state = apply_action(self.state, make_action(pairs))
            for task, agent in pairs:
                self.truth[task] = self.domain.realize(self.state, task, agent, self.scenario)
                self.post({"type": "start", "task": task, "agent": agent, "time": self.state.time})
        ends = {t: s + self.truth[t].duration for t, _, s in self.state.running}
        t_next = min(ends.values())
        events = sorted(
            (Event(t, a, self.truth[t]) for t, a, _ in self.state.running if ends[t] == t_next),
            key=lambda e: e.task,
        )
        for e in events:
            start = self.state.of(e.task).start
            kind = self.state.problem.task(e.task).kind
            self.result.schedule.append(
                ExecutedTask(e.task, e.agent, start, t_next, e.outcome.label, kind)
            )
            event = {"type": "end" if e.outcome.nominal else "fail", "task": e.task}
            event |= {"agent": e.agent, "time": t_next}
            if e.outcome.detail:  # a failed test: the tasks it revealed
                event["failed"] = list(e.outcome.detail)
            self.post(event)
            del self.truth[e.task]
        self.state = complete(self.state, self.domain, t_next, events)

    def run(
        self,
        first_budget_s: float | None = None,
        budget_s: float | None = None,
        max_steps: int = 100_000,
    ) -> RunResult:
        """Until every task is done (the first decision with ``first_budget_s``, the
        others with ``budget_s``); the executed run."""
        for _ in range(max_steps):
            if self.state.is_goal:
                break
            self.step(first_budget_s if not self.decisions else budget_s)
        self.result.makespan = self.state.time
        self.result.final_problem = self.state.problem
        return self.result
