"""Experiment configurations: cases (a domain, a problem file, or both) x searches x runs.

```yaml
name: table2
solver: {name: cpsat, time_limit_s: 5, workers: 1, max_deterministic_time: 2}
cases:
  - {label: "26", domain: {name: incapacitated, assemblies: 1, seed: 11}}
  - {label: "52", domain: {name: incapacitated, assemblies: 2, seed: 11}}
searches: [{name: reactive}, {name: mcts}, {name: lookahead}, {name: ho}]
runs: 30
seed: 0
paper: {"26": {makespan: {reactive: 264, mcts: 245, lookahead: 237, ho: 231},
                improvement: {reactive: 13.4, mcts: 5.7, lookahead: 2.5}}}
bound_time_limit_s: 600     # the clairvoyant bound of each run (room accounting); per case
```
``paper:`` gives, per case, the makespans the paper prints and, optionally, the
improvement percentages it prints (which its own makespans need not reproduce);
the older form, ``{"26": {reactive: 264, ...}}``, gives the makespans alone. A case's
``bound: false`` turns room accounting off for it.
Every plugin's options are validated when the file is read; the config hash
(everything that changes results) guards resumed output directories.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

from pydantic import Field, ValidationError, field_validator, model_validator

from hindsched.core.config import (
    ExecutorConfig,
    PluginSpec,
    ResolvedPlugin,
    SearchSpec,
    StrictModel,
    read_yaml,
    resolve_plugin,
    resolve_search,
)
from hindsched.core.errors import ConfigError, HindschedError
from hindsched.core.options import format_validation_error

__all__ = [
    "CaseConfig",
    "Experiment",
    "ExperimentConfig",
    "PaperFigures",
    "load_experiment",
    "resolve_experiment",
]


class CaseConfig(StrictModel):
    """One problem of the grid: a domain's generated instance and/or a problem file."""

    label: str
    domain: PluginSpec | None = None
    problem: str | None = None
    runs: int | None = Field(default=None, ge=1)
    scenarios: Literal["random", "predefined"] | None = None
    instances: int = Field(
        default=1,
        ge=1,
        description="distinct generated instances: run i uses the domain's seed + i mod this",
    )
    bound: bool | None = Field(
        default=None,
        description="compute the clairvoyant bound of every run (room accounting); "
        "default: the experiment's",
    )
    bound_time_limit_s: float | None = Field(
        default=None,
        gt=0,
        description="wall-clock limit of one run's bound; default: the experiment's",
    )

    @model_validator(mode="after")
    def _source(self) -> CaseConfig:
        if self.domain is None and self.problem is None:
            raise ValueError(f"case {self.label}: give a domain or a problem")
        if self.instances > 1 and (self.domain is None or self.problem is not None):
            raise ValueError(f"case {self.label}: several instances need a domain generator")
        return self


class PaperFigures(StrictModel):
    """What the paper prints for one case."""

    makespan: dict[str, float] = Field(
        default_factory=dict, description="mean makespan per method, as printed"
    )
    improvement: dict[str, float] = Field(
        default_factory=dict,
        description="the proposed method's improvement over each baseline in %, as printed",
    )


class ExperimentConfig(StrictModel):
    """A grid of simulated runs and how to report it."""

    name: str
    description: str = ""
    cases: list[CaseConfig] = Field(min_length=1)
    solver: PluginSpec = PluginSpec(name="cpsat")
    searches: list[SearchSpec] = Field(min_length=1)
    runs: int = Field(default=30, ge=1)
    seed: int = Field(default=0, ge=0)
    scenarios: Literal["random", "predefined"] = "random"
    proposed: str = "ho"
    paper: dict[str, PaperFigures] = Field(default_factory=dict)
    executor: ExecutorConfig = Field(default_factory=ExecutorConfig)
    gantt: list[str] = Field(default_factory=lambda: ["reactive", "ho"])
    bound: bool = Field(
        default=True,
        description="compute the clairvoyant bound of every run and the room above reactive",
    )
    bound_time_limit_s: float = Field(
        default=600.0, gt=0, description="wall-clock limit of one run's clairvoyant bound"
    )
    bound_deterministic_time: float = Field(
        default=20.0,
        gt=0,
        description="CP-SAT deterministic time per case of a bound (1 worker: reproducible)",
    )
    room_baseline: str = Field(
        default="reactive", description="the method whose room above the bound is measured"
    )

    @field_validator("paper", mode="before")
    @classmethod
    def _paper_forms(cls, value: Any) -> Any:
        """The older form gives a case's makespans alone: ``{"26": {reactive: 264, ...}}``."""
        if not isinstance(value, Mapping):
            return value
        out = {}
        for label, figures in value.items():
            if isinstance(figures, Mapping) and not set(figures) <= {"makespan", "improvement"}:
                figures = {"makespan": figures}
            out[label] = figures
        return out

    @model_validator(mode="after")
    def _unique(self) -> ExperimentConfig:
        labels = [c.label for c in self.cases]
        for i, label in enumerate(labels):
            if label in labels[:i]:
                raise ValueError(f"case label '{label}' appears twice")
        for c in self.cases:
            if c.instances > 1 and (c.scenarios or self.scenarios) == "predefined":
                raise ValueError(f"case {c.label}: predefined scenarios belong to one instance")
        titles = [s.title for s in self.searches]
        for i, title in enumerate(titles):
            if title in titles[:i]:
                raise ValueError(f"search '{title}' appears twice; give one a distinct label")
        return self


