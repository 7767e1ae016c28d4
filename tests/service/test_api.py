"""The service's API through the test client: cells, events, next actions, refusals."""

from __future__ import annotations

import pickle
import sqlite3

import pytest
from fastapi.testclient import TestClient
from service_helpers import (
    CELL,
    Driver,
    assert_same_decision,
    check_execution,
    check_planned,
    executed,
    plugin,
    write_config,
)

from hindsched.core.domain import Domain, Scenario
from hindsched.core.dynamics import check_action, make_action
from hindsched.core.plugins import get_plugin
from hindsched.core.problem_file import dump_problem, read_problem
from hindsched.core.simulator import simulate
from hindsched.core.state import State
from hindsched.service import create_app
from hindsched.service.cells import code_version
from hindsched.service.events import apply_event
from hindsched.service.models import EventIn

SOLVER = {"name": "cpsat", "time_limit_s": 5, "workers": 1, "max_deterministic_time": 0.3}
HO = {"name": "ho", "exploration_calls": 2, "exploitation_calls": 4}


@pytest.fixture
def config(tmp_path):
    """The served run config (the example cell, a small ``ho``)."""
    return write_config(tmp_path)


@pytest.fixture
def client(tmp_path, config):
    """A test client of a fresh app (lifespan run) on ``tmp_path/cells.sqlite``."""
    with TestClient(create_app(config, tmp_path / "cells.sqlite")) as c:
        yield c


def new_cell(client, **body):
    r = client.post("/cells", json=body)
    assert r.status_code == 201, r.text
    return r.json()["id"]


def test_a_cell_from_the_served_config_answers_a_valid_first_action(client):
    cell = new_cell(client)
    state = client.get(f"/cells/{cell}").json()
    assert state["time"] == 0 and state["done"] == [] and state["running"] == []
    assert state["search"] == "ho" and state["solver"] == "cpsat"
    nxt = client.get(f"/cells/{cell}/next").json()
    assert nxt["time"] == 0 and nxt["seq"] == 0 and nxt["assignments"]
    problem = read_problem(CELL)
    pairs = [(a["task"], a["agent"]) for a in nxt["assignments"]]
    check_action(State.initial(problem), make_action(pairs))  # raises if invalid
    assert nxt["alternatives"][0]["expected_makespan"] == pytest.approx(nxt["expected_makespan"])
    # asked again, the same decision (taken once per state)
    assert client.get(f"/cells/{cell}/next").json() == nxt


def test_the_planned_schedule_is_valid_and_starts_with_the_decision(client):
    cell = new_cell(client)
    nxt = client.get(f"/cells/{cell}/next").json()
    schedule = client.get(f"/cells/{cell}/schedule").json()
    planned_now = {
        (r["task"], r["agent"])
        for r in schedule["assignments"]
        if r["phase"] == "planned" and r["start"] == 0
    }
    assert {(a["task"], a["agent"]) for a in nxt["assignments"]} <= planned_now
    problem = read_problem(CELL)
    assert check_planned(schedule, State.initial(problem), Domain()) == []
    assert schedule["makespan"] == max(r["end"] for r in schedule["assignments"])


@pytest.mark.parametrize("search", [{"name": "reactive"}, HO])
def test_a_run_through_the_api_is_the_simulators_run(client, search):
    """Same problem, search, seed and scenario: the service decides as the simulator does
    (ho keeps its tree between decisions in both)."""
    problem = read_problem(CELL)
    domain = Domain()
    for seed in (1, 4):
        cell = new_cell(client, problem=dump_problem(problem), search=search, solver=SOLVER)
        ours = Driver(client, cell, problem, domain, seed).run()
        assert check_execution(ours) == []
        theirs = simulate(
            problem, Domain(), plugin("search", search), plugin("solver", SOLVER), Scenario(seed)
        )
        assert executed(ours) == executed(theirs)
        state = client.get(f"/cells/{cell}").json()
        assert state["complete"] and state["time"] == theirs.makespan
        done = client.get(f"/cells/{cell}/next").json()
        assert done["assignments"] == [] and done["reason"] == "every task is done"


