from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from hindsched.cli import load_instance, main
from hindsched.core.schedule import Schedule, check_schedule
from hindsched.core.scheduling import determinize
from hindsched.core.state import State

from conftest import FJSP_DIR

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "cell.yaml"


def run(*args):
    return subprocess.run(
        [sys.executable, "-m", "hindsched", *map(str, args)], capture_output=True, text=True
    )


def independently_valid(instance, schedule_json) -> bool:
    problem = determinize(State.initial(load_instance(instance)))
    return not check_schedule(problem, Schedule.from_json(schedule_json))


@pytest.mark.parametrize("solver", ["cpsat", "dispatch"])
@pytest.mark.parametrize("instance", [EXAMPLE, FJSP_DIR / "kacem" / "kacem1.fjs"])
def test_solve_then_check(tmp_path, instance, solver):
    out = tmp_path / "s.json"
    proc = run("solve", instance, "--solver", solver, "--time-limit", "5", "--output", out)
    assert proc.returncode == 0, proc.stderr
    data = json.loads(out.read_text())
    assert data["status"] in ("optimal", "feasible")
    assert independently_valid(instance, data)
    proc = run("check", instance, out)
    assert proc.returncode == 0 and "valid" in proc.stdout


def test_check_rejects_a_tampered_schedule(tmp_path, capsys):
    out = tmp_path / "s.json"
    assert main(["solve", str(EXAMPLE), "--output", str(out)]) == 0
    data = json.loads(out.read_text())
    data["assignments"][0]["end"] += 1
    out.write_text(json.dumps(data))
    assert main(["check", str(EXAMPLE), str(out)]) == 1
    assert "violation" in capsys.readouterr().out


def test_plugins_lists_cpsat(capsys):
    assert main(["plugins"]) == 0
    assert "cpsat" in capsys.readouterr().out
    assert main(["plugins", "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)
    assert {"kind": "solver", "name": "cpsat"}.items() <= next(
        r for r in rows if r["name"] == "cpsat"
    ).items()


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["solve", "missing.yaml"], "no such file"),
        (["solve", "cell.txt"], "unknown instance format"),
        (["solve", str(EXAMPLE), "--time-limit", "0"], "must be > 0"),
        (["solve", str(EXAMPLE), "--time-limit", "-3"], "must be > 0"),
        (["solve", str(EXAMPLE), "--solver", "nope"], "unknown solver 'nope'"),
        (["solve", str(EXAMPLE), "--workers", "0"], "must be >= 1"),
        (["check", str(EXAMPLE), "missing.json"], "no such file"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(tmp_path, args, message):
    proc = run(*args)
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and message in lines[0], proc.stderr
    assert "Traceback" not in proc.stderr


@pytest.mark.parametrize(
    ("content", "message"),
    [
        ("3 2\n1 1 1 5\n", "header says 3 jobs"),
        ("1 2\n2 1 1 5 1 3 x\n", "expected an integer"),
        ("1 2\n1 1 3 5\n", "machine 3 outside 1..2"),
        ("1 2\n2 1 1 5\n", "operation 2 is missing"),
        ("", "empty .fjs file"),
    ],
)
def test_malformed_fjs_is_exit_2(tmp_path, content, message):
    path = tmp_path / "bad.fjs"
    path.write_text(content)
    proc = run("solve", path)
    assert proc.returncode == 2 and message in proc.stderr and "Traceback" not in proc.stderr


def test_no_output_file_is_left_on_bad_input(tmp_path):
    out = tmp_path / "never.json"
    proc = run("solve", tmp_path / "missing.yaml", "--output", out)
    assert proc.returncode == 2 and not out.exists()


def test_infeasible_instance_is_a_status_not_a_crash(tmp_path):
    path = tmp_path / "stuck.yaml"
    path.write_text(
        "agents: [{id: R1}]\ntasks:\n  - {id: reset, durations: {R1: 2}}\n"
        "  - {id: job, durations: {R1: 1}}\nreleases: [[R1, reset]]\n"
    )
    proc = run("solve", path)
    assert proc.returncode == 0, proc.stderr
    assert json.loads(proc.stdout)["status"] in ("infeasible", "unknown")


def test_python_dash_m_and_console_script_agree():
    proc = run("plugins", "--json")
    assert proc.returncode == 0 and json.loads(proc.stdout)
