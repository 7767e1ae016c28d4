"""Root plans valued on common sampled scenarios with recovery plans (the sound root decision).

Hindsight optimization (paper Alg. 2) compares root actions by eq. (15) over the
outcomes its tree happened to explore, so an action born of mitigation (valued at
a failure scenario) and one born of prevention (valued at its no-failure
makespan) stand on different footings, and the minimum over them is the
optimizer's curse (Smith & Winkler 2006). Here every candidate root plan — the
optimistic plan (eq. 12 from the root), mitigation plans (eq. 13) and prevention
plans (eq. 14) — is executed against the *same* sampled scenarios (common random
numbers, Law & Kelton, *Simulation Modeling and Analysis*, ch. 11): its schedule
is followed while the scenario agrees with it and, at each deviation, a recovery
plan (eq. 12) is solved from the contingency state reached and followed in turn.
That is the rollout of a base policy (Bertsekas, Tsitsiklis & Wu 1997, *Rollout
algorithms for combinatorial optimization*): the optimistic plan's rollout is
reactive replanning itself, so choosing among candidates by their sampled values
improves on it. The best candidate is picked on one half of the scenarios (where
candidates clearly worse than the optimistic plan drop out of the race, so the
budget goes to those that can still change the decision) and replaces the
optimistic plan only if its paired mean improvement on the other, held-out half
exceeds ``z`` standard errors: the estimate that decides is free of the
selection's optimism (split-sample validation against the optimizer's curse), so
an action is preferred for a measured reason and not for the luck of a few
scenarios.

Rollouts are generators: they yield the recovery requests they need, so the
requests of one scenario round (every candidate on one scenario) are solved as
one batch — in parallel with workers — and a budget is checked only between
rounds, which keeps results identical whatever the number of workers.
"""

from __future__ import annotations

import hashlib
import math
from collections.abc import Generator, Sequence
from dataclasses import dataclass, field

from hindsched.core.domain import Attempt, Domain, Outcome, Scenario
from hindsched.core.dynamics import Event, apply_action, complete, possible_outcomes
from hindsched.core.state import State
from hindsched.core.trajectory import Step, Trajectory
from hindsched.searches.planner import Plan, Request

__all__ = ["Candidate", "Rollout", "choose", "rollout", "sample_scenarios", "suffix", "worse"]

Rollout = Generator[Request, Plan | None, tuple[float, frozenset[Attempt]]]


@dataclass
class Candidate:
    """A root plan, how it was made, and its makespan on each scenario evaluated so far."""

    plan: Plan
    kind: str
    makespans: list[float] = field(default_factory=list)

    @property
    def action(self) -> tuple[tuple[str, str], ...]:
        """The root joint action (the plan's first step)."""
        return self.plan.trajectory.steps[0].action if self.plan.trajectory.steps else ()

    def mean(self, n: int) -> float:
        """Mean makespan over the first ``n`` scenarios."""
        return math.fsum(self.makespans[:n]) / n


def sample_scenarios(seed: int, salt: str, count: int) -> list[Scenario]:
    """``count`` scenarios of the search's own, independent of the one being executed
    (their seeds hash the run's seed with a salt, so the draws share nothing with it)."""
    out = []
    for k in range(count):
        digest = hashlib.blake2b(f"ho-scenarios\x00{salt}\x00{seed}\x00{k}".encode(), digest_size=8)
        out.append(Scenario(int.from_bytes(digest.digest(), "big")))
    return out


def suffix(plan: Plan, state: State) -> Plan | None:
    """The rest of ``plan`` from ``state`` if its trajectory passes through ``state``."""
    for i, step in enumerate(plan.trajectory.steps):
        if step.state == state:
            return Plan(plan.problem, plan.schedule, Trajectory(state, plan.trajectory.steps[i:]))
    return None