def test_a_failed_test_names_its_culprits_and_runs_as_in_the_simulator(client):
    """failure_testing: a test can fail in several ways; the fail event names the tasks it
    revealed (``failed``), and the rework follows as in the simulator."""
    spec = {"name": "failure_testing", "assemblies": 1, "tasks": 12, "seed": 2}
    domain = plugin("domain", spec)
    problem = domain.generate()
    solver = plugin("solver", SOLVER)
    seed = next(
        s
        for s in range(50)
        if simulate(
            problem, domain, get_plugin("search", "reactive")(), solver, Scenario(s)
        ).failures
    )
    theirs = simulate(problem, domain, get_plugin("search", "reactive")(), solver, Scenario(seed))
    cell = new_cell(client, domain=spec, search={"name": "reactive"}, solver=SOLVER)
    ours = Driver(client, cell, problem, domain, seed).run()
    assert check_execution(ours) == []
    assert executed(ours) == executed(theirs)
    fails = [e for e in client.get(f"/cells/{cell}/events").json() if e["type"] == "fail"]
    assert fails and all(e["failed"] for e in fails)


def test_a_fail_that_could_be_several_contingencies_must_name_them(client):
    spec = {"name": "failure_testing", "assemblies": 1, "tasks": 12, "seed": 2}
    cell = new_cell(client, domain=spec, search={"name": "reactive"})
    domain = plugin("domain", spec)
    state = State.initial(domain.generate())

    def post(**event):
        r = client.post(f"/cells/{cell}/events", json=event)
        return r.status_code, r.json()

    while True:  # one task at a time, in order, up to a test covering two or more
        task = state.ready[0]
        t = state.problem.task(task)
        agent = next(iter(t.durations))
        if t.kind == "test" and len(t.attrs.get("covers", ())) >= 2:
            break
        for kind, at in (("start", state.time), ("end", state.time + t.durations[agent])):
            assert post(type=kind, task=task, agent=agent, time=at)[0] == 201
            state = apply_event(state, EventIn(type=kind, task=task, agent=agent, time=at), domain)
    covers = list(t.attrs["covers"])
    now = state.time
    assert post(type="start", task=task, agent=agent, time=now)[0] == 201
    status, body = post(type="fail", task=task, agent=agent, time=now + 5)
    assert status == 422 and "name the failed tasks" in body["detail"]
    status, body = post(type="fail", task=task, agent=agent, time=now + 5, failed=["zz"])
    assert status == 422 and "no contingency" in body["detail"]
    status, body = post(type="fail", task=task, agent=agent, time=now + 5, failed=covers[:1])
    assert status == 201 and f"{task}/rework" in body["added_tasks"]


def test_a_failure_adds_contingency_tasks_shown_in_the_schedule(client):
    cell = new_cell(client)
    post = lambda e: client.post(f"/cells/{cell}/events", json=e)  # noqa: E731
    assert post({"type": "start", "task": "battery.pick", "agent": "R2", "time": 0}).status_code
    post({"type": "end", "task": "battery.pick", "agent": "R2", "time": 8})
    post({"type": "start", "task": "battery.insert", "agent": "R2", "time": 8})
    r = post({"type": "fail", "task": "battery.insert", "agent": "R2", "time": 22})
    assert r.status_code == 201 and r.json()["added_tasks"] == ["battery.insert/redo"]
    state = client.get(f"/cells/{cell}").json()
    assert {"task": "battery.insert", "agent": "R2", "start": 8, "end": 22} | {
        "outcome": "failure"
    } in state["done"]
    assert "battery.insert/redo" in state["ready"]
    rows = {r["task"]: r for r in client.get(f"/cells/{cell}/schedule").json()["assignments"]}
    assert rows["battery.insert"]["outcome"] == "failure"
    assert rows["battery.insert/redo"]["contingency"] and rows["battery.insert/redo"]["phase"]


def test_a_cell_from_a_domain_with_its_own_search(client):
    cell = new_cell(
        client,
        domain={"name": "incapacitated", "assemblies": 1, "seed": 3},
        search={"name": "reactive"},
        seed=5,
    )
    state = client.get(f"/cells/{cell}").json()
    assert state["search"] == "reactive" and len(state["pending"]) == 26
    assert client.get("/cells").json()[-1]["id"] == cell


