"""The satellite-assembly HTN template (paper Fig. 5, Sec. VII-A/B) and the plain `assembly` domain.

One assembly is four subassemblies built in parallel, merged into the full
assembly, a functionality test, the external parts, and a final test::

    A1 = seq( par(S1, S2, S3, S4), merge, test, E, final_test )

A multi-assembly problem is a parallel node over assemblies. The *lowest
groups* — the subassemblies ``A1.S1`` .. ``A1.S4`` and the external parts
``A1.E`` — hold the atomic tasks; ``constraint_level`` decides how many of them
are sequential rather than parallel (Sec. VII-B: 6 / 12 / 18 of the 20 groups of
a four-assembly HTN for low / medium / high). With five tasks per subassembly
and three external parts, one assembly has 26 tasks (Sec. VII-C: 26 and 52
tasks for one and two assemblies).

Choices where the paper is vague (each an option):

- group sizes: ``subassembly_tasks = 5``, ``external_tasks = 3`` (what makes 26);
- constraint levels scale with the number of lowest groups as the fractions
  0.3 / 0.6 / 0.9 (rounded half up), which is 6 / 12 / 18 of the paper's 20;
  ``sequential_groups`` sets an exact count instead; which groups are sequential
  is drawn at random on the full template (before any removal); the default
  level is ``medium``;
- ``tasks`` removes random atomic tasks of the lowest groups to hit an exact
  count (the paper's 30 / 50 / 100-task cases come from a four-assembly HTN);
  merges and tests are never removed, every subassembly keeps at least one
  task, the external parts may vanish;
- durations: a base (robot) duration uniform in ``[min_duration, max_duration]``
  per atomic task; a human takes ``human_factor`` times the base, rounded half
  up (the 1.5x of Sec. VII-A); the base is kept in ``attrs["base"]``.

Every random choice comes from the options' ``seed``, one independent stream
per stage, so e.g. the constraint level does not change the durations.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any, ClassVar, Literal

import numpy as np
from pydantic import Field, model_validator
from pydantic_core import PydanticCustomError

from hindsched.core.domain import Domain
from hindsched.core.htn import Leaf, Node, Par, Seq
from hindsched.core.model import Agent, Problem, Task
from hindsched.core.options import PluginOptions

__all__ = [
    "CONSTRAINT_FRACTIONS",
    "AssemblyDomain",
    "AssemblyTemplate",
    "TeamOptions",
    "TemplateOptions",
    "TemplateTask",
    "build_template",
    "human_duration",
    "pick_positions",
    "problem_name",
    "robot_human_durations",
    "round_half_up",
    "stage_rng",
    "team",
    "with_preset",
]

CONSTRAINT_FRACTIONS = {"low": 0.3, "medium": 0.6, "high": 0.9}
"""Share of the lowest groups that are sequential per constraint level (6/12/18 of 20)."""

SUBASSEMBLY, MERGE, TEST, EXTERNAL = "subassembly", "merge", "test", "external"

_STAGES = {"durations": 1, "constraint": 2, "remove": 3, "team": 4, "failure": 5, "extra": 6}


def with_preset(data: Any, presets: Mapping[str, Mapping[str, Any]]) -> Any:
    """Raw options with the named ``regime`` preset filled in under the keys not given
    (a domain's options validator, ``mode="before"``); anything else unchanged."""
    if isinstance(data, Mapping) and data.get("regime") in presets:
        return {**presets[str(data["regime"])], **data}
    return data


def stage_rng(seed: int, stage: str) -> np.random.Generator:
    """An independent random stream for one generation stage of ``seed``."""
    return np.random.default_rng([seed, _STAGES[stage]])


def round_half_up(x: float) -> int:
    """``x`` rounded to the nearest integer, halves up (Python's round() rounds to even)."""
    return math.floor(x + 0.5)


def human_duration(base: int, factor: float) -> int:
    """A human's duration for a task whose robot (base) duration is ``base``."""
    return max(1, round_half_up(base * factor))


def _task_count_error(message: str) -> PydanticCustomError:
    return PydanticCustomError("task_count", message)


class TemplateOptions(PluginOptions):
    """Options of the assembly HTN template (shared by the assembly domains)."""

    assemblies: int = Field(default=1, ge=1, description="assemblies in parallel")
    subassemblies: int = Field(default=4, ge=1, description="subassemblies per assembly")
    subassembly_tasks: int = Field(default=5, ge=1, description="atomic tasks per subassembly")
    external_tasks: int = Field(default=3, ge=0, description="external parts per assembly")
    min_duration: int = Field(default=10, ge=1, description="shortest base duration")
    max_duration: int = Field(default=25, ge=1, description="longest base duration")
    human_factor: float = Field(default=1.5, gt=0, description="human duration / robot duration")
    constraint_level: Literal["low", "medium", "high"] = Field(
        default="medium", description="share of sequential lowest groups: 0.3 / 0.6 / 0.9"
    )
    sequential_groups: int | None = Field(
        default=None, ge=0, description="exact number of sequential lowest groups (overrides)"
    )
    tasks: int | None = Field(
        default=None, ge=1, description="remove random atomic tasks down to this count"
    )
    seed: int = Field(default=0, ge=0, description="seed of every random choice")

    def tasks_per_assembly(self) -> int:
        """Atomic tasks of one full assembly (26 by default)."""
        return self.subassemblies * self.subassembly_tasks + self.external_tasks + 3

    def groups_per_assembly(self) -> int:
        """Lowest groups of one assembly: the subassemblies and the external parts."""
        return self.subassemblies + (1 if self.external_tasks else 0)

    def min_tasks_per_assembly(self) -> int:
        """The fewest tasks an assembly keeps when tasks are removed."""
        return self.subassemblies + 3

    def sequential_count(self) -> int:
        """How many lowest groups are sequential."""
        if self.sequential_groups is not None:
            return self.sequential_groups
        groups = self.assemblies * self.groups_per_assembly()
        return round_half_up(CONSTRAINT_FRACTIONS[self.constraint_level] * groups)

    @model_validator(mode="after")
    def _consistent(self) -> TemplateOptions:
        if self.min_duration > self.max_duration:
            raise PydanticCustomError(
                "duration_range",
                "min_duration {lo} is more than max_duration {hi}",
                {"lo": self.min_duration, "hi": self.max_duration},
            )
        groups = self.assemblies * self.groups_per_assembly()
        if self.sequential_groups is not None and self.sequential_groups > groups:
            raise PydanticCustomError(
                "sequential_groups",
                "sequential_groups {n} is more than the {g} lowest groups",
                {"n": self.sequential_groups, "g": groups},
            )
        if self.tasks is not None:
            full = self.assemblies * self.tasks_per_assembly()
            least = self.assemblies * self.min_tasks_per_assembly()
            if self.tasks > full:
                raise _task_count_error(
                    f"tasks {self.tasks} is more than the {full} tasks of "
                    f"{self.assemblies} assemblies"
                )
            if self.tasks < least:
                raise _task_count_error(
                    f"tasks {self.tasks} is fewer than the {least} that {self.assemblies} "
                    f"assemblies keep at least ({self.min_tasks_per_assembly()} each)"
                )
        return self


@dataclass(frozen=True, slots=True)
class TemplateTask:
    """An atomic task of the template, before agents are given to it."""

    id: str
    kind: str
    assembly: str
    group: str | None
    base: int

    def attrs(self) -> dict[str, Any]:
        """Task attributes a problem keeps: assembly, group (if any), base duration."""
        out: dict[str, Any] = {"assembly": self.assembly, "base": self.base}
        if self.group is not None:
            out["group"] = self.group
        return out


@dataclass(frozen=True)
class AssemblyTemplate:
    """The template's atomic tasks (after removal), its HTN, and the sequential groups."""

    tasks: tuple[TemplateTask, ...]
    htn: Node
    sequential: frozenset[str]

    def by_assembly(self) -> dict[str, list[TemplateTask]]:
        """The tasks of each assembly, in template order."""
        out: dict[str, list[TemplateTask]] = {}
        for t in self.tasks:
            out.setdefault(t.assembly, []).append(t)
        return out


def build_template(options: TemplateOptions, min_per_assembly: int = 0) -> AssemblyTemplate:
    """The template for ``options``: durations drawn, sequential groups chosen, tasks removed
    (each assembly keeping at least ``min_per_assembly``)."""
    seed = options.seed
    tasks = _full_template(options, stage_rng(seed, "durations"))
    groups = sorted({t.group for t in tasks if t.group is not None}, key=_group_order)
    k = options.sequential_count()
    chosen = stage_rng(seed, "constraint").choice(len(groups), size=k, replace=False)
    sequential = frozenset(groups[int(i)] for i in chosen)
    if options.tasks is not None:
        least = max(min_per_assembly, options.min_tasks_per_assembly())
        tasks = _remove(tasks, options.tasks, least, stage_rng(seed, "remove"))
    return AssemblyTemplate(tuple(tasks), _htn(tasks, sequential, options), sequential)


def _group_order(group: str) -> tuple[int, ...]:
    # "A2.S3" -> (2, 0, 3); "A2.E" -> (2, 1, 0): assemblies in order, subassemblies first
    a, g = group.split(".")
    return (int(a[1:]), 1, 0) if g == "E" else (int(a[1:]), 0, int(g[1:]))


def _full_template(options: TemplateOptions, rng: np.random.Generator) -> list[TemplateTask]:
    lo, hi = options.min_duration, options.max_duration
    draws = iter(rng.integers(lo, hi + 1, size=options.assemblies * options.tasks_per_assembly()))
    tasks: list[TemplateTask] = []
    for a in range(1, options.assemblies + 1):
        asm = f"A{a}"

        def add(task_id: str, kind: str, group: str | None, asm: str = asm) -> None:
            tasks.append(TemplateTask(task_id, kind, asm, group, int(next(draws))))

        for s in range(1, options.subassemblies + 1):
            for i in range(1, options.subassembly_tasks + 1):
                add(f"{asm}.S{s}.T{i}", SUBASSEMBLY, f"{asm}.S{s}")
        add(f"{asm}.merge", MERGE, None)
        add(f"{asm}.test", TEST, None)
        for i in range(1, options.external_tasks + 1):
            add(f"{asm}.E.T{i}", EXTERNAL, f"{asm}.E")
        add(f"{asm}.final_test", TEST, None)
    return tasks


def _remove(
    tasks: list[TemplateTask], target: int, least: int, rng: np.random.Generator
) -> list[TemplateTask]:
    """Drop random lowest-group tasks until ``target`` remain; every subassembly keeps one and
    every assembly ``least``. One pass over a random order suffices: a task skipped once
    stays unremovable, as counts only fall."""
    per_group: dict[str, int] = {}
    per_assembly: dict[str, int] = {}
    for t in tasks:
        per_assembly[t.assembly] = per_assembly.get(t.assembly, 0) + 1
        if t.group is not None:
            per_group[t.group] = per_group.get(t.group, 0) + 1
    removable = [i for i, t in enumerate(tasks) if t.group is not None]
    gone: set[int] = set()
    excess = len(tasks) - target
    for i in rng.permutation(removable):
        if excess == 0:
            break
        t = tasks[int(i)]
        assert t.group is not None
        if per_assembly[t.assembly] <= least:
            continue
        if t.kind == SUBASSEMBLY and per_group[t.group] <= 1:
            continue
        gone.add(int(i))
        per_group[t.group] -= 1
        per_assembly[t.assembly] -= 1
        excess -= 1
    assert excess == 0, "the task-count bounds are checked by the options"
    return [t for i, t in enumerate(tasks) if i not in gone]


def _htn(
    tasks: Sequence[TemplateTask], sequential: frozenset[str], options: TemplateOptions
) -> Node:
    """Fig. 5: seq(par(subassemblies), merge, test, external parts, final test) per assembly,
    the assemblies in parallel."""
    by_group: dict[str, list[str]] = {}
    for t in tasks:
        if t.group is not None:
            by_group.setdefault(t.group, []).append(t.id)

    def group(name: str) -> Node | None:
        ids = by_group.get(name, [])
        if not ids:
            return None
        if len(ids) == 1:
            return Leaf(ids[0])
        leaves = tuple(Leaf(i) for i in ids)
        return Seq(leaves) if name in sequential else Par(leaves)

    assemblies: list[Node] = []
    for a in range(1, options.assemblies + 1):
        asm = f"A{a}"
        subs = [group(f"{asm}.S{s}") for s in range(1, options.subassemblies + 1)]
        parts = _one_or_par([s for s in subs if s is not None])
        steps: list[Node | None] = [
            parts,
            Leaf(f"{asm}.merge"),
            Leaf(f"{asm}.test"),
            group(f"{asm}.E"),
            Leaf(f"{asm}.final_test"),
        ]
        assemblies.append(Seq(tuple(s for s in steps if s is not None)))
    result = _one_or_par(assemblies)
    assert result is not None
    return result


def _one_or_par(nodes: Sequence[Node]) -> Node | None:
    if not nodes:
        return None
    return nodes[0] if len(nodes) == 1 else Par(tuple(nodes))


# -- robots and humans ---------------------------------------------------------------------------
class TeamOptions(TemplateOptions):
    """The template with a team of robots and humans (the `assembly` domain's options)."""

    robots: int = Field(default=4, ge=1, description="robots R1..Rn")
    humans: int = Field(default=1, ge=1, description="humans H1..Hn")
    human_only: int = Field(default=4, ge=0, description="human-only tasks per assembly")
    shared_fraction: float = Field(
        default=0.5, ge=0, le=1, description="share of robot tasks a human can do too"
    )

    def min_tasks_per_assembly(self) -> int:
        return max(super().min_tasks_per_assembly(), self.designated_per_assembly())

    def designated_per_assembly(self) -> int:
        """Tasks per assembly with a designated role (human-only here)."""
        return self.human_only

    @model_validator(mode="after")
    def _room_for_roles(self) -> TeamOptions:
        if self.designated_per_assembly() > self.tasks_per_assembly():
            raise PydanticCustomError(
                "task_count",
                "an assembly has {n} tasks, fewer than the {d} with designated roles",
                {"n": self.tasks_per_assembly(), "d": self.designated_per_assembly()},
            )
        return self


def team(robots: int, humans: int) -> tuple[tuple[Agent, ...], list[str], list[str]]:
    """Agents R1..Rn (robots) and H1..Hm (humans), and the two id lists."""
    robot_ids = [f"R{i}" for i in range(1, robots + 1)]
    human_ids = [f"H{i}" for i in range(1, humans + 1)]
    agents = tuple(Agent(r, "robot") for r in robot_ids) + tuple(
        Agent(h, "human") for h in human_ids
    )
    return agents, robot_ids, human_ids


def robot_human_durations(
    t: TemplateTask,
    human_only: bool,
    shared: bool,
    robot: str,
    humans: Iterable[str],
    factor: float,
) -> dict[str, int]:
    """Durations of a task done by the humans only, by one robot, or by one robot or a human."""
    human = {h: human_duration(t.base, factor) for h in humans}
    if human_only:
        return human
    return {robot: t.base, **(human if shared else {})}


class AssemblyDomain(Domain):
    """The assembly HTN template with a robot-human team and no contingencies.

    Each task is done by one robot, by one robot or a human (``shared_fraction``
    of the robot tasks), or — ``human_only`` per assembly — by a human only
    (Sec. VII-A: 1-2 agents per task). Failed tasks (none here unless a problem
    file adds failure probabilities) are redone, as in the base domain. Used for
    the low-level scalability study (Sec. VII-B).
    """

    name: ClassVar[str] = "assembly"
    Options: ClassVar[type[PluginOptions]] = TeamOptions
    options: TeamOptions

    def generate(self, seed: int | None = None) -> Problem:
        """A problem for these options; ``seed`` overrides the options' seed."""
        opts = self.options if seed is None else self.options.model_copy(update={"seed": seed})
        template = build_template(opts, opts.min_tasks_per_assembly())
        agents, robots, humans = team(opts.robots, opts.humans)
        rng = stage_rng(opts.seed, "team")
        tasks = []
        for members in template.by_assembly().values():
            human_only = pick_positions(rng, len(members), opts.human_only)
            for i, t in enumerate(members):
                durations = robot_human_durations(
                    t,
                    i in human_only,
                    bool(rng.random() < opts.shared_fraction),
                    robots[int(rng.integers(len(robots)))],
                    humans,
                    opts.human_factor,
                )
                tasks.append(Task(t.id, durations, kind=t.kind, attrs=t.attrs()))
        return Problem(problem_name(self.name, opts), agents, tuple(tasks), template.htn)


def pick_positions(
    rng: np.random.Generator, n: int, k: int, exclude: Iterable[int] = ()
) -> set[int]:
    """``k`` random positions of ``range(n)`` outside ``exclude``."""
    skip = set(exclude)
    pool = [i for i in range(n) if i not in skip]
    return {int(pool[j]) for j in rng.choice(len(pool), size=k, replace=False)}


def problem_name(domain: str, options: TemplateOptions) -> str:
    """E.g. ``incapacitated-a2-t52-medium-s7``."""
    full = options.assemblies * options.tasks_per_assembly()
    n = options.tasks if options.tasks is not None else full
    level = (
        options.constraint_level
        if options.sequential_groups is None
        else f"seq{options.sequential_groups}"
    )
    return f"{domain}-a{options.assemblies}-t{n}-{level}-s{options.seed}"
