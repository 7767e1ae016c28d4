"""Run configurations: YAML mixing plugins by name, each plugin validating its own options.

```yaml
domain: {name: incapacitated, assemblies: 1, seed: 11}   # or: problem: path/to/problem.yaml
solver: {name: cpsat, time_limit_s: 0.5, workers: 1}
searches: [{name: reactive}, {name: ho, exploration_calls: 20}]
simulation: {runs: 30, seed: 0}
executor: {name: process, workers: 2}
```
Only ``yaml.safe_load`` is used. Any mistake is one :class:`ConfigError` line
naming the file and the key; nothing runs.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_serializer

from hindsched.core.errors import ConfigError, HindschedError, InputError
from hindsched.core.options import PluginOptions, coerce_options, format_validation_error
from hindsched.core.plugins import get_plugin

__all__ = [
    "ExecutorConfig",
    "PluginSpec",
    "ResolvedPlugin",
    "RunConfig",
    "SearchSpec",
    "SimulationConfig",
    "StrictModel",
    "load_run_config",
    "read_yaml",
    "resolve_plugin",
    "resolve_search",
]


class StrictModel(BaseModel):
    """Base of configuration models: frozen, unknown keys refused."""

    model_config = ConfigDict(extra="forbid", frozen=True)


class PluginSpec(BaseModel):
    """``{name: ..., <option>: ...}``: a plugin by name and its options."""

    model_config = ConfigDict(extra="allow", frozen=True)
    name: str
    label: str | None = None

    @property
    def options(self) -> dict[str, Any]:
        """The keys other than ``name`` and ``label``."""
        return dict(self.model_extra or {})

    @property
    def title(self) -> str:
        """How results name this plugin: its label, or its name."""
        return self.label or self.name


class SearchSpec(PluginSpec):
    """A search entry: its plugin and options, and optionally its own low-level solver
    (``solver: {name: highs, time_limit_s: 10}``; default: the config's solver)."""

    solver: PluginSpec | None = None

    @model_serializer(mode="wrap")
    def _without_default_solver(self, handler: Any) -> dict[str, Any]:
        # an entry without a solver dumps as before, so config hashes of results stay valid
        data: dict[str, Any] = handler(self)
        if data.get("solver") is None:
            data.pop("solver", None)
        return data


class SimulationConfig(StrictModel):
    """How many simulated runs and from which seed (scenario ``i`` uses ``seed + i``)."""

    runs: int = Field(default=30, ge=1)
    seed: int = Field(default=0, ge=0)
    scenarios: Literal["random", "predefined"] = "random"


class ExecutorConfig(StrictModel):
    """Where runs execute."""

    name: Literal["local", "process", "ray"] = "local"
    workers: int = Field(default=1, ge=1)
    address: str | None = None


class RunConfig(StrictModel):
    """The whole run: a domain and/or a problem file, a solver, searches, simulation, executor.

    With a domain only, its generator makes the problem; with a problem file only, the
    generic ``static`` domain runs it; with both, the file's problem runs under the
    domain's transitions and contingencies."""

    domain: PluginSpec | None = None
    problem: str | None = None
    solver: PluginSpec = PluginSpec(name="cpsat")
    searches: list[SearchSpec] = Field(default_factory=list)
    simulation: SimulationConfig = Field(default_factory=SimulationConfig)
    executor: ExecutorConfig = Field(default_factory=ExecutorConfig)


@dataclass(frozen=True)
class ResolvedPlugin:
    """A plugin class with its validated options."""

    kind: str
    name: str
    cls: type[Any]
    options: PluginOptions
    label: str = ""
    solver: ResolvedPlugin | None = None
    """A search's own solver (None: the config's)."""

    def create(self) -> Any:
        """An instance of the plugin with these options."""
        return self.cls(self.options)


def read_yaml(path: str | Path) -> Any:
    """Parse a YAML (or JSON) file with ``yaml.safe_load``; errors are one line."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise InputError(f"{path}: no such file") from None
    except IsADirectoryError:
        raise InputError(f"{path}: is a directory") from None
    except (OSError, UnicodeDecodeError) as err:
        raise InputError(f"{path}: cannot read: {err}") from None
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError as err:
        mark = getattr(err, "problem_mark", None)
        where = f"{path}:{mark.line + 1}" if mark is not None else str(path)
        problem = getattr(err, "problem", None) or str(err).splitlines()[0]
        raise InputError(f"{where}: malformed YAML: {problem}") from None


def resolve_plugin(kind: str, spec: PluginSpec, where: str) -> ResolvedPlugin:
    """Look ``spec.name`` up among the ``kind`` plugins and validate its options."""
    try:
        cls = get_plugin(kind, spec.name)
        options = coerce_options(cls.Options, spec.options, where)
    except HindschedError as err:
        raise ConfigError(
            f"{where}: {err}" if not str(err).startswith(where) else str(err)
        ) from None
    return ResolvedPlugin(kind, spec.name, cls, options, spec.title)


def resolve_search(
    spec: SearchSpec, where: str, default_solver: ResolvedPlugin | None = None
) -> ResolvedPlugin:
    """Resolve a search entry and, if it names one, its own solver (``where.solver``);
    the search checks its options against the solver it will run with (its own, else
    ``default_solver``, the config's)."""
    search = resolve_plugin("search", spec, where)
    if spec.solver is not None:
        solver = resolve_plugin("solver", spec.solver, f"{where}.solver")
        search = dataclasses.replace(search, solver=solver)
    runs_with = search.solver or default_solver
    check = getattr(search.cls, "check_solver", None)
    if runs_with is not None and check is not None:
        try:
            check(search.options, runs_with.cls, runs_with.options)
        except HindschedError as err:
            raise ConfigError(f"{where}: {err}") from None
    return search


@dataclass(frozen=True)
class LoadedRun:
    """A validated run configuration with its plugins resolved."""

    path: Path
    config: RunConfig
    domain: ResolvedPlugin | None
    problem_path: Path | None
    solver: ResolvedPlugin
    searches: tuple[ResolvedPlugin, ...]


def load_run_config(path: str | Path, data: Mapping[str, Any] | None = None) -> LoadedRun:
    """Read, validate and resolve a run configuration file."""
    path = Path(path)
    raw = read_yaml(path) if data is None else data
    if not isinstance(raw, Mapping):
        raise ConfigError(f"{path}: a run configuration is a mapping of keys")
    try:
        config = RunConfig.model_validate(dict(raw))
    except ValidationError as err:
        raise ConfigError(f"{path}: {format_validation_error(err)}") from None
    try:
        domain = (
            None if config.domain is None else resolve_plugin("domain", config.domain, "domain")
        )
        solver = resolve_plugin("solver", config.solver, "solver")
        searches = tuple(
            resolve_search(s, f"searches[{i}]", solver) for i, s in enumerate(config.searches)
        )
    except ConfigError as err:
        raise ConfigError(f"{path}: {err}") from None
    labels = [s.title for s in config.searches]
    for i, label in enumerate(labels):
        if label in labels[:i]:
            raise ConfigError(
                f"{path}: searches[{i}]: '{label}' appears twice; give one a distinct label"
            )
    problem_path = None
    if config.problem is not None:
        problem_path = (path.parent / config.problem).resolve()
    return LoadedRun(path, config, domain, problem_path, solver, searches)