@dataclass(frozen=True)
class Experiment:
    """A validated experiment with its plugins resolved and its hash."""

    path: Path
    config: ExperimentConfig
    solver: ResolvedPlugin
    searches: tuple[ResolvedPlugin, ...]
    domains: dict[str, ResolvedPlugin | None]
    problems: dict[str, Path | None]
    hash: str

    def runs_of(self, case: CaseConfig) -> int:
        """How many scenarios a case runs."""
        return case.runs or self.config.runs

    def scenarios_of(self, case: CaseConfig) -> str:
        """Random or predefined scenarios for a case."""
        return case.scenarios or self.config.scenarios

    def bound_of(self, case: CaseConfig) -> float | None:
        """The time limit of a case's clairvoyant bounds, or None when they are off."""
        on = self.config.bound if case.bound is None else case.bound
        if not on:
            return None
        return case.bound_time_limit_s or self.config.bound_time_limit_s


def load_experiment(
    path: str | Path,
    overrides: Mapping[str, Any] | None = None,
    cases: Sequence[str] = (),
    runs: int | None = None,
) -> Experiment:
    """Read, validate and resolve an experiment file (``overrides`` replace top-level keys;
    ``cases`` keeps only the cases of those labels; ``runs`` sets every case's run count)."""
    path = Path(path)
    raw = read_yaml(path)
    if not isinstance(raw, Mapping):
        raise ConfigError(f"{path}: an experiment configuration is a mapping of keys")
    data = {**raw, **(overrides or {})}
    try:
        config = ExperimentConfig.model_validate(data)
    except ValidationError as err:
        raise ConfigError(f"{path}: {format_validation_error(err)}") from None
    return resolve_experiment(_narrowed(config, path, cases, runs), path)


def _narrowed(
    config: ExperimentConfig, path: Path, cases: Sequence[str], runs: int | None
) -> ExperimentConfig:
    """Only the cases named (all if none), each with ``runs`` runs if given."""
    labels = [c.label for c in config.cases]
    unknown = [c for c in cases if c not in labels]
    if unknown:
        raise ConfigError(
            f"{path}: no case labelled {', '.join(unknown)}; the cases are {', '.join(labels)}"
        )
    if runs is not None and runs < 1:
        raise ConfigError(f"{path}: --runs must be at least 1, not {runs}")
    kept = [c for c in config.cases if not cases or c.label in cases]
    if runs is not None:
        kept = [c.model_copy(update={"runs": runs}) for c in kept]
    return config.model_copy(update={"cases": kept})


def resolve_experiment(config: ExperimentConfig, path: Path) -> Experiment:
    """Resolve a validated configuration's plugins (files relative to ``path``'s folder)."""
    try:
        solver = resolve_plugin("solver", config.solver, "solver")
        searches = tuple(
            resolve_search(s, f"searches[{i}]", solver) for i, s in enumerate(config.searches)
        )
        domains = {
            c.label: None
            if c.domain is None
            else resolve_plugin("domain", c.domain, f"cases[{i}].domain")
            for i, c in enumerate(config.cases)
        }
    except HindschedError as err:
        raise ConfigError(f"{path}: {err}") from None
    problems = {
        c.label: None if c.problem is None else (path.parent / c.problem).resolve()
        for c in config.cases
    }
    for label, p in problems.items():
        if p is not None and not p.exists():
            raise ConfigError(f"{path}: case {label}: problem file {p} does not exist")
    return Experiment(path, config, solver, searches, domains, problems, _hash(config, problems))


_ROOM_KEYS = ("bound", "bound_time_limit_s", "bound_deterministic_time", "room_baseline")


def _hash(config: ExperimentConfig, problems: Mapping[str, Path | None]) -> str:
    """A digest of everything that changes results (not the executor or the report)."""
    # room accounting changes no run: bounds.jsonl keeps its own identity
    ignored = ("executor", "description", "paper", "gantt", *_ROOM_KEYS)
    exclude: dict[str, Any] = {key: True for key in ignored}
    exclude["cases"] = {"__all__": {"bound": True, "bound_time_limit_s": True}}
    data = config.model_dump(mode="json", exclude=exclude)
    files = {label: p.read_text(encoding="utf-8") for label, p in problems.items() if p}
    text = json.dumps({"config": data, "files": files}, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:16]