def rollout(plan: Plan, scenario: Scenario, domain: Domain) -> Rollout:
    """Execute ``plan`` against ``scenario``, re-planning (recovery, eq. 12) at each deviation;
    returns the makespan and the failed attempts revealed on the way."""
    state = plan.trajectory.start
    expected = _steps(plan.trajectory)
    warm = plan.schedule
    truth = {t: _realize_running(state, domain, t, a, s, scenario) for t, a, s in state.running}
    revealed: set[Attempt] = set()
    while not state.is_goal:
        step = expected.get(state)
        if step is None:
            replanned = yield Request(state, warm_start=warm)
            if replanned is None or not replanned.trajectory.steps:
                return math.inf, frozenset(revealed)  # no plan from here: never choose this
            expected, warm = _steps(replanned.trajectory), replanned.schedule
            step = expected[state]
        started = apply_action(state, step.action, check=False)
        for t, a in step.action:
            truth[t] = domain.realize(started, t, a, scenario)
        ends = {t: s + truth[t].duration for t, _, s in started.running}
        t_next = min(ends.values())
        events = tuple(Event(t, a, truth[t]) for t, a, _ in started.running if ends[t] == t_next)
        for e in events:
            if not e.outcome.nominal:
                revealed.update(domain.culprits(started, e.task, e.agent, e.outcome))
            del truth[e.task]
        if t_next == step.next_state.time and _same(events, step.events):
            state = step.next_state  # the plan's own next state: nothing deviated
        else:
            state = complete(started, domain, t_next, events)
    return float(state.time), frozenset(revealed)


def _steps(trajectory: Trajectory) -> dict[State, Step]:
    return {s.state: s for s in trajectory.steps}


def _same(a: Sequence[Event], b: Sequence[Event]) -> bool:
    def key(events: Sequence[Event]) -> set[tuple[str, str, str, int, tuple[str, ...]]]:
        return {
            (e.task, e.agent, e.outcome.label, e.outcome.duration, e.outcome.detail) for e in events
        }

    return len(a) == len(b) and key(a) == key(b)


def _realize_running(
    state: State, domain: Domain, task: str, agent: str, start: int, scenario: Scenario
) -> Outcome:
    """The scenario's outcome of an attempt already running, conditioned on what can still
    happen at ``state.time`` (an early failure that has not happened by now will not)."""
    drawn = domain.realize(state, task, agent, scenario)
    options = possible_outcomes(state, domain, task, agent, start)
    for o in options:
        if (o.label, o.duration, o.detail) == (drawn.label, drawn.duration, drawn.detail):
            return o
    return max(options, key=lambda o: (o.probability, o.nominal))


def _paired(base: Candidate, c: Candidate, n: int) -> tuple[float, float]:
    """Mean and standard error of ``base − c`` over the first ``n`` scenarios."""
    diffs = [b - x for b, x in zip(base.makespans[:n], c.makespans[:n], strict=True)]
    mean = math.fsum(diffs) / n
    if not math.isfinite(mean):
        return mean, math.inf
    var = math.fsum((d - mean) ** 2 for d in diffs) / (n - 1)
    return mean, math.sqrt(var / n)


def worse(base: Candidate, c: Candidate, n: int, z: float, min_n: int = 8) -> bool:
    """Whether ``c`` is worse than ``base`` by more than ``z`` standard errors after ``n``
    common scenarios (a race drops it: Maron & Moore 1997, *The racing algorithm*). Never on
    a zero spread: the contingency that a candidate insures against may not have come yet."""
    if n < min_n:
        return False
    mean, se = _paired(base, c, n)
    return mean == -math.inf or (math.isfinite(se) and se > 0 and mean < 0 and -mean > z * se)


def choose(candidates: Sequence[Candidate], n: int, z: float) -> tuple[Candidate, float]:
    """The candidate to follow after ``n`` common scenarios: the lowest mean among those whose
    paired improvement over the first (optimistic) candidate exceeds ``z`` standard errors;
    the first otherwise. Returns it with its paired improvement (0 for the first)."""
    base = candidates[0]
    if n < 2:
        return base, 0.0
    best, gain = base, 0.0
    for c in candidates[1:]:
        if len(c.makespans) < n:
            continue  # dropped from the race
        mean, se = _paired(base, c, n)
        if math.isfinite(mean) and mean > 0 and mean > z * se and c.mean(n) < best.mean(n):
            best, gain = c, mean
    return best, gain
