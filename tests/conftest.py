"""Shared fixtures: small problems, and a ``solver`` argument over every registered solver."""

from __future__ import annotations

import signal
import subprocess
import time
from collections.abc import Callable
from pathlib import Path

import pytest

from hindsched.core.htn import Leaf, Par, Seq
from hindsched.core.model import Agent, Problem, Task
from hindsched.core.plugins import registry
from hindsched.core.schedule import Schedule, check_schedule
from hindsched.core.scheduling import SchedulingProblem

FJSP_DIR = Path(__file__).resolve().parent / "data" / "fjsp"  # a copy: tests run from any clone
DATA = Path(__file__).resolve().parent / "data"


def _default_sigint() -> None:
    # a shell starts background jobs with SIGINT ignored, which the child would inherit
    # (and then not stop): the child gets the default disposition, so Python raises
    # KeyboardInterrupt
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def interrupt_when(
    cmd: list[str], ready: Callable[[], bool], how: int, wait_s: float = 120
) -> tuple[int, str]:
    """Run ``cmd`` as a child, send it ``how`` once ``ready()`` holds (checked every 10 ms,
    for at most ``wait_s``), and return its exit status and stderr. Fails the test if the
    child ended before it could be interrupted."""
    proc = subprocess.Popen(
        cmd,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
        preexec_fn=_default_sigint,
    )
    deadline = time.monotonic() + wait_s
    while time.monotonic() < deadline and proc.poll() is None and not ready():
        time.sleep(0.01)
    if proc.poll() is not None:
        pytest.fail(f"{' '.join(map(str, cmd[2:4]))} ended before it could be interrupted")
    proc.send_signal(how)
    _, err = proc.communicate(timeout=120)
    return proc.returncode, err


# fast settings per solver for the small test problems; a third-party solver gets its defaults
SOLVER_TEST_OPTIONS: dict[str, dict[str, object]] = {
    "cpsat": {"time_limit_s": 20.0, "workers": 1},
    "highs": {"time_limit_s": 20.0, "threads": 1},
    "pyomo": {"time_limit_s": 20.0, "threads": 1},
}


def solver_names() -> list[str]:
    """Every registered solver whose backend is installed."""
    return sorted(name for name, info in registry()["solver"].items() if info.cls.available())


def pytest_generate_tests(metafunc: pytest.Metafunc) -> None:
    if "solver_name" in metafunc.fixturenames:
        metafunc.parametrize("solver_name", solver_names())


@pytest.fixture
def solver(solver_name: str):
    """An instance of each registered solver (parametrised)."""
    cls = registry()["solver"][solver_name].cls
    return cls(SOLVER_TEST_OPTIONS.get(solver_name, {}))


def assert_valid(problem: SchedulingProblem, schedule: Schedule) -> None:
    """Every schedule a test produces goes through the checker."""
    assert schedule.has_solution, schedule.status
    errors = check_schedule(problem, schedule)
    assert not errors, errors


def two_robot_problem() -> Problem:
    """Two robots and a human; a small HTN with sequence and parallel nodes."""
    agents = (Agent("R1"), Agent("R2"), Agent("H1", "human"))
    tasks = (
        Task("a", {"R1": 4, "H1": 6}),
        Task("b", {"R2": 3, "H1": 5}, failure={"R2": 0.2}),
        Task("c", {"R1": 2, "R2": 2}),
        Task("d", {"H1": 5}),
        Task("e", {"R1": 3, "R2": 4, "H1": 4}),
    )
    htn = Seq((Par((Leaf("a"), Leaf("b"))), Leaf("c"), Par((Leaf("d"), Leaf("e")))))
    return Problem("tiny", agents, tasks, htn)


@pytest.fixture
def tiny() -> Problem:
    return two_robot_problem()
