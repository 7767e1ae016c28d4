from __future__ import annotations

import itertools

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hindsched.core.errors import ProblemError
from hindsched.core.htn import (
    Leaf,
    Par,
    Seq,
    dump_htn,
    leaves,
    parse_htn,
    precedence_edges,
    precedence_pairs,
    replace_leaf,
    restrict,
)


def closure(edges, nodes):
    reach = {n: set() for n in nodes}
    for a, b in edges:
        reach[a].add(b)
    changed = True
    while changed:
        changed = False
        for a in nodes:
            extra = set().union(*(reach[b] for b in reach[a])) - reach[a]
            if extra:
                reach[a] |= extra
                changed = True
    return {(a, b) for a in nodes for b in reach[a]}


def test_sequence_of_parallel_groups_orders_every_leaf_pair():
    htn = Seq((Par((Leaf("a"), Leaf("b"))), Leaf("c"), Par((Leaf("d"), Leaf("e")))))
    pairs = precedence_pairs(htn)
    expected = {
        ("a", "c"),
        ("b", "c"),
        ("c", "d"),
        ("c", "e"),
        ("a", "d"),
        ("a", "e"),
        ("b", "d"),
        ("b", "e"),
    }
    assert pairs == expected
    assert set(precedence_edges(htn)) == {("a", "c"), ("b", "c"), ("c", "d"), ("c", "e")}


def test_parallel_node_adds_no_order():
    assert precedence_pairs(Par((Leaf("a"), Seq((Leaf("b"), Leaf("c")))))) == {("b", "c")}


def test_nested_sequence_links_sinks_to_sources_only():
    htn = Seq((Seq((Leaf("a"), Leaf("b"))), Seq((Leaf("c"), Leaf("d")))))
    assert set(precedence_edges(htn)) == {("a", "b"), ("b", "c"), ("c", "d")}
    assert len(precedence_pairs(htn)) == 6


@st.composite
def htns(draw, depth=3):
    counter = itertools.count()

    def node(level):
        if level == 0 or draw(st.booleans()):
            return Leaf(f"t{next(counter)}")
        kids = tuple(node(level - 1) for _ in range(draw(st.integers(1, 3))))
        return Seq(kids) if draw(st.booleans()) else Par(kids)

    return node(depth)


@settings(max_examples=150, deadline=None)
@given(htns())
def test_reduced_edges_have_the_full_order_as_closure(htn):
    nodes = list(leaves(htn))
    assert closure(precedence_edges(htn), nodes) == precedence_pairs(htn)


@settings(max_examples=50, deadline=None)
@given(htns())
def test_file_form_round_trips(htn):
    assert parse_htn(dump_htn(htn)) == htn


@settings(max_examples=100, deadline=None)
@given(htns(), st.data())
def test_edges_of_a_grown_network_that_shares_subtrees_are_those_of_a_fresh_copy(htn, data):
    # a contingency replaces one leaf and keeps every other subtree object: the edges of
    # the shared subtrees are remembered, and must be what a network of new objects gives
    precedence_edges(htn)
    task = data.draw(st.sampled_from(list(leaves(htn))))
    grown = replace_leaf(htn, task, Seq((Leaf(task), Leaf(f"{task}/redo"))))
    fresh = parse_htn(dump_htn(grown))
    assert precedence_edges(grown) == precedence_edges(fresh)
    assert closure(precedence_edges(grown), list(leaves(grown))) == precedence_pairs(grown)


def test_replace_and_restrict():
    htn = Seq((Leaf("a"), Par((Leaf("b"), Leaf("c"))), Leaf("d")))
    grown = replace_leaf(htn, "b", Seq((Leaf("b"), Leaf("b2"))))
    assert ("b2", "d") in precedence_pairs(grown) and ("a", "b2") in precedence_pairs(grown)
    assert restrict(htn, {"a", "d"}) == Seq((Leaf("a"), Leaf("d")))
    assert restrict(htn, {"x"}) is None


@pytest.mark.parametrize(
    "bad", [{"seq": []}, {"loop": ["a"]}, 5, {"seq": "a"}, {"seq": ["a"], "par": ["b"]}]
)
def test_malformed_nodes_are_problem_errors(bad):
    with pytest.raises(ProblemError):
        parse_htn(bad)


@settings(max_examples=100, deadline=None)
@given(htns(), st.data())
def test_remembered_leaves_of_a_grown_network_are_those_of_a_fresh_copy(htn, data):
    # inner nodes keep their leaves (replace_leaf and restrict skip the subtrees without
    # the task): a grown network and its restriction must be what new objects give
    task = data.draw(st.sampled_from(list(leaves(htn))))
    grown = replace_leaf(htn, task, Seq((Leaf(task), Leaf(f"{task}/redo"))))
    fresh = parse_htn(dump_htn(grown))
    assert list(leaves(grown)) == list(leaves(fresh)) == _walk(fresh)
    assert grown == fresh and hash(grown) == hash(fresh)
    keep = data.draw(st.sets(st.sampled_from(list(leaves(grown)))))
    assert restrict(grown, keep) == restrict(fresh, keep)
    assert replace_leaf(grown, "absent", Leaf("x")) is grown  # nothing to replace: the same


def _walk(node):
    return [node.task] if isinstance(node, Leaf) else [t for c in node.children for t in _walk(c)]


def test_pickled_networks_rebuild_their_leaves():
    import pickle

    htn = Seq((Leaf("a"), Par((Leaf("b"), Leaf("c")))))
    copy = pickle.loads(pickle.dumps(htn))
    assert list(leaves(copy)) == ["a", "b", "c"] and copy == htn
    assert replace_leaf(copy, "c", Leaf("d")) == Seq((Leaf("a"), Par((Leaf("b"), Leaf("d")))))
