"""Fixtures of the service tests: an app per test on a fresh database."""

from __future__ import annotations

import pytest
from fastapi.testclient import TestClient
from service_helpers import write_config

from hindsched.service import create_app


@pytest.fixture
def config(tmp_path):
    """The served run config (the example cell, a small ``ho``)."""
    return write_config(tmp_path)


@pytest.fixture
def client(tmp_path, config):
    """A test client of a fresh app (lifespan run) on ``tmp_path/cells.sqlite``."""
    with TestClient(create_app(config, tmp_path / "cells.sqlite")) as c:
        yield c
