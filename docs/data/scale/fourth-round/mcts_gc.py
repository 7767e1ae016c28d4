"""benchmarks/decisions.py with each MCTS decision's garbage-collection pauses in its stats.

    python mcts_gc.py CONFIG --case 100 --method mcts --run R --output F

(run from the repository's root). Adds ``gc_s`` (seconds of collection pauses during the
decision) and ``gc_full`` (full collections) to every decision's stats, to see whether
collections explain the decisions that outlast ``max_time_s``.
"""

import gc
import runpy
import sys
import time

from hindsched.searches import mcts

paused = [0.0, 0]  # seconds paused, full collections
_began = [0.0]


def _on_gc(phase, info):
    if phase == "start":
        _began[0] = time.perf_counter()
    else:
        paused[0] += time.perf_counter() - _began[0]
        paused[1] += info["generation"] == 2


_decide = mcts.MCTS.decide


def decide(self, *args, **kwargs):
    seconds, full = paused
    decision = _decide(self, *args, **kwargs)
    decision.stats["gc_s"] = round(paused[0] - seconds, 4)
    decision.stats["gc_full"] = paused[1] - full
    return decision


gc.callbacks.append(_on_gc)
mcts.MCTS.decide = decide
sys.argv = ["benchmarks/decisions.py", *sys.argv[1:]]
runpy.run_path("benchmarks/decisions.py", run_name="__main__")
