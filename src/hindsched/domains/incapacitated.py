"""The `incapacitated` domain (paper Sec. III-D, VII-C, Fig. 6a and 7).

Four robots and a human work on the assembly template (26 tasks per assembly).
Per assembly, 4 tasks are human-only and 4 robot tasks can fail, each with a
failure probability drawn uniformly in [0.10, 0.20]. A robot that fails a task
fails *early* — at ``failure_fraction`` of the nominal duration — and is
incapacitated: it may start nothing until a human has reset it. The
contingency function F replaces the failed task ``t`` in the HTN by
``seq(t, t/recover, t/redo)``: a human-only recovery task, then a redo copy of
``t`` before ``t``'s successors, and adds the release pair
``(robot, t/recover)`` — the robot is available again when the recovery ends.
A redo can fail again and then nests (``t/redo/recover``, ``t/redo/redo``).

Choices where the paper is vague (each an option):

- the failable tasks are robot tasks a human can do too (``failable_shared``),
  so that prevention — giving the task to the human — is possible; the other
  robot tasks are shared with the human with probability ``shared_fraction``;
- each robot task belongs to one robot drawn at random (1-2 agents per task);
- the recovery takes a human ``human_factor`` times a base duration drawn per
  failable task in ``recovery_range`` (default: the template's duration range);
  it is stored in the task's ``attrs["recovery"]`` so F is a function of the problem;
- a redo has the failed task's agents, durations and failure odds
  (``redo_can_fail: false`` makes redos safe);
- the recovery can be done by any human except the failed agent;
- ``failable_at: bottleneck`` draws the failable tasks among merges, tests and tasks
  of sequential groups (topped up from the other robot tasks if there are fewer),
  where Fig. 7's caption places the cost of a failure: "reactively addressing the
  contingency creates a bottleneck as other agents can not perform tasks due to
  sequential dependencies"; the default ``any`` draws them among all robot tasks.

Regimes (``regime``, issue 10.3). ``mild`` is the defaults above exactly. ``paper``
is calibrated on one observable that no policy controls — the room reactive
replanning leaves above the clairvoyant bound, ``(reactive - bound) / reactive``,
which must reach what the paper's margins over its reactive baseline need (12.5 %
at 26 tasks, 10.2 % at 52) — and on nothing else (never on how a search does):
``benchmarks/regime_sweep.py`` on seeds 200-204, 150 scenarios per setting
(``docs/data/regime-sweep/``). It changes one option: ``recovery_range: [35, 55]``,
a reset of 53-83 time units for the human. The paper bounds only the durations of
the template's atomic tasks ("we randomly generate task durations ranging from 10
to 25 time units"); a reset is a contingency task, which it describes as "a large
delay due to the robot having to recover and try the task again" and as leaving
"bottlenecks where no tasks are completed during the recovery period" (Fig. 7).
With resets as long as a task (the ``mild`` default) handing a failable task of
robot duration d to the human pays only when p > 0.5d / (0.5d + R) ~ 0.25, above
the paper's 0.10-0.20, so prevention would never pay — against the paper's
ablation, where prevention is the dominant mechanism; with the ``paper`` resets it
pays from p ~ 0.11 (d = 17.5, R = 68), inside the paper's range. Everything the paper states
stays as printed: 4 robots and 1 human, 4 human-only and 4 failable tasks per
assembly, failure probabilities 0.10-0.20, human durations 1.5x. The other levers
the sweep tried (constraint level, shared fraction, failure timing, bottleneck
placement) moved the room by under two points. Explicit options override the preset.

Mitigation knowing a failure in hindsight (``anticipate``) adds the recovery
and the redo, and a release triple ``(robot, t/recover, t)``: the robot is down
from the end of the failing attempt (pinned to it) until its recovery ends, so
the anticipated problem counts the robot's idle time as the real contingency
will (a plain release pair would block the robot from time 0, the failing
attempt included). Once the failure happens the triple becomes the pair.
"""

from __future__ import annotations

from typing import Annotated, Any, ClassVar, Literal

import numpy as np
from pydantic import Field, model_validator
from pydantic_core import PydanticCustomError

