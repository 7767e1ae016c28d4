"""hindsched: proactive, contingency-aware task allocation and scheduling for
multi-robot multi-human cells by hindsight optimization."""

from hindsched.core.domain import FAILURE, Attempt, Domain, Outcome, Scenario
from hindsched.core.dynamics import (
    Action,
    Event,
    Transition,
    apply_action,
    make_action,
    transitions,
)
from hindsched.core.errors import (
    ConfigError,
    HindschedError,
    InputError,
    InvalidActionError,
    PluginError,
    ProblemError,
    SolverUnavailableError,
)
from hindsched.core.hookspecs import hookimpl
from hindsched.core.htn import Leaf, Node, Par, Seq
from hindsched.core.model import Agent, Problem, Task
from hindsched.core.options import PluginOptions
from hindsched.core.plugins import get_plugin, registry
from hindsched.core.problem_file import read_problem, write_problem
from hindsched.core.schedule import Assignment, Schedule, Status, check_schedule
from hindsched.core.scheduling import SchedulingProblem, determinize
from hindsched.core.solver import Solver, SolverOptions
from hindsched.core.state import SUCCESS, AgentStatus, Phase, State, TaskState
from hindsched.core.trajectory import Step, Trajectory, extract_trajectory

__version__ = "0.1.0"

__all__ = [
    "FAILURE",
    "SUCCESS",
    "Action",
    "Agent",
    "AgentStatus",
    "Assignment",
    "Attempt",
    "ConfigError",
    "Domain",
    "Event",
    "HindschedError",
    "InputError",
    "InvalidActionError",
    "Leaf",
    "Node",
    "Outcome",
    "Par",
    "Phase",
    "PluginError",
    "PluginOptions",
    "Problem",
    "ProblemError",
    "Scenario",
    "Schedule",
    "SchedulingProblem",
    "Seq",
    "Solver",
    "SolverOptions",
    "SolverUnavailableError",
    "State",
    "Status",
    "Step",
    "Task",
    "TaskState",
    "Trajectory",
    "Transition",
    "__version__",
    "apply_action",
    "check_schedule",
    "determinize",
    "extract_trajectory",
    "get_plugin",
    "hookimpl",
    "make_action",
    "read_problem",
    "registry",
    "transitions",
    "write_problem",
]
