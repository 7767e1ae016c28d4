"""Fixtures the service tests share: the served run config and an app on a fresh database."""

from __future__ import annotations

import pytest
from service_helpers import write_config

from hindsched.service import create_app


@pytest.fixture
def config(tmp_path):
    """The served run config (the example cell, a small ``ho``)."""
    return write_config(tmp_path)


@pytest.fixture
def app(tmp_path, config):
    """An app on ``tmp_path/cells.sqlite`` (its lifespan runs in a test client)."""
    return create_app(config, tmp_path / "cells.sqlite")
