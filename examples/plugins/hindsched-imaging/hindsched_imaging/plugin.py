"""The `imaging` domain: insertions that fail on slot-location uncertainty (paper Sec. I, Fig. 2).

"Consider a scenario where a robotic manipulator is performing an insertion task.
However, this task may fail due to the high uncertainty in the slot location" — and
the paper names the three ways to reason about it, which this domain makes possible:

- **recovery**: "the robot can plan to attempt the task again by waiting for the mobile
  agent to perform high-resolution imaging". A failed insertion ``t`` is followed by
  ``t/image`` (a mobile agent) and then ``t/retry`` (the robot that failed, which now
  knows the slot and does not fail again unless ``retry_can_fail``). The contingency
  function F replaces ``t`` in the HTN by ``seq(t, t/image, t/retry)``; with
  ``robot_waits`` the robot holds the part and may start nothing until the image ends
  (release pair ``(robot, t/image)``);
- **mitigation**: "performing the task earlier or later when the mobile agent is more
  likely to be available for imaging". The mobile agent has work of its own — the
  assemblies' tests (inspection by imaging) and ``scans`` tasks per assembly — and
  several assemblies share it, so when an insertion runs decides how long a failed one
  waits. Knowing a failure in hindsight (``anticipate``, eq. 13) adds the image and the
  retry ahead of time, the robot down from the end of its failing attempt until the
  image ends (a release triple; it becomes the pair when the failure happens);
- **prevention**: "the task can be assigned to a different robotic station that has
  close-up imaging capability". Every insertion can be done by a station too,
  ``station_factor`` times slower, and a station never fails (eq. 14 re-plans without
  the failing robot).

The HTN is the assembly template of the built-in domains (paper Fig. 5), reused
through hindsched's public API. Choices the paper leaves open, each an option,
follow the sentence of Sec. VII they copy: four insertions per assembly failing
with a probability uniform in [0.10, 0.20] (Sec. VII-C: "we selected four tasks in
the assembly that can fail with a task failure probability of 0.10-0.20"), the
station 1.5 times slower than the robot (Sec. VII-A: "for all human tasks, we scale
the duration by 1.5 times", for the slower alternative agent), a failure detected
halfway (``failure_fraction``, the built-in incapacitated domain's default), an image
and a scan lasting a base duration of the template's range. Each ordinary task belongs to one robot, and ``shared_fraction`` of
them to a second robot too (1-2 agents per task, Sec. VII-A).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Annotated, Any, ClassVar

from hindsched import (
    Agent,
    Domain,
    Leaf,
    Outcome,
    PluginOptions,
    Problem,
    ProblemError,
    Scenario,
    Seq,
    State,
    Task,
    TemplateOptions,
    build_template,
    evaluation_scenarios,
    failure_end,
    hookimpl,
    human_duration,
    pick_positions,
    problem_name,
    replace_leaf,
    round_half_up,
    stage_rng,
)
from pydantic import Field, model_validator
from pydantic_core import PydanticCustomError

__all__ = ["ImagingDomain", "ImagingOptions", "register_domains"]

Probability = Annotated[float, Field(ge=0.0, le=1.0)]
INSERTION, SCAN, IMAGE, RETRY = "insertion", "scan", "imaging", "retry"


class ImagingOptions(TemplateOptions):
    """Options of the imaging domain (the template's, and the cell's)."""

    assemblies: int = Field(default=2, ge=1, description="assemblies sharing the mobile agent")
    robots: int = Field(default=3, ge=1, description="robots R1..Rn")
    mobiles: int = Field(default=1, ge=1, description="mobile imaging agents M1..Mn")
    stations: int = Field(default=1, ge=1, description="close-up imaging stations C1..Cn")
    insertions: int = Field(default=4, ge=0, description="insertions per assembly (can fail)")
    scans: int = Field(
        default=2, ge=0, description="non-test tasks per assembly that only a mobile agent does"
    )
    mobile_tests: bool = Field(
        default=True, description="the assemblies' tests are a mobile agent's (imaging)"
    )
    shared_fraction: float = Field(
        default=0.5, ge=0, le=1, description="share of ordinary tasks a second robot can do"
    )
    failure_range: tuple[Probability, Probability] = Field(
        default=(0.10, 0.20), description="failure probability of an insertion, uniform"
    )
    failure_fraction: float = Field(
        default=0.5, gt=0, le=1, description="a failed insertion ends at this share of it"
    )
    station_factor: float = Field(
        default=1.5, gt=0, description="a station's duration / the robot's, for an insertion"
    )
    imaging_range: tuple[int, int] | None = Field(
        default=None, description="base duration range of an image (default: the template's)"
    )
    robot_waits: bool = Field(
        default=True, description="the failed robot holds the part until the image is taken"
    )
    retry_can_fail: bool = Field(
        default=False, description="a retry fails like the insertion (else the image fixed it)"
    )

    def min_tasks_per_assembly(self) -> int:
        # merge, test and final test stay; insertions and scans need their own tasks
        return max(super().min_tasks_per_assembly(), self.insertions + self.scans + 2)

    @model_validator(mode="after")
    def _ranges(self) -> ImagingOptions:
        lo, hi = self.failure_range
        if lo > hi:
            raise PydanticCustomError(
                "range", "failure_range [{lo}, {hi}] is empty", {"lo": lo, "hi": hi}
            )
        if (
            self.imaging_range is not None
            and not 1 <= self.imaging_range[0] <= self.imaging_range[1]
        ):
            raise PydanticCustomError("range", "imaging_range must have 1 <= low <= high", {})
        non_tests = self.tasks_per_assembly() - 2
        if self.insertions + self.scans > non_tests:
            raise PydanticCustomError(
                "task_count",
                "an assembly has {n} non-test tasks, fewer than {k} insertions and scans",
                {"n": non_tests, "k": self.insertions + self.scans},
            )
        return self


class ImagingDomain(Domain):
    """Insertions fail on slot uncertainty; a shared mobile agent images, the robot retries
    (paper Sec. I, Fig. 2)."""

    name: ClassVar[str] = "imaging"
    Options: ClassVar[type[PluginOptions]] = ImagingOptions
    options: ImagingOptions

    # -- instances ----------------------------------------------------------------------------
    def generate(self, seed: int | None = None) -> Problem:
        """A problem for these options; ``seed`` overrides the options' seed."""
        opts = self.options if seed is None else self.options.model_copy(update={"seed": seed})
        template = build_template(opts, opts.min_tasks_per_assembly())
        robots = [f"R{i}" for i in range(1, opts.robots + 1)]
        mobiles = [f"M{i}" for i in range(1, opts.mobiles + 1)]
        stations = [f"C{i}" for i in range(1, opts.stations + 1)]
        agents = (
            *(Agent(r, "robot") for r in robots),
            *(Agent(m, "mobile") for m in mobiles),
            *(Agent(c, "station") for c in stations),
        )
        team, fail = stage_rng(opts.seed, "team"), stage_rng(opts.seed, "failure")
        extra = stage_rng(opts.seed, "extra")
        lo, hi = opts.failure_range
        im_lo, im_hi = opts.imaging_range or (opts.min_duration, opts.max_duration)
        tasks = []
        for members in template.by_assembly().values():
            tests = {i for i, t in enumerate(members) if t.kind == "test"}
            insertions = pick_positions(team, len(members), opts.insertions, tests)
            scans = pick_positions(team, len(members), opts.scans, tests | insertions)
            for i, t in enumerate(members):
                robot = robots[int(team.integers(len(robots)))]
                attrs, failure, kind = t.attrs(), {}, t.kind
                if i in scans or (i in tests and opts.mobile_tests):
                    durations = {m: t.base for m in mobiles}
                    kind = kind if i in tests else SCAN
                elif i in insertions:
                    slow = human_duration(t.base, opts.station_factor)
                    durations = {robot: t.base, **{c: slow for c in stations}}
                    failure = {robot: round(float(fail.uniform(lo, hi)), 4)}
                    attrs["imaging"] = int(extra.integers(im_lo, im_hi + 1))
                    kind = INSERTION
                else:
                    durations = {robot: t.base}
                    if len(robots) > 1 and team.random() < opts.shared_fraction:
                        other = [r for r in robots if r != robot]
                        durations[other[int(team.integers(len(other)))]] = t.base
                tasks.append(Task(t.id, durations, failure, kind=kind, attrs=attrs))
        return Problem(problem_name(self.name, opts), agents, tuple(tasks), template.htn)

    def predefined_scenarios(self, problem: Problem, seed: int = 0) -> tuple[Scenario, ...]:
        """Ten scenarios with 1 to 8 failing insertions (each fails with its robot, not with a
        station) and one where nothing fails, as the paper's evaluation set (Sec. VII-D)."""
        return evaluation_scenarios(problem, seed)

    # -- T(s_tau, a, s'_tau) ------------------------------------------------------------------
    def failure_duration(self, duration: int) -> int:
        """When a failed insertion ends: ``failure_fraction`` of it, at least 1."""
        return failure_end(duration, self.options.failure_fraction)

    # -- F(tau, T, HTN) -----------------------------------------------------------------------
    def contingency(self, state: State, task: str, agent: str, outcome: Outcome) -> Problem:
        """Fig. 2: ``seq(t, t/image, t/retry)`` in place of ``t``; the robot waits for the
        image if ``robot_waits``."""
        if outcome.nominal:
            return state.problem
        return self._contingent(state.problem, task, agent, happened=True)

    def foreseen(self, state: State, task: str, agent: str, outcome: Outcome) -> Problem:
        """The image and retry a failing insertion will need (mitigation, eq. 13), the
        robot down from its failing attempt's end until its image is taken."""
        if f"{task}/image" in state.problem.task_index:
            return state.problem
        return self._contingent(state.problem, task, agent, happened=False)

    def _contingent(self, problem: Problem, task: str, agent: str, happened: bool) -> Problem:
        return self.cached_problem(
            (problem, task, agent, happened), lambda: self._build(problem, task, agent, happened)
        )

    def _build(self, problem: Problem, task: str, agent: str, happened: bool) -> Problem:
        image_id = f"{task}/image"
        wait = (agent, image_id)
        if image_id in problem.task_index:  # anticipated already: the failure has happened
            if not (happened and self.options.robot_waits) or wait in problem.releases:
                return problem
            kept = tuple(r for r in problem.releases if r[:2] != wait)
            return problem.replace(releases=(*kept, wait))
        t = problem.task(task)
        image = Task(
            image_id, self._imaging_durations(problem, t), kind=IMAGE, attrs=_origin(t, task)
        )
        failure = {agent: t.failure_prob(agent)} if self.options.retry_can_fail else {}
        retry = Task(
            f"{task}/retry",
            {agent: t.durations[agent]},
            failure,
            kind=RETRY,
            attrs={**t.attrs, "origin": task},
        )
        htn = replace_leaf(problem.htn, task, Seq((Leaf(task), Leaf(image.id), Leaf(retry.id))))
        releases = problem.releases
        if self.options.robot_waits:
            releases = (*releases, wait if happened else (*wait, task))
        return problem.replace(tasks=(*problem.tasks, image, retry), htn=htn, releases=releases)

    def _imaging_durations(self, problem: Problem, t: Task) -> dict[str, int]:
        mobiles = [a.id for a in problem.agents if a.kind == "mobile"]
        if not mobiles:
            raise ProblemError(f"task {t.id}: no agent of kind 'mobile' to image the slot")
        duration = t.attrs.get("imaging")
        if not isinstance(duration, int):
            opts = self.options
            duration = round_half_up((opts.min_duration + opts.max_duration) / 2)
        return {m: duration for m in mobiles}


def _origin(t: Task, task: str) -> dict[str, object]:
    out: dict[str, object] = {"origin": task}
    if "assembly" in t.attrs:
        out["assembly"] = t.attrs["assembly"]
    return out


@hookimpl
def register_domains(register: Callable[[type[Any]], None]) -> None:
    """The imaging domain."""
    register(ImagingDomain)
