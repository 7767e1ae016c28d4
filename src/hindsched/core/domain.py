"""The domain interface: instance generator, task transitions T and contingencies F.

A domain plugin subclasses :class:`Domain`. The base class is a complete, simple
domain on its own: a task fails with its per-agent ``failure`` probability, after
its full duration, and a failed task is done again (a copy takes its place
before its successors). The built-in domains override what they model differently;
what several of them (and plugins) share is here: :meth:`Domain.failure_duration` (when a
failure ends, with :func:`failure_end` for one detected part-way), :meth:`Domain.foreseen`
(mitigation's contingency, eq. 13, that :meth:`Domain.anticipate` adds per failing
attempt) and :meth:`Domain.cached_problem` (contingency problems built once).
"""

from __future__ import annotations

import hashlib
import math
from collections.abc import Callable, Hashable, Iterable, Mapping
from dataclasses import dataclass, field
from typing import Any, ClassVar, Generic, TypeVar

from hindsched.core.errors import PluginError
from hindsched.core.frozen import FrozenMap
from hindsched.core.htn import Leaf, Seq, replace_leaf
from hindsched.core.model import Problem, Task
from hindsched.core.options import PluginOptions, coerce_options
from hindsched.core.state import SUCCESS, State

__all__ = [
    "FAILURE",
    "Attempt",
    "Domain",
    "Outcome",
    "Scenario",
    "failure_end",
]

FAILURE = "failure"

Attempt = tuple[str, str]
"""A ``(task, agent)`` pair: that agent doing that task."""


@dataclass(frozen=True, slots=True)
class Outcome:
    """One way a task attempt can end: its label, probability and actual duration.

    ``detail`` carries domain data, e.g. the tasks a failed test revealed.
    """

    label: str
    probability: float
    duration: int
    detail: tuple[str, ...] = ()

    @property
    def nominal(self) -> bool:
        """Whether this is the plain success (no contingency)."""
        return self.label == SUCCESS


@dataclass(frozen=True)
class Scenario:
    """Common random numbers: one fixed uniform draw per task attempt (keyed by task id).

    A task fails when its draw falls below the failure probability of the agent
    doing it, so every method faces the same luck and a safer agent still
    prevents a failure. ``draws`` pins chosen keys (predefined scenarios).
    """

    seed: int
    draws: Mapping[str, float] = field(default_factory=FrozenMap)
    name: str = ""

    def draw(self, key: str) -> float:
        """The uniform [0, 1) draw for ``key``."""
        if key in self.draws:
            return float(self.draws[key])
        digest = hashlib.blake2b(f"{self.seed}\x00{key}".encode(), digest_size=8).digest()
        return int.from_bytes(digest, "big") / 2.0**64


def failure_end(duration: int, fraction: float) -> int:
    """When an attempt of nominal ``duration`` that fails at ``fraction`` of it ends: the
    share rounded half up, at least 1 and at most ``duration`` (an instant task: 0)."""
    if duration <= 0:
        return duration
    return min(duration, max(1, math.floor(fraction * duration + 0.5)))  # halves up


V = TypeVar("V")
_CACHE_SIZE = 4096


class _Cache(Generic[V]):
    """What a domain built, by key (a pure function of it: contingency problems, the
    layouts of determinizations): at most ``size`` kept (all forgotten when full), none
    pickled with the domain."""

    def __init__(self, size: int = _CACHE_SIZE) -> None:
        self.size = size
        self._built: dict[Hashable, V] = {}

    def get(self, key: Hashable, build: Callable[[], V]) -> V:
        """The value for ``key``, built by ``build()`` the first time."""
        value = self._built.get(key)
        if value is None:
            value = build()
            if len(self._built) >= self.size:
                self._built.clear()
            self._built[key] = value
        return value

    def find(self, key: Hashable) -> V | None:
        """The value kept for ``key``, if any."""
        return self._built.get(key)

    def put(self, key: Hashable, value: V) -> V:
        """Keep ``value`` for ``key`` (replacing any) and return it."""
        if key not in self._built and len(self._built) >= self.size:
            self._built.clear()
        self._built[key] = value
        return value

    def __getstate__(self) -> dict[str, object]:
        return {"size": self.size, "_built": {}}


