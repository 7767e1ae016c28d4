"""Pyomo specifics; behaviour shared by every solver lives in test_all_solvers.py."""

from __future__ import annotations

from pathlib import Path

import pytest

from hindsched.cli import main
from hindsched.core.errors import SolverUnavailableError
from hindsched.core.schedule import Status
from hindsched.core.scheduling import determinize
from hindsched.core.state import State
from hindsched.domains.fjs import read_fjs
from hindsched.solvers.milp import FAMILIES, build_milp, starting_point
from hindsched.solvers.pyomo import PyomoSolver, pyomo_model
from solvers.cases import known_optimum

from conftest import FJSP_DIR, assert_valid

ROOT = Path(__file__).resolve().parents[2]


def fjs(name: str):
    return determinize(State.initial(read_fjs(FJSP_DIR / f"{name}.fjs")))


def test_an_unknown_solver_name_is_one_error_naming_it():
    with pytest.raises(SolverUnavailableError, match="'no_such_solver'") as err:
        PyomoSolver({"solver_name": "no_such_solver"})
    assert "\n" not in str(err.value)


def test_a_known_but_uninstalled_solver_is_one_error_naming_it():
    import pyomo.environ as pyo

    missing = next(
        (
            n
            for n in ("glpk", "cbc", "scip", "cplex", "gurobi")
            if not pyo.SolverFactory(n).available(exception_flag=False)
        ),
        None,
    )
    if missing is None:
        pytest.skip("every candidate solver is installed here")
    with pytest.raises(SolverUnavailableError, match=f"'{missing}' is not installed"):
        PyomoSolver({"solver_name": missing})


def test_the_cli_reports_a_missing_pyomo_solver_in_one_line(tmp_path, capsys):
    config = tmp_path / "run.yaml"
    cell = ROOT / "examples" / "cell.yaml"
    config.write_text(
        f"problem: {cell}\nsolver: {{name: pyomo, solver_name: no_such_solver}}\n"
        "searches:\n  - {name: reactive}\n"
    )
    assert main(["plan", str(config)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "no_such_solver" in err


@pytest.mark.parametrize("backend", ["highs", "appsi_highs"])
def test_the_current_and_the_legacy_interface_agree(backend):
    problem = fjs("fattahi/fattahi5")
    result = PyomoSolver({"solver_name": backend}).solve(problem)
    assert_valid(problem, result)
    assert result.status is Status.OPTIMAL
    assert result.makespan == result.lower_bound == known_optimum("fattahi/fattahi5")


def test_solver_options_pass_through(capfd):
    problem = fjs("kacem/kacem1")
    result = PyomoSolver({"solver_options": {"presolve": "off"}}).solve(problem)
    assert_valid(problem, result)
    assert capfd.readouterr().out == ""  # Pyomo captures HiGHS' banner and log


def test_the_pyomo_model_has_one_constraint_per_row_family():
    import pyomo.environ as pyo

    problem = fjs("kacem/kacem1")
    model = build_milp(problem, starting_point(problem, None).horizon)
    m, variables = pyomo_model(model)
    assert len(variables) == len(model.columns)
    rows = sum(len(getattr(m, f)) for f in FAMILIES if hasattr(m, f))
    assert rows == model.num_rows
    assert {f for f in FAMILIES if hasattr(m, f)} == set(model.row_family)
    assert m.objective.sense == pyo.minimize
    assert len(m.x) == sum(len(c) for c in model.x) and len(m.y) == len(model.y)