@pytest.mark.parametrize(
    ("body", "status", "words"),
    [
        ({"search": {"name": "nope"}}, 422, "nope"),
        ({"search": {"name": "ho", "exploration_calls": -1}}, 422, "exploration_calls"),
        ({"solver": {"name": "cpsat", "bogus": 1}}, 422, "bogus"),
        ({"domain": {"name": "incapacitated", "tasks": 1000}}, 422, ""),
        ({"problem": {"agents": [], "tasks": []}}, 422, "agents"),
        (
            {"problem": {"agents": [{"id": "R"}], "tasks": [{"id": "a", "durations": {"X": 1}}]}},
            422,
            "X",
        ),
        ({"unknown": 1}, 422, "unknown"),
    ],
)
def test_a_bad_cell_is_refused_in_one_line_and_not_stored(client, body, status, words):
    r = client.post("/cells", json=body)
    assert r.status_code == status, r.text
    detail = r.json()["detail"]
    assert isinstance(detail, str) and "\n" not in detail and words in detail
    assert client.get("/cells").json() == []


BAD_EVENTS = [
    ({"type": "start", "task": "nope", "agent": "R1", "time": 0}, 422, "unknown task"),
    ({"type": "start", "task": "frame.place", "agent": "R9", "time": 0}, 422, "unknown agent"),
    ({"type": "start", "task": "harness.route", "agent": "R1", "time": 5}, 422, "cannot do"),
    ({"type": "start", "task": "panel.glue", "agent": "R1", "time": 5}, 409, "already runs"),
    ({"type": "start", "task": "frame.place", "agent": "H1", "time": 5}, 409, "already runs"),
    ({"type": "start", "task": "merge", "agent": "R2", "time": 5}, 409, "predecessor"),
    ({"type": "end", "task": "frame.place", "agent": "R1", "time": 2}, 409, "before"),
    ({"type": "end", "task": "panel.glue", "agent": "R1", "time": 9}, 409, "not started"),
    ({"type": "end", "task": "frame.place", "agent": "R2", "time": 9}, 409, "runs on R1"),
    ({"type": "end", "task": "frame.place", "agent": "R1", "time": -1}, 422, "time"),
    ({"type": "begin", "task": "frame.place", "agent": "R1", "time": 9}, 422, "type"),
    ({"type": "end", "task": "frame.place", "agent": "R1"}, 422, "time"),
    ({"type": "end", "task": "frame.place", "agent": "R1", "time": 9, "x": 1}, 422, "unknown"),
    ({"type": "end", "task": "frame.place", "agent": "R1", "time": 9, "failed": []}, 422, "fail"),
]


@pytest.mark.parametrize(("event", "status", "words"), BAD_EVENTS)
def test_a_contradicting_event_is_refused_and_changes_nothing(client, event, status, words):
    cell = new_cell(client)
    ok = client.post(
        f"/cells/{cell}/events",
        json={"type": "start", "task": "frame.place", "agent": "R1", "time": 4},
    )
    assert ok.status_code == 201
    before = client.get(f"/cells/{cell}").json()
    r = client.post(f"/cells/{cell}/events", json=event)
    assert r.status_code == status, r.text
    detail = r.json()["detail"]
    assert isinstance(detail, str) and "\n" not in detail and words in detail, detail
    assert client.get(f"/cells/{cell}").json() == before
    assert len(client.get(f"/cells/{cell}/events").json()) == 1


def test_malformed_json_and_unknown_cells_are_4xx(client):
    cell = new_cell(client)
    r = client.post(
        f"/cells/{cell}/events",
        content=b'{"type": "start",',
        headers={"content-type": "application/json"},
    )
    assert r.status_code == 422 and "JSON" in r.json()["detail"]
    for method, path in [
        ("get", "/cells/99"),
        ("get", "/cells/99/next"),
        ("get", "/cells/99/schedule"),
        ("get", "/cells/99/view"),
        ("get", "/cells/99/events"),
        ("post", "/cells/99/events"),
    ]:
        kwargs = {"json": {"type": "start", "task": "a", "agent": "b", "time": 0}}
        r = getattr(client, method)(path, **(kwargs if method == "post" else {}))
        assert r.status_code == 404 and r.json()["detail"] == "no cell 99"
    assert client.get("/cells/x").status_code == 422
    assert client.get(f"/cells/{cell}/next?budget_s=-1").status_code == 422


