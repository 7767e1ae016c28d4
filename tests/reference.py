"""An exhaustive reference scheduler for tiny problems: the independent route to optima.

Every semi-active schedule is the serial placement of tasks in start-time order
(each task appended after the earlier tasks of its agent), so enumerating all
precedence-respecting orders and all modes, with a simple bound, finds an
optimal makespan. Only for a handful of tasks.
"""

from __future__ import annotations

from hindsched.core.scheduling import SchedulingProblem


def optimal_makespan(problem: SchedulingProblem) -> int | None:
    """The optimal makespan by enumeration, or None when infeasible."""
    n = len(problem.tasks)
    preds = problem.predecessors
    release_of: dict[int, list[int]] = {}
    for k, i in problem.releases:
        release_of.setdefault(k, []).append(i)
    best = [None]

    def rec(done: dict[int, int], agent_free: dict[int, int], makespan: int) -> None:
        if best[0] is not None and makespan >= best[0]:
            return
        if len(done) == n:
            best[0] = makespan
            return
        for i in range(n):
            if i in done or any(p not in done for p in preds[i]):
                continue
            if (
                problem.running
                and i not in problem.running
                and any(r not in done for r in problem.running)
            ):
                continue  # running tasks sit at 0: place them first
            for k, d in problem.modes[i]:
                blockers = [r for r in release_of.get(k, []) if r != i]
                if any(r not in done for r in blockers):
                    continue
                start = max(
                    [agent_free.get(k, 0)]
                    + [done[p] for p in preds[i]]
                    + [done[r] for r in blockers]
                )
                if i in problem.running and start != 0:
                    continue
                done[i] = start + d
                old = agent_free.get(k)
                agent_free[k] = start + d
                rec(done, agent_free, max(makespan, start + d))
                del done[i]
                if old is None:
                    del agent_free[k]
                else:
                    agent_free[k] = old

    rec({}, {}, 0)
    return best[0]
