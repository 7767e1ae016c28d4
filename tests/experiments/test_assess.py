"""``hindsched assess``: the room above reactive replanning on a user's own cell."""

from __future__ import annotations

import json
import signal
import statistics
import subprocess
import sys
from pathlib import Path

import pytest

from hindsched.core.domain import Domain, Scenario
from hindsched.core.problem_file import write_problem
from hindsched.core.simulator import check_execution, simulate
from hindsched.core.state import State
from hindsched.domains.incapacitated import IncapacitatedDomain
from hindsched.experiments.assess import DEFAULT_SOLVER, assess
from hindsched.experiments.clairvoyant import clairvoyant_bound
from hindsched.instances import load_instance
from hindsched.searches.exact import Exact
from hindsched.searches.reactive import Reactive
from hindsched.solvers.cpsat import CpSatSolver
from searches.exact import SMALL_CELL, Expectimax

from conftest import interrupt_when

ROOT = Path(__file__).resolve().parents[2]
CELL = ROOT / "examples" / "cell.yaml"
KEYS = ["scenarios", "reactive", "bound", "failure_free", "room", "room_ci95", "avoid"]


def run(*args):
    return subprocess.run(
        [sys.executable, "-m", "hindsched", "assess", *map(str, args)],
        capture_output=True,
        text=True,
    )


@pytest.fixture(scope="module")
def cell_report(tmp_path_factory):
    out = tmp_path_factory.mktemp("assess") / "cell.json"
    proc = run(CELL, "--scenarios", 6, "--seed", 4, "--output", out)
    assert proc.returncode == 0, proc.stderr
    return json.loads(out.read_text()), proc


def test_the_report_is_the_documented_json(cell_report):
    r, proc = cell_report
    assert list(r) == KEYS and r["scenarios"] == 6
    assert set(r["reactive"]) == set(r["bound"]) == {"mean", "stderr"}
    assert r["failure_free"] <= r["bound"]["mean"] <= r["reactive"]["mean"]
    room = (r["reactive"]["mean"] - r["bound"]["mean"]) / r["reactive"]["mean"]
    assert r["room"] == pytest.approx(room, abs=1e-3)
    lo, hi = r["room_ci95"]
    assert lo <= r["room"] <= hi
    for a in r["avoid"]:
        assert set(a) == {"task", "agent", "share"} and 0 < a["share"] <= 1
    assert "room above reactive" in proc.stdout and "6/12" not in proc.stdout
    assert "12/12" in proc.stderr  # progress: 6 runs and 6 bounds, on stderr


def test_the_figures_agree_with_simulating_and_bounding_each_scenario(cell_report):
    """The independent route: reactive simulated and the bound solved scenario by scenario."""
    r, _ = cell_report
    problem, domain = load_instance(CELL), Domain()
    solver = CpSatSolver({k: v for k, v in DEFAULT_SOLVER.items() if k != "name"})
    exact = CpSatSolver({"workers": 1, "max_deterministic_time": 20.0, "time_limit_s": 300})
    made, bounds = [], []
    for seed in range(4, 10):
        result = simulate(problem, domain, Reactive(), solver, Scenario(seed, name=f"seed-{seed}"))
        assert check_execution(result) == []
        made.append(result.makespan)
        bounds.append(clairvoyant_bound(problem, domain, exact, Scenario(seed)).lower_bound)
    assert r["reactive"]["mean"] == pytest.approx(statistics.fmean(made), abs=1e-3)
    assert r["bound"]["mean"] == pytest.approx(statistics.fmean(bounds), abs=1e-3)


def test_the_same_input_and_seed_give_the_same_report_on_any_number_of_workers(cell_report):
    r, _ = cell_report
    again = assess(CELL, scenarios=6, seed=4, workers=1, quiet=True)
    assert again.report == r and again.over_time_limit == 0