from hindsched.core.domain import Outcome, failure_end
from hindsched.core.errors import ProblemError
from hindsched.core.htn import Leaf, Seq, replace_leaf
from hindsched.core.model import Problem, Task
from hindsched.core.options import PluginOptions
from hindsched.core.state import State
from hindsched.domains.assembly import (
    MERGE,
    TEST,
    AssemblyDomain,
    AssemblyTemplate,
    TeamOptions,
    TemplateTask,
    build_template,
    human_duration,
    pick_positions,
    problem_name,
    robot_human_durations,
    round_half_up,
    stage_rng,
    team,
    with_preset,
)

__all__ = ["REGIMES", "IncapacitatedDomain", "IncapacitatedOptions"]

Probability = Annotated[float, Field(ge=0.0, le=1.0)]
RECOVERY, REDO = "recovery", "redo"


REGIMES: dict[str, dict[str, Any]] = {
    "mild": {},
    "paper": {"recovery_range": (35, 55)},
}
"""Option presets (issue 10.3): ``mild`` is the defaults; ``paper`` is calibrated on the room
reactive replanning leaves above the clairvoyant bound (see the module docstring)."""


class IncapacitatedOptions(TeamOptions):
    """Options of the incapacitated-robot domain."""

    regime: Literal["paper", "mild"] = Field(
        default="mild",
        description="option preset: mild (the defaults) or paper (calibrated to the room the "
        "paper's margins need); explicit options override it",
    )

    failable: int = Field(default=4, ge=0, description="robot tasks per assembly that can fail")
    failure_range: tuple[Probability, Probability] = Field(
        default=(0.10, 0.20), description="failure probability of a failable task, uniform"
    )
    failure_fraction: float = Field(
        default=0.5, gt=0, le=1, description="a failure ends at this share of the duration"
    )
    failable_shared: bool = Field(default=True, description="a human can do failable tasks too")
    recovery_range: tuple[int, int] | None = Field(
        default=None, description="base duration range of a recovery (default: the template's)"
    )
    redo_can_fail: bool = Field(default=True, description="a redo fails like the original")
    failable_at: Literal["any", "bottleneck"] = Field(
        default="any",
        description="failable tasks among all robot tasks, or among merges, tests and "
        "tasks of sequential groups (bottleneck)",
    )

    def designated_per_assembly(self) -> int:
        return self.human_only + self.failable

    @model_validator(mode="before")
    @classmethod
    def _preset(cls, data: Any) -> Any:
        return with_preset(data, REGIMES)

    @model_validator(mode="after")
    def _ranges(self) -> IncapacitatedOptions:
        lo, hi = self.failure_range
        if lo > hi:
            raise PydanticCustomError(
                "range", "failure_range [{lo}, {hi}] is empty", {"lo": lo, "hi": hi}
            )
        if self.recovery_range is not None:
            a, b = self.recovery_range
            if not 1 <= a <= b:
                raise PydanticCustomError(
                    "range",
                    "recovery_range [{a}, {b}] must have 1 <= low <= high",
                    {"a": a, "b": b},
                )
        return self


