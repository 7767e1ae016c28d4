"""The incapacitated domain's regime presets (issue 10.3) and the bottleneck placement of
failable tasks."""

from __future__ import annotations

from collections import Counter
from pathlib import Path

import pytest
import yaml
from domain_checks import check_run

from hindsched.core.domain import Scenario
from hindsched.core.errors import ConfigError
from hindsched.core.simulator import simulate
from hindsched.domains.assembly import MERGE, TEST, build_template, human_duration
from hindsched.domains.incapacitated import REGIMES, IncapacitatedDomain
from hindsched.searches.reactive import Reactive
from hindsched.solvers.dispatch import DispatchSolver


@pytest.mark.parametrize("seed", [0, 7, 103])
@pytest.mark.parametrize("assemblies", [1, 2])
def test_mild_is_the_defaults_exactly(seed, assemblies):
    default = IncapacitatedDomain({"seed": seed, "assemblies": assemblies})
    mild = IncapacitatedDomain({"seed": seed, "assemblies": assemblies, "regime": "mild"})
    assert mild.generate() == default.generate()
    assert mild.options.model_dump(exclude={"regime"}) == default.options.model_dump(
        exclude={"regime"}
    )


def test_the_paper_regime_sets_its_preset_and_explicit_options_win():
    paper = IncapacitatedDomain({"regime": "paper"}).options
    for key, value in REGIMES["paper"].items():
        assert getattr(paper, key) == value
    lo, hi = REGIMES["paper"]["recovery_range"]
    override = IncapacitatedDomain({"regime": "paper", "recovery_range": [10, 25]}).options
    assert override.recovery_range == (10, 25)
    # a preset survives the dump-and-validate round trip run specs make
    again = type(paper).model_validate(paper.model_dump(mode="json"))
    assert again == paper
    problem = IncapacitatedDomain({"regime": "paper", "seed": 3}).generate()
    resets = [t.attrs["recovery"] for t in problem.tasks if t.failure]
    assert len(resets) == 4
    assert all(human_duration(lo, 1.5) <= r <= human_duration(hi, 1.5) for r in resets)
    # only the reset durations differ from mild on the same seed
    mild = IncapacitatedDomain({"regime": "mild", "seed": 3}).generate()
    assert [(t.id, t.durations, t.failure) for t in mild.tasks] == [
        (t.id, t.durations, t.failure) for t in problem.tasks
    ]


def test_an_unknown_regime_is_refused():
    with pytest.raises(ConfigError, match="regime: Input should be 'paper' or 'mild'"):
        IncapacitatedDomain({"regime": "wild"})


@pytest.mark.parametrize("seed", range(6))
def test_bottleneck_failable_tasks_sit_on_merges_tests_and_sequential_groups(seed):
    opts = {"seed": seed, "assemblies": 2, "failable_at": "bottleneck"}
    d = IncapacitatedDomain(opts)
    problem = d.generate()
    sequential = build_template(d.options, d.options.min_tasks_per_assembly()).sequential
    fails = [t for t in problem.tasks if t.failure]
    assert Counter(t.attrs["assembly"] for t in fails) == {"A1": 4, "A2": 4}
    for t in fails:
        on_bottleneck = t.kind in (MERGE, TEST) or t.attrs.get("group") in sequential
        assert on_bottleneck, t.id
        assert "H1" in t.durations and len(t.durations) == 2


def test_bottleneck_tops_up_from_other_tasks_when_there_are_too_few():
    # no sequential groups: merge, test and final test leave one failable task to draw
    d = IncapacitatedDomain({"seed": 1, "sequential_groups": 0, "failable_at": "bottleneck"})
    problem = d.generate()
    fails = [t for t in problem.tasks if t.failure]
    assert len(fails) == 4
    human_only = {t.id for t in problem.tasks if set(t.durations) == {"H1"}}
    kinds = Counter(t.kind for t in fails)
    assert kinds[MERGE] + kinds[TEST] == 3 - len(
        {"A1.merge", "A1.test", "A1.final_test"} & human_only
    )


def test_paper_regime_runs_are_valid_executions_with_long_resets():
    d = IncapacitatedDomain({"regime": "paper", "seed": 5, "failure_range": [0.5, 0.5]})
    problem = d.generate()
    failures = 0
    for seed in range(4):
        result = simulate(problem, d, Reactive(), DispatchSolver(), Scenario(seed))
        assert check_run(result, d) == []
        recovers = [e for e in result.schedule if e.task.endswith("/recover")]
        assert all(e.end - e.start >= human_duration(35, 1.5) for e in recovers)
        failures += len(result.failures)
    assert failures > 0, "failure probability 0.5 on four tasks makes some fail"


def _incapacitated_domains(node):
    if isinstance(node, dict):
        if node.get("name") == "incapacitated":
            yield node
        for v in node.values():
            yield from _incapacitated_domains(v)
    elif isinstance(node, list):
        for v in node:
            yield from _incapacitated_domains(v)


def test_every_shipped_paper_config_runs_the_paper_regime():
    configs = sorted((Path(__file__).resolve().parents[2] / "configs" / "paper").glob("*.yaml"))
    found = 0
    for path in configs:
        for d in _incapacitated_domains(yaml.safe_load(path.read_text())):
            assert d.get("regime") == "paper", path.name
            found += 1
    assert found >= 5
