"""``ho``'s ``root_solver``: one solve from the root at every decision with changed solver
options (the tree's calls keep the run's), whether or not the subtree is reused."""

from __future__ import annotations

from pathlib import Path

import pytest

from hindsched.core.domain import Scenario
from hindsched.core.dynamics import check_action
from hindsched.core.errors import ConfigError
from hindsched.core.plugins import get_plugin
from hindsched.core.schedule import Schedule, Status
from hindsched.core.simulator import simulate
from hindsched.core.state import State
from hindsched.experiments.config import load_experiment
from hindsched.searches.ho import HindsightOptimization
from hindsched.searches.planner import Planner
from hindsched.solvers.cpsat import CpSatSolver
from hindsched.testing import check_run, same_run

HO = {"exploration_calls": 3, "exploitation_calls": 8}
ROOT = {"max_deterministic_time": 1.0}
DATA = Path(__file__).parents[1] / "data"


def _cell():
    domain = get_plugin("domain", "incapacitated")({"assemblies": 1, "seed": 7})
    return domain, domain.generate()


def _cheap() -> CpSatSolver:
    """The tree's calls: a small fraction of the root's work."""
    return CpSatSolver({"workers": 1, "time_limit_s": 30, "max_deterministic_time": 0.005})


def _walk(ho: HindsightOptimization, domain, state: State, solver, decisions: int):
    """Decisions along the most probable explored outcome of each chosen action (the
    subtree is reused from the second decision on): (state, decision, the root's actions
    after it) triples."""
    out = []
    for _ in range(decisions):
        d = ho.decide(state, domain, solver)
        root = ho._tree.root
        assert root.state == state
        out.append((state, d, set(root.children)))
        kids = [c for c in root.children[d.action].children.values() if c.explored and not c.dead]
        if not kids:
            break
        state = max(kids, key=lambda c: c.prob).state
    return out


def test_every_decision_holds_the_root_plan_of_the_root_solver():
    domain, problem = _cell()
    cheap = _cheap()
    full = Planner(domain, cheap.with_options(**ROOT))  # an independent planner
    ho = HindsightOptimization({**HO, "root_solver": ROOT})
    walk = _walk(ho, domain, State.initial(problem), cheap, 4)
    assert len(walk) == 4
    for state, _, actions in walk:
        plan = full.plan(state)
        assert plan is not None
        assert plan.trajectory.actions[0] in actions
    # one root call per decision, the subtree reused or not; every call in the stats
    assert ho._root.planner is not None and ho._root.planner.calls == 4
    assert sum(d.stats["solver_calls"] for _, d, _ in walk) == (
        ho._planner.planner.calls + ho._root.planner.calls
    )


def test_the_tree_calls_keep_the_run_solver():
    domain, problem = _cell()
    cheap = _cheap()
    ho = HindsightOptimization({**HO, "root_solver": ROOT})
    _walk(ho, domain, State.initial(problem), cheap, 2)
    tree = ho._planner.planner
    assert tree.solver is cheap and tree.calls > 0
    kept = ho._root.planner
    assert ho._root.key == (domain, cheap) and kept.solver.options.max_deterministic_time == 1.0
    assert cheap.options.max_deterministic_time == 0.005  # unchanged
    assert ho._root_planner_for(domain, cheap) is kept
    other = _cheap()  # another run solver: a root planner of its own
    assert ho._root_planner_for(domain, other) is not kept and ho._root.key[1] is other
    plain = HindsightOptimization(HO)
    _walk(plain, domain, State.initial(problem), cheap, 2)
    assert plain._root.planner is None


def test_runs_with_a_root_solver_are_feasible_and_reproducible():
    domain, problem = _cell()
    runs = []
    for _ in range(2):
        ho = HindsightOptimization({**HO, "root_solver": ROOT})
        result = simulate(problem, domain, ho, _cheap(), Scenario(3))
        assert check_run(result, domain) == []
        runs.append(result)
    assert same_run(*runs)


@pytest.mark.parametrize(
    ("root", "message"),
    [
        ("{max_deterministic_tim: 1.0}", r"root_solver.max_deterministic_tim: unknown key"),
        ("{time_limit_s: -1}", r"root_solver.time_limit_s: Input should be greater than 0"),
        ("{time_limit_s: 5}, value: scenarios", r"root_solver is an option of value: tree"),
    ],
)
def test_a_root_solver_the_solver_does_not_take_is_one_line_at_load(tmp_path, root, message):
    path = tmp_path / "bad.yaml"
    text = (DATA / "small-experiment.yaml").read_text()
    old = "{name: ho, exploration_calls: 2, exploitation_calls: 4}"
    assert old in text
    text = text.replace(old, f"{{name: ho, exploration_calls: 2, root_solver: {root}}}")
    path.write_text(text.replace("../../examples", str(DATA.parents[1] / "examples")))
    with pytest.raises(ConfigError, match=message) as info:
        load_experiment(path)
    assert "\n" not in str(info.value) and ": searches[1]: " in str(info.value)


class _Nothing(CpSatSolver):
    """A solver that never finds a schedule (a root call cut short with nothing)."""

    def _solve(self, problem, warm_start, time_limit_s):
        return Schedule(Status.UNKNOWN, solver="nothing")


def test_a_root_call_that_finds_nothing_leaves_a_reused_tree_alive():
    domain, problem = _cell()
    cheap = _cheap()
    ho = HindsightOptimization({**HO, "root_solver": ROOT})
    ((_, d, _),) = _walk(ho, domain, State.initial(problem), cheap, 1)
    kids = [c for c in ho._tree.root.children[d.action].children.values() if c.explored]
    reached = max(kids, key=lambda c: c.prob).state
    # kept: the same domain and run solver
    ho._root.hold(Planner(domain, _Nothing({"workers": 1})), domain, cheap)
    d2 = ho.decide(reached, domain, cheap)
    assert not ho._tree.root.dead and ho._root.planner.calls == 1
    check_action(reached, d2.action)
