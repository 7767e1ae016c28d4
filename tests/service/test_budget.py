"""A ``next`` request's budget counts from its arrival: the search gets what is left, less the
measured allowance for the work after it; and the package's client. No timing is asserted:
the request's own work is made long on purpose (a sleep), and what the search received is
checked."""

from __future__ import annotations

import socket
import time

import pytest
from fastapi.testclient import TestClient
from service_helpers import check_first_answer, write_config

from hindsched.service import create_app
from hindsched.service.budget import MIN_SEARCH_S, Lateness
from hindsched.service.cells import Cells
from hindsched.service.client import Client, ServiceError, TransportError, create_cell


@pytest.fixture
def app(tmp_path):
    return create_app(write_config(tmp_path), tmp_path / "cells.sqlite")


def _slow_bookkeeping(monkeypatch, seconds: float) -> None:
    """The request's work before its search (storing the previous snapshot) takes this long."""
    flush = Cells._flush

    def slow(self, cell):
        time.sleep(seconds)
        flush(self, cell)

    monkeypatch.setattr(Cells, "_flush", slow)


def test_the_search_gets_what_is_left_of_the_requests_budget(app, monkeypatch):
    with TestClient(app) as c:
        cell = create_cell(c)
        lateness = app.state.cells.lateness
        assert lateness.samples == ()
        _slow_bookkeeping(monkeypatch, 0.2)
        nxt = c.get(f"/cells/{cell}/next", params={"budget_s": 1.0}).json()
        assert nxt["budget_s"] == 1.0
        given = nxt["search_budget_s"]
        # at least the 0.2 s spent, and the allowance before any measurement, were kept back
        assert MIN_SEARCH_S < given <= 1.0 - 0.2 - lateness.initial_s
        assert nxt["stats"]["budget_s"] == given  # what the search had as its max_time_s
        # the reply's tail was measured once it was sent, and is the allowance now
        (late,) = lateness.samples
        assert late > 0 and lateness.allowance() == late
        # a stored answer takes no search: nothing more measured
        assert c.get(f"/cells/{cell}/next", params={"budget_s": 1.0}).json() == nxt
        assert len(lateness.samples) == 1


def test_a_request_spent_before_its_search_still_gets_a_valid_action(app, monkeypatch):
    with TestClient(app) as c:
        cell = create_cell(c)
        _slow_bookkeeping(monkeypatch, 0.3)
        nxt = c.get(f"/cells/{cell}/next", params={"budget_s": 0.1}).json()
        assert nxt["search_budget_s"] == MIN_SEARCH_S
        check_first_answer(c, cell, nxt)


def test_a_static_hedge_cells_first_decision_trains_within_the_budget(app, monkeypatch):
    from hindsched.searches import hedge

    hedge._CHOSEN.clear()
    readings = iter(range(10**6))  # each reading of the training's clock a second later
    monkeypatch.setattr(hedge, "_clock", lambda: float(next(readings)))
    with TestClient(app) as c:
        cell = create_cell(c, {"search": {"name": "static-hedge", "training_scenarios": 3}})
        nxt = c.get(f"/cells/{cell}/next", params={"budget_s": 1.0}).json()
        stats = nxt["stats"]
        assert stats["trained"] and stats["training_cut"] and stats["hedge"] == []
        assert stats["budget_s"] == nxt["search_budget_s"]
        check_first_answer(c, cell, nxt)


def test_garbage_collection_waits_for_a_budgeted_searchs_reply(app, monkeypatch):
    """No automatic collection inside a budgeted search (a full one took up to 0.4 s);
    it runs again once the reply is out. Without a budget nothing changes."""
    import gc

    from hindsched.searches.ho import HindsightOptimization

    during: list[bool] = []
    decide = HindsightOptimization.decide

    def spy(self, state, domain, solver):
        during.append(gc.isenabled())
        return decide(self, state, domain, solver)

    monkeypatch.setattr(HindsightOptimization, "decide", spy)
    assert gc.isenabled()
    with TestClient(app) as c:
        budgeted, free = create_cell(c), create_cell(c)
        c.get(f"/cells/{budgeted}/next", params={"budget_s": 1.0})
        assert gc.isenabled()  # the test client has run the reply's background work
        c.get(f"/cells/{free}/next")
    assert during == [False, True]
    assert gc.isenabled()


def test_without_a_budget_the_search_has_none(app):
    with TestClient(app) as c:
        cell = create_cell(c)
        nxt = c.get(f"/cells/{cell}/next").json()
        assert nxt["budget_s"] is None and nxt["search_budget_s"] is None
        assert nxt["stats"]["budget_s"] is None
        assert app.state.cells.lateness.samples == ()


def test_the_allowance_is_the_largest_recent_tail():
    lateness = Lateness(initial_s=0.05, window=3)
    assert lateness.allowance() == 0.05  # nothing measured yet
    lateness.observe(search_end=10.0, sent=10.01)
    assert lateness.allowance() == pytest.approx(0.01)
    lateness.observe(search_end=20.0, sent=20.12)
    assert lateness.allowance() == pytest.approx(0.12)
    for t in (30.0, 40.0, 50.0):  # the long tail leaves the window
        lateness.observe(search_end=t, sent=t + 0.02)
    assert lateness.allowance() == pytest.approx(0.02)
    assert lateness.search_budget(0.25, 0.03) == pytest.approx(0.2)
    assert lateness.search_budget(0.25, 0.5) == MIN_SEARCH_S


def test_the_client_reports_refusals_and_a_missing_server_in_one_line(app):
    with TestClient(app) as c, pytest.raises(ServiceError) as refused:
        create_cell(c, {"search": {"name": "nope"}})
    assert refused.value.status == 422 and "nope" in str(refused.value)
    assert "\n" not in str(refused.value)
    with socket.socket() as s:  # a port nobody listens on
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    with Client(f"http://127.0.0.1:{port}", timeout=5) as client, pytest.raises(TransportError):
        client.get("/cells")
    with pytest.raises(ValueError):
        Client("127.0.0.1:8000")
