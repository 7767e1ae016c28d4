"""A ``solver:`` per search entry (issue 11.3): run configs, plan, experiments."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from hindsched import runs
from hindsched.core.config import load_run_config
from hindsched.core.errors import ConfigError
from hindsched.experiments.config import load_experiment
from hindsched.experiments.runner import run_experiment
from hindsched.experiments.specs import expand

ROOT = Path(__file__).resolve().parents[2]
CELL = ROOT / "examples" / "cell.yaml"

RUN = f"""\
problem: {CELL}
solver: {{name: cpsat, time_limit_s: 5, workers: 1, max_deterministic_time: 0.5}}
searches:
  - {{name: reactive}}
  - {{name: reactive, label: r-milp, solver: {{name: highs, time_limit_s: 10}}}}
"""

EXPERIMENT = f"""\
name: r-milp
solver: {{name: cpsat, time_limit_s: 5, workers: 1, max_deterministic_time: 0.5}}
cases: [{{label: cell, problem: {CELL}}}]
searches:
  - {{name: reactive}}
  - {{name: reactive, label: r-milp, solver: {{name: highs, time_limit_s: 10}}}}
runs: 2
seed: 1
proposed: reactive
gantt: []
"""


def write(tmp_path, text, name="run.yaml"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_a_search_entry_may_carry_its_own_solver(tmp_path):
    loaded = load_run_config(write(tmp_path, RUN))
    plain, milp = loaded.searches
    assert plain.solver is None
    assert milp.solver is not None and milp.solver.name == "highs"
    assert milp.solver.options.time_limit_s == 10
    assert milp.options.model_dump() == plain.options.model_dump()  # not a search option
    setup = runs.prepare(write(tmp_path, RUN))
    assert setup.solver_for("reactive").name == "cpsat"
    assert setup.solver_for("r-milp").name == "highs"


@pytest.mark.parametrize(
    ("entry", "message"),
    [
        ("solver: {name: gurobi}", r"run.yaml: searches\[1\].solver: unknown solver 'gurobi'"),
        ("solver: {name: highs, time_limt_s: 1}", r"searches\[1\].solver.time_limt_s: unknown key"),
        ("solver: highs", r"searches.1.solver"),
    ],
)
def test_a_bad_search_solver_is_one_line_naming_file_and_key(tmp_path, entry, message):
    text = RUN.replace("solver: {name: highs, time_limit_s: 10}", entry)
    with pytest.raises(ConfigError, match=message) as info:
        load_run_config(write(tmp_path, text))
    assert "\n" not in str(info.value)


def test_plan_uses_each_search_solver_and_bad_ones_exit_2(tmp_path):
    def plan(path):
        return subprocess.run(
            [sys.executable, "-m", "hindsched", "plan", str(path)], capture_output=True, text=True
        )

    proc = plan(write(tmp_path, RUN))
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout)["searches"]
    assert set(out) == {"reactive", "r-milp"}
    assert out["reactive"]["expected_makespan"] == out["r-milp"]["expected_makespan"]
    bad = plan(write(tmp_path, RUN.replace("name: highs", "name: gurobi"), "bad.yaml"))
    assert bad.returncode == 2
    assert bad.stderr.count("\n") == 1 and "searches[1].solver" in bad.stderr
    assert not bad.stdout


def test_experiment_runs_each_search_with_its_solver(tmp_path):
    exp = load_experiment(write(tmp_path, EXPERIMENT, "exp.yaml"))
    solvers = {s.method: s.solver[0] for s in expand(exp)}
    assert solvers == {"reactive": "cpsat", "r-milp": "highs"}
    run_experiment(exp, tmp_path / "out", quiet=True, figures=False)
    records = [json.loads(x) for x in (tmp_path / "out" / "runs.jsonl").read_text().splitlines()]
    assert {(r["method"], r["solver"]) for r in records} == {
        ("reactive", "cpsat"),
        ("r-milp", "highs"),
    }
    for r in records:
        assert max(e[3] for e in r["schedule"]) == r["makespan"]
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert set(summary["cases"]["cell"]["methods"]) == {"reactive", "r-milp"}


def test_a_search_solver_changes_the_config_hash_and_its_absence_does_not(tmp_path):
    with_solver = load_experiment(write(tmp_path, EXPERIMENT, "a.yaml"))
    plain = EXPERIMENT.replace(", solver: {name: highs, time_limit_s: 10}", "")
    without = load_experiment(write(tmp_path, plain, "b.yaml"))
    assert with_solver.hash != without.hash
    dumped = without.config.model_dump(mode="json")["searches"]
    assert all("solver" not in s for s in dumped)  # old results directories still resume