class IncapacitatedDomain(AssemblyDomain):
    """Robots fail early, are incapacitated until a human resets them (Sec. VII-C)."""

    name: ClassVar[str] = "incapacitated"
    Options: ClassVar[type[PluginOptions]] = IncapacitatedOptions
    done_agents_matter: ClassVar[bool] = False  # F puts the failed robot into the problem
    options: IncapacitatedOptions

    # -- instances ----------------------------------------------------------------------------
    def generate(self, seed: int | None = None) -> Problem:
        """A problem for these options; ``seed`` overrides the options' seed."""
        opts = self.options if seed is None else self.options.model_copy(update={"seed": seed})
        template = build_template(opts, opts.min_tasks_per_assembly())
        agents, robots, humans = team(opts.robots, opts.humans)
        team_rng, fail_rng = stage_rng(opts.seed, "team"), stage_rng(opts.seed, "failure")
        lo, hi = opts.failure_range
        rec_lo, rec_hi = opts.recovery_range or (opts.min_duration, opts.max_duration)
        tasks = []
        for members in template.by_assembly().values():
            human_only = pick_positions(team_rng, len(members), opts.human_only)
            failable = _failable_positions(team_rng, members, template, opts, human_only)
            for i, t in enumerate(members):
                shared = bool(team_rng.random() < opts.shared_fraction)
                robot = robots[int(team_rng.integers(len(robots)))]
                attrs = t.attrs()
                failure = {}
                if i in failable:
                    shared = shared or opts.failable_shared
                    failure = {robot: round(float(fail_rng.uniform(lo, hi)), 4)}
                    base = int(fail_rng.integers(rec_lo, rec_hi + 1))
                    attrs["recovery"] = human_duration(base, opts.human_factor)
                durations = robot_human_durations(
                    t, i in human_only, shared, robot, humans, opts.human_factor
                )
                tasks.append(Task(t.id, durations, failure, kind=t.kind, attrs=attrs))
        return Problem(problem_name(self.name, opts), agents, tuple(tasks), template.htn)

    # -- T(s_tau, a, s'_tau) ------------------------------------------------------------------
    def failure_duration(self, duration: int) -> int:
        """When a failure ends: ``failure_fraction`` of the nominal duration, at least 1."""
        return failure_end(duration, self.options.failure_fraction)

    # -- F(tau, T, HTN) -----------------------------------------------------------------------
    def contingency(self, state: State, task: str, agent: str, outcome: Outcome) -> Problem:
        """Fig. 6a: ``seq(t, t/recover, t/redo)`` in place of ``t``; ``agent`` released by the
        recovery."""
        if outcome.nominal:
            return state.problem
        return self._contingent(state.problem, task, agent, release=True)

    def foreseen(self, state: State, task: str, agent: str, outcome: Outcome) -> Problem:
        """The recovery and redo a failing attempt will need (mitigation, eq. 13), the robot
        down from its failing attempt's end until recovered (see the module docstring)."""
        if f"{task}/redo" in state.problem.task_index:
            return state.problem
        return self._contingent(state.problem, task, agent, release=False)

    def _contingent(self, problem: Problem, task: str, agent: str, release: bool) -> Problem:
        return self.cached_problem(
            (problem, task, agent, release), lambda: self._build(problem, task, agent, release)
        )

    def _build(self, problem: Problem, task: str, agent: str, release: bool) -> Problem:
        recover_id = f"{task}/recover"
        pair = (agent, recover_id)
        if recover_id in problem.task_index:  # anticipated already: the failure has happened
            if not release or pair in problem.releases:
                return problem
            kept = tuple(r for r in problem.releases if r[:2] != pair)
            return problem.replace(releases=(*kept, pair))
        t = problem.task(task)
        recover = Task(
            recover_id,
            self._recovery_durations(problem, t, agent),
            kind=RECOVERY,
            attrs={**_assembly_of(t), "origin": task},
        )
        failure = t.failure if self.options.redo_can_fail else {}
        redo = Task(f"{task}/redo", t.durations, failure, REDO, {**t.attrs, "origin": task})
        htn = replace_leaf(problem.htn, task, Seq((Leaf(task), Leaf(recover.id), Leaf(redo.id))))
        releases = (*problem.releases, pair if release else (*pair, task))
        return problem.replace(tasks=(*problem.tasks, recover, redo), htn=htn, releases=releases)

    def _recovery_durations(self, problem: Problem, t: Task, agent: str) -> dict[str, int]:
        humans = [a.id for a in problem.agents if a.kind == "human" and a.id != agent]
        if not humans:
            raise ProblemError(f"task {t.id}: no human other than {agent} to recover {agent}")
        duration = t.attrs.get("recovery")
        if not isinstance(duration, int):
            opts = self.options
            base = round_half_up((opts.min_duration + opts.max_duration) / 2)
            duration = human_duration(base, opts.human_factor)
        return {h: duration for h in humans}


def _failable_positions(
    rng: np.random.Generator,
    members: list[TemplateTask],
    template: AssemblyTemplate,
    opts: IncapacitatedOptions,
    human_only: set[int],
) -> set[int]:
    """Positions of an assembly's failable tasks. ``bottleneck``: merges, tests and tasks
    of sequential groups first (Fig. 7: a failure there stops its successors), topped up
    from the other robot tasks when there are fewer of them than ``failable``."""
    if opts.failable_at == "any":
        return pick_positions(rng, len(members), opts.failable, human_only)
    pool = {
        i
        for i, t in enumerate(members)
        if i not in human_only and (t.kind in (MERGE, TEST) or t.group in template.sequential)
    }
    if len(pool) >= opts.failable:
        outside = set(range(len(members))) - pool
        return pick_positions(rng, len(members), opts.failable, outside)
    return pool | pick_positions(rng, len(members), opts.failable - len(pool), human_only | pool)


def _assembly_of(t: Task) -> dict[str, object]:
    return {"assembly": t.attrs["assembly"]} if "assembly" in t.attrs else {}
