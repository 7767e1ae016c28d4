"""Generated requests against the OpenAPI schema (schemathesis): no 5xx, and every answer
matches its documented schema. Bounded in examples so it stays fast."""

from __future__ import annotations

import shutil
import tempfile
from pathlib import Path

import pytest
import schemathesis
from hypothesis import HealthCheck, settings
from schemathesis.checks import not_a_server_error
from schemathesis.specs.openapi.checks import response_schema_conformance
from service_helpers import write_config

from hindsched.service import create_app

_TMP = Path(tempfile.mkdtemp(prefix="hindsched-schema-"))
schema = schemathesis.openapi.from_asgi(
    "/openapi.json", create_app(write_config(_TMP), _TMP / "cells.sqlite")
)


@pytest.fixture(scope="module", autouse=True)
def _cleanup():
    yield
    shutil.rmtree(_TMP, ignore_errors=True)


@schema.parametrize()
@settings(
    max_examples=15,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much],
    derandomize=True,
)
def test_no_generated_request_is_a_server_error(case):
    case.call_and_validate(checks=[not_a_server_error, response_schema_conformance])
