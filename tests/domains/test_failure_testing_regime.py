"""The failure-testing domain's regime presets (issue 10.3): ``mild`` is the defaults, ``paper``
lengthens the rework; generated problems, executions and the latent clairvoyant bound."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml
from domain_checks import check_run

from hindsched.core.domain import Scenario
from hindsched.core.errors import ConfigError
from hindsched.core.scheduling import determinize
from hindsched.core.simulator import check_execution, simulate
from hindsched.core.state import State
from hindsched.domains.assembly import round_half_up
from hindsched.domains.failure_testing import REGIMES, FailureTestingDomain
from hindsched.experiments.clairvoyant import clairvoyant_bound
from hindsched.searches.reactive import Reactive
from hindsched.solvers.cpsat import CpSatSolver
from hindsched.solvers.dispatch import DispatchSolver


def solver() -> CpSatSolver:
    return CpSatSolver({"workers": 1, "time_limit_s": 10})


def reworks(problem):
    return [t.attrs["rework"] for t in problem.tasks if t.kind == "test"]


@pytest.mark.parametrize("seed", [0, 3, 11])
@pytest.mark.parametrize("tasks", [30, 50])
def test_mild_is_the_defaults_exactly(seed, tasks):
    base = {"assemblies": 4, "tasks": tasks, "seed": seed}
    default = FailureTestingDomain(base)
    mild = FailureTestingDomain({**base, "regime": "mild"})
    assert mild.generate() == default.generate()
    assert mild.options.model_dump(exclude={"regime"}) == default.options.model_dump(
        exclude={"regime"}
    )
    assert default.options.regime == "mild" and default.options.rework_range is None


def test_the_paper_regime_sets_its_preset_and_explicit_options_win():
    paper = FailureTestingDomain({"regime": "paper"}).options
    assert REGIMES["paper"] and REGIMES["mild"] == {}
    for key, value in REGIMES["paper"].items():
        assert getattr(paper, key) == value
    override = FailureTestingDomain({"regime": "paper", "rework_range": [10, 25]}).options
    assert override.rework_range == (10, 25) and override.regime == "paper"
    # the preset survives the dump-and-validate round trip that run specs make
    assert type(paper).model_validate(paper.model_dump(mode="json")) == paper


def test_an_unknown_regime_is_refused():
    with pytest.raises(ConfigError, match="regime: Input should be 'paper' or 'mild'"):
        FailureTestingDomain({"regime": "wild"})


@pytest.mark.parametrize(("tasks", "seed"), [(30, 3), (50, 3), (30, 10), (100, 12)])
def test_paper_problems_keep_what_the_paper_states_and_only_lengthen_the_rework(tasks, seed):
    lo, hi = REGIMES["paper"]["rework_range"]
    base = {"assemblies": 4, "tasks": tasks, "seed": seed}
    paper = FailureTestingDomain({**base, "regime": "paper"}).generate()
    mild = FailureTestingDomain(base).generate()
    assert len(paper.tasks) == tasks
    assert [a.id for a in paper.agents] == ["Tester", "Rework", "R1", "R2", "R3", "H1"]
    fails = [t for t in paper.tasks if t.failure]
    assert len(fails) == round_half_up(0.25 * tasks)
    for t in fails:
        for agent, p in t.failure.items():
            assert p == pytest.approx(0.05) if agent == "H1" else 0.10 <= p <= 0.20
    assert all(lo <= r <= hi for r in reworks(paper))
    assert all(r <= 25 for r in reworks(mild))
    # the same cell otherwise: tasks, agents, durations, failure odds, HTN, covers
    strip = lambda p: [  # noqa: E731
        (t.id, t.kind, t.durations, t.failure, t.attrs.get("covers")) for t in p.tasks
    ]
    assert strip(paper) == strip(mild) and paper.htn == mild.htn


def test_paper_regime_runs_are_valid_executions_with_long_reworks():
    """Robots that fail more often than not (p 0.5-0.6): reactive plans with every test
    passing (no rework is anticipated), so the plan never waits on an unscheduled rework."""
    lo = REGIMES["paper"]["rework_range"][0]
    d = FailureTestingDomain(
        {"regime": "paper", "assemblies": 2, "tasks": 16, "seed": 4, "robot_success": (0.4, 0.5)}
    )
    problem = d.generate()
    seen = 0
    for seed in range(4):
        result = simulate(problem, d, Reactive(), DispatchSolver(), Scenario(seed))
        assert check_run(result, d) == []
        done = [e for e in result.schedule if e.task.endswith("/rework")]
        assert all(e.end - e.start >= lo for e in done)
        seen += len(done)
    assert seen > 0, "robots failing half their failable tasks make some test fail"


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_the_paper_regime_bound_on_a_small_cell(seed):
    """No execution lies below the clairvoyant bound, the bound is no lower than the
    failure-free optimum, and no lower than the same cell's bound with mild reworks
    (every rework of the paper regime is longer, so every schedule is)."""
    options = {"assemblies": 1, "tasks": 12, "seed": 5, "robot_success": (0.5, 0.6)}
    paper = FailureTestingDomain({**options, "regime": "paper"})
    mild = FailureTestingDomain(options)
    problem = paper.generate()
    s = Scenario(seed)
    b = clairvoyant_bound(problem, paper, solver(), s)
    assert b.optimal
    free = solver().solve(determinize(State.initial(problem), paper)).makespan
    assert b.lower_bound >= free
    b_mild = clairvoyant_bound(mild.generate(), mild, solver(), s)
    assert b.lower_bound >= b_mild.lower_bound
    result = simulate(problem, paper, Reactive(), solver(), s)
    assert check_execution(result) == []
    assert result.makespan >= b.lower_bound


def _failure_testing_domains(node):
    if isinstance(node, dict):
        if node.get("name") == "failure_testing":
            yield node
        for v in node.values():
            yield from _failure_testing_domains(v)
    elif isinstance(node, list):
        for v in node:
            yield from _failure_testing_domains(v)


def test_table3_runs_the_paper_regime_and_mild_stays_available():
    paper_dir = Path(__file__).resolve().parents[2] / "configs" / "paper"
    table3 = yaml.safe_load((paper_dir / "table3.yaml").read_text())
    found = list(_failure_testing_domains(table3))
    assert found and all(d.get("regime") == "paper" for d in found)
    mild = yaml.safe_load((paper_dir / "table3-mild.yaml").read_text())
    found = list(_failure_testing_domains(mild))
    assert found and all(d.get("regime") == "mild" for d in found)
