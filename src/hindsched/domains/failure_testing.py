"""The `failure_testing` domain (paper Sec. III-D, VII-D, Fig. 6b and 8).

Agents: a Tester, a Rework agent, three robots with distinct task proficiencies
and a human who can do every assembly task. Tests are the Tester's; every other
task of the assembly template is the human's and, for ``robot_fraction`` of
them, one robot's too (1-2 agent types per task). A quarter of all tasks
(``failable_fraction``) can fail: a robot succeeds with a probability drawn in
[0.80, 0.90], the human with 0.95.

A failure is **latent**: the task itself ends normally, and the failure shows
only at the assembly's next test. A test *covers* the failable tasks done since
the assembly's last passed test (``attrs["covers"]``: the functionality test
covers the subassemblies and the merge, the final test the external parts).
Its outcome distribution follows from who did each covered task — completed
tasks record their agent, so the state hides nothing. A failed test's outcome
lists the failed tasks in ``detail``; the contingency function F replaces the
test ``x`` by ``seq(x, x/rework, copies, x/retest)``: a rework task (Rework
agent) that disassembles the assembly, reassembly copies ``t/redo`` of the
failed tasks (in their original order) and a re-test covering the copies, which
can fail again with their own draws (ids then nest: ``x/retest/rework``).

Choices where the paper is vague (each an option):

- "25% of tasks" is of all tasks, rounded half up, chosen among non-test tasks;
- each robot-capable task belongs to one robot drawn at random, which gives the
  three robots distinct proficiencies; the Tester's and Rework agent's
  durations are the base durations (they are stations, not humans);
- the rework takes a base duration drawn per test in ``rework_range`` (default:
  the template's range), stored in the test's ``attrs["rework"]``;
- a test's outcome list (T) holds success and every set of at most
  ``max_joint_failures`` failed tasks, renormalised, so that searches branch
  boundedly; executing against a scenario (``realize``) is exact whatever the
  number of failures;
- probabilities are rounded to 4 decimals so problem files round-trip.

Regimes (``regime``, issue 10.3), as in the ``incapacitated`` domain. ``mild`` is the
defaults above exactly. ``paper`` is calibrated on one observable that no policy
controls — the room reactive replanning leaves above the clairvoyant bound of latent
failures, ``(reactive - bound) / reactive``, which must reach what the paper's margins
over its reactive baseline (R-MILP) need: 7.9 % at 30 tasks, 14.5 % at 50 — and on
nothing else (never on how a search does): ``benchmarks/regime_sweep.py`` on instances
of seeds 10-14 (Table III's is seed 3), sampled scenarios at 30 and 50 tasks and the
predefined evaluation set at 30 (``docs/data/regime-sweep-ft/``). It changes one option:
``rework_range: [60, 90]``. The paper bounds only the atomic tasks' durations ("For the
atomic tasks, we randomly generate task durations ranging from 10 to 25 time units",
Sec. VII-A); a rework is a contingency task in which "the assembly is disassembled, and
the issue is resolved" — the whole assembly, not one part — and "Without proactively
managing the contingency, the rework tasks become a major bottleneck in Figure 8"
(Sec. VII-D). A rework as long as one atomic task (the ``mild`` default, 10-25) is no
bottleneck: the room is 10 % at 50 tasks on the calibration instances, below the
paper's 14.5 %; reworks of 40-60 reach 14.6 % there (at the target, no margin), 60-90
reach 18.3 % (30.0 % on the predefined scenarios at 30 tasks, 16.1 % on sampled ones).
The 50-task figure rests on five sampled scenarios only, and the other levers (where the
failable tasks sit, test durations, agents per task) were not swept. On Table III's own
instance (seed 3, its predefined scenarios) the paper regime's room is 25.4 % at 30 tasks
but 13.3 % at 50, short of the 14.5 % (``docs/data/table3-2026-12-17/``).
Everything the paper states stays as printed: the Tester, the Rework agent, three
robots and a human, tasks of 1-2 agent types, 25 % of tasks failable, success
0.80-0.90 for a robot and 0.95 for the human, the functionality and final tests.
Explicit options override the preset (``{regime: paper, rework_range: [10, 25]}`` is
mild's reworks); on the same seed the two regimes differ in the rework durations only.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Iterable, Mapping
from functools import lru_cache
from typing import Annotated, Any, ClassVar, Literal

from pydantic import Field, model_validator
from pydantic_core import PydanticCustomError

from hindsched.core.domain import FAILURE, Attempt, Domain, Outcome, Scenario
from hindsched.core.errors import ProblemError
from hindsched.core.htn import Leaf, Node, Par, Seq, replace_leaf, restrict
from hindsched.core.model import Agent, Problem, Task
from hindsched.core.options import PluginOptions
from hindsched.core.state import SUCCESS, Phase, State
from hindsched.domains.assembly import (
    TEST,
    TemplateOptions,
    build_template,
    human_duration,
    problem_name,
    round_half_up,
    stage_rng,
    with_preset,
)

__all__ = ["REGIMES", "FailureTestingDomain", "FailureTestingOptions"]

Probability = Annotated[float, Field(ge=0.0, le=1.0)]
REWORK, REASSEMBLY = "rework", "reassembly"
TESTER, REWORKER = "Tester", "Rework"
PAPER_REWORK = (60, 90)
_CACHE_SIZE = 4096


REGIMES: dict[str, dict[str, Any]] = {
    "mild": {},
    "paper": {"rework_range": PAPER_REWORK},
}
"""Option presets (issue 10.3): ``mild`` is the defaults; ``paper`` is calibrated on the room
reactive replanning leaves above the clairvoyant bound (see the module docstring)."""


class FailureTestingOptions(TemplateOptions):
    """Options of the failure-testing domain."""

    regime: Literal["paper", "mild"] = Field(
        default="mild",
        description="option preset: mild (the defaults) or paper (calibrated to the room the "
        "paper's margins need); explicit options override it",
    )
    robots: int = Field(default=3, ge=1, description="robots R1..Rn")
    humans: int = Field(default=1, ge=1, description="humans H1..Hn, each able to do every task")
    robot_fraction: float = Field(
        default=0.8, ge=0, le=1, description="share of assembly tasks one robot can do too"
    )
    failable_fraction: float = Field(default=0.25, ge=0, le=1, description="share that can fail")
    robot_success: tuple[Probability, Probability] = Field(
        default=(0.80, 0.90), description="success probability of a robot, uniform in range"
    )
    human_success: Probability = Field(default=0.95, description="success probability of a human")
    rework_range: tuple[int, int] | None = Field(
        default=None, description="base duration range of a rework (default: the template's)"
    )
    max_joint_failures: int = Field(
        default=3, ge=1, description="a test's outcome list holds up to this many failed tasks"
    )

    @model_validator(mode="before")
    @classmethod
    def _preset(cls, data: Any) -> Any:
        return with_preset(data, REGIMES)

    @model_validator(mode="after")
    def _ranges(self) -> FailureTestingOptions:
        lo, hi = self.robot_success
        if lo > hi:
            raise PydanticCustomError(
                "range", "robot_success [{lo}, {hi}] is empty", {"lo": lo, "hi": hi}
            )
        if self.rework_range is not None:
            a, b = self.rework_range
            if not 1 <= a <= b:
                raise PydanticCustomError(
                    "range", "rework_range [{a}, {b}] must have 1 <= low <= high", {"a": a, "b": b}
                )
        return self


class FailureTestingDomain(Domain):
    """Latent task failures found at the assembly's tests, then rework (Sec. VII-D)."""

    name: ClassVar[str] = "failure_testing"
    Options: ClassVar[type[PluginOptions]] = FailureTestingOptions
    options: FailureTestingOptions

    def __init__(self, options: PluginOptions | Mapping[str, Any] | None = None) -> None:
        super().__init__(options)
        self._contingencies: dict[tuple[Problem, str, tuple[str, ...]], Problem] = {}

    def __getstate__(self) -> dict[str, object]:
        return {**self.__dict__, "_contingencies": {}}

    # -- instances ----------------------------------------------------------------------------
    def generate(self, seed: int | None = None) -> Problem:
        """A problem for these options; ``seed`` overrides the options' seed."""
        opts = self.options if seed is None else self.options.model_copy(update={"seed": seed})
        template = build_template(opts)
        robots = [f"R{i}" for i in range(1, opts.robots + 1)]
        humans = [f"H{i}" for i in range(1, opts.humans + 1)]
        agents = (
            Agent(TESTER, "tester"),
            Agent(REWORKER, "rework"),
            *(Agent(r, "robot") for r in robots),
            *(Agent(h, "human") for h in humans),
        )
        team_rng, fail_rng = stage_rng(opts.seed, "team"), stage_rng(opts.seed, "failure")
        work = [t for t in template.tasks if t.kind != TEST]
        n_fail = min(len(work), round_half_up(opts.failable_fraction * len(template.tasks)))
        failable = {work[int(i)].id for i in fail_rng.choice(len(work), n_fail, replace=False)}
        rework_lo, rework_hi = opts.rework_range or (opts.min_duration, opts.max_duration)
        lo, hi = opts.robot_success
        human_fail = round(1.0 - opts.human_success, 4)
        tasks: list[Task] = []
        section: list[str] = []
        for t in template.tasks:
            attrs = t.attrs()
            if t.kind == TEST:
                attrs["covers"] = tuple(c for c in section if c in failable)
                attrs["rework"] = int(fail_rng.integers(rework_lo, rework_hi + 1))
                tasks.append(Task(t.id, {TESTER: t.base}, kind=t.kind, attrs=attrs))
                section = []
                continue
            section.append(t.id)
            durations = {h: human_duration(t.base, opts.human_factor) for h in humans}
            robot = robots[int(team_rng.integers(len(robots)))]
            if team_rng.random() < opts.robot_fraction:
                durations = {robot: t.base, **durations}
            failure: dict[str, float] = {}
            if t.id in failable:
                p_robot = round(1.0 - float(fail_rng.uniform(lo, hi)), 4)
                failure = {a: (p_robot if a in robots else human_fail) for a in durations}
                failure = {a: p for a, p in failure.items() if p > 0.0}
            tasks.append(Task(t.id, durations, failure, kind=t.kind, attrs=attrs))
        return Problem(problem_name(self.name, opts), agents, tuple(tasks), template.htn)

    def predefined_scenarios(self, problem: Problem, seed: int = 0) -> tuple[Scenario, ...]:
        """The paper's evaluation set: 10 scenarios with 1-8 failing tasks and one with none
        (see :func:`hindsched.domains.scenarios.evaluation_scenarios`)."""
        from hindsched.domains.scenarios import evaluation_scenarios

        return evaluation_scenarios(problem, seed)

    # -- T(s_tau, a, s'_tau) ------------------------------------------------------------------
    def outcomes(self, state: State, task: str, agent: str) -> tuple[Outcome, ...]:
        """An assembly task always ends nominally (its failure is latent); a test fails with
        every set of failed covered tasks (up to ``max_joint_failures``)."""
        t = state.problem.task(task)
        d = t.durations[agent]
        if t.kind != TEST:
            return (Outcome(SUCCESS, 1.0, d),)
        return _test_outcomes(d, _risks(state, t), self.options.max_joint_failures)

    def planned_outcome(
        self, state: State, task: str, agent: str, failing: frozenset[Attempt] = frozenset()
    ) -> Outcome:
        """A test fails with the covered attempts in ``failing``; without any, it passes. The
        determinized problem holds a rework only where ``failing`` anticipated it, so a test
        planned to fail on its own (covered tasks failing with p > 0.5, outside the paper's
        range) would leave its rework unscheduled and the plan stuck."""
        t = state.problem.task(task)
        d = t.durations[agent]
        if t.kind != TEST:
            return Outcome(SUCCESS, 1.0, d)
        risks = _risks(state, t)
        failed = tuple(c for c, _, a in risks if (c, a) in failing)
        return _outcome_for(d, risks, failed, self.options.max_joint_failures)

    def planned_duration(
        self, state: State, task: str, agent: str, failing: frozenset[Attempt] = frozenset()
    ) -> int:
        """The nominal duration: an assembly task's failure is latent, and every outcome of a
        test, passed or failed, takes the test's own time (a failure adds rework tasks, not
        time to the test; see :func:`_test_outcomes`)."""
        return state.problem.task(task).durations[agent]

    def planned_is_static(self, task: Task) -> bool:
        """True for every task: planned durations are the nominal ones, whoever did the
        tasks a test covers (:meth:`planned_duration`)."""
        return True

    def culprits(
        self, state: State, task: str, agent: str, outcome: Outcome
    ) -> tuple[Attempt, ...]:
        """The failed assembly tasks a failed test revealed, with the agent who did each."""
        if outcome.nominal:
            return ()
        return tuple((c, _agent_of(state, c)) for c in outcome.detail)

    def realize(self, state: State, task: str, agent: str, scenario: Scenario) -> Outcome:
        """A test fails with the covered tasks whose draw is below the failure probability of
        the agent who did them (common random numbers); other tasks end nominally."""
        t = state.problem.task(task)
        d = t.durations[agent]
        if t.kind != TEST:
            return Outcome(SUCCESS, 1.0, d)
        risks = _risks(state, t)
        failed = tuple(c for c, p, _ in risks if scenario.draw(c) < p)
        return _outcome_for(d, risks, failed, self.options.max_joint_failures)

    def fails_in(self, state: State, task: str, agent: str, scenario: Scenario) -> bool:
        """Whether ``scenario`` makes ``agent`` doing ``task`` fail, latently: the attempt ends
        nominally, but its covering test will fail with it (what :meth:`realize` decides at
        the test). A test itself fails only through the attempts it covers. Used by the
        clairvoyant bound (``hindsched.experiments.clairvoyant``)."""
        t = state.problem.task(task)
        return t.kind != TEST and scenario.draw(task) < t.failure_prob(agent)

    # -- F(tau, T, HTN) -----------------------------------------------------------------------
    def contingency(self, state: State, task: str, agent: str, outcome: Outcome) -> Problem:
        """Fig. 6b: ``seq(x, x/rework, reassembly copies, x/retest)`` in place of the test."""
        if outcome.nominal or not outcome.detail:
            return state.problem
        return self._rework(state.problem, task, tuple(outcome.detail))

    def anticipate(self, state: State, failing: Iterable[Attempt]) -> Problem:
        """The rework that ``failing`` attempts will cause at their covering tests, ahead of
        time (tests that pass or already ran add nothing)."""
        failing = frozenset(failing)
        if not failing:
            return state.problem
        current = state
        handled: set[str] = set()
        while True:
            problem = current.problem
            todo = None
            for t in problem.tasks:
                if t.kind != TEST or t.id in handled or current.is_done(t.id):
                    continue
                handled.add(t.id)
                failed = tuple(c for c in t.attrs.get("covers", ()) if _fails(current, c, failing))
                if failed:
                    todo = (t.id, failed)
                    break
            if todo is None:
                return problem
            current = current.with_problem(self._rework(problem, *todo))

    def _rework(self, problem: Problem, test: str, failed: tuple[str, ...]) -> Problem:
        key = (problem, test, failed)
        cached = self._contingencies.get(key)
        if cached is not None:
            return cached
        if f"{test}/rework" in problem.task_index:  # anticipated already
            return problem
        t = problem.task(test)
        reworkers = [a.id for a in problem.agents if a.kind == "rework"]
        if not reworkers:
            raise ProblemError(f"test {test} failed but the problem has no rework agent")
        base = t.attrs.get("rework")
        if not isinstance(base, int):
            base = round_half_up((self.options.min_duration + self.options.max_duration) / 2)
        assembly = {"assembly": t.attrs["assembly"]} if "assembly" in t.attrs else {}
        rework = Task(
            f"{test}/rework",
            {a: base for a in reworkers},
            kind=REWORK,
            attrs={**assembly, "origin": test},
        )
        copies = {c: _copy(problem.task(c)) for c in failed}
        retest = Task(
            f"{test}/retest",
            t.durations,
            t.failure,
            kind=TEST,
            attrs={**t.attrs, "covers": tuple(copies[c].id for c in failed), "origin": test},
        )
        order = restrict(problem.htn, failed)
        assert order is not None
        repair = Seq((Leaf(test), Leaf(rework.id), _renamed(order, copies), Leaf(retest.id)))
        result = problem.replace(
            tasks=(*problem.tasks, rework, *copies.values(), retest),
            htn=replace_leaf(problem.htn, test, repair),
        )
        if len(self._contingencies) >= _CACHE_SIZE:
            self._contingencies.clear()
        self._contingencies[key] = result
        return result


