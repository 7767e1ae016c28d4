"""Hierarchical task networks: task leaves, sequential and parallel nodes.

A sequential node orders its children left to right: every leaf of child ``i``
precedes every leaf of child ``i + 1`` (paper Sec. III-A). A parallel node adds
no constraint between its children.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass, field
from typing import Any

from hindsched.core.errors import ProblemError

__all__ = [
    "Leaf",
    "Node",
    "Par",
    "Seq",
    "dump_htn",
    "leaves",
    "parse_htn",
    "precedence_edges",
    "precedence_pairs",
    "replace_leaf",
    "restrict",
]


@dataclass(frozen=True, slots=True)
class Leaf:
    """An atomic task of the network."""

    task: str


class _Inner:
    """A node with children. Its hash and its leaves are computed once, when it is made:
    problems (and so states) hash their network and check its leaves, and a contingency's
    network shares every subtree but one path with its parent's, whose hashes and leaves
    it reuses; the set of leaves lets :func:`replace_leaf` and :func:`restrict` skip the
    subtrees that do not hold a task. Neither is pickled (string hashes differ between
    processes)."""

    __slots__ = ()
    children: tuple[Node, ...]
    _hash: int
    _leaves: tuple[str, ...]
    _leafset: frozenset[str]

    def __post_init__(self) -> None:
        object.__setattr__(self, "_hash", hash((type(self).__name__, self.children)))
        below = tuple(
            t for c in self.children for t in ((c.task,) if isinstance(c, Leaf) else c._leaves)
        )
        object.__setattr__(self, "_leaves", below)
        object.__setattr__(self, "_leafset", frozenset(below))

    def __hash__(self) -> int:
        return self._hash

    def __reduce__(self) -> tuple[Any, ...]:
        return (type(self), (self.children,))


@dataclass(frozen=True, slots=True)
class Seq(_Inner):
    """Children done one after the other, left to right."""

    children: tuple[Node, ...]
    _hash: int = field(init=False, repr=False, compare=False)
    _leaves: tuple[str, ...] = field(init=False, repr=False, compare=False)
    _leafset: frozenset[str] = field(init=False, repr=False, compare=False)
    __hash__ = _Inner.__hash__  # in the class body, or the dataclass writes its own


@dataclass(frozen=True, slots=True)
class Par(_Inner):
    """Children with no ordering between them."""

    children: tuple[Node, ...]
    _hash: int = field(init=False, repr=False, compare=False)
    _leaves: tuple[str, ...] = field(init=False, repr=False, compare=False)
    _leafset: frozenset[str] = field(init=False, repr=False, compare=False)
    __hash__ = _Inner.__hash__  # in the class body, or the dataclass writes its own


Node = Leaf | Seq | Par


def leaves(node: Node) -> Iterator[str]:
    """The task ids of ``node`` from left to right."""
    if isinstance(node, Leaf):
        return iter((node.task,))
    return iter(node._leaves)


def precedence_pairs(node: Node) -> set[tuple[str, str]]:
    """Every pair ``(a, b)`` with ``a`` required to end before ``b`` starts (the full order:
    leaves of an earlier child of a sequential node precede leaves of every later one)."""
    pairs: set[tuple[str, str]] = set()
    _full_pairs(node, pairs)
    return pairs


def _full_pairs(node: Node, pairs: set[tuple[str, str]]) -> None:
    if isinstance(node, Leaf):
        return
    for child in node.children:
        _full_pairs(child, pairs)
    if isinstance(node, Seq):
        groups = [list(leaves(c)) for c in node.children]
        for i, before in enumerate(groups):
            for after in groups[i + 1 :]:
                pairs.update((a, b) for a in before for b in after)


def precedence_edges(node: Node) -> list[tuple[str, str]]:
    """A small edge set with the same transitive closure as :func:`precedence_pairs`.

    Between consecutive children of a sequential node only the last tasks of the
    first (its sinks) are linked to the first tasks of the second (its sources);
    the rest follows by transitivity. Solvers get these edges.
    """
    return list(_edges(node)[2])


_EDGES: dict[int, tuple[Node, tuple[str, ...], tuple[str, ...], tuple[tuple[str, str], ...]]] = {}
_EDGES_KEPT = 100_000  # subtrees remembered (a contingency's network shares all but one path)


def _edges(node: Node) -> tuple[tuple[str, ...], tuple[str, ...], tuple[tuple[str, str], ...]]:
    """``node``'s (sources, sinks, edges inside it), the edges in post-order. Remembered per
    subtree object: a contingency replaces one leaf, and its network keeps every other
    subtree, so only the path to that leaf is walked again."""
    known = _EDGES.get(id(node))
    if known is not None and known[0] is node:
        return known[1], known[2], known[3]
    if isinstance(node, Leaf):
        result: tuple[tuple[str, ...], tuple[str, ...], tuple[tuple[str, str], ...]] = (
            (node.task,),
            (node.task,),
            (),
        )
    else:
        parts = [p for p in (_edges(child) for child in node.children) if p[0]]
        if not parts:
            result = ((), (), ())
        elif isinstance(node, Par):
            result = (
                tuple(t for p in parts for t in p[0]),
                tuple(t for p in parts for t in p[1]),
                tuple(e for p in parts for e in p[2]),
            )
        else:
            inner = [e for p in parts for e in p[2]]
            for (_, sinks, _), (sources, _, _) in itertools.pairwise(parts):
                inner.extend((a, b) for a in sinks for b in sources)
            result = (parts[0][0], parts[-1][1], tuple(inner))
    if len(_EDGES) >= _EDGES_KEPT:
        _EDGES.clear()
    _EDGES[id(node)] = (node, *result)
    return result


def replace_leaf(node: Node, task: str, new: Node) -> Node:
    """Return ``node`` with the leaf of ``task`` replaced by ``new``; every subtree without
    that leaf is kept as it is (the same object)."""
    if isinstance(node, Leaf):
        return new if node.task == task else node
    if task not in node._leafset:
        return node
    children = tuple(replace_leaf(c, task, new) for c in node.children)
    if all(c is old for c, old in zip(children, node.children, strict=True)):
        return node
    return type(node)(children)


def restrict(node: Node, keep: Iterable[str]) -> Node | None:
    """The network projected onto the tasks in ``keep`` (structure kept), or None if empty."""
    wanted = set(keep)

    def walk(n: Node) -> Node | None:
        if isinstance(n, Leaf):
            return n if n.task in wanted else None
        if wanted.isdisjoint(n._leafset):
            return None
        kids = tuple(k for k in (walk(c) for c in n.children) if k is not None)
        if not kids:
            return None
        return kids[0] if len(kids) == 1 else type(n)(kids)

    return walk(node)


def parse_htn(obj: Any, where: str = "htn") -> Node:
    """Read a network from its file form: a task id, ``{seq: [...]}`` or ``{par: [...]}``."""
    if isinstance(obj, str):
        return Leaf(obj)
    if isinstance(obj, Mapping) and len(obj) == 1:
        ((kind, children),) = obj.items()
        if kind in ("seq", "par"):
            if not isinstance(children, list) or not children:
                raise ProblemError(f"{where}.{kind}: expected a non-empty list of nodes")
            nodes = tuple(parse_htn(c, f"{where}.{kind}[{i}]") for i, c in enumerate(children))
            return Seq(nodes) if kind == "seq" else Par(nodes)
    raise ProblemError(
        f"{where}: a node is a task id, {{seq: [nodes]}} or {{par: [nodes]}}, got {obj!r}"
    )


def dump_htn(node: Node) -> Any:
    """The file form of a network (inverse of :func:`parse_htn`)."""
    if isinstance(node, Leaf):
        return node.task
    key = "seq" if isinstance(node, Seq) else "par"
    return {key: [dump_htn(c) for c in node.children]}
