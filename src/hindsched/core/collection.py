"""Garbage collection held off while a search decides, and made up for after it.

A full collection walks every object the interpreter holds; a search that keeps a
large tree (MCTS's reused tree and rollout cache, ``ho`` at 100 tasks) makes each
one take 1-2 s, which the automatic collector starts wherever an allocation crosses
its threshold, so inside a decision's budget (docs/sections/scale.md). The simulator
and ``plan`` decide inside :func:`held`, whose end makes at once the collection the
automatic collector would have made meanwhile: the time moves
out of the decision (the cell runs the action meanwhile), and the heap is kept as
bounded as before. The service holds collection the same way and lets it run after
its reply.
"""

from __future__ import annotations

import gc
import time
from collections.abc import Iterator
from contextlib import contextmanager

__all__ = ["Hold", "held"]


class Hold:
    """What a held block's end did: ``catch_up_s``, the seconds of the collection made
    up for (0 when none was due or collection was off for the whole process)."""

    catch_up_s: float = 0.0


@contextmanager
def held() -> Iterator[Hold]:
    """No automatic collection inside the block. At its end, the collection that the
    automatic collector would have made meanwhile is made (before collection is on
    again: its first allocation would otherwise start a young collection first).

    The collector runs generation 0 every ``threshold0`` net allocations, generation 1
    every ``threshold1`` of those and generation 2 every ``threshold2`` of those: the
    block's allocation count gets the collection of the oldest generation whose period
    it covers. Below ``threshold0 * threshold1`` the automatic collector is left to do
    what it would have done anyway.
    """
    hold = Hold()
    was_on = gc.isenabled()
    gc.disable()
    try:
        yield hold
    finally:
        if was_on:
            hold.catch_up_s = _catch_up()
            gc.enable()


def _catch_up() -> float:
    first, second, third = gc.get_threshold()
    if first <= 0:
        return 0.0
    allocated = gc.get_count()[0]
    if allocated >= first * second * third:
        generation = 2
    elif allocated >= first * second:
        generation = 1
    else:
        return 0.0
    began = time.perf_counter()
    gc.collect(generation)
    return time.perf_counter() - began
