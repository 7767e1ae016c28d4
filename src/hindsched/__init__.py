"""hindsched: proactive, contingency-aware task allocation and scheduling for
multi-robot multi-human cells by hindsight optimization."""

from hindsched.core.domain import FAILURE, Attempt, Domain, Outcome, Scenario, failure_end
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
from hindsched.core.htn import Leaf, Node, Par, Seq, replace_leaf
from hindsched.core.model import Agent, Problem, Task
from hindsched.core.options import PluginOptions
from hindsched.core.plugins import get_plugin, registry
from hindsched.core.problem_file import read_problem, write_problem
from hindsched.core.schedule import Assignment, Schedule, Status, check_schedule
from hindsched.core.scheduling import SchedulingProblem, determinize
from hindsched.core.solver import Solver, SolverOptions
from hindsched.core.state import SUCCESS, AgentStatus, Phase, State, TaskState
from hindsched.core.trajectory import Step, Trajectory, extract_trajectory
from hindsched.domains.assembly import (
    AssemblyTemplate,
    TemplateOptions,
    TemplateTask,
    build_template,
    human_duration,
    pick_positions,
    problem_name,
    round_half_up,
    stage_rng,
)
from hindsched.domains.scenarios import evaluation_scenarios, random_scenarios

__version__ = "0.1.0"

__all__ = [
    "FAILURE",
    "SUCCESS",
    "Action",
    "Agent",
    "AgentStatus",
    "AssemblyTemplate",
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
    "TemplateOptions",
    "TemplateTask",
    "Trajectory",
    "Transition",
    "__version__",
    "apply_action",
    "build_template",
    "check_schedule",
    "determinize",
    "evaluation_scenarios",
    "extract_trajectory",
    "failure_end",
    "get_plugin",
    "hookimpl",
    "human_duration",
    "make_action",
    "pick_positions",
    "problem_name",
    "random_scenarios",
    "read_problem",
    "registry",
    "replace_leaf",
    "round_half_up",
    "stage_rng",
    "transitions",
    "write_problem",
]
