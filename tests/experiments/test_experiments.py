from __future__ import annotations

import csv
import io
import json
import os
import shutil
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from hindsched.core.errors import ConfigError, InputError
from hindsched.experiments import executors
from hindsched.experiments.config import load_experiment
from hindsched.experiments.runner import run_experiment
from hindsched.experiments.specs import expand, key_of

from conftest import DATA, interrupt_when

CONFIG = DATA / "small-experiment.yaml"


def rows(directory: Path) -> list[dict]:
    return [json.loads(x) for x in (directory / "runs.jsonl").read_text().splitlines() if x]


def outcome(row: dict) -> dict:
    """A record without its wall-clock fields."""
    return {k: v for k, v in row.items() if not k.startswith("planning_time")}


@pytest.fixture(scope="module")
def finished(tmp_path_factory):
    out = tmp_path_factory.mktemp("exp") / "full"
    run_experiment(load_experiment(CONFIG), out, quiet=True)
    return out


def test_an_experiment_writes_results_summaries_and_figures(finished):
    names = {p.name for p in finished.iterdir()}
    assert {
        "runs.jsonl",
        "summary.md",
        "summary.csv",
        "summary.json",
        "timing.md",
        "makespans.png",
    } <= names
    assert any(n.startswith("gantt-cell-run") for n in names)
    data = rows(finished)
    assert len(data) == (3 + 2) * 2
    assert {"domain", "tasks", "method", "run", "seed", "makespan"} <= set(data[0])
    summary = json.loads((finished / "summary.json").read_text())
    cell = summary["cases"]["cell"]
    assert cell["methods"]["reactive"]["n"] == 3
    assert cell["paper_improvement"]["reactive"] == pytest.approx(10.0)
    md = (finished / "summary.md").read_text()
    assert "(paper 100)" in md and "Improvement of ho" in md


def test_every_run_is_a_valid_execution(finished):
    for r in rows(finished):
        ends = [e[3] for e in r["schedule"]]
        assert max(ends) == r["makespan"]


def test_runs_record_every_decisions_time_and_timing_pools_them(finished):
    every = []
    for r in rows(finished):
        times = r["planning_times_s"]
        assert len(times) == r["decisions"] > 0
        assert max(times) == r["planning_time_max_s"]
        assert sum(times) == pytest.approx(r["planning_time_s"], abs=1e-3)
        if (r["case"], r["method"]) == ("cell", "ho"):
            every += times
    timing = csv.DictReader(io.StringIO((finished / "timing.csv").read_text()))
    (ho,) = [t for t in timing if (t["case"], t["method"]) == ("cell", "ho")]
    assert int(ho["decisions"]) == len(every)
    assert float(ho["decision_p95_s"]) == pytest.approx(np.percentile(every, 95), abs=1e-4)
    assert "median, p95 over every decision" in (finished / "timing.md").read_text()


def test_resume_after_an_interruption_repeats_nothing_and_summarises_the_same(
    finished, tmp_path, monkeypatch
):
    out = tmp_path / "resumed"
    real = executors.run
    calls = []

    def interrupted(specs, *args, **kwargs):
        for row in real(specs, *args, **kwargs):
            calls.append(row)
            yield row
            if len(calls) == 4:
                raise KeyboardInterrupt

    monkeypatch.setattr(executors, "run", interrupted)
    with pytest.raises(KeyboardInterrupt):
        run_experiment(load_experiment(CONFIG), out, quiet=True)
    assert len(rows(out)) == 4
    monkeypatch.setattr(executors, "run", real)
    with pytest.raises(InputError, match="pass --resume"):
        run_experiment(load_experiment(CONFIG), out, quiet=True)
    run_experiment(load_experiment(CONFIG), out, resume=True, quiet=True)
    data = rows(out)
    assert len(data) == 10 and len({key_of(r) for r in data}) == 10
    assert (out / "summary.csv").read_text() == (finished / "summary.csv").read_text()
    assert (out / "summary.md").read_text() == (finished / "summary.md").read_text()


def test_a_half_written_last_line_is_dropped_on_resume(finished, tmp_path):
    out = tmp_path / "torn"
    out.mkdir()
    lines = (finished / "runs.jsonl").read_text().splitlines()
    (out / "runs.jsonl").write_text("\n".join(lines[:3]) + "\n" + lines[3][:40])
    run_experiment(load_experiment(CONFIG), out, resume=True, quiet=True, figures=False)
    assert sorted(map(key_of, rows(out))) == sorted(map(key_of, rows(finished)))


def test_a_changed_config_is_refused(finished, tmp_path):
    out = tmp_path / "changed"
    shutil.copytree(finished, out)
    changed = tmp_path / "changed.yaml"
    changed.write_text(
        CONFIG.read_text()
        .replace("seed: 5", "seed: 6")
        .replace("../../examples", str(Path(CONFIG).parents[2] / "examples"))
    )
    with pytest.raises(InputError, match="different configuration"):
        run_experiment(load_experiment(changed), out, resume=True, quiet=True)


