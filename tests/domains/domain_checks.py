"""The domain checks now live in :mod:`hindsched.testing` (public, for plugin authors too);
this module re-exports them for the built-in domain tests."""

from __future__ import annotations

from hindsched.testing import (
    check_domain,
    check_run,
    expected_draw_failure,
    failure_duration,
    lowest_groups,
    run_checked,
    same_run,
    sequential_groups,
)

__all__ = [
    "check_domain",
    "check_run",
    "expected_draw_failure",
    "failure_duration",
    "lowest_groups",
    "run_checked",
    "same_run",
    "sequential_groups",
]
