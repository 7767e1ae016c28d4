from __future__ import annotations

from hindsched.core.domain import Domain
from hindsched.core.dynamics import apply_action, make_action
from hindsched.core.schedule import Assignment, Schedule, Status
from hindsched.core.scheduling import determinize
from hindsched.core.state import State
from hindsched.core.trajectory import extract_trajectory
from hindsched.solvers.dispatch import dispatch_schedule


def hand_schedule() -> Schedule:
    # a: R1 [0,4); b: R2 [0,3); c: R2 [4,6); d: H1 [6,11); e: R1 [6,9)
    rows = [
        ("a", "R1", 0, 4),
        ("b", "R2", 0, 3),
        ("c", "R2", 4, 6),
        ("d", "H1", 6, 11),
        ("e", "R1", 6, 9),
    ]
    return Schedule.from_assignments(Status.FEASIBLE, [Assignment(*r) for r in rows])


def test_epochs_are_task_ends_and_actions_the_tasks_starting_there(tiny):
    traj = extract_trajectory(State.initial(tiny), hand_schedule())
    times = [step.state.time for step in traj.steps]
    assert times == [0, 3, 4, 6, 9]
    actions = traj.actions
    assert actions[0] == make_action([("a", "R1"), ("b", "R2")])
    assert actions[1] == ()  # b ended at 3, nothing starts: a no-op
    assert actions[2] == make_action([("c", "R2")])
    assert actions[3] == make_action([("d", "H1"), ("e", "R1")])
    assert actions[4] == ()
    assert traj.makespan == 11 and traj.final.is_goal


def test_each_step_state_is_the_previous_next_state(tiny):
    traj = extract_trajectory(State.initial(tiny), hand_schedule())
    for before, after in zip(traj.steps, traj.steps[1:], strict=False):
        assert before.next_state == after.state


def test_trajectory_from_a_running_state_uses_relative_times(tiny):
    domain = Domain()
    s = apply_action(State.initial(tiny), make_action([("a", "H1")]))
    s = State(2, s.problem, s.tasks)  # two time units into a (6 long on H1)
    sp = determinize(s, domain)
    schedule = dispatch_schedule(sp)
    traj = extract_trajectory(s, schedule, domain)
    assert traj.final.is_goal
    assert traj.makespan == s.time + schedule.makespan
    assert traj.final.of("a").agent == "H1" and traj.final.of("a").end == 6