def _copy(task: Task) -> Task:
    attrs = {**task.attrs, "origin": task.id}
    return Task(f"{task.id}/redo", task.durations, task.failure, REASSEMBLY, attrs)


def _renamed(node: Node, copies: dict[str, Task]) -> Node:
    if isinstance(node, Leaf):
        return Leaf(copies[node.task].id)
    children = tuple(_renamed(c, copies) for c in node.children)
    return Seq(children) if isinstance(node, Seq) else Par(children)


def _agent_of(state: State, task: str) -> str:
    agent = state.of(task).agent
    if agent is None:
        raise ProblemError(f"task {task} is covered by a test that ran before it started")
    return agent


def _risks(state: State, test: Task) -> tuple[tuple[str, float, str], ...]:
    """``(task, failure probability, agent)`` of the covered tasks started so far that can fail
    with the agent who did them."""
    problem = state.problem
    out = []
    for c in test.attrs.get("covers", ()):
        agent = state.of(c).agent
        if agent is None:
            continue
        p = problem.task(c).failure_prob(agent)
        if p > 0.0:
            out.append((c, p, agent))
    return tuple(out)


def _fails(state: State, task: str, failing: frozenset[Attempt]) -> bool:
    """Whether ``failing`` says this covered task fails: by its agent if it started, else by
    the agent ``failing`` names (the determinization pins it there)."""
    if task not in state.problem.task_index:
        return False
    ts = state.of(task)
    t = state.problem.task(task)
    if ts.phase is not Phase.PENDING:
        assert ts.agent is not None
        return (task, ts.agent) in failing and t.failure_prob(ts.agent) > 0.0
    return any((task, a) in failing and t.failure_prob(a) > 0.0 for a in t.durations)