def test_a_run_config_and_a_problem_file_with_its_domain(tmp_path):
    domain = IncapacitatedDomain({"seed": 11, "tasks": 12, "failure_range": (0.3, 0.5)})
    problem_path = tmp_path / "inc12.yaml"
    write_problem(domain.generate(), problem_path)
    by_file = assess(problem_path, scenarios=3, domain="incapacitated", quiet=True).report
    config = tmp_path / "run.yaml"
    config.write_text(
        f"problem: {problem_path.name}\n"
        "domain: {name: incapacitated}\n"
        f"solver: {json.dumps(DEFAULT_SOLVER)}\n"
        "searches: [{name: ho}]\n"
    )
    by_config = assess(config, scenarios=3, quiet=True).report
    assert by_config == by_file
    assert by_file["bound"]["mean"] > by_file["failure_free"]  # failures with p 0.3-0.5 cost


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["missing.yaml"], "no such file"),
        (["LIST"], "neither a run configuration nor a problem file"),
        (["RUN", "--domain", "incapacitated"], "drop --domain"),
        ([CELL, "--domain", "nosuch"], "nosuch"),
        ([CELL, "--scenarios", "0"], "must be >= 1"),
        ([CELL, "--time-limit", "-1"], "must be > 0"),
    ],
)
def test_bad_input_is_one_line_exit_2_and_nothing_written(tmp_path, args, message):
    (tmp_path / "LIST").write_text("- a\n- b\n")
    (tmp_path / "RUN").write_text(f"problem: {CELL}\nsearches: [{{name: reactive}}]\n")
    out = tmp_path / "out.json"
    args = [tmp_path / a if a in ("LIST", "RUN", "missing.yaml") else a for a in args]
    proc = run(*args, "--output", out)
    assert proc.returncode == 2, proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1 and message in proc.stderr
    assert not out.exists() and not list(tmp_path.glob("*.work.jsonl"))  # no work file either


# -- resuming an interrupted assessment ------------------------------------------------


def _interrupt_after(monkeypatch, k):
    """Let the executor finish k jobs, then stop as Ctrl-C would."""
    import hindsched.experiments.assess as module

    real = module.executors.run

    def run_k(jobs, *args):
        for n, row in enumerate(real(jobs, *args)):
            if n == k:
                raise KeyboardInterrupt
            yield row

    monkeypatch.setattr(module.executors, "run", run_k)


def _count_jobs(monkeypatch):
    import hindsched.experiments.assess as module

    real, seen = module.executors.run, []

    def counting(jobs, *args):
        seen.append(len(jobs))
        yield from real(jobs, *args)

    monkeypatch.setattr(module.executors, "run", counting)
    return seen


@pytest.mark.parametrize("k", [0, 3, 8])
def test_an_interrupted_assessment_continues_where_it_stopped(cell_report, tmp_path, k):
    r, _ = cell_report
    work = tmp_path / "cell.work.jsonl"
    with pytest.MonkeyPatch.context() as mp:
        _interrupt_after(mp, k)
        with pytest.raises(KeyboardInterrupt):
            assess(CELL, scenarios=6, seed=4, workers=1, quiet=True, work=work)
    lines = work.read_text().splitlines()
    assert len(lines) == 1 + k  # the header and the k finished jobs
    with pytest.MonkeyPatch.context() as mp:
        seen = _count_jobs(mp)
        again = assess(CELL, scenarios=6, seed=4, workers=1, quiet=True, work=work)
    assert seen == [12 - k]  # only what was missing was computed
    assert again.report == r
    with pytest.MonkeyPatch.context() as mp:  # a finished work file: nothing left to do
        seen = _count_jobs(mp)
        assert assess(CELL, scenarios=6, seed=4, quiet=True, work=work).report == r
    assert seen == [0]


