"""What the service tests share: the served config, the server as a process, a checker.

Cells are driven like a cell controller by :class:`hindsched.service.client.CellDriver`
(``Driver`` here), through the test client or over loopback with the package's client.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from hindsched.core.domain import Domain
from hindsched.core.dynamics import apply_action, make_action
from hindsched.core.schedule import Assignment, Schedule, Status, check_schedule
from hindsched.core.scheduling import determinize
from hindsched.core.simulator import check_execution
from hindsched.core.state import State
from hindsched.service.client import CellDriver as Driver
from hindsched.service.client import Client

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

    def client(self) -> Client:
        """The package's client (standard library) on this server."""
        return Client(self.url, timeout=120)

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