def _probability(risks: tuple[tuple[str, float, str], ...], failed: Iterable[str]) -> float:
    bad = set(failed)
    return math.prod(p if c in bad else 1.0 - p for c, p, _ in risks)


@lru_cache(maxsize=65536)
def _test_outcomes(
    duration: int, risks: tuple[tuple[str, float, str], ...], cap: int
) -> tuple[Outcome, ...]:
    """Success and each failed set of at most ``cap`` covered tasks, renormalised when the cap
    cuts some off."""
    names = [c for c, _, _ in risks]
    sets = [s for k in range(min(cap, len(names)) + 1) for s in itertools.combinations(names, k)]
    probs = [_probability(risks, s) for s in sets]
    total = math.fsum(probs)
    scale = 1.0 if len(sets) == 2 ** len(names) or total <= 0.0 else 1.0 / total
    return tuple(
        Outcome(FAILURE if s else SUCCESS, p * scale, duration, s)
        for s, p in zip(sets, probs, strict=True)
        if p > 0.0
    )


def _outcome_for(
    duration: int, risks: tuple[tuple[str, float, str], ...], failed: tuple[str, ...], cap: int
) -> Outcome:
    """The outcome in which exactly ``failed`` failed (from the outcome list when it is there)."""
    known = _outcome_index(duration, risks, cap)
    found = known.get(failed)
    if found is not None:
        return found
    order = {c: i for i, (c, _, _) in enumerate(risks)}
    failed = tuple(sorted(set(failed), key=order.__getitem__))
    found = known.get(failed)
    if found is not None:
        return found
    return Outcome(FAILURE if failed else SUCCESS, _probability(risks, failed), duration, failed)


@lru_cache(maxsize=65536)
def _outcome_index(
    duration: int, risks: tuple[tuple[str, float, str], ...], cap: int
) -> dict[tuple[str, ...], Outcome]:
    return {o.detail: o for o in _test_outcomes(duration, risks, cap)}
