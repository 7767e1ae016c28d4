"""Hierarchical task networks: task leaves, sequential and parallel nodes.

A sequential node orders its children left to right: every leaf of child ``i``
precedes every leaf of child ``i + 1`` (paper Sec. III-A). A parallel node adds
no constraint between its children.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass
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


@dataclass(frozen=True, slots=True)
class Seq:
    """Children done one after the other, left to right."""

    children: tuple[Node, ...]


@dataclass(frozen=True, slots=True)
class Par:
    """Children with no ordering between them."""

    children: tuple[Node, ...]


Node = Leaf | Seq | Par


def leaves(node: Node) -> Iterator[str]:
    """Yield the task ids of ``node`` from left to right."""
    if isinstance(node, Leaf):
        yield node.task
        return
    for child in node.children:
        yield from leaves(child)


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
    edges: list[tuple[str, str]] = []
    _edges(node, edges)
    return edges


def _edges(node: Node, edges: list[tuple[str, str]]) -> tuple[list[str], list[str]]:
    """Append the edges inside ``node``; return its (sources, sinks)."""
    if isinstance(node, Leaf):
        return [node.task], [node.task]
    parts = [_edges(child, edges) for child in node.children]
    parts = [p for p in parts if p[0]]
    if not parts:
        return [], []
    if isinstance(node, Par):
        return [t for p in parts for t in p[0]], [t for p in parts for t in p[1]]
    for (_, sinks), (sources, _) in itertools.pairwise(parts):
        edges.extend((a, b) for a in sinks for b in sources)
    return parts[0][0], parts[-1][1]


def replace_leaf(node: Node, task: str, new: Node) -> Node:
    """Return ``node`` with the leaf of ``task`` replaced by ``new``."""
    if isinstance(node, Leaf):
        return new if node.task == task else node
    children = tuple(replace_leaf(c, task, new) for c in node.children)
    return type(node)(children)


def restrict(node: Node, keep: Iterable[str]) -> Node | None:
    """The network projected onto the tasks in ``keep`` (structure kept), or None if empty."""
    wanted = set(keep)

    def walk(n: Node) -> Node | None:
        if isinstance(n, Leaf):
            return n if n.task in wanted else None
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