class Domain:
    """Base class of domain plugins (and the generic domain of problem files)."""

    name: ClassVar[str] = "static"
    Options: ClassVar[type[PluginOptions]] = PluginOptions
    done_agents_matter: ClassVar[bool] = True
    """Whether a state's future may depend on which agent did a done task (the exact
    search's future key, :mod:`hindsched.searches.exact`); a domain whose outcomes and
    contingencies read only the problem and the running tasks says False."""

    def __init__(self, options: PluginOptions | Mapping[str, Any] | None = None) -> None:
        self.options = coerce_options(self.Options, options, f"domain {self.name}")

    # -- instances ----------------------------------------------------------------------------
    def generate(self, seed: int | None = None) -> Problem:
        """A problem instance for these options (``seed`` overrides the options' seed)."""
        raise PluginError(f"domain {self.name} does not generate problems")

    def cached_problem(self, key: Hashable, build: Callable[[], Problem]) -> Problem:
        """``build()``, made once per ``key`` that determines it (a contingency problem F
        builds often): kept while the domain lives, never pickled with it."""
        return self._memo("_problems").get(key, build)

    def _memo(self, name: str, size: int = _CACHE_SIZE) -> _Cache[Any]:
        """The domain's cache called ``name`` (made on first use, never pickled)."""
        cache: _Cache[Any] | None = self.__dict__.get(name)
        if cache is None:
            cache = self.__dict__[name] = _Cache(size)
        return cache

    # -- T(s_tau, a, s'_tau) ------------------------------------------------------------------
    def outcomes(self, state: State, task: str, agent: str) -> tuple[Outcome, ...]:
        """The outcome distribution of ``agent`` doing ``task`` from ``state``."""
        t = state.problem.task(task)
        d = t.durations[agent]
        p = t.failure_prob(agent)
        if p <= 0.0:
            return (Outcome(SUCCESS, 1.0, d),)
        if p >= 1.0:
            return (Outcome(FAILURE, 1.0, self.failure_duration(d)),)
        return (Outcome(SUCCESS, 1.0 - p, d), Outcome(FAILURE, p, self.failure_duration(d)))

    def failure_duration(self, duration: int) -> int:
        """How long a failed attempt of nominal ``duration`` lasts: here all of it (a domain
        whose failures show part-way returns :func:`failure_end` of its fraction)."""
        return duration

    def planned_outcome(
        self, state: State, task: str, agent: str, failing: frozenset[Attempt] = frozenset()
    ) -> Outcome:
        """The determinized outcome: a failure if ``(task, agent)`` is in ``failing``, else the
        most likely one (paper Sec. IV: most-likely determinization)."""
        options = self.outcomes(state, task, agent)
        if (task, agent) in failing:
            failed = [o for o in options if not o.nominal]
            if failed:
                return max(failed, key=lambda o: o.probability)
        return max(options, key=lambda o: (o.probability, o.nominal))

    def planned_duration(
        self, state: State, task: str, agent: str, failing: frozenset[Attempt] = frozenset()
    ) -> int:
        """How long :meth:`planned_outcome` lasts: what the determinized problem holds for
        this mode (asked for every mode of every task of every determinization; a domain
        that can say it without building the outcome overrides this)."""
        return self.planned_outcome(state, task, agent, failing).duration

    def planned_is_static(self, task: Task) -> bool:
        """Whether :meth:`planned_duration` of ``task``'s modes, with no failing attempt,
        depends on the problem alone and not on the state: the determinizations of a
        problem's states then ask once per problem. True here, unless a subclass changes
        how outcomes are planned (then it says which tasks stay static)."""
        cls = type(self)
        return (
            cls.outcomes is Domain.outcomes
            and cls.planned_outcome is Domain.planned_outcome
            and cls.planned_duration is Domain.planned_duration
        )

    def culprits(
        self, state: State, task: str, agent: str, outcome: Outcome
    ) -> tuple[Attempt, ...]:
        """The failed attempts an outcome reveals (the attempt itself here)."""
        return () if outcome.nominal else ((task, agent),)

    # -- F(tau, T, HTN) -----------------------------------------------------------------------
    def contingency(self, state: State, task: str, agent: str, outcome: Outcome) -> Problem:
        """The problem after ``task`` ended with a contingency outcome: here, a redo copy."""
        problem = state.problem
        redo = _copy_task(problem.task(task), f"{task}/redo", kind="redo", origin=task)
        htn = replace_leaf(problem.htn, task, Seq((Leaf(task), Leaf(redo.id))))
        return problem.replace(tasks=(*problem.tasks, redo), htn=htn)

    def anticipate(self, state: State, failing: Iterable[Attempt]) -> Problem:
        """The problem with the contingencies that ``failing`` attempts will trigger, added
        ahead of time (mitigation, eq. 13, re-plans from the root knowing them)."""
        current = state
        for task, agent in sorted(failing):
            if task not in current.problem.task_index or current.is_done(task):
                continue
            outcome = self.planned_outcome(current, task, agent, frozenset({(task, agent)}))
            if outcome.nominal:
                continue
            current = current.with_problem(self.foreseen(current, task, agent, outcome))
        return current.problem

    def foreseen(self, state: State, task: str, agent: str, outcome: Outcome) -> Problem:
        """The problem of ``state`` with the contingency of ``agent`` failing ``task`` (with
        ``outcome``) added ahead of time, for :meth:`anticipate`: here the contingency
        itself. A domain whose failure has effects only once it happens (an agent released)
        adds less, and adds nothing for a failure already foreseen."""
        return self.contingency(state, task, agent, outcome)

    # -- execution against a scenario ---------------------------------------------------------
    def realize(self, state: State, task: str, agent: str, scenario: Scenario) -> Outcome:
        """The outcome this scenario's draw gives ``agent`` doing ``task``."""
        options = self.outcomes(state, task, agent)
        if len(options) == 1:
            return options[0]
        u = scenario.draw(task)
        # failures first, so a draw below p(agent) is a failure whatever the agent
        ordered = sorted(options, key=lambda o: o.nominal)
        acc = 0.0
        for o in ordered:
            acc += o.probability
            if u < acc:
                return o
        return ordered[-1]

    def fails_in(self, state: State, task: str, agent: str, scenario: Scenario) -> bool:
        """Whether ``scenario`` makes ``agent`` doing ``task`` fail. By default the attempt's
        own outcome decides; a domain whose failures are latent (they show at a later test,
        like ``failure_testing``) overrides this. The clairvoyant bound and the scenario
        searches enumerate the attempts for which this is true."""
        return not self.realize(state, task, agent, scenario).nominal


def _copy_task(task: Task, new_id: str, kind: str, origin: str) -> Task:
    attrs = dict(task.attrs)
    attrs["origin"] = origin
    return Task(new_id, task.durations, task.failure, kind=kind, attrs=attrs)
