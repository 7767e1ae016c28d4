"""expectation, consensus and regret on toy problems whose right actions are worked out by
hand (tests/searches/toy.py)."""

from __future__ import annotations

import pytest

from hindsched.core.clairvoyance import SAMPLED_SEED_BASE
from hindsched.core.domain import Scenario
from hindsched.core.dynamics import apply_action, check_action, make_action
from hindsched.core.simulator import check_execution, simulate
from hindsched.core.state import State
from hindsched.searches.osco import Consensus, Expectation, Regret
from hindsched.searches.reactive import Reactive
from hindsched.solvers.cpsat import CpSatSolver
from searches.toy import Fixable, Stall, mitigation_problem, prevention_problem

RISKY = make_action([("X", "R1"), ("Z", "R2")])  # 10, or 23 when X fails on R1
SAFE = make_action([("X", "R2"), ("Z", "R1")])  # 11 whatever happens


def solver():
    return CpSatSolver({"workers": 1, "time_limit_s": 10, "max_deterministic_time": 1.0})


def values(decision):
    return {make_action(map(tuple, a["action"])): a["expected_makespan"]
            for a in decision.stats["alternatives"]}  # fmt: skip


@pytest.mark.parametrize("cls", [Expectation, Regret])
def test_evaluating_rules_prevent_the_likely_failure(cls):
    root = State.initial(prevention_problem(0.3))
    decision = cls({"scenarios": 20}).decide(root, Stall(), solver())
    assert decision.action == SAFE
    # a scenario whose optimum is the safe action is one where X fails on R1 (else 10 < 11)
    n_fail = decision.stats["votes"]["Z@R1 X@R2"]
    assert 0 < n_fail < 20
    assert values(decision)[SAFE] == pytest.approx(11)
    # the risky action: 10, or fail at 5, recovery [5, 13], then the redo: 23
    assert values(decision)[RISKY] == pytest.approx(10 + 13 * n_fail / 20)
    assert decision.stats["alternatives"][0]["action"] == [list(p) for p in SAFE]


def test_consensus_follows_the_majority_of_optima():
    root = State.initial(prevention_problem(0.3))
    decision = Consensus({"scenarios": 20}).decide(root, Stall(), solver())
    votes = decision.stats["votes"]
    assert votes["X@R1 Z@R2"] > votes["Z@R1 X@R2"]  # most scenarios do not fail X
    assert decision.action == RISKY
    assert decision.stats["solver_calls"] < 20  # scenarios meeting the same case share a solve


@pytest.mark.parametrize("cls", [Expectation, Regret])
def test_mitigation_schedules_the_risky_task_first(cls):
    root = State.initial(mitigation_problem(0.3))
    decision = cls({"scenarios": 20}).decide(root, Fixable(), solver())
    assert decision.action == make_action([("tau1", "A1"), ("tau3", "A2")])
    assert decision.expected_makespan == pytest.approx(21)  # hand calculation in toy.py


def test_expectation_beats_reactive_under_common_random_numbers():
    problem, domain = mitigation_problem(0.3), Fixable()
    runs = {}
    for name, search in [("reactive", Reactive()), ("expectation", Expectation())]:
        results = [simulate(problem, domain, search, solver(), Scenario(i)) for i in range(8)]
        assert all(check_execution(r) == [] for r in results)
        runs[name] = [r.makespan for r in results]
    assert sum(runs["expectation"]) < sum(runs["reactive"])
    assert all(m == 21 for m in runs["expectation"])


@pytest.mark.parametrize("cls", [Expectation, Consensus, Regret])
def test_the_same_seed_gives_the_same_decision(cls):
    root = State.initial(prevention_problem(0.3))
    a = cls({"scenarios": 8, "seed": 5}).decide(root, Stall(), solver())
    b = cls({"scenarios": 8, "seed": 5}).decide(root, Stall(), solver())
    assert (a.action, a.expected_makespan, a.stats["votes"]) == (
        b.action,
        b.expected_makespan,
        b.stats["votes"],
    )


def test_decisions_are_conditioned_on_a_running_task():
    # X already running on R1 past its failure time (5): it cannot fail any more
    root = State.initial(prevention_problem(0.5))
    started = apply_action(root, make_action([("X", "R1")]))
    state = State(6, started.problem, started.tasks)
    decision = Expectation({"scenarios": 10}).decide(state, Stall(), solver())
    assert decision.action == make_action([("Z", "R2")])
    assert decision.expected_makespan == pytest.approx(16)  # Z on R2 from 6: no failure left


def test_an_exhausted_budget_still_returns_a_valid_action():
    root = State.initial(prevention_problem(0.3))
    decision = Expectation({"scenarios": 10, "max_time_s": 1e-9}).decide(root, Stall(), solver())
    check_action(root, decision.action)
    assert decision.action
    assert decision.stats["unexplored"] > 0
    assert decision.stats["budget_s"] == 1e-9


def test_sampled_scenarios_are_not_evaluation_scenarios():
    search = Expectation({"scenarios": 4})
    search.reset(seed=3)
    root = State.initial(prevention_problem(0.3))
    import numpy as np

    from hindsched.core.clairvoyance import sample_scenarios

    seeds = [s.seed for s in sample_scenarios(root, Stall(), np.random.default_rng(0), 50)]
    assert min(seeds) >= SAMPLED_SEED_BASE


def test_non_delay_candidates_leave_no_agent_idle_beside_work_it_could_start():
    from hindsched.domains.incapacitated import IncapacitatedDomain
    from hindsched.searches.osco import _non_delay

    domain = IncapacitatedDomain({"assemblies": 1, "seed": 15, "recovery_range": (30, 50)})
    root = State.initial(domain.generate())
    plain = Expectation({"scenarios": 6}).decide(root, domain, solver())
    delayed = [a["action"] for a in plain.stats["alternatives"]]
    strict = Expectation({"scenarios": 6, "non_delay": True}).decide(root, domain, solver())
    kept = [make_action(map(tuple, a["action"])) for a in strict.stats["alternatives"]]
    optimistic = Reactive().decide(root, domain, solver()).action
    assert all(_non_delay(root, a) or a == optimistic for a in kept)
    assert not _non_delay(root, ())  # waiting while work is ready is a delay
    assert len(kept) <= len(delayed)
    check_action(root, strict.action)