def test_a_half_written_last_line_is_cut_and_its_job_redone(cell_report, tmp_path):
    r, _ = cell_report
    work = tmp_path / "w.jsonl"
    with pytest.MonkeyPatch.context() as mp:
        _interrupt_after(mp, 5)
        with pytest.raises(KeyboardInterrupt):
            assess(CELL, scenarios=6, seed=4, workers=1, quiet=True, work=work)
    text = work.read_text()
    last = text.splitlines()[-1]
    work.write_text(text[: -len(last) // 2 - 1])  # a kill in the middle of the fifth write
    with pytest.MonkeyPatch.context() as mp:
        seen = _count_jobs(mp)
        assert assess(CELL, scenarios=6, seed=4, workers=1, quiet=True, work=work).report == r
    assert seen == [12 - 4]


def test_kill_9_then_the_same_command_gives_the_uninterrupted_report(tmp_path):
    out = tmp_path / "cell.json"
    work = tmp_path / "cell.json.work.jsonl"
    args = [sys.executable, "-m", "hindsched", "assess", str(CELL), "--scenarios", "30"]
    args += ["--seed", "4", "--workers", "1", "--output", str(out)]

    def four_lines() -> bool:
        return work.exists() and len(work.read_text().splitlines()) >= 4

    interrupt_when(args, four_lines, signal.SIGKILL)
    assert not out.exists() and work.exists()
    kept = len(work.read_text().splitlines()) - 1
    assert 3 <= kept < 60
    again = subprocess.run(args, capture_output=True, text=True)
    assert again.returncode == 0, again.stderr
    assert f"resuming from {work}: {kept} of 60" in again.stderr
    assert not work.exists()  # the report holds it all now
    reference = assess(CELL, scenarios=30, seed=4, workers=1, quiet=True).report
    assert json.loads(out.read_text()) == reference


@pytest.mark.parametrize(
    "change", [["--seed", "5"], ["--scenarios", "7"], ["--time-limit", "100"], ["OTHER"]]
)
def test_the_work_of_another_assessment_is_refused_not_mixed(tmp_path, change):
    other = tmp_path / "other.yaml"
    other.write_text(CELL.read_text().replace("name:", "name: other #", 1))
    out = tmp_path / "cell.json"
    work = tmp_path / "cell.json.work.jsonl"
    with pytest.MonkeyPatch.context() as mp:
        _interrupt_after(mp, 2)
        with pytest.raises(KeyboardInterrupt):
            assess(CELL, scenarios=6, seed=4, workers=1, quiet=True, work=work)
    before = work.read_text()
    args = [CELL, "--scenarios", "6", "--seed", "4", "--workers", "1", "--output", out]
    if change == ["OTHER"]:
        args[0] = other
    else:
        args += change
    proc = run(*args)
    assert proc.returncode == 2, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "another assessment" in lines[0] and str(work) in lines[0]
    assert not out.exists() and work.read_text() == before


# -- the attainable room (--exact) ------------------------------------------------------
SMALL = {**SMALL_CELL, "name": "incapacitated", "seed": 101, "failure_range": [0.3, 0.5]}


def test_exact_reports_the_optimal_policy_on_the_same_scenarios(tmp_path):
    config = tmp_path / "small.yaml"
    config.write_text(f"domain: {json.dumps(SMALL)}\n")
    out = tmp_path / "small.json"
    proc = run(config, "--scenarios", 5, "--exact", "--output", out)
    assert proc.returncode == 0, proc.stderr
    r = json.loads(out.read_text())
    e = r["exact"]
    assert "optimal policy" in proc.stdout
    # the independent routes: the tests' expectimax for the expectation, and each
    # scenario simulated here for the mean and the share
    options = {k: v for k, v in SMALL.items() if k != "name"}
    domain = IncapacitatedDomain(options)
    problem = domain.generate()
    assert e["expected"] == pytest.approx(Expectimax(domain).value(State.initial(problem)), 1e-3)
    made = []
    for seed in range(5):
        result = simulate(problem, domain, Exact(), None, Scenario(seed))
        assert check_execution(result) == []
        made.append(result.makespan)
    assert e["mean"] == pytest.approx(statistics.fmean(made), abs=1e-3)
    gain = r["reactive"]["mean"] - e["mean"]
    room = r["reactive"]["mean"] - r["bound"]["mean"]
    assert room > 0  # the test means something
    assert e["captures"] == pytest.approx(gain / room, abs=1e-3)
    assert r["bound"]["mean"] <= e["mean"]  # no policy beats knowing the draws


def test_exact_on_a_cell_it_cannot_solve_is_one_line_exit_2_and_nothing_written(tmp_path):
    out = tmp_path / "out.json"
    proc = run(CELL, "--scenarios", 2, "--exact", "--output", out)  # redos can fail again
    assert proc.returncode == 2, proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1 and "infinite" in proc.stderr
    assert not out.exists() and not list(tmp_path.glob("*.work.jsonl"))
