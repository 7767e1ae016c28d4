"""Driving a service cell like a cell controller, against a scenario (common random numbers).

The controller asks for the next action, posts a start per assignment, and, at
the next end the scenario gives, posts an end or a fail per task ending then:
the loop of :func:`hindsched.core.simulator.simulate`, through the API.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from hindsched.core.domain import Domain, Outcome, Scenario
from hindsched.core.dynamics import Event, apply_action, complete, make_action
from hindsched.core.schedule import Assignment, Schedule, Status, check_schedule
from hindsched.core.scheduling import determinize
from hindsched.core.simulator import ExecutedTask, RunResult, check_execution
from hindsched.core.state import State

ROOT = Path(__file__).resolve().parents[2]
CELL = ROOT / "examples" / "cell.yaml"

CONFIG = """\
problem: CELL
solver: {name: cpsat, time_limit_s: 5, workers: 1, max_deterministic_time: 0.3}
searches:
  - {name: ho, exploration_calls: 2, exploitation_calls: 4}
"""


def write_config(tmp_path: Path, text: str = CONFIG) -> Path:
    """A run config in ``tmp_path`` naming the bundled example cell."""
    path = tmp_path / "serve.yaml"
    path.write_text(text.replace("CELL", str(CELL)))
    return path


class Driver:
    """Runs one scenario through a cell of a service (any client with get/post)."""

    def __init__(self, client: Any, cell: int, problem: Any, domain: Domain, seed: int) -> None:
        self.client, self.cell, self.domain = client, cell, domain
        self.scenario = Scenario(seed)
        self.state = State.initial(problem)
        self.truth: dict[str, Outcome] = {}
        self.result = RunResult(makespan=0)
        self.decisions: list[dict[str, Any]] = []

    def post(self, event: dict[str, Any]) -> dict[str, Any]:
        r = self.client.post(f"/cells/{self.cell}/events", json=event)
        assert r.status_code == 201, r.text
        return r.json()

    def step(self) -> None:
        """One decision (when an agent can start) and the next epoch."""
        r = self.client.get(f"/cells/{self.cell}/next")
        assert r.status_code == 200, r.text
        decision = r.json()
        if decision["assignments"]:
            self.decisions.append(decision)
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

    def run(self, max_steps: int = 500) -> RunResult:
        """Until every task is done; the executed run."""
        for _ in range(max_steps):
            if self.state.is_goal:
                break
            self.step()
        self.result.makespan = self.state.time
        self.result.final_problem = self.state.problem
        return self.result


def check_planned(schedule: dict[str, Any], state: State, domain: Domain) -> list[str]:
    """The checker's verdict on the running and planned part of a ``/schedule`` answer, as a
    schedule of the determinized problem from ``state`` with the planned first moves started."""
    t0 = schedule["time"]
    rows = [r for r in schedule["assignments"] if r["phase"] != "done"]
    first = [(r["task"], r["agent"]) for r in rows if r["phase"] == "planned" and r["start"] == t0]
    started = {t for t, _ in first}
    decided = [(t, a) for t, a in first if state.of(t).phase.name == "PENDING" and t in started]
    s = apply_action(state, make_action(decided)) if decided else state
    assignments = [Assignment(r["task"], r["agent"], r["start"] - t0, r["end"] - t0) for r in rows]
    sched = Schedule.from_assignments(Status.FEASIBLE, assignments)
    return check_schedule(determinize(s, domain), sched)


__all__ = [
    "CELL",
    "CONFIG",
    "ROOT",
    "Driver",
    "Server",
    "check_execution",
    "check_planned",
    "write_config",
]


class Server:
    """``hindsched serve`` as a process on 127.0.0.1 (a free port), for crash, load and
    browser tests; stopped by :meth:`kill` (SIGKILL) or :meth:`stop`."""

    def __init__(self, config: Path, db: Path, startup_s: float = 60.0) -> None:
        import os
        import subprocess
        import sys
        import time

        env = {**os.environ, "PYTHONPATH": str(ROOT / "src")}
        args = ["serve", str(config), "--port", "0", "--db", str(db), "--log-level", "warning"]
        self.proc = subprocess.Popen(
            [sys.executable, "-m", "hindsched", *args],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
            env=env,
        )
        began = time.monotonic()
        assert self.proc.stdout is not None
        line = self.proc.stdout.readline()  # the address line, printed once bound
        if "http://" not in line:
            self.proc.kill()
            raise AssertionError(f"server did not start: {line!r} {self.proc.stderr.read()}")
        self.url = line.split("http://", 1)[1].split()[0]
        self.url = "http://" + self.url
        self.started_s = time.monotonic() - began

    def client(self) -> Any:
        import httpx

        return httpx.Client(base_url=self.url, timeout=120)

    def kill(self) -> None:
        """``kill -9``."""
        self.proc.kill()
        self.proc.wait(30)
        self._close()

    def stop(self) -> None:
        """Ctrl-C: a graceful stop."""
        import signal

        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGINT)
            try:
                self.proc.wait(20)
            except Exception:
                self.proc.kill()
                self.proc.wait(10)
        self._close()

    def _close(self) -> None:
        for stream in (self.proc.stdout, self.proc.stderr):
            if stream is not None:
                stream.close()
