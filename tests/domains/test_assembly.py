from __future__ import annotations

from collections import Counter

import pytest

from domains.domain_checks import lowest_groups, sequential_groups
from hindsched.core.errors import ConfigError
from hindsched.core.htn import Leaf, Par, Seq, leaves
from hindsched.core.plugins import registry
from hindsched.core.problem_file import read_problem, write_problem
from hindsched.domains.assembly import (
    AssemblyDomain,
    TemplateOptions,
    build_template,
    round_half_up,
)
from hindsched.domains.failure_testing import FailureTestingDomain
from hindsched.domains.incapacitated import IncapacitatedDomain


def test_the_domains_are_registered_as_plugins():
    domains = registry()["domain"]
    assert {"assembly", "incapacitated", "failure_testing"} <= set(domains)
    assert domains["incapacitated"].source == "built-in"


def test_one_assembly_has_the_shape_of_fig5():
    template = build_template(TemplateOptions())
    assert len(template.tasks) == 26
    assert Counter(t.kind for t in template.tasks) == {
        "subassembly": 20,
        "merge": 1,
        "test": 2,
        "external": 3,
    }
    htn = template.htn
    assert isinstance(htn, Seq)
    subs, merge, test, external, final = htn.children
    assert isinstance(subs, Par) and len(subs.children) == 4
    assert [list(leaves(s)) for s in subs.children] == [
        [f"A1.S{s}.T{i}" for i in range(1, 6)] for s in range(1, 5)
    ]
    assert (merge, test, final) == (Leaf("A1.merge"), Leaf("A1.test"), Leaf("A1.final_test"))
    assert list(leaves(external)) == ["A1.E.T1", "A1.E.T2", "A1.E.T3"]


def test_several_assemblies_are_a_parallel_node_over_assemblies():
    template = build_template(TemplateOptions(assemblies=4))
    assert len(template.tasks) == 104
    assert isinstance(template.htn, Par) and len(template.htn.children) == 4
    for a, child in enumerate(template.htn.children, 1):
        assert isinstance(child, Seq)
        assert {t.split(".")[0] for t in leaves(child)} == {f"A{a}"}


@pytest.mark.parametrize(
    ("assemblies", "expected"),
    [
        (4, {"low": 6, "medium": 12, "high": 18}),  # the paper's four-assembly HTN
        (2, {"low": 3, "medium": 6, "high": 9}),
        (1, {"low": 2, "medium": 3, "high": 5}),  # 1.5, 3, 4.5 rounded half up
    ],
)
def test_constraint_levels_set_the_number_of_sequential_lowest_groups(assemblies, expected):
    for level, count in expected.items():
        template = build_template(TemplateOptions(assemblies=assemblies, constraint_level=level))
        assert len(lowest_groups(template.htn)) == 5 * assemblies
        assert sequential_groups(template.htn) == count
        assert len(template.sequential) == count


def test_an_exact_number_of_sequential_groups_overrides_the_level():
    template = build_template(TemplateOptions(assemblies=4, sequential_groups=20))
    assert sequential_groups(template.htn) == 20
    none = build_template(TemplateOptions(assemblies=4, sequential_groups=0))
    assert sequential_groups(none.htn) == 0


@pytest.mark.parametrize("n", [30, 50, 100, 28, 104])
def test_removing_tasks_hits_the_exact_count_and_keeps_the_structure(n):
    template = build_template(TemplateOptions(assemblies=4, tasks=n, seed=5))
    ids = [t.id for t in template.tasks]
    assert len(ids) == n
    assert sorted(leaves(template.htn)) == sorted(ids)
    kept = set(ids)
    for a in range(1, 5):
        assert {f"A{a}.merge", f"A{a}.test", f"A{a}.final_test"} <= kept
        for s in range(1, 5):
            assert any(t.startswith(f"A{a}.S{s}.") for t in kept), "a subassembly vanished"


def test_durations_are_uniform_integers_and_humans_take_one_and_a_half_times():
    problem = AssemblyDomain({"assemblies": 4, "seed": 2}).generate()
    bases = [t.attrs["base"] for t in problem.tasks]
    assert min(bases) == 10 and max(bases) == 25
    assert all(isinstance(b, int) for b in bases)
    for t in problem.tasks:
        human = t.durations.get("H1")
        robots = [d for a, d in t.durations.items() if a != "H1"]
        assert all(d == t.attrs["base"] for d in robots)
        if human is not None:
            assert human == round_half_up(1.5 * t.attrs["base"])


def test_each_task_has_one_or_two_agents_and_four_human_only_per_assembly():
    problem = AssemblyDomain({"assemblies": 2, "seed": 4}).generate()
    assert [a.id for a in problem.agents] == ["R1", "R2", "R3", "R4", "H1"]
    assert all(1 <= len(t.durations) <= 2 for t in problem.tasks)
    human_only = Counter(t.attrs["assembly"] for t in problem.tasks if set(t.durations) == {"H1"})
    assert human_only == {"A1": 4, "A2": 4}
    assert not any(t.failure for t in problem.tasks)


@pytest.mark.parametrize("cls", [AssemblyDomain, IncapacitatedDomain, FailureTestingDomain])
def test_same_options_and_seed_give_the_same_problem(cls):
    options = {"assemblies": 2, "seed": 9, "constraint_level": "high"}
    one, two = cls(options).generate(), cls(options).generate()
    assert one == two and one.tasks == two.tasks and one.htn == two.htn
    assert cls(options).generate(10) != one
    assert cls({**options, "seed": 10}).generate() == cls(options).generate(10)


def test_the_constraint_level_does_not_change_the_durations():
    low = build_template(TemplateOptions(assemblies=2, constraint_level="low", seed=3))
    high = build_template(TemplateOptions(assemblies=2, constraint_level="high", seed=3))
    assert [t.base for t in low.tasks] == [t.base for t in high.tasks]


@pytest.mark.parametrize("cls", [AssemblyDomain, IncapacitatedDomain, FailureTestingDomain])
def test_generated_problems_round_trip_through_problem_files(tmp_path, cls):
    problem = cls({"assemblies": 2, "seed": 1}).generate()
    for name in ("p.yaml", "p.json"):
        write_problem(problem, tmp_path / name)
        back = read_problem(tmp_path / name)
        assert back == problem


@pytest.mark.parametrize(
    ("options", "message"),
    [
        ({"assemblies": 4, "tasks": 105}, "tasks 105 is more than the 104 tasks of 4 assemblies"),
        ({"assemblies": 4, "tasks": 27}, "fewer than the 28"),
        ({"sequential_groups": 6}, "more than the 5 lowest groups"),
        ({"min_duration": 30}, "min_duration 30 is more than max_duration 25"),
        ({"constraint_level": "extreme"}, "constraint_level"),
        ({"colour": "red"}, "colour: unknown key"),
        ({"assemblies": 0}, "assemblies"),
    ],
)
def test_impossible_options_are_one_clear_error(options, message):
    with pytest.raises(ConfigError, match=message) as err:
        AssemblyDomain(options)
    assert "\n" not in str(err.value)
