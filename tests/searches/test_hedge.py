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


class _Clock:
    """A stand-in for the training deadline's clock: it moves only when told to."""

    def __init__(self, step: float = 0.0) -> None:
        self.now = 0.0
        self.step = step

    def __call__(self) -> float:
        self.now += self.step
        return self.now


def test_static_hedge_under_a_spent_budget_decides_unhedged_and_says_training_was_cut(
    monkeypatch,
):
    hedge._CHOSEN.clear()
    monkeypatch.setattr(hedge, "_clock", _Clock(step=1.0))  # every reading a second later
    problem, domain = prevention_problem(0.5), Stall()  # trained unbounded, X on R1 is hedged
    search = StaticHedge({"training_scenarios": 4, "max_time_s": 1.0})
    result = simulate(problem, domain, search, solver(), Scenario(0))
    assert check_execution(result) == []
    first = result.stats[0]
    assert first["trained"] and first["training_cut"] and not first["training_cached"]
    assert first["hedge"] == [] and first["budget_s"] == 1.0
    assert search._training["sets_simulated"] == 0 and search._training["training_mean"] is None
    assert not any(s["training_cut"] for s in result.stats[1:])
    assert not hedge._CHOSEN  # a cut training is not kept for the next run
    unbounded = StaticHedge({"training_scenarios": 4})
    decision = unbounded.decide(State.initial(problem), domain, solver())
    assert decision.stats["hedge"] == [["X", "R1"]] and not decision.stats["training_cut"]


@pytest.mark.parametrize("method", ["greedy", "exhaustive"])
def test_a_training_cut_mid_set_keeps_the_best_set_it_finished(monkeypatch, method):
    hedge._CHOSEN.clear()
    clock = _Clock()
    monkeypatch.setattr(hedge, "_clock", clock)
    real = hedge.simulate

    def one_second_each(*args, **kwargs):  # a training simulation takes a second
        result = real(*args, **kwargs)
        clock.now += 1.0
        return result

    monkeypatch.setattr(hedge, "simulate", one_second_each)
    problem, domain = prevention_problem(0.5), Stall()
    # deadline at 5 s: the empty set's 4 simulations end at 4 s, X-on-R1's second at 6 s
    search = StaticHedge({"training_scenarios": 4, "method": method, "max_time_s": 10.0})
    decision = search.decide(State.initial(problem), domain, solver())
    assert decision.stats["training_cut"] and decision.stats["unexplored"] == 1
    assert decision.stats["hedge"] == []
    assert search._training["sets_simulated"] == 1
    unhedged = [
        real(problem, domain, hedge.HedgedReplanning({}, lambda s: frozenset()), solver(), sc)
        for sc in search.training_scenarios(problem, domain)
    ]
    assert search._training["training_mean"] == pytest.approx(
        statistics.fmean(r.makespan for r in unhedged)
    )
    assert decision.action == make_action([("X", "R1"), ("Z", "R2")])


def test_static_hedge_with_room_in_its_budget_trains_fully_and_keeps_the_training():
    hedge._CHOSEN.clear()
    problem, domain = prevention_problem(0.5), Stall()
    bounded = StaticHedge({"training_scenarios": 4, "max_time_s": 1000.0})
    decision = bounded.decide(State.initial(problem), domain, solver())
    assert not decision.stats["training_cut"] and decision.stats["hedge"] == [["X", "R1"]]
    again = StaticHedge({"training_scenarios": 4}).decide(State.initial(problem), domain, solver())
    assert again.stats["training_cached"] and again.stats["hedge"] == [["X", "R1"]]