@pytest.mark.parametrize("lost", [False, True, "old", "other"])
def test_a_restarted_app_has_every_cell_and_decides_as_the_running_one(tmp_path, config, lost):
    """Events are replayed and the search's snapshot restored: after a restart the next
    decision equals the one an uninterrupted server gives (ho keeps its tree). ``lost``:
    the server died before writing its last snapshot; the decisions after the one before
    are taken again. ``old``: the snapshot is in the format of an older version (no code
    hash, ``ho``'s planner a bare field), ``other``: of other code: not restored, every
    decision is taken again."""

    def drive(client, cell, upto):
        d = Driver(client, cell, read_problem(CELL), Domain(), seed=2)
        for _ in range(upto):
            d.step()
        return d

    with TestClient(create_app(config, tmp_path / "a.sqlite")) as c:
        cell = new_cell(c)
        drive(c, cell, 3)
        reference_state = c.get(f"/cells/{cell}").json()
        reference = c.get(f"/cells/{cell}/next").json()
    with TestClient(create_app(config, tmp_path / "b.sqlite")) as c:
        cell = new_cell(c)
        drive(c, cell, 3)
        before = c.get(f"/cells/{cell}").json()
        events = c.get(f"/cells/{cell}/events").json()
    if lost is True:
        with sqlite3.connect(tmp_path / "b.sqlite") as db:
            (seq,) = db.execute("SELECT seq FROM snapshots").fetchone()
            assert seq == before["last_decision"]["seq"] and seq > 0
            db.execute("DELETE FROM snapshots")  # died before any snapshot was written
    if lost in ("old", "other"):
        with sqlite3.connect(tmp_path / "b.sqlite") as db:
            (blob,) = db.execute("SELECT blob FROM snapshots").fetchone()
            version, domain, solver, search = pickle.loads(blob)
            assert version == code_version()
            search._planner = search._planner.planner  # as older versions kept it
            old = (domain, solver, search) if lost == "old" else ("0" * 16, domain, solver, search)
            db.execute("UPDATE snapshots SET blob = ?", (pickle.dumps(old),))
    with TestClient(create_app(config, tmp_path / "b.sqlite")) as c:
        assert c.get(f"/cells/{cell}").json() == before
        strip = lambda s: {k: v for k, v in s.items() if k != "last_decision"}  # noqa: E731
        assert strip(before) == strip(reference_state)
        assert c.get(f"/cells/{cell}/events").json() == events
        again = c.get(f"/cells/{cell}/next").json()
    assert_same_decision(again, reference)


def test_alternatives_a_search_reports_are_answered_best_first():
    """The convention searches share: ``Decision.stats["alternatives"]``."""
    from hindsched.core.search import Decision
    from hindsched.service.views import decision_record

    state = State.initial(read_problem(CELL))
    weighed = [
        {"action": [["frame.place", "R1"], ["battery.pick", "H1"]], "expected_makespan": 90.5},
        {"action": [["frame.place", "H1"]], "expected_makespan": 97.0},
    ]
    decision = Decision(
        (("battery.pick", "H1"), ("frame.place", "R1")), 90.5, {"alternatives": weighed, "n": 3}
    )
    record = decision_record(decision, state, 0, 0.5)
    assert record["alternatives"] == [
        {
            "assignments": [
                {"task": "frame.place", "agent": "R1"},
                {"task": "battery.pick", "agent": "H1"},
            ],
            "expected_makespan": 90.5,
        },
        {"assignments": [{"task": "frame.place", "agent": "H1"}], "expected_makespan": 97.0},
    ]
    assert record["stats"] == {"n": 3} and record["budget_s"] == 0.5
    alone = decision_record(Decision((("frame.place", "R1"),), 95.0), state, 0, None)
    assert alone["alternatives"] == [
        {"assignments": [{"task": "frame.place", "agent": "R1"}], "expected_makespan": 95.0}
    ]