@pytest.fixture(scope="module")
def on_processes(tmp_path_factory):
    out = tmp_path_factory.mktemp("exp") / "processes"
    run_experiment(
        load_experiment(CONFIG), out, executor="process", workers=2, quiet=True, figures=False
    )
    return out


def test_process_executor_gives_the_same_records(finished, on_processes):
    ours = sorted(map(outcome, rows(on_processes)), key=key_of)
    theirs = sorted(map(outcome, rows(finished)), key=key_of)
    assert ours == theirs


@pytest.mark.timeout(600)
def test_ray_executor_gives_the_same_records_as_processes(on_processes, tmp_path, monkeypatch):
    # a local Ray cluster of 2 CPUs, no dashboard, started and shut down by the executor
    ray = pytest.importorskip("ray")
    monkeypatch.delenv("RAY_ADDRESS", raising=False)
    assert not ray.is_initialized()
    out = tmp_path / "ray"
    run_experiment(
        load_experiment(CONFIG), out, executor="ray", workers=2, quiet=True, figures=False
    )
    assert not ray.is_initialized()
    assert sorted(map(outcome, rows(out)), key=key_of) == sorted(
        map(outcome, rows(on_processes)), key=key_of
    )


def test_specs_are_in_a_fixed_order_and_seeded():
    specs = expand(load_experiment(CONFIG))
    assert [s.key for s in specs][:3] == [
        ("cell", "reactive", 0),
        ("cell", "reactive", 1),
        ("cell", "reactive", 2),
    ]
    assert [s.scenario.seed for s in specs[:3]] == [5, 6, 7]


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (("runs: 3", "runs: 0"), "runs: Input should be greater than or equal to 1"),
        (("{name: reactive}", "{name: reactiv}"), "unknown search 'reactiv'"),
        (("{name: reactive}", "{name: ho}"), "'ho' appears twice"),
        (("exploration_calls: 2", "exploration_calls: -2"), "exploration_calls"),
        (("label: cell-fails-more", "label: cell"), "case label 'cell' appears twice"),
        (("seed: 5", "sed: 5"), "sed: unknown key"),
    ],
)
def test_bad_experiment_configs_are_one_line(tmp_path, change, message):
    path = tmp_path / "bad.yaml"
    path.write_text(
        CONFIG.read_text()
        .replace(*change, 1)
        .replace("../../examples", str(Path(CONFIG).parents[2] / "examples"))
    )
    with pytest.raises(ConfigError, match=message) as info:
        load_experiment(path)
    assert "\n" not in str(info.value)


