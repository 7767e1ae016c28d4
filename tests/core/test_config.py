from __future__ import annotations

import pytest

from hindsched.core.config import load_run_config
from hindsched.core.errors import ConfigError, InputError


def write(tmp_path, text, name="run.yaml"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_problem_and_solver_options_are_validated_by_the_plugin(tmp_path):
    path = write(
        tmp_path, "problem: cell.yaml\nsolver: {name: cpsat, time_limit_s: 0.5, workers: 1}\n"
    )
    run = load_run_config(path)
    assert run.solver.name == "cpsat"
    assert run.solver.options.time_limit_s == 0.5
    assert run.problem_path == (tmp_path / "cell.yaml").resolve()


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("solver: {name: cpsat, time_limt_s: 1}\n", r"run.yaml: solver.time_limt_s: unknown key"),
        (
            "solver: {name: cpsat, time_limit_s: -1}\n",
            r"solver.time_limit_s: Input should be greater than 0",
        ),
        (
            "solver: {name: cpsat, workers: many}\n",
            r"solver.workers: Input should be a valid integer",
        ),
        ("solver: {name: gurobi}\n", r"solver: unknown solver 'gurobi'; known solvers:"),
        ("searches: [{name: nosuch}]\n", r"searches\[0\]: unknown search 'nosuch'"),
        ("simulation: {runs: 0}\n", r"simulation.runs: Input should be greater than or equal to 1"),
        ("colour: blue\n", r"colour: unknown key"),
        ("- just\n- a list\n", "a mapping of keys"),
    ],
)
def test_mistakes_are_one_line_naming_file_and_key(tmp_path, text, message):
    with pytest.raises(ConfigError, match=message) as info:
        load_run_config(write(tmp_path, text))
    assert "\n" not in str(info.value)


def test_malformed_yaml_names_the_line(tmp_path):
    with pytest.raises(InputError, match=r"run.yaml:2: malformed YAML"):
        load_run_config(write(tmp_path, "solver: {name: cpsat\nsearches: [\n"))


def test_missing_file(tmp_path):
    with pytest.raises(InputError, match="no such file"):
        load_run_config(tmp_path / "absent.yaml")


def test_yaml_tags_are_not_executed(tmp_path):
    with pytest.raises(InputError, match="malformed YAML"):
        load_run_config(write(tmp_path, "solver: !!python/object/apply:os.system ['true']\n"))
