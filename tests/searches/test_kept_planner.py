"""The planner a search keeps per (domain, solver): made again when either changes."""

from __future__ import annotations

from hindsched.core.state import State
from hindsched.domains.incapacitated import IncapacitatedDomain
from hindsched.searches.hedge import HedgedReplanning
from hindsched.searches.planner import KeptPlanner, Planner
from hindsched.searches.reactive import Reactive
from hindsched.solvers.cpsat import CpSatSolver


def _solver() -> CpSatSolver:
    return CpSatSolver({"workers": 1, "time_limit_s": 10, "max_deterministic_time": 0.2})


def test_a_kept_planner_is_kept_for_the_same_objects_and_made_again_for_others():
    one, two = (
        IncapacitatedDomain({"assemblies": 1, "seed": 4}),
        IncapacitatedDomain({"assemblies": 1, "seed": 4}),
    )
    a, b = _solver(), _solver()  # equal options, different objects
    made: list[Planner] = []

    def make(domain, solver):
        def new() -> Planner:
            made.append(Planner(domain, solver))
            return made[-1]

        return new

    kept = KeptPlanner()
    first = kept.get(make(one, a), one, a)
    assert kept.get(make(one, a), one, a) is first and len(made) == 1
    assert kept.get(make(one, b), one, b) is not first and kept.key == (one, b)
    assert kept.get(make(two, b), two, b) is made[-1] and len(made) == 3
    assert kept.get(make(two, b), two) is not made[1]  # another key, even a shorter one
    shared = Planner(one, a)
    kept.hold(shared, one, a)
    assert kept.get(make(one, a), one, a) is shared and len(made) == 4


def test_reactive_plans_with_the_solver_of_each_decision():
    domain = IncapacitatedDomain({"assemblies": 1, "seed": 4})
    state = State.initial(domain.generate())
    a, b = _solver(), _solver()
    search = Reactive()
    search.decide(state, domain, a)
    planner = search._planner.planner
    assert planner is not None and planner.solver is a and planner.calls == 1
    search.decide(state, domain, a)  # the state was expected: kept, nothing solved
    assert search._planner.planner is planner and planner.calls == 1
    search.decide(state, domain, b)  # another solver: a planner of its own
    assert search._planner.planner.solver is b and search._planner.planner is not planner


def test_a_hedged_replanner_uses_the_planner_it_shares_for_its_own_domain_and_solver():
    domain = IncapacitatedDomain({"assemblies": 1, "seed": 4})
    state = State.initial(domain.generate())
    a = _solver()
    shared = Planner(domain, a)
    search = HedgedReplanning(planner=shared)
    search.decide(state, domain, a)
    assert search._planner.planner is shared and shared.calls == 1
    search.reset()
    assert search._planner.planner is shared  # held again after a reset
    search.decide(state, domain, _solver())  # another solver: a planner of its own
    assert search._planner.planner is not shared and shared.calls == 1