@pytest.mark.parametrize("how", [signal.SIGINT, signal.SIGKILL])
def test_killing_the_command_then_resuming_completes(tmp_path, how):
    config = DATA / "kill-experiment.yaml"
    out = tmp_path / "killed"
    cmd = [
        sys.executable,
        "-m",
        "hindsched",
        "experiment",
        str(config),
        "--output",
        str(out),
        "--no-figures",
    ]

    def into_the_ho_runs() -> bool:
        return (out / "runs.jsonl").exists() and len(rows(out)) >= 9

    code, err = interrupt_when(cmd, into_the_ho_runs, how)
    if how == signal.SIGINT:
        assert code == 130, err
        assert "continue with --resume" in err
    else:
        assert code == -signal.SIGKILL
    stored = len(rows(out))
    assert 9 <= stored < 16
    done = subprocess.run([*cmd, "--resume"], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    data = rows(out)
    assert len(data) == 16 and len({key_of(r) for r in data}) == 16
    assert os.path.exists(out / "summary.md")


PAPER_CONFIGS = sorted((Path(__file__).resolve().parents[2] / "configs" / "paper").glob("*.yaml"))


@pytest.mark.parametrize("path", PAPER_CONFIGS, ids=lambda p: p.stem)
def test_every_shipped_paper_config_is_valid(path):
    from hindsched.core.config import read_yaml
    from hindsched.experiments.scalability import ScalabilityConfig, is_scalability

    if is_scalability(path):
        config = ScalabilityConfig.model_validate(read_yaml(path))
        assert config.tasks and config.solvers
        return
    exp = load_experiment(path)
    assert exp.config.proposed in {s.title for s in exp.config.searches}
    # the paper's figures name cases and methods that exist
    for case, figures in exp.config.paper.items():
        assert case in {c.label for c in exp.config.cases}
        named = set(figures.makespan) | set(figures.improvement)
        assert named <= {s.title for s in exp.config.searches}


def test_the_paper_configs_are_all_there():
    assert {p.stem for p in PAPER_CONFIGS} >= {"quick", "table1", "table2", "table3", "ablation"}


SCALABILITY = """\
kind: scalability
name: tiny-table1
domain: {name: incapacitated}
tasks: [20]
constraint_levels: [low, high]
presolve_s: 0.5
best_known_s: 1.0
ladder_s: [0.05, 0.2, 1.0]
within: 0.05
max_states: 2
solvers:
  - {name: cpsat, workers: 1}
  - {name: dispatch}
"""


def test_a_scalability_study_times_each_solver_against_the_best_known(tmp_path):
    config = tmp_path / "table1.yaml"
    config.write_text(SCALABILITY)
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "hindsched", "experiment", str(config), "--output", str(out)]
    proc = subprocess.run([*cmd, "--quiet"], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    rows = [json.loads(line) for line in (out / "runs.jsonl").read_text().splitlines()]
    # 2 levels x up to 2 next states x 2 solvers x cold/warm
    assert len(rows) % 4 == 0 and 8 <= len(rows) <= 16
    for r in rows:
        assert r["best_known"] > 0
        if r["time_to_within_s"] is not None:
            assert r["reached"] <= r["best_known"] * 1.05
            if r["best_known_status"] == "optimal":
                assert r["reached"] >= r["best_known"]  # nothing beats a proven optimum
    # cpsat with this much time reaches the best known everywhere (the best known is cpsat's)
    assert all(r["time_to_within_s"] is not None for r in rows if r["solver"] == "cpsat")
    assert "time to a schedule within 5%" in (out / "summary.md").read_text()
    # resuming a finished study runs nothing again; --case is refused for studies
    again = subprocess.run([*cmd, "--quiet", "--resume"], capture_output=True, text=True)
    assert again.returncode == 0, again.stderr
    assert len((out / "runs.jsonl").read_text().splitlines()) == len(rows)
    refused = subprocess.run([*cmd, "--case", "20"], capture_output=True, text=True)
    assert refused.returncode == 2 and "--case" in refused.stderr


def test_a_work_ladder_study_reports_the_work_limit_that_reaches_the_best_known(tmp_path):
    config = tmp_path / "work.yaml"
    config.write_text(
        SCALABILITY.replace("constraint_levels: [low, high]", "constraint_levels: [default]")
        .replace("ladder_s: [0.05, 0.2, 1.0]", "ladder_s: [5]\nladder_work: [0.001, 0.05, 0.5]")
        .replace("  - {name: dispatch}\n", "")
    )
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "hindsched", "experiment", str(config), "--output", str(out)]
    proc = subprocess.run([*cmd, "--quiet"], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    rows = [json.loads(line) for line in (out / "runs.jsonl").read_text().splitlines()]
    assert rows and all(r["level"] == "default" for r in rows)
    for r in rows:
        assert r["work_to_within"] in (0.001, 0.05, 0.5)
        assert r["reached"] <= r["best_known"] * 1.05
    summary = json.loads((out / "summary.json").read_text())
    for cell in summary["cells"]:
        works = [r["work_to_within"] for r in rows if r["warm_start"] == cell["warm_start"]]
        assert cell["max_work"] == max(works)
    assert "work ladder 0.001, 0.05, 0.5" in (out / "summary.md").read_text()


def test_a_work_ladder_study_refuses_a_solver_without_a_work_limit(tmp_path):
    config = tmp_path / "work.yaml"
    config.write_text(SCALABILITY.replace("within: 0.05", "within: 0.05\nladder_work: [0.1]"))
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "hindsched", "experiment", str(config), "--output", str(out)]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    assert proc.returncode == 2 and "no work limit" in proc.stderr
    assert proc.stderr.count("\n") == 1 and not out.exists()


def test_anova_is_undefined_without_spread_within_the_methods():
    import warnings

    from scipy.stats import f_oneway

    from hindsched.experiments.summary import anova_p

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert anova_p([[352.0], [360.0]]) is None  # one run each: no within-method spread
        assert anova_p([[352.0, 352.0], [352.0]]) is None  # every run the same
        assert anova_p([[1.0, 2.0, 3.0]]) is None  # one method
        p = anova_p([[1.0, 2.0, 3.0], [4.0]])
    assert p == pytest.approx(float(f_oneway([1.0, 2.0, 3.0], [4.0]).pvalue))


def test_the_process_executor_exits_cleanly_from_the_command(finished, tmp_path):
    out = tmp_path / "processes"
    cmd = [sys.executable, "-m", "hindsched", "experiment", str(CONFIG), "--output", str(out)]
    cmd += ["--executor", "process", "--workers", "2", "--quiet", "--no-figures"]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    assert "Traceback" not in proc.stderr and "Exception ignored" not in proc.stderr
    assert sorted(map(json.dumps, map(outcome, rows(out)))) == sorted(
        map(json.dumps, map(outcome, rows(finished)))
    )
