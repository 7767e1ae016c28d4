"""``hindsched plan CONFIG --budget S`` (issue 13): every search gets S seconds."""

from __future__ import annotations

import json
import subprocess
import sys
import time

import pytest

from hindsched.cli import main
from hindsched.core.dynamics import apply_action, make_action
from hindsched.core.hookspecs import hookimpl
from hindsched.core.plugins import get_plugin, plugin_manager
from hindsched.core.search import Search
from hindsched.core.state import State

CONFIG = """\
domain: {name: incapacitated, assemblies: 1, seed: 100}
solver: {name: cpsat, time_limit_s: 60, workers: 1}
searches:
  - {name: reactive}
  - {name: mcts, iterations: 1000000}
  - {name: ho, exploration_calls: 20, exploitation_calls: 40}
"""
"""Unbounded, mcts alone would run for hours and ho for a minute or more."""


def run(*args):
    return subprocess.run(
        [sys.executable, "-m", "hindsched", *map(str, args)], capture_output=True, text=True
    )


def test_plan_within_a_budget_returns_valid_actions_in_time(tmp_path):
    config = tmp_path / "run.yaml"
    config.write_text(CONFIG)
    began = time.perf_counter()
    proc = run("plan", config, "--budget", "1")
    elapsed = time.perf_counter() - began
    assert proc.returncode == 0, proc.stderr
    # generous: interpreter start, three searches, a loaded machine
    assert elapsed < 120
    out = json.loads(proc.stdout)
    root = State.initial(get_plugin("domain", "incapacitated")({"seed": 100}).generate())
    for label, decision in out["searches"].items():
        action = make_action([(a["task"], a["agent"]) for a in decision["action"]])
        assert action, label
        apply_action(root, action)  # raises on a task not ready or an agent not idle
    assert out["searches"]["mcts"]["wall_time_s"] < 30  # stopped by the budget
    stats = out["searches"]["reactive"]["stats"]
    assert stats["budget_s"] == 1.0 and stats["unexplored"] in (0, 1)
    assert 0 <= stats["used_s"] < 30


@pytest.mark.parametrize("budget", ["0", "-2", "soon"])
def test_a_budget_that_is_not_positive_is_exit_2(tmp_path, budget):
    config = tmp_path / "run.yaml"
    config.write_text(CONFIG)
    proc = run("plan", config, "--budget", budget)
    assert proc.returncode == 2 and proc.stdout == ""
    assert len(proc.stderr.strip().splitlines()) == 1 and "Traceback" not in proc.stderr


class _NoBudget(Search):
    """A third-party search that cannot keep a wall-clock budget."""

    name = "no-budget"

    def decide(self, state, domain, solver):
        raise AssertionError("a search that cannot keep the budget must not run")


class _NoBudgetPlugin:
    @hookimpl
    def register_searches(self, register):
        register(_NoBudget)


def test_a_search_without_max_time_s_refuses_the_budget(tmp_path, capsys):
    config = tmp_path / "run.yaml"
    config.write_text(CONFIG.replace("{name: mcts, iterations: 1000000}", "{name: no-budget}"))
    out = tmp_path / "plan.json"
    pm = plugin_manager()
    pm.register(_NoBudgetPlugin(), "no-budget-plugin")
    try:
        assert main(["plan", str(config), "--budget", "1", "--output", str(out)]) == 2
    finally:
        pm.unregister(name="no-budget-plugin")
    err = capsys.readouterr().err
    assert "no-budget" in err and "max_time_s" in err and not out.exists()
