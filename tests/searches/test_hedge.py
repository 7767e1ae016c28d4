"""prevent-all and static-hedge: what they forbid, and how the static hedge is chosen."""

from __future__ import annotations

import statistics

import pytest

from hindsched.core.domain import Scenario
from hindsched.core.dynamics import make_action
from hindsched.core.simulator import check_execution, simulate
from hindsched.core.state import State
from hindsched.domains.incapacitated import IncapacitatedDomain
from hindsched.searches import hedge
from hindsched.searches.hedge import PreventAll, StaticHedge, preventable_attempts
from hindsched.solvers.cpsat import CpSatSolver
from searches.toy import Stall, prevention_problem


def solver():
    return CpSatSolver({"workers": 1, "time_limit_s": 10, "max_deterministic_time": 0.5})


def test_prevent_all_never_makes_a_failable_attempt_that_has_a_safe_alternative():
    domain = IncapacitatedDomain({"assemblies": 1, "seed": 4})
    problem = domain.generate()
    assert preventable_attempts(State.initial(problem))  # the test means something
    for seed in range(3):
        result = simulate(problem, domain, PreventAll(), solver(), Scenario(seed))
        assert check_execution(result) == []
        final = result.final_problem
        assert final is not None
        for e in result.schedule:
            task = final.task(e.task)
            risky = task.failure_prob(e.agent) > 0
            assert not (risky and any(task.failure_prob(a) == 0 for a in task.durations)), e
        assert not result.failures  # every failable task here has a human alternative


def test_prevent_all_on_the_toy_problem_takes_the_safe_agent():
    decision = PreventAll().decide(State.initial(prevention_problem(0.3)), Stall(), solver())
    assert decision.action == make_action([("X", "R2"), ("Z", "R1")])
    assert decision.expected_makespan == 11


def fails_x(search, problem, domain):
    """How many training scenarios fail X on R1."""
    scenarios = search.training_scenarios(problem, domain)
    return sum(not domain.realize(State.initial(problem), "X", "R1", s).nominal for s in scenarios)


@pytest.mark.parametrize("method", ["greedy", "exhaustive"])
@pytest.mark.parametrize("p", [0.02, 0.5])
def test_static_hedge_forbids_the_attempt_when_training_says_it_pays(method, p):
    hedge._CHOSEN.clear()
    problem, domain = prevention_problem(p), Stall()
    search = StaticHedge({"training_scenarios": 12, "method": method, "seed": 1})
    decision = search.decide(State.initial(problem), domain, solver())
    k = fails_x(search, problem, domain)
    # unhedged: 10, or 23 when X fails (recovery [5, 13], then the redo); hedged: 11
    hedged = 10 + 13 * k / 12 > 11
    assert decision.stats["hedge"] == ([["X", "R1"]] if hedged else [])
    assert decision.action == make_action(
        [("X", "R2"), ("Z", "R1")] if hedged else [("X", "R1"), ("Z", "R2")]
    )
    if p == 0.5:
        assert hedged


def test_static_hedge_is_reproducible_and_trains_on_its_own_scenarios():
    problem, domain = prevention_problem(0.3), Stall()
    chosen = []
    for _ in range(2):
        hedge._CHOSEN.clear()
        search = StaticHedge({"training_scenarios": 6, "seed": 2})
        search.decide(State.initial(problem), domain, solver())
        chosen.append((search._hedge, search._training["training_mean"]))
    assert chosen[0] == chosen[1]
    seeds = search._training["training_seeds"]
    assert len(set(seeds)) == 6
    evaluation = {Scenario(i).seed for i in range(10_000)}  # experiments use seed + i
    assert not evaluation & set(seeds)
    other = StaticHedge({"training_scenarios": 6, "seed": 3})
    assert {s.seed for s in other.training_scenarios(problem, domain)}.isdisjoint(seeds)


def test_static_hedge_training_mean_is_the_mean_of_its_simulations():
    hedge._CHOSEN.clear()
    problem, domain = prevention_problem(0.5), Stall()
    search = StaticHedge({"training_scenarios": 5, "method": "exhaustive", "max_size": 1})
    search.decide(State.initial(problem), domain, solver())
    scenarios = search.training_scenarios(problem, domain)
    forbid = search._hedge
    replay = [
        simulate(
            problem,
            domain,
            hedge.HedgedReplanning({}, lambda s: forbid & preventable_attempts(s)),
            solver(),
            sc,
        )
        for sc in scenarios
    ]
    assert all(check_execution(r) == [] for r in replay)
    assert search._training["training_mean"] == pytest.approx(
        statistics.fmean(r.makespan for r in replay)
    )
