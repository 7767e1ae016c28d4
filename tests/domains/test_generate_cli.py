from __future__ import annotations

import json
import subprocess
import sys

import pytest

from hindsched.cli import main
from hindsched.core.problem_file import read_problem
from hindsched.core.schedule import Schedule, check_schedule
from hindsched.core.scheduling import determinize
from hindsched.core.state import State
from hindsched.domains.failure_testing import FailureTestingDomain


def test_generate_writes_a_problem_that_solve_and_check_accept(tmp_path):
    problem_path, schedule_path = tmp_path / "p.yaml", tmp_path / "s.json"
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "hindsched",
            "generate",
            "failure_testing",
            "--assemblies",
            "4",
            "--tasks",
            "30",
            "--constraint-level",
            "high",
            "--seed",
            "3",
            "--output",
            str(problem_path),
        ],
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 0, proc.stderr
    assert "30 tasks" in proc.stdout
    problem = read_problem(problem_path)
    options = {"assemblies": 4, "tasks": 30, "constraint_level": "high", "seed": 3}
    assert problem == FailureTestingDomain(options).generate()
    assert any(t.failure for t in problem.tasks)
    solve = ["solve", str(problem_path), "--time-limit", "1", "--output", str(schedule_path)]
    assert main(solve) == 0
    assert main(["check", str(problem_path), str(schedule_path)]) == 0
    schedule = Schedule.from_json(json.loads(schedule_path.read_text()))
    assert not check_schedule(determinize(State.initial(problem)), schedule)


def test_generate_takes_any_option_and_the_same_seed_gives_the_same_file(tmp_path):
    one, two = tmp_path / "a.yaml", tmp_path / "b.yaml"
    args = ["generate", "incapacitated", "--assemblies", "2", "-o", "failure_range=[0.3, 0.4]"]
    assert main([*args, "--output", str(one)]) == 0
    assert main([*args, "--output", str(two)]) == 0
    assert one.read_text() == two.read_text()
    problem = read_problem(one)
    assert len(problem.tasks) == 52
    assert all(0.3 <= p <= 0.4 for t in problem.tasks for p in t.failure.values())


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["nope"], "unknown domain 'nope'"),
        (["static", "--seed", "1"], "domain static has no option seed"),
        (["incapacitated", "-o", "colour=3"], "domain incapacitated.colour: unknown key"),
        (["incapacitated", "-o", "colour"], "--option expects KEY=VALUE"),
        (["incapacitated", "--tasks", "27"], "tasks 27 is more than the 26 tasks of 1 assemblies"),
        (["failure_testing", "--assemblies", "4", "--tasks", "20"], "fewer than the 28"),
        (["incapacitated", "-o", "failure_range=[0.1, 1.5]"], "less than or equal to 1"),
        (["failure_testing", "-o", "human_success=-0.5"], "greater than or equal to 0"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(tmp_path, capsys, args, message):
    out = tmp_path / "p.yaml"
    assert main(["generate", *args, "--output", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err, err
    assert not out.exists()


def test_static_domain_does_not_generate(tmp_path, capsys):
    assert main(["generate", "static", "--output", str(tmp_path / "p.yaml")]) == 2
    assert "domain static does not generate problems" in capsys.readouterr().err


@pytest.mark.parametrize(
    "args", [["incapacitated", "--constraint-level", "extreme"], ["incapacitated", "--tasks", "0"]]
)
def test_bad_flags_are_usage_errors(tmp_path, capsys, args):
    with pytest.raises(SystemExit) as exit_:
        main(["generate", *args, "--output", str(tmp_path / "p.yaml")])
    assert exit_.value.code == 2
    assert capsys.readouterr().err.count("\n") == 1
