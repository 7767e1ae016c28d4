"""Tiny test domains whose right answers can be worked out by hand."""

from __future__ import annotations

import math

from hindsched.core.domain import FAILURE, Domain, Outcome
from hindsched.core.htn import Leaf, Seq, replace_leaf
from hindsched.core.model import Agent, Problem, Task
from hindsched.core.options import PluginOptions
from hindsched.core.state import SUCCESS


class FixOptions(PluginOptions):
    fixer: str = "A1"
    fix_duration: int = 10


class Fixable(Domain):
    """A failed task is repaired by a fix task of the fixer agent (no redo)."""

    name = "toy-fixable"
    Options = FixOptions
    options: FixOptions

    def contingency(self, state, task, agent, outcome):
        problem = state.problem
        fix = Task(f"{task}/fix", {self.options.fixer: self.options.fix_duration}, kind="fix")
        htn = replace_leaf(problem.htn, task, Seq((Leaf(task), Leaf(fix.id))))
        return problem.replace(tasks=(*problem.tasks, fix), htn=htn)


class StallOptions(PluginOptions):
    human: str = "H1"
    recovery_duration: int = 8
    fail_fraction: float = 0.5


class Stall(Domain):
    """A robot that fails stops halfway, waits for the human's recovery, then the task is redone."""

    name = "toy-stall"
    Options = StallOptions
    options: StallOptions

    def outcomes(self, state, task, agent):
        t = state.problem.task(task)
        d, p = t.durations[agent], t.failure_prob(agent)
        if p <= 0:
            return (Outcome(SUCCESS, 1.0, d),)
        early = max(1, math.ceil(self.options.fail_fraction * d))
        return (Outcome(SUCCESS, 1 - p, d), Outcome(FAILURE, p, early))

    def contingency(self, state, task, agent, outcome):
        problem = state.problem
        failed = problem.task(task)
        recover = Task(
            f"{task}/recover", {self.options.human: self.options.recovery_duration}, kind="recovery"
        )
        redo = Task(f"{task}/redo", failed.durations, failed.failure, kind="redo")
        htn = replace_leaf(problem.htn, task, Seq((Leaf(task), Leaf(recover.id), Leaf(redo.id))))
        return problem.replace(
            tasks=(*problem.tasks, recover, redo),
            htn=htn,
            releases=(*problem.releases, (agent, recover.id)),
        )


def mitigation_problem(p: float = 0.3) -> Problem:
    """Paper Fig. 3 in numbers: tau3 may fail and then needs A1's fix; tau2 precedes tau4.

    Optimistic: tau2 first (makespan 20) beats tau3 first (21). If tau3 fails, tau2 first
    ends at 30 and tau3 first still at 21, so tau3 first costs 21 < 20 + 10p for p > 0.1.
    """
    agents = (Agent("A1"), Agent("A2"))
    tasks = (
        Task("tau1", {"A1": 10}),
        Task("tau2", {"A2": 10}),
        Task("tau3", {"A2": 10}, failure={"A2": p}),
        Task("tau4", {"A1": 1}),
    )
    from hindsched.core.htn import Par

    htn = Par((Leaf("tau1"), Seq((Leaf("tau2"), Leaf("tau4"))), Leaf("tau3")))
    return Problem("fig3", agents, tasks, htn)


def prevention_problem(p: float = 0.3) -> Problem:
    """X is as fast on R1 (fails with probability p) as on R2 (never fails); Z is faster on
    R2. Optimistic: X on R1, Z on R2 (10). Safe: X on R2, Z on R1 (11). If X fails on R1
    (halfway at 5, then 8 of recovery and the redo from 13), the best finish is 23: expected
    10 + 13p."""
    agents = (Agent("R1"), Agent("R2"), Agent("H1", "human"))
    tasks = (
        Task("X", {"R1": 10, "R2": 10}, failure={"R1": p}),
        Task("Z", {"R2": 10, "R1": 11}),
    )
    from hindsched.core.htn import Par

    return Problem("prevent", agents, tasks, Par((Leaf("X"), Leaf("Z"))))
