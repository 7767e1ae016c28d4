"""plan, simulate and experiment from the command line."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

from conftest import DATA

ROOT = Path(__file__).resolve().parents[1]


def run(*args):
    return subprocess.run(
        [sys.executable, "-m", "hindsched", *map(str, args)], capture_output=True, text=True
    )


def write_config(tmp_path, text):
    path = tmp_path / "run.yaml"
    path.write_text(text.replace("CELL", str(ROOT / "examples" / "cell.yaml")))
    return path


CONFIG = """\
problem: CELL
solver: {name: cpsat, time_limit_s: 5, workers: 1, max_deterministic_time: 0.5}
searches:
  - {name: reactive}
  - {name: ho, exploration_calls: 2, exploitation_calls: 4}
simulation: {runs: 2, seed: 3}
"""


def test_plan_prints_a_valid_first_action_per_search(tmp_path):
    proc = run("plan", write_config(tmp_path, CONFIG))
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout)
    assert out["time"] == 0 and set(out["searches"]) == {"reactive", "ho"}
    for decision in out["searches"].values():
        agents = [a["agent"] for a in decision["action"]]
        assert len(agents) == len(set(agents)) and set(agents) <= set(out["idle_agents"])


def test_plan_from_a_state_file(tmp_path):
    state = tmp_path / "now.yaml"
    state.write_text(
        "time: 12\ndone:\n  - {task: frame.place, agent: R1, start: 0, end: 12}\n"
        "  - {task: battery.pick, agent: H1, start: 0, end: 12}\n"
        "running:\n  - {task: panel.glue, agent: R2, start: 0}\n"
    )
    proc = run("plan", write_config(tmp_path, CONFIG), "--state", state)
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout)
    assert out["time"] == 12 and out["idle_agents"] == ["R1", "H1"]
    chosen = {a["task"] for a in out["searches"]["reactive"]["action"]}
    assert chosen <= {"frame.fasten", "battery.insert", "harness.route", "panel.mount"}


def test_simulate_writes_runs_and_a_summary_keyed_by_method(tmp_path):
    out = tmp_path / "sim"
    proc = run("simulate", write_config(tmp_path, CONFIG), "--output", out, "--quiet")
    assert proc.returncode == 0, proc.stderr
    rows = [json.loads(x) for x in (out / "runs.jsonl").read_text().splitlines()]
    assert len(rows) == 4
    assert {"method", "run", "seed", "makespan", "failures", "decisions", "planning_time_s"} <= set(
        rows[0]
    )
    assert [r["seed"] for r in rows if r["method"] == "ho"] == [3, 4]
    summary = json.loads((out / "summary.json").read_text())
    assert set(summary) == {"reactive", "ho"} and summary["ho"]["n"] == 2


def test_bad_run_config_is_exit_2(tmp_path):
    proc = run(
        "simulate",
        write_config(tmp_path, CONFIG.replace("runs: 2", "runs: two")),
        "--output",
        tmp_path / "x",
    )
    assert proc.returncode == 2 and "simulation.runs" in proc.stderr
    assert not (tmp_path / "x").exists()


def test_experiment_command(tmp_path):
    out = tmp_path / "exp"
    proc = run("experiment", DATA / "small-experiment.yaml", "--output", out, "--quiet")
    assert proc.returncode == 0, proc.stderr
    assert (out / "summary.md").exists() and (out / "makespans.png").exists()


def test_experiment_command_runs_only_the_cases_and_runs_asked_for(tmp_path):
    out = tmp_path / "exp"
    proc = run(
        "experiment", DATA / "small-experiment.yaml", "--output", out, "--quiet",
        "--no-figures", "--case", "cell-fails-more", "--runs", "1",
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    rows = [json.loads(line) for line in (out / "runs.jsonl").read_text().splitlines()]
    assert {(r["case"], r["method"], r["run"]) for r in rows} == {
        ("cell-fails-more", "reactive", 0),
        ("cell-fails-more", "ho", 0),
    }
    summary = json.loads((out / "summary.json").read_text())
    assert set(summary["cases"]) == {"cell-fails-more"}


def test_experiment_command_refuses_an_unknown_case(tmp_path):
    out = tmp_path / "exp"
    proc = run("experiment", DATA / "small-experiment.yaml", "--output", out, "--case", "nope")
    assert proc.returncode == 2
    assert proc.stderr.strip().count("\n") == 0 and "cell, cell-fails-more" in proc.stderr
    assert not out.exists()
