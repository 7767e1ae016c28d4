"""The public domain checks: the built-in domains keep the contract, a broken domain is caught,
and importing hindsched.testing does not import pytest."""

from __future__ import annotations

import subprocess
import sys

import pytest

from hindsched.core.domain import FAILURE, Domain, Outcome
from hindsched.core.model import Problem
from hindsched.core.state import SUCCESS, State
from hindsched.domains.failure_testing import FailureTestingDomain
from hindsched.domains.incapacitated import IncapacitatedDomain
from hindsched.testing import check_domain

from conftest import two_robot_problem


@pytest.mark.parametrize(
    "domain",
    [
        IncapacitatedDomain({"seed": 3}),
        FailureTestingDomain({"assemblies": 2, "tasks": 20, "seed": 1}),
    ],
    ids=["incapacitated", "failure_testing"],
)
def test_the_built_in_domains_keep_the_contract(domain):
    assert check_domain(domain, scenarios=2) == []


def test_the_generic_domain_keeps_the_contract_on_a_problem_file():
    assert check_domain(Domain(), problem=two_robot_problem(), scenarios=2) == []


class _Lopsided(Domain):
    """Failure odds that do not sum to one, and a contingency that drops the failed task."""

    name = "lopsided"

    def outcomes(self, state: State, task: str, agent: str) -> tuple[Outcome, ...]:
        d = state.problem.task(task).durations[agent]
        if state.problem.task(task).failure_prob(agent) > 0:
            return (Outcome(SUCCESS, 0.7, d), Outcome(FAILURE, 0.2, d))
        return (Outcome(SUCCESS, 1.0, d),)

    def contingency(self, state, task, agent, outcome) -> Problem:
        problem = state.problem
        kept = tuple(t for t in problem.tasks if t.id != task)
        from hindsched.core.htn import restrict

        return problem.replace(tasks=kept, htn=restrict(problem.htn, {t.id for t in kept}))


def test_a_broken_domain_is_reported_not_crashed():
    errors = check_domain(_Lopsided(), problem=two_robot_problem(), scenarios=1)
    assert any("sum to 0.9" in e for e in errors), errors
    assert any("disappeared" in e for e in errors), errors


def test_importing_the_helpers_does_not_import_pytest():
    code = "import sys, hindsched, hindsched.testing; print('pytest' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"
