"""``hindsched serve`` as a process on loopback: kill -9 and restart, several clients at once."""

from __future__ import annotations

import subprocess
import sys
import threading

import pytest
from fastapi.testclient import TestClient
from service_helpers import (
    CELL,
    Driver,
    Server,
    assert_same_decision,
    write_config,
)

from hindsched.core.domain import Domain
from hindsched.core.problem_file import read_problem
from hindsched.service import create_app
from hindsched.service.process import serve_env


@pytest.fixture
def config(tmp_path):
    """The served run config (the example cell, a small ``ho``)."""
    return write_config(tmp_path)


def test_after_kill_9_every_cell_is_back_and_decides_as_without_the_crash(tmp_path, config):
    db = tmp_path / "cells.sqlite"
    problem = read_problem(CELL)
    server = Server(config, db)
    try:
        with server.client() as c:
            cells = [c.post("/cells", json={"seed": s}).json()["id"] for s in (0, 1)]
            drivers = [Driver(c, cell, problem, Domain(), seed=3) for cell in cells]
            for d in drivers:
                for _ in range(3):
                    d.step()
            states = [c.get(f"/cells/{cell}").json() for cell in cells]
            logs = [c.get(f"/cells/{cell}/events").json() for cell in cells]
    finally:
        server.kill()
    server = Server(config, db)
    try:
        with server.client() as c:
            assert [c.get(f"/cells/{cell}").json() for cell in cells] == states
            assert [c.get(f"/cells/{cell}/events").json() for cell in cells] == logs
            after = [c.get(f"/cells/{cell}/next").json() for cell in cells]
    finally:
        server.stop()
    # the same requests on a server that never crashed
    with TestClient(create_app(config, tmp_path / "reference.sqlite")) as c:
        for s, expected in zip((0, 1), after, strict=True):
            cell = c.post("/cells", json={"seed": s}).json()["id"]
            d = Driver(c, cell, problem, Domain(), seed=3)
            for _ in range(3):
                d.step()
            assert_same_decision(c.get(f"/cells/{cell}/next").json(), expected)


def test_several_clients_at_once_and_a_long_plan_blocks_no_other_cell(tmp_path):
    """Four clients drive their own cells to the end while a fifth cell plans at length."""
    config = tmp_path / "serve.yaml"
    config.write_text(
        "domain: {name: incapacitated, assemblies: 2, seed: 1}\n"
        "solver: {name: cpsat, time_limit_s: 30, workers: 1, max_deterministic_time: 2.0}\n"
        "searches: [{name: ho, exploration_calls: 50, exploitation_calls: 100}]\n"
    )
    server = Server(config, tmp_path / "cells.sqlite")
    problem = read_problem(CELL)
    fast = {"problem": _problem_json(), "search": {"name": "reactive"}}
    errors: list[BaseException] = []
    results: dict[int, int] = {}
    try:
        with server.client() as c:
            slow = c.post("/cells", json={}).json()["id"]
        planning = threading.Thread(target=_ask, args=(server, slow, errors), daemon=True)
        planning.start()

        def drive(seed: int) -> None:
            try:
                with server.client() as c:
                    cell = c.post("/cells", json=fast).json()["id"]
                    results[seed] = Driver(c, cell, problem, Domain(), seed).run().makespan
            except BaseException as err:
                errors.append(err)

        clients = [threading.Thread(target=drive, args=(s,)) for s in range(4)]
        for t in clients:
            t.start()
        for t in clients:
            t.join(240)
        assert not errors, errors
        assert sorted(results) == [0, 1, 2, 3] and all(m > 0 for m in results.values())
        # the slow cell's plan was still running while the four cells ran to completion
        assert planning.is_alive()
    finally:
        server.kill()


def _problem_json() -> dict:
    from hindsched.core.problem_file import dump_problem

    return dump_problem(read_problem(CELL))


def _ask(server: Server, cell: int, errors: list[BaseException]) -> None:
    try:
        with server.client() as c:
            c.get(f"/cells/{cell}/next")
    except Exception:
        pass  # the server is killed under it: expected


def _serve(cwd, *args):
    return subprocess.run(
        [sys.executable, "-m", "hindsched", "serve", *map(str, args)],
        capture_output=True,
        text=True,
        env=serve_env(),
        timeout=120,
        cwd=cwd,
    )


def test_serve_refuses_bad_input_in_one_line(tmp_path, config):
    bad_db = tmp_path / "bad.sqlite"
    bad_db.write_text("not a database")
    bad_config = tmp_path / "bad.yaml"
    bad_config.write_text("searches: [{name: nope}]\n")
    cases = [
        (["/nonexistent.yaml"], "no such file"),
        ([bad_config], "nope"),
        ([config, "--db", bad_db], "not a database"),
        ([config, "--port", "70000"], "--port"),
    ]
    for args, words in cases:
        proc = _serve(tmp_path, *args)
        assert proc.returncode == 2, proc.stderr
        lines = proc.stderr.strip().splitlines()
        assert len(lines) == 1 and words in lines[0], proc.stderr
        assert not (tmp_path / "cells.sqlite").exists()  # nothing written
    server = Server(config, tmp_path / "cells.sqlite")
    try:
        port = server.url.rsplit(":", 1)[1]
        proc = _serve(tmp_path, config, "--port", port, "--db", tmp_path / "other.sqlite")
        assert proc.returncode == 2 and "cannot listen" in proc.stderr, proc.stderr
        assert not (tmp_path / "other.sqlite").exists()
    finally:
        server.stop()
